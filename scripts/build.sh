#!/usr/bin/env bash
# Configures and builds Kerb. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# Release with -O3 -march=native by default; pass -DKERB_SANITIZE=ON for an ASan+UBSan build.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build}
shift || true
# The Python module is built for Debian's interpreter, where Debian's numpy and pytest live (a pyenv
# python3 earlier on PATH has neither); pass -DPython3_EXECUTABLE=... to choose another.
py=()
case " $* " in *Python3_EXECUTABLE*) ;; *) [ -x /usr/bin/python3 ] && py=(-DPython3_EXECUTABLE=/usr/bin/python3) ;; esac
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DKERB_BUILD_TESTS=ON "${py[@]}" "$@" >/dev/null
cmake --build "$dir" -j"$(nproc)"
