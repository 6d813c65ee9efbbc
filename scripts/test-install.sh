#!/usr/bin/env bash
# Installs a build into a temporary prefix, then builds and runs tests/consumer against it, the way
# a C++ project would use Kerb: the headers, libraries and CMake files come from the prefix, and so
# do the model and recipe files (pointed at explicitly, since this build's source tree is still here).
#   scripts/test-install.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
for f in lib/cmake/Kerb/KerbConfig.cmake lib/cmake/Kerb/KerbConfigVersion.cmake include/kerb/kerb/version.h \
         include/kerb/env/carracing/car_racing.h share/kerb/models/hopper.xml share/kerb/recipes/cleanrl.yaml \
         share/kerb/studies/collapse_ant.yaml bin/ppo-train bin/study; do
  [ -e "$tmp/prefix/$f" ] || { echo "test-install: $f is not installed" >&2; exit 1; }
done
if grep -rq "$(pwd)" "$tmp/prefix/lib/cmake/Kerb/"; then
  echo "test-install: the installed CMake files name the source or build tree:" >&2
  grep -rn "$(pwd)" "$tmp/prefix/lib/cmake/Kerb/" >&2
  exit 1
fi
cmake -S tests/consumer -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/consumer" -j"$(nproc)" >/dev/null
# The data must come from the prefix: point every lookup there.
KERB_MODEL_DIR="$tmp/prefix/share/kerb/models" KERB_RECIPE_DIR="$tmp/prefix/share/kerb/recipes" "$tmp/consumer/kerb_consumer"
# And an installed command runs from the prefix.
"$tmp/prefix/bin/ppo-train" --env hopper --config cleanrl --print-config | grep -q "norm_obs: true"
echo "test-install: installed, found with find_package(Kerb), consumer built and ran"
