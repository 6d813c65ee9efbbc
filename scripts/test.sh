#!/usr/bin/env bash
# Installs dependencies, builds, and passes the tests: the Release build runs every label that is
# not `slow` (`slurm` against a local one-node Slurm when run as root, left out otherwise); an ASan+UBSan build runs the unit tests again. With clang (Debian's
# clang-14) that build is also the fuzzing build, and every fuzz target then runs KERB_FUZZ_RUNS
# inputs (default 5000) from its seed corpus and random seed 1, whatever the machine's speed;
# without clang it is a GCC build, unfuzzed.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
# The Slurm backend's tests need a controller: a one-node Slurm, stopped by pid when the tests end.
if [ "$(id -u)" -eq 0 ]; then
  scripts/slurm-local.sh start
  trap 'scripts/slurm-local.sh stop' EXIT
else
  echo "test.sh: not root, so no local Slurm: the slurm label is left out"
  without=slow\|slurm
fi
(cd build && ctest --output-on-failure -LE "${without:-slow}" -j"$(nproc)")
if [ "${KERB_SKIP_SANITIZE:-0}" != "1" ]; then
  clang=$(command -v clang++-14 || command -v clang++ || true)
  # A build directory configured with the other compiler is made again (CMake cannot switch one).
  if [ -f build-asan/CMakeCache.txt ]; then
    was_clang=no
    grep -q "^CMAKE_CXX_COMPILER:.*clang" build-asan/CMakeCache.txt && was_clang=yes
    if { [ -n "$clang" ] && [ $was_clang = no ]; } || { [ -z "$clang" ] && [ $was_clang = yes ]; }; then
      rm -rf build-asan
    fi
  fi
  if [ -n "$clang" ]; then
    scripts/build.sh build-asan -DCMAKE_CXX_COMPILER="$clang" -DKERB_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DKERB_BUILD_BENCHMARKS=OFF
  else
    scripts/build.sh build-asan -DKERB_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKERB_BUILD_BENCHMARKS=OFF
  fi
  (cd build-asan && ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -L unit -j"$(nproc)")
  if [ -n "$clang" ]; then
    KERB_FUZZ_BUILD=build-asan KERB_FUZZ_RUNS="${KERB_FUZZ_RUNS:-5000}" scripts/fuzz.sh
  fi
fi
echo "tests passed"
