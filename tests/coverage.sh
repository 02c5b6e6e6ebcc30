#!/usr/bin/env bash
# Firmware line and branch coverage (gcovr) of the unit, closed_loop and faults
# tests in the coverage preset (gcc --coverage). Goal: >= 95 % lines, >= 90 %
# branches of firmware/, checked (gcovr exits non-zero below either). usage: tests/coverage.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cmake --preset coverage >/dev/null
cmake --build --preset coverage
find build/coverage -name '*.gcda' -delete
ctest --preset coverage -L 'unit|closed_loop|faults' -E 'FaultMatrix80'   # the 80 m/s matrix: same paths, 10 x the time
gcovr --root "$root" --filter "$root/firmware/" --exclude-unreachable-branches \
      --fail-under-line 95 --fail-under-branch 90 \
      --txt build/coverage/coverage-firmware.txt --print-summary build/coverage
cat build/coverage/coverage-firmware.txt
