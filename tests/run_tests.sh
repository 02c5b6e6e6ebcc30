#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds the host preset,
# runs every ctest label through the skip gate (tests/ctest_gated.sh: a test that
# skips outside tests/skip_allowlist.txt fails the run). Extra arguments go to
# ctest (e.g. -L unit).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cmake/install-deps.sh
cmake --preset host >/dev/null
cmake --build --preset host
tests/ctest_gated.sh build/host/ctest-junit.xml --preset host "$@"
