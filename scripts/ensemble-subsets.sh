#!/usr/bin/env bash
# Scores every K-member subset of the given runs driving as one (ppo-eval --ensemble) on the same
# held-out tracks, one JSON per subset named by its members' positions in the list (k6_012345 holds
# the first six runs), so how an ensemble's score depends on its size can be read off without
# choosing the members by hand. The last line summarises the subsets as a markdown table row
# (means, spreads, IQMs, how many pass 880 with std <= 60, tracks under 750, laps finished).
# PPO_EVAL, EPISODES (100) and SEED (ppo-eval's first held-out track) may be set in the environment.
#   scripts/ensemble-subsets.sh K OUT_DIR RUN_DIR RUN_DIR ...
set -euo pipefail
usage="usage: scripts/ensemble-subsets.sh K OUT_DIR RUN_DIR RUN_DIR ..."
k=${1:?$usage}
out=${2:?$usage}
shift 2
runs=("$@")
n=${#runs[@]}
[[ "$k" =~ ^[0-9]+$ ]] && [ "$k" -ge 2 ] && [ "$k" -le "$n" ] \
  || { echo "ensemble-subsets: K must be from 2 to the number of runs ($n)" >&2; exit 2; }
for r in "${runs[@]}"; do
  [ -f "$r/model.bin" ] || { echo "ensemble-subsets: $r has no model.bin" >&2; exit 2; }
done
eval_bin=${PPO_EVAL:-build/ppo/ppo-eval}
seed_args=()
[ -n "${SEED:-}" ] && seed_args=(--seed "$SEED")
mkdir -p "$out"
# Every subset as a bit mask over the runs, in increasing order of the mask.
for ((mask = 0; mask < (1 << n); mask++)); do
  members=() name=""
  for ((i = 0; i < n; i++)); do
    if (( mask >> i & 1 )); then members+=("${runs[$i]}"); name+="$i"; fi
  done
  [ ${#members[@]} -eq "$k" ] || continue
  json="$out/k${k}_${name}.json"
  "$eval_bin" --checkpoint "${members[0]}" --ensemble "${members[@]:1}" --episodes "${EPISODES:-100}" \
    "${seed_args[@]}" --threads 1 --out "$json" > "$out/.log" 2>&1 \
    || { echo "ensemble-subsets: ppo-eval failed on $name:" >&2; tail -5 "$out/.log" >&2; exit 1; }
  echo "k${k}_${name}: $(tail -n 1 "$out/.log" | sed 's/^ppo-eval: //')"
done
rm -f "$out/.log"
python3 - "$out" "$k" <<'PY'
import glob, json, statistics, sys
out, k = sys.argv[1:]
evals = [json.load(open(p)) for p in sorted(glob.glob(f"{out}/k{k}_*.json"))]
def span(values, fmt="{:.1f}"):
    return f"{fmt.format(min(values))} to {fmt.format(max(values))}"
means = [e["mean"] for e in evals]
stds = [e["std"] for e in evals]
iqms = [e["distribution"]["iqm"] for e in evals]
lost = [sum(r < 750 for r in e["returns"]) for e in evals]
laps = [100 * e["lap_finished_rate"] for e in evals]
bar = sum(e["mean"] >= 880 and e["std"] <= 60 for e in evals)
# A row of results/carracing_tanh_4m/README.md's table: members, subsets, mean of the means, means,
# std, IQM, subsets at >= 880 with std <= 60 (the project's CarRacing bar), tracks under 750, laps.
print(f"| {k} | {len(evals)} | {statistics.mean(means):.1f} | {span(means)} | {span(stds)} | {span(iqms)} | "
      f"{bar} of {len(evals)} | {span(lost, '{}')} | {span(laps, '{:.0f}%')} |")
PY
