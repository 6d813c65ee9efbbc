#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (-DKERB_FUZZ=ON, in $KERB_FUZZ_BUILD, default build-fuzz/)
# and runs each for SECONDS (default 60) from the committed seed corpora in tests/fuzz/corpus/, on
# copies, so a run never edits the committed files. With KERB_FUZZ_RUNS=N each target instead runs
# N inputs from random seed 1, a budget that does not depend on the machine's speed or load, as CI
# wants (a time budget on a busy machine runs few inputs and a different set each time). A target that finds a crash or a broken
# property stops the script with its reproducer (crash-*, in <build>/findings/<target>/); replay one
#   <build>/tests/fuzz/fuzz_<target> <build>/findings/<target>/crash-...
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
dir=${KERB_FUZZ_BUILD:-build-fuzz}
cxx=$(command -v clang++-14 || command -v clang++ || true)
[ -n "$cxx" ] || { echo "fuzz: clang++ not found (Debian: clang-14 libclang-rt-14-dev)" >&2; exit 1; }
# A build directory already configured for fuzzing (scripts/test.sh's sanitizer build) is used as it is.
if ! grep -q "^KERB_FUZZ:BOOL=ON" "$dir/CMakeCache.txt" 2>/dev/null; then
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" -DKERB_FUZZ=ON \
    -DKERB_BUILD_TESTS=OFF -DKERB_BUILD_BENCHMARKS=OFF -DKERB_PYTHON=OFF >/dev/null
fi
targets=(config study track model checkpoint replay actions mujoco_model)
cmake --build "$dir" -j"$(nproc)" --target "${targets[@]/#/fuzz_}"
for t in "${targets[@]}"; do
  work=$(mktemp -d)
  cp -r tests/fuzz/corpus/"$t"/. "$work"/
  mkdir -p "$dir/findings/$t"
  dict=()
  case $t in config | study) dict=(-dict=tests/fuzz/yaml.dict) ;; esac
  if [ -n "${KERB_FUZZ_RUNS:-}" ]; then
    budget=(-runs="$KERB_FUZZ_RUNS" -seed=1)
    echo "fuzz: $t for $KERB_FUZZ_RUNS inputs"
  else
    budget=(-max_total_time="$seconds")
    echo "fuzz: $t for ${seconds}s"
  fi
  if ! "$dir/tests/fuzz/fuzz_$t" "$work" "${dict[@]}" "${budget[@]}" -timeout=20 -rss_limit_mb=4096 \
       -artifact_prefix="$dir/findings/$t/" -print_final_stats=1 > "$dir/findings/$t/log.txt" 2>&1; then
    tail -40 "$dir/findings/$t/log.txt" >&2
    echo "fuzz: $t found a failure; reproducer in $dir/findings/$t/" >&2
    rm -rf "$work"
    exit 1
  fi
  grep -E "stat::number_of_executed_units|stat::new_units_added" "$dir/findings/$t/log.txt" | tr '\n' ' '
  grep -oE "cov: [0-9]+" "$dir/findings/$t/log.txt" | tail -1
  rm -rf "$work"
done
echo "fuzz: every target ran without a failure"
