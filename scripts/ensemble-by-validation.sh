#!/usr/bin/env bash
# Chooses an ensemble's members without touching the held-out tracks: scores each run alone on
# the validation tracks (1e9 .., the tracks of the periodic evaluations during training), keeps the
# K with the highest validation mean, and drives those K as one (ppo-eval --ensemble) on the
# held-out tracks (2e9 ..). Writes, under OUT_DIR:
#   validation/<run>.json    each run alone on the validation tracks (kept and reused if present;
#                            VALIDATION_DIR puts them elsewhere, to share them between selections)
#   selection.txt            the runs ranked by validation mean; the first K are the members
#   best<K>_eval<EPISODES>[_seed<SEED>].json   the K as one on the held-out tracks, and
#   best<K>[_seed<SEED>]_worst.gif             its worst episode
# The last line is the ensemble's row of `study evals` (mean +- std and its CI, median, IQM with its
# CI, laps finished, tracks under 750, episodes skipping tiles). PPO_EVAL, STUDY, EPISODES (100),
# VALIDATION_SEED (1000000000) and SEED (ppo-eval's first held-out track) may be set in the
# environment.
#   scripts/ensemble-by-validation.sh K OUT_DIR RUN_DIR RUN_DIR ...
set -euo pipefail
usage="usage: scripts/ensemble-by-validation.sh K OUT_DIR RUN_DIR RUN_DIR ..."
k=${1:?$usage}
out=${2:?$usage}
shift 2
runs=("$@")
n=${#runs[@]}
[[ "$k" =~ ^[0-9]+$ ]] && [ "$k" -ge 1 ] && [ "$k" -le "$n" ] \
  || { echo "ensemble-by-validation: K must be from 1 to the number of runs ($n)" >&2; exit 2; }
declare -A seen=()
for r in "${runs[@]}"; do
  [ -f "$r/model.bin" ] || { echo "ensemble-by-validation: $r has no model.bin" >&2; exit 2; }
  name=$(basename "$r")
  [ -z "${seen[$name]:-}" ] \
    || { echo "ensemble-by-validation: two runs are named $name; their validation files would clash" >&2; exit 2; }
  seen[$name]=1
done
eval_bin=${PPO_EVAL:-build/ppo/ppo-eval}
study_bin=${STUDY:-build/studies/study}
episodes=${EPISODES:-100}
vdir=${VALIDATION_DIR:-$out/validation}
vseed=${VALIDATION_SEED:-1000000000}
mkdir -p "$out" "$vdir"
run_eval() {  # LOG ARGS...: one ppo-eval call, its last lines shown if it fails
  local log=$1
  shift
  "$eval_bin" "$@" --episodes "$episodes" --threads 1 > "$log" 2>&1 \
    || { echo "ensemble-by-validation: ppo-eval $* failed:" >&2; tail -5 "$log" >&2; exit 1; }
}
for r in "${runs[@]}"; do
  json="$vdir/$(basename "$r").json"
  [ -f "$json" ] || run_eval "$out/.log" --checkpoint "$r" --seed "$vseed" --out "$json"
done
# Rank by validation mean (ties keep the order given), and keep the first K. A reused validation
# file must have scored the same tracks.
ranking=$(python3 - "$vdir" "$episodes" "$vseed" "${runs[@]}" <<'PY'
import json, os, sys
vdir, episodes, vseed, runs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
scored = []
for i, run in enumerate(runs):
    path = f"{vdir}/{os.path.basename(run)}.json"
    e = json.load(open(path))
    if e["episodes"] != episodes or e["first_seed"] != vseed:
        sys.exit(f"ensemble-by-validation: {path} scored {e['episodes']} tracks from {e['first_seed']}, "
                 f"not {episodes} from {vseed}; remove it to re-score the run")
    scored.append((-e["mean"], i, run, e["mean"]))
for _, _, run, mean in sorted(scored):
    print(f"{run} {mean:.1f}")
PY
)
mapfile -t ranked <<< "$ranking"
printf '%s\n' "${ranked[@]}" > "$out/selection.txt"
members=()
for line in "${ranked[@]:0:$k}"; do members+=("${line% *}"); done
seed_args=() tag=""
[ -n "${SEED:-}" ] && seed_args=(--seed "$SEED") && tag="_seed$SEED"
json="$out/best${k}_eval${episodes}${tag}.json"
extra=()
[ "$k" -gt 1 ] && extra=(--ensemble "${members[@]:1}")
run_eval "$out/.log" --checkpoint "${members[0]}" "${extra[@]}" "${seed_args[@]}" --out "$json" \
  --worst-video "$out/best${k}${tag}_worst.gif"
rm -f "$out/.log"
"$study_bin" evals "$json" | tail -n 1
