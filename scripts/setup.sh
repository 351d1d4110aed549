#!/usr/bin/env bash
# Installs what ricimaf needs on Debian 12 and is missing; runs apt-get only when something is.
#
#   scripts/setup.sh            the simulator: the build tools and the libraries ricimaf-sim is
#                               built from (Eigen, SUNDIALS, yaml-cpp, CLI11): the README's first
#                               command
#   scripts/setup.sh --all      everything the test suite and CI use besides: Catch2, clang-format,
#                               the ARM cross toolchain of the firmware build and QEMU's Arm
#                               emulator to run it (mps2-an386), the Python binding's
#                               build and test stack (pybind11-dev, python3-dev, python3-venv for
#                               `pip install .`, NumPy, pandas, pytest, Dask's python3-distributed;
#                               matplotlib, PIL and PyYAML for the plot and animation scripts),
#                               MuJoCo and urdfdom for the export checks (docs/export.md) and
#                               doxygen for the API reference (docs/api.md): the README's second command
#   scripts/setup.sh --fuzz     clang and its runtimes for the libFuzzer targets (scripts/fuzz.sh,
#                               docs/reliability.md); combines with --all
set -euo pipefail
packages=(cmake g++ make libeigen3-dev libsundials-dev libyaml-cpp-dev libcli11-dev)
for arg in "$@"; do
  case "$arg" in
  --all)
    packages+=(catch2 clang-format
               gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi qemu-system-arm
               python3 python3-matplotlib python3-pil python3-yaml
               pybind11-dev python3-dev python3-venv python3-numpy python3-pandas python3-pytest python3-distributed
               libmujoco-dev liburdfdom-dev doxygen) ;;
  --fuzz) packages+=(clang libclang-rt-14-dev) ;;
  *)
    echo "setup: unknown option '$arg'; the options are --all (the test suite's packages) and --fuzz (clang for the fuzzers)" >&2
    exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
