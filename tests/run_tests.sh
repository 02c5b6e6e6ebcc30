#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds the host preset,
# runs every ctest label. Extra arguments go to ctest (e.g. -L unit).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cmake/install-deps.sh
cmake --preset host >/dev/null
cmake --build --preset host
ctest --preset host "$@"
