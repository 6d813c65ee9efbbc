#!/usr/bin/env bash
# Configures and builds Kerb. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# Release with -O3 -march=native by default; pass -DKERB_SANITIZE=ON for an ASan+UBSan build.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build}
shift || true
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DKERB_BUILD_TESTS=ON "$@" >/dev/null
cmake --build "$dir" -j"$(nproc)"
