#!/usr/bin/env bash
# Installs what ricimaf needs on Debian 12 and is missing: the build tools, the libraries
# (Eigen, SUNDIALS, yaml-cpp, CLI11, Catch2), the ARM cross toolchain for the firmware build and
# QEMU's Arm system emulator to run it (mps2-an386),
# and for Python: the binding's build (pybind11-dev, python3-dev, python3-venv for `pip install .`), what it
# runs with and is tested with (python3-numpy, python3-pandas, python3-pytest, python3-distributed
# for Dask), python3-matplotlib, python3-pil and python3-yaml for the plot and animation scripts. Runs apt-get
# only when something is missing.
set -euo pipefail
packages=(cmake g++ make libeigen3-dev libsundials-dev libyaml-cpp-dev libcli11-dev catch2
          gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi qemu-system-arm
          python3 python3-matplotlib python3-pil python3-yaml clang-format
          pybind11-dev python3-dev python3-venv python3-numpy python3-pandas python3-pytest python3-distributed)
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
