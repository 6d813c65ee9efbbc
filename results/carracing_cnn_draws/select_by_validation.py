#!/usr/bin/env python3
# The table "train three, drive which?" in README.md, from the evaluations committed beside it:
#   python3 results/carracing_cnn_draws/select_by_validation.py   (from the repository root)
# Over every triple of the eight runs: all three as one, the best two on the validation tracks as
# one, the best one alone; mean of held-out means and share passing, with jackknife SEs over runs.
import csv, itertools, json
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
def stats(triples, rule):
    scores = [rule(t) for t in triples]
    return sum(m for m, _ in scores) / len(scores), sum(m >= 880 and s <= 60 for m, s in scores) / len(scores)
triples = list(itertools.combinations(order, 3))
print("| rule, over the 56 triples | mean of held-out means | share passing |\n|---|---|---|")
for name, rule in rules.items():
    m, p = stats(triples, rule)
    loo = [stats([t for t in triples if run not in t], rule) for run in order]
    n = len(order)
    se = [((n - 1) / n * sum((x[i] - sum(y[i] for y in loo) / n) ** 2 for x in loo)) ** 0.5 for i in (0, 1)]
    print(f"| {name} | {m:.1f} ± {se[0]:.1f} | {p:.2f} ± {se[1]:.2f} ({round(p * 56)} of 56) |")
def diff(ts):
    a = [rules["the best two on validation as one"](t)[0] - rules["all three as one"](t)[0] for t in ts]
    return sum(a) / len(a), sum(x > 0 for x in a)
d, wins = diff(triples)
loo = [diff([t for t in triples if run not in t])[0] for run in order]
n = len(order)
se = ((n - 1) / n * sum((x - sum(loo) / n) ** 2 for x in loo)) ** 0.5
print(f"\nthe best two minus all three, paired over the triples: {d:+.1f} ± {se:.1f} (higher in {wins} of 56)")
