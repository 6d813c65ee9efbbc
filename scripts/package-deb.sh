#!/usr/bin/env bash
# Builds the Debian package: a portable build (no -march=native) installed under /usr, packed by
# CPack. Prints the package's path; install it with `apt install ./kerb_<version>_amd64.deb`.
#   scripts/package-deb.sh [BUILD_DIR]     (default build-deb)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-deb}
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr -DKERB_NATIVE=OFF \
  -DKERB_BUILD_TESTS=OFF -DKERB_BUILD_BENCHMARKS=OFF -DKERB_PYTHON=OFF >/dev/null
cmake --build "$dir" -j"$(nproc)"
(cd "$dir" && cpack -G DEB >/dev/null)
ls "$dir"/kerb_*.deb
