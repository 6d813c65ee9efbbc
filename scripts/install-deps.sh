#!/usr/bin/env bash
# Installs Kerb's build and test dependencies from Debian 12 packages. Idempotent: packages already
# present are left alone, and apt-get update runs only when something is missing.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libbox2d-dev libeigen3-dev libopencv-dev libnlopt-cxx-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev libgif-dev zlib1g-dev libboost-dev
  # oneDNN: the float convolutions' kernels; its CMake config asks for OpenCL (its GPU runtime),
  # whose headers and library link no package here pulls in without recommends
  libdnnl-dev ocl-icd-opencl-dev
  # libmujoco-dev's CMake target names libqhull_r's include folder, which libqhull-dev provides.
  libmujoco-dev libqhull-dev libosmesa6-dev
  # the Python module (python/) and its tests
  pybind11-dev python3-dev python3-numpy python3-pytest
  # the Slurm backend's tests run against a one-node Slurm (scripts/slurm-local.sh)
  slurmctld slurmd slurm-client munge
  # the sanitizer and fuzzing build (scripts/test.sh, scripts/fuzz.sh): clang with libFuzzer
  clang-14 libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
