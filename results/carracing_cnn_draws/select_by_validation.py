#!/usr/bin/env python3
# The table "train three, drive which?" in README.md, from the evaluations committed beside it:
#   python3 results/carracing_cnn_draws/select_by_validation.py   (from the repository root)
# Over every triple of the eight runs: all three as one, the best two on the validation tracks as
# one, the best one alone; mean of held-out means and share passing, with jackknife SEs over runs.
import csv, itertools, json, os, sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from draws_stats import jackknife, passes
R = "results"
files = {"s3": f"{R}/carracing_cnn/cnn1-s3", "s4": f"{R}/carracing_cnn/cnn1-s4"}
files.update({f"s{s}": f"{R}/carracing_cnn_value/cnn1-s{s}" for s in (12, 13, 14)})
files.update({f"s{s}": f"{R}/carracing_cnn_draws/cnn1-s{s}" for s in (15, 16, 17)})
val = {k: json.load(open(p + "_validation.json"))["mean"] for k, p in files.items()}
alone = {k: json.load(open(p + "_eval100.json")) for k, p in files.items()}
draws = {r["members"]: r for r in csv.DictReader(open(f"{R}/carracing_cnn_draws/draws/draws.csv"))}
order = list(files)
def draw(ms):
    r = draws["+".join(sorted(ms, key=order.index))]
    return float(r["mean"]), float(r["std"])
rules = {"all three as one": lambda t: draw(t),
         "the best two on validation as one": lambda t: draw(sorted(t, key=lambda m: -val[m])[:2]),
         "the best one on validation alone": lambda t: (lambda e: (e["mean"], e["std"]))(alone[max(t, key=val.get)])}
triples = list(itertools.combinations(order, 3))
mean_of = lambda rule: lambda ts: sum(rule(t)[0] for t in ts) / len(ts)
share_of = lambda rule: lambda ts: sum(passes(*rule(t)) for t in ts) / len(ts)
print("| rule, over the 56 triples | mean of held-out means | share passing |\n|---|---|---|")
for name, rule in rules.items():
    m, m_se = jackknife(triples, set, mean_of(rule))
    p, p_se = jackknife(triples, set, share_of(rule))
    print(f"| {name} | {m:.1f} ± {m_se:.1f} | {p:.2f} ± {p_se:.2f} ({round(p * 56)} of 56) |")
best_two, all_three = rules["the best two on validation as one"], rules["all three as one"]
gain = lambda ts: sum(best_two(t)[0] - all_three(t)[0] for t in ts) / len(ts)
d, se = jackknife(triples, set, gain)
wins = sum(best_two(t)[0] > all_three(t)[0] for t in triples)
print(f"\nthe best two minus all three, paired over the triples: {d:+.1f} ± {se:.1f} (higher in {wins} of 56)")
