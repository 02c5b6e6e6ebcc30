#!/usr/bin/env bash
# Modified condition/decision coverage (MC/DC) of the firmware (docs/verification.md):
# the mcdc preset (clang-19 -fcoverage-mcdc, source-based coverage at -O0) builds the
# test programs that link the firmware alone (the unit tests and the protections'),
# runs each, merges their profiles (llvm-profdata-19) and reports every file of
# firmware/src with llvm-cov-19 (--show-mcdc-summary) into build/mcdc/mcdc-firmware.txt.
# Fails when a test program fails, or when the total MC/DC is under the floor kept in
# tests/coverage_floor.txt (key mcdc: a ratchet, like the line and branch floors).
# usage: tests/mcdc.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
floor=$(awk '$1 == "mcdc" { print $2 }' tests/coverage_floor.txt)
[ -n "$floor" ] || { echo "mcdc: tests/coverage_floor.txt lacks mcdc" >&2; exit 2; }
command -v clang-19 >/dev/null && command -v llvm-cov-19 >/dev/null || ./cmake/install-deps.sh
for tool in clang-19 llvm-profdata-19 llvm-cov-19; do
  command -v "$tool" >/dev/null || { echo "mcdc: $tool missing (cmake/install-deps.sh installs clang-19 and llvm-19)" >&2; exit 2; }
done
# the test programs on the firmware alone (tests/unit, tests/faults/test_protections)
programs=(tests/unit/test_abs_math tests/unit/test_messages tests/unit/test_control_laws tests/unit/test_etm
          tests/unit/test_bcu tests/unit/test_fault_output tests/unit/test_param_checks
          tests/unit/test_slip_reference tests/faults/test_protections)
build=build/mcdc
cmake --preset mcdc >/dev/null
cmake --build --preset mcdc --target $(for p in "${programs[@]}"; do basename "$p"; done)
rm -rf "$build/profiles"
mkdir -p "$build/profiles"
objects=()
for p in "${programs[@]}"; do
  LLVM_PROFILE_FILE="$build/profiles/$(basename "$p")-%p.profraw" "$build/$p" --gtest_brief=1 >/dev/null ||
    { echo "mcdc: $p failed (run it alone for its output)" >&2; exit 1; }
  objects+=(-object "$build/$p")
done
llvm-profdata-19 merge -sparse "$build"/profiles/*.profraw -o "$build/firmware.profdata"
# the first -object is the binary, the others follow it
llvm-cov-19 report --show-mcdc-summary -instr-profile="$build/firmware.profdata" "${objects[@]:1}" \
  --sources "$root/firmware/src" > "$build/mcdc-firmware.txt"
cat "$build/mcdc-firmware.txt"
# TOTAL row: ... MC/DC Conditions, Missed Conditions, Cover (the last three columns)
read -r conditions missed cover < <(awk '$1 == "TOTAL" { print $(NF-2), $(NF-1), $NF }' "$build/mcdc-firmware.txt")
[ -n "${cover:-}" ] || { echo "mcdc: no TOTAL row in $build/mcdc-firmware.txt" >&2; exit 1; }
echo "mcdc: firmware/src: $((conditions - missed)) of $conditions conditions shown independent ($cover), floor $floor % (tests/coverage_floor.txt)"
awk -v c="${cover%\%}" -v f="$floor" 'BEGIN { exit !(c + 0 >= f + 0) }' ||
  { echo "mcdc: $cover is under the floor of $floor %" >&2; exit 1; }
