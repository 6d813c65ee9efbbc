#!/usr/bin/env bash
# Two ppo-train binaries on the main job, run alternately on an otherwise idle machine: each runs
# `ppo-train --continuous` on its own defaults for UPDATES updates with evaluations off, and prints
# its agent steps/s (wall clock from updates.csv, updates 5 onwards) and, where its log has them,
# the rollout and update seconds per update. This VM's speed drifts, so compare the rounds' ratios.
#   scripts/ab-main-job.sh BINARY_A BINARY_B [ROUNDS=3] [UPDATES=48]
set -euo pipefail
a=${1:?usage: scripts/ab-main-job.sh BINARY_A BINARY_B [ROUNDS] [UPDATES]}
b=${2:?usage: scripts/ab-main-job.sh BINARY_A BINARY_B [ROUNDS] [UPDATES]}
rounds=${3:-3}
updates=${4:-48}
[ "$updates" -gt 8 ] || { echo "ab-main-job: UPDATES must be more than 8" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for k in $(seq "$rounds"); do
  for bin in "$a" "$b"; do
    out="$work/run"
    rm -rf "$out"
    "$bin" --continuous --steps $((updates * 1024)) --set eval_every=0 --set checkpoint_every=0 --out "$out" \
      > "$work/log.txt" 2>&1 || { echo "ab-main-job: $bin failed:" >&2; tail -5 "$work/log.txt" >&2; exit 1; }
    python3 - "$out/updates.csv" "$k" "$bin" <<'PY'
import csv, sys
path, k, binary = sys.argv[1:]
rows = list(csv.DictReader(open(path)))
late = rows[4:]
t0, t1 = float(rows[3]["time_s"]), float(rows[-1]["time_s"])
s0, s1 = int(rows[3]["step"]), int(rows[-1]["step"])
def mean(col):
    vals = [float(r[col]) for r in late if r.get(col)]
    return f"{sum(vals) / len(vals):.3f} s" if vals else "-"
print(f"round {k}  {binary}: {(s1 - s0) / (t1 - t0):.0f} agent steps/s (updates 5-{len(rows)}), "
      f"rollout {mean('rollout_s')}, update {mean('learn_s')}", flush=True)
PY
  done
done
