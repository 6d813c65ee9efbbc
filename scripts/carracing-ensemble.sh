#!/usr/bin/env bash
# CarRacing's ensemble recipes: K seeds of `ppo-train --config RECIPE` (carracing_cnn unless RECIPE
# is set; carracing_cnn_skips is the best) trained at once, one thread each (two: 63-65 min,
# three: 90-100 min on a 2-core AMD EPYC VM), then driven as one
# (ppo-eval --ensemble: their deterministic actions averaged) on the 100 held-out tracks. Writes,
# under OUT_DIR (NAME: pair for two seeds, triple for three, ensemble<K> for more):
#   seed<S>/ ...            the ppo-train runs (their log.txt holds the progress lines)
#   NAME_eval100.json       the ensemble on the held-out tracks 2e9 .. 2e9+99
#   NAME_worst.gif          its worst episode
# Interrupted (Ctrl-C: each run checkpoints and exits), the same command continues every run from
# its checkpoint; a finished run is not trained again. RECIPE, PPO_TRAIN and PPO_EVAL may be set, and
# ENSEMBLE_POLL_S (or PAIR_POLL_S), the seconds between progress lines (60).
#   scripts/carracing-ensemble.sh OUT_DIR SEED SEED [SEED ...]
set -euo pipefail
usage="usage: scripts/carracing-ensemble.sh OUT_DIR SEED SEED [SEED ...]"
me=carracing-ensemble
out=${1:?$usage}
shift
seeds=("$@")
[ ${#seeds[@]} -ge 2 ] || { echo "$me: give at least two seeds ($usage)" >&2; exit 2; }
for s in "${seeds[@]}"; do
  [[ "$s" =~ ^[0-9]+$ ]] || { echo "$me: a seed must be a non-negative integer, not '$s'" >&2; exit 2; }
done
repeated=$(printf '%s\n' "${seeds[@]}" | sort | uniq -d | head -1)
[ -z "$repeated" ] || { echo "$me: the seeds must differ (seed $repeated is given twice)" >&2; exit 2; }
case ${#seeds[@]} in 2) name=pair ;; 3) name=triple ;; *) name=ensemble${#seeds[@]} ;; esac
recipe=${RECIPE:-carracing_cnn}
[[ "$recipe" =~ ^[A-Za-z0-9_]+$ ]] || { echo "$me: RECIPE must name a recipe (e.g. carracing_cnn_skips), not '$recipe'" >&2; exit 2; }
train=${PPO_TRAIN:-build/ppo/ppo-train}
evaluate=${PPO_EVAL:-build/ppo/ppo-eval}
for bin in "$train" "$evaluate"; do
  [ -x "$bin" ] || { echo "$me: $bin is not built (scripts/build.sh build), or set PPO_TRAIN / PPO_EVAL" >&2; exit 2; }
done
poll=${ENSEMBLE_POLL_S:-${PAIR_POLL_S:-60}}
finished() { [ -f "$1/model.bin" ] && grep -q '^ppo-train: done:' "$1/log.txt" 2>/dev/null; }
# Ctrl-C reaches the runs too (one process group): each checkpoints at the end of its update and
# exits, and a second signal would kill it unsaved, so only wait for them. A TERM sent to this
# script alone is passed on.
stopped() { wait; echo "$me: stopped; rerun the same command to continue" >&2; exit "$1"; }
trap 'stopped 130' INT
trap 'kill -TERM $(jobs -p) 2>/dev/null || true; stopped 143' TERM
for s in "${seeds[@]}"; do
  dir="$out/seed$s"
  mkdir -p "$dir"
  if finished "$dir"; then
    echo "$me: $dir is finished"
    continue
  elif [ -f "$dir/checkpoint.bin" ]; then
    echo "$me: $dir continues from its checkpoint"
    "$train" --resume "$dir" >> "$dir/log.txt" 2>&1 &
  else
    "$train" --continuous --config "$recipe" --seed "$s" --threads 1 --out "$dir" > "$dir/log.txt" 2>&1 &
  fi
done
# Each run's last progress line once a minute (steps, steps/s, recent return, last evaluation, ETA),
# and once more when all have ended, so even runs shorter than a poll report where they stopped.
progress() {
  local s line
  for s in "${seeds[@]}"; do
    line=$(grep '^step' "$out/seed$s/log.txt" | tail -1 || true)
    if [ -n "$line" ]; then echo "seed $s: $line"; fi
  done
}
while [ -n "$(jobs -rp)" ]; do
  sleep "$poll"
  progress
done
status=0
for p in $(jobs -p); do wait "$p" || status=$?; done
progress
for s in "${seeds[@]}"; do
  finished "$out/seed$s" || {
    echo "$me: seed $s did not finish (exit $status); see $out/seed$s/log.txt, and rerun the same" \
         "command to continue from its checkpoint" >&2
    exit 1
  }
done
members=()
for s in "${seeds[@]:1}"; do members+=("$out/seed$s"); done
"$evaluate" --checkpoint "$out/seed${seeds[0]}" --ensemble "${members[@]}" --episodes 100 --threads 1 \
  --out "$out/${name}_eval100.json" --worst-video "$out/${name}_worst.gif"
