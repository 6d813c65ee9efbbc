#!/usr/bin/env bash
# Installs dependencies, builds, and passes the tests: the Release build runs every label that is
# not `slow` (`slurm` against a local one-node Slurm when run as root, skipped by
# KERB_SKIP_SLURM=1 otherwise); an ASan+UBSan build runs the unit tests again.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
# The Slurm backend's tests need a controller: a one-node Slurm, stopped by pid when the tests end.
if [ "$(id -u)" -eq 0 ]; then
  scripts/slurm-local.sh start
  trap 'scripts/slurm-local.sh stop' EXIT
else
  echo "test.sh: not root, so no local Slurm: the slurm tests are skipped (KERB_SKIP_SLURM=1)"
  export KERB_SKIP_SLURM=1
fi
(cd build && ctest --output-on-failure -LE slow -j"$(nproc)")
if [ "${KERB_SKIP_SANITIZE:-0}" != "1" ]; then
  scripts/build.sh build-asan -DKERB_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKERB_BUILD_BENCHMARKS=OFF
  (cd build-asan && ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -L unit -j"$(nproc)")
fi
echo "tests passed"
