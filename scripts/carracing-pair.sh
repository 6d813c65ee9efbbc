#!/usr/bin/env bash
# CarRacing's two-run recipe: two seeds of `ppo-train --config carracing_cnn` trained side by side,
# one thread each (63-65 min on a 2-core AMD EPYC VM), then driven as one (ppo-eval --ensemble: their
# deterministic actions averaged) on the 100 held-out tracks. Writes, under OUT_DIR:
#   seed<A>/, seed<B>/      the two ppo-train runs (their log.txt holds the progress lines)
#   pair_eval100.json       the pair on the held-out tracks 2e9 .. 2e9+99
#   pair_worst.gif          its worst episode
# Interrupted (Ctrl-C: each run checkpoints and exits), the same command continues both runs from
# their checkpoints; a finished run is not trained again. PPO_TRAIN and PPO_EVAL may be set, and
# PAIR_POLL_S, the seconds between progress lines (60).
#   scripts/carracing-pair.sh OUT_DIR [SEED_A=1] [SEED_B=2]
set -euo pipefail
usage="usage: scripts/carracing-pair.sh OUT_DIR [SEED_A] [SEED_B]"
out=${1:?$usage}
seeds=("${2:-1}" "${3:-2}")
for s in "${seeds[@]}"; do
  [[ "$s" =~ ^[0-9]+$ ]] || { echo "carracing-pair: a seed must be a non-negative integer, not '$s'" >&2; exit 2; }
done
[ "${seeds[0]}" != "${seeds[1]}" ] || { echo "carracing-pair: the two seeds must differ (both are ${seeds[0]})" >&2; exit 2; }
train=${PPO_TRAIN:-build/ppo/ppo-train}
evaluate=${PPO_EVAL:-build/ppo/ppo-eval}
for bin in "$train" "$evaluate"; do
  [ -x "$bin" ] || { echo "carracing-pair: $bin is not built (scripts/build.sh build), or set PPO_TRAIN / PPO_EVAL" >&2; exit 2; }
done
finished() { [ -f "$1/model.bin" ] && grep -q '^ppo-train: done:' "$1/log.txt" 2>/dev/null; }
# Ctrl-C reaches the runs too (one process group): each checkpoints at the end of its update and
# exits, and a second signal would kill it unsaved, so only wait for them. A TERM sent to this
# script alone is passed on.
stopped() { wait; echo "carracing-pair: stopped; rerun the same command to continue" >&2; exit "$1"; }
trap 'stopped 130' INT
trap 'kill -TERM $(jobs -p) 2>/dev/null || true; stopped 143' TERM
for s in "${seeds[@]}"; do
  dir="$out/seed$s"
  mkdir -p "$dir"
  if finished "$dir"; then
    echo "carracing-pair: $dir is finished"
    continue
  elif [ -f "$dir/checkpoint.bin" ]; then
    echo "carracing-pair: $dir continues from its checkpoint"
    "$train" --resume "$dir" >> "$dir/log.txt" 2>&1 &
  else
    "$train" --continuous --config carracing_cnn --seed "$s" --threads 1 --out "$dir" > "$dir/log.txt" 2>&1 &
  fi
done
# Each run's last progress line once a minute (steps, steps/s, recent return, last evaluation, ETA).
while [ -n "$(jobs -rp)" ]; do
  sleep ${PAIR_POLL_S:-60}
  for s in "${seeds[@]}"; do
    line=$(grep '^step' "$out/seed$s/log.txt" | tail -1 || true)
    [ -n "$line" ] && echo "seed $s: $line"
  done
done
status=0
for p in $(jobs -p); do wait "$p" || status=$?; done
for s in "${seeds[@]}"; do
  finished "$out/seed$s" || {
    echo "carracing-pair: seed $s did not finish (exit $status); see $out/seed$s/log.txt, and rerun the same" \
         "command to continue from its checkpoint" >&2
    exit 1
  }
done
"$evaluate" --checkpoint "$out/seed${seeds[0]}" --ensemble "$out/seed${seeds[1]}" --episodes 100 --threads 1 \
  --out "$out/pair_eval100.json" --worst-video "$out/pair_worst.gif"
