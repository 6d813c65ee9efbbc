#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install dependencies, build, run.
# The main job is `ppo-train --continuous` on defaults. PPO is not built yet (issue 5), so until it
# is this runs what exists: the CarRacing port's benchmark and a scripted lap replayed to CSV.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
if [ -x build/ppo/ppo-train ]; then
  exec build/ppo/ppo-train --continuous "$@"
fi
echo "ppo-train does not exist yet (PPO is issue 5); running the CarRacing port instead."
build/env/carracing bench
mkdir -p out
printf 'steer,gas,brake\n' > out/straight.csv
for _ in $(seq 300); do printf '0,0.3,0\n' >> out/straight.csv; done
build/env/carracing replay --seed 0 --actions out/straight.csv --out out/replay_seed0.csv \
  --frames out/frames --frame-steps 0,50,100,200
echo "wrote out/replay_seed0.csv and out/frames/*.png"
