#!/usr/bin/env python3
# The table "skips and scores" in README.md, from the evaluations committed beside it and in the
# full-CNN studies before it:
#   python3 results/carracing_cnn_skips/skips_and_scores.py   (from the repository root)
# Per run alone on the 100 held-out tracks (2e9..): its episodes' median skipped tiles, the episodes
# with a skip, laps finished, mean, IQM, tracks under 750; then the correlation over the runs
# without the aid between the median skips and the IQM (and the mean), and the study's rule.
import glob, json, re, statistics as st

def iqm(xs):
    xs = sorted(xs)
    n = len(xs)
    return st.mean(xs[n // 4 : n - n // 4])

def row(path):
    d = json.load(open(path))
    sk, r = d["skipped_tiles"], d["returns"]
    return {"median_skips": st.median(sk), "with_skips": sum(s > 0 for s in sk), "laps": d["lap_finished_rate"],
            "mean": d["mean"], "std": d["std"], "iqm": iqm(r), "under_750": sum(x < 750 for x in r)}

def seed_of(path):
    return int(re.search(r"-s(\d+)_eval100\.json$", path).group(1))

before = sorted(glob.glob("results/carracing_cnn*/cnn1-s*_eval100.json"), key=seed_of)
aided = sorted(glob.glob("results/carracing_cnn_skips/cnn1_skip5-s*_eval100.json"), key=seed_of)
rows = [("without", seed_of(p), row(p)) for p in before] + [("skip 5", seed_of(p), row(p)) for p in aided]
print("| aid | seed | median skipped tiles | episodes with a skip | laps | mean ± std | IQM | under 750 |")
print("|---|---|---|---|---|---|---|---|")
for aid, seed, r in rows:
    print(f"| {aid} | {seed} | {r['median_skips']:g} | {r['with_skips']} | {r['laps']:.0%} | "
          f"{r['mean']:.1f} ± {r['std']:.1f} | {r['iqm']:.1f} | {r['under_750']} |")
base = [r for aid, _, r in rows if aid == "without"]
x = [r["median_skips"] for r in base]
print(f"\nwithout the aid, {len(base)} runs: median skipped tiles against IQM r = "
      f"{st.correlation(x, [r['iqm'] for r in base]):.2f}, against the mean r = "
      f"{st.correlation(x, [r['mean'] for r in base]):.2f}")
means = [r["mean"] for r in base]
bar = st.mean(means) + st.stdev(means) / 3 ** 0.5
print(f"mean of means {st.mean(means):.1f} (sd {st.stdev(means):.1f} over runs); median of the runs' median "
      f"skips {st.median(x):g}; the aid's bar for three runs' mean of means: {bar:.1f}")
ours = [r for aid, _, r in rows if aid == "skip 5"]
if ours:
    m = st.mean(r["mean"] for r in ours)
    fewer = sum(r["median_skips"] < st.median(x) for r in ours)
    verdict = "adopted" if len(ours) == 3 and m > bar and fewer >= 2 else "not adopted"
    print(f"with the aid, {len(ours)} runs: mean of means {m:.1f}, {fewer} with a median skip count below "
          f"{st.median(x):g}: {verdict}")
