#!/usr/bin/env bash
# Installs what the project needs on Debian 12, only what is missing.
# Debian packages through apt-get (as root, or through sudo); the project's one
# Python home is a venv at build/pyvenv made from Debian's /usr/bin/python3 with
# its system packages (matplotlib, numpy) plus cantools and dask[distributed] from PyPI.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

packages=(cmake ninja-build gcc g++ pkg-config libgtest-dev libeigen3-dev libtomlplusplus-dev
          python3 python3-venv python3-matplotlib python3-numpy
          liblcm-dev liblcm-bin libglib2.0-dev valgrind iproute2 util-linux
          cppcheck gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
          qemu-system-x86 busybox-static
          clang libclang-rt-14-dev gcovr)   # fuzzing (tests/fuzz), coverage (tests/coverage.sh)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then SUDO=""; elif command -v sudo >/dev/null; then SUDO="sudo"; else
    echo "install-deps: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2; exit 1; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

venv="$here/build/pyvenv"
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import cantools, matplotlib, numpy" 2>/dev/null; then
  echo "install-deps: preparing the Python venv at $venv"
  rm -rf "$venv"
  mkdir -p "$here/build"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
  "$venv/bin/pip" install -q --disable-pip-version-check cantools
fi
# the dispersion campaign's engine (hil/tools/abs_campaign.py, docs/campaign.md)
if ! "$venv/bin/python" -c "import dask.distributed" 2>/dev/null; then
  echo "install-deps: adding dask[distributed] to the Python venv"
  "$venv/bin/pip" install -q --disable-pip-version-check "dask[distributed]"
fi
