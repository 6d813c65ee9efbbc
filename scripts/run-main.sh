#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install dependencies, build, run
# `ppo-train --continuous` on its defaults (arguments are passed on, e.g. --seed 2 --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
exec build/ppo/ppo-train --continuous "$@"
