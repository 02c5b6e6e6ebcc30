#!/usr/bin/env bash
# Firmware line and branch coverage (gcovr) of the unit, closed_loop and faults
# tests in the coverage preset (gcc --coverage), held to the floor kept in
# tests/coverage_floor.txt (a ratchet just under today's figures; gcovr exits
# non-zero below either). usage: tests/coverage.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
floor() { awk -v k="$1" '$1 == k { print $2 }' tests/coverage_floor.txt; }
lines=$(floor lines); branches=$(floor branches)
[ -n "$lines" ] && [ -n "$branches" ] || { echo "coverage: tests/coverage_floor.txt lacks lines/branches" >&2; exit 2; }
cmake --preset coverage >/dev/null
cmake --build --preset coverage
find build/coverage -name '*.gcda' -delete
# the 80 m/s matrix: same paths, 10 x the time
tests/ctest_gated.sh build/coverage/ctest-junit.xml --preset coverage -L 'unit|closed_loop|faults' -E 'FaultMatrix80|^ci\.'
echo "coverage: floor $lines % lines, $branches % branches (tests/coverage_floor.txt)"
gcovr --root "$root" --filter "$root/firmware/" --exclude-unreachable-branches \
      --fail-under-line "$lines" --fail-under-branch "$branches" \
      --txt build/coverage/coverage-firmware.txt --print-summary build/coverage
cat build/coverage/coverage-firmware.txt
