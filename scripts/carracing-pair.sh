#!/usr/bin/env bash
# CarRacing's two-run recipe: scripts/carracing-ensemble.sh with two seeds (63-65 min on a 2-core
# AMD EPYC VM), writing OUT_DIR/seed<A>/, seed<B>/, pair_eval100.json and pair_worst.gif.
#   scripts/carracing-pair.sh OUT_DIR [SEED_A=1] [SEED_B=2]      (RECIPE=carracing_cnn_skips for the best)
set -euo pipefail
out=${1:?usage: scripts/carracing-pair.sh OUT_DIR [SEED_A] [SEED_B]}
exec "$(dirname "$0")/carracing-ensemble.sh" "$out" "${2:-1}" "${3:-2}"
