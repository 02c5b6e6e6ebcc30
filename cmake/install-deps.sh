#!/usr/bin/env bash
# Installs what the project needs on Debian 12, only what is missing.
# Debian packages through apt-get (as root, or through sudo); the project's one
# Python home is a venv at build/pyvenv made from Debian's /usr/bin/python3 with
# its system packages (matplotlib, numpy) plus, from PyPI, cantools, python-can, fmpy and
# dask[distributed],
# and the project's hil/python/abs_can (editable).
# fmpy (the FMU's tests, and the FMI 2.0 C headers the FMU is built against) is
# pinned to 0.3.21: later releases require numpy >= 2, which would replace
# Debian's numpy 1.24 in the venv and break Debian's matplotlib built against it.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

packages=(cmake ninja-build gcc g++ pkg-config libgtest-dev libeigen3-dev libtomlplusplus-dev
          python3 python3-venv python3-matplotlib python3-numpy
          liblcm-dev liblcm-bin libglib2.0-dev valgrind iproute2 util-linux
          cppcheck gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
          qemu-system-x86 busybox-static
          clang libclang-rt-14-dev gcovr    # fuzzing (tests/fuzz), coverage (tests/coverage.sh)
          clang-19 llvm-19 libclang-rt-19-dev  # MC/DC of the firmware (tests/mcdc.sh: -fcoverage-mcdc, llvm-cov;
                                            # the profile runtime is only a recommendation of clang-19)
          frama-c-base                      # Eva over the BCU step (tests/frama/check_eva.py)
          libcli11-dev                      # the command lines of abs-bcu and abs-plant
          nlohmann-json3-dev                # the harness's JSON files (hil/include/abs_hil/json.hpp)
          ccache)                           # one compiler cache for the presets' trees (CMakeLists.txt)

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
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import matplotlib, numpy" 2>/dev/null; then
  echo "install-deps: preparing the Python venv at $venv"
  rm -rf "$venv"
  mkdir -p "$here/build"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
# PyPI: cantools (DBC), python-can (bus logs, the abs-lcm interface's base), fmpy; the
# project's own package hil/python/abs_can (abs-lcm interface, abs-replay), editable
if ! "$venv/bin/python" -c "import cantools, can, fmpy, abs_can" 2>/dev/null ||
   [ "$("$venv/bin/python" -c "import abs_can, os; print(os.path.realpath(abs_can.__file__))" 2>/dev/null)" != \
     "$(realpath "$here/hil/python/abs_can/abs_can/__init__.py")" ]; then
  echo "install-deps: installing cantools, python-can, fmpy and hil/python/abs_can into $venv"
  "$venv/bin/pip" install -q --disable-pip-version-check cantools python-can fmpy==0.3.21
  "$venv/bin/pip" install -q --disable-pip-version-check -e "$here/hil/python/abs_can"
fi
# the dispersion campaign's engine (abs_tools.campaign, docs/campaign.md)
if ! "$venv/bin/python" -c "import dask.distributed" 2>/dev/null; then
  echo "install-deps: adding dask[distributed] to the Python venv"
  "$venv/bin/pip" install -q --disable-pip-version-check "dask[distributed]"
fi
# the project's tools, one package (hil/python/abs_tools: abs-campaign, abs-compare, abs-plots,
# abs-tune, abs-fault-sweep, abs-bench-sim, abs-bench-campaign), editable; its dependencies are
# the ones above
if [ "$("$venv/bin/python" -c "import abs_tools, os; print(os.path.realpath(abs_tools.__file__))" 2>/dev/null)" != \
     "$(realpath "$here/hil/python/abs_tools/abs_tools/__init__.py")" ] || [ ! -x "$venv/bin/abs-campaign" ]; then
  echo "install-deps: installing hil/python/abs_tools into $venv"
  "$venv/bin/pip" install -q --disable-pip-version-check --no-deps -e "$here/hil/python/abs_tools"
fi
