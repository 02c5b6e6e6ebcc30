#!/usr/bin/env bash
# Modified condition/decision coverage (MC/DC) of the firmware (docs/verification.md):
# the mcdc preset (clang-19 -fcoverage-mcdc, source-based coverage at -O0 for the C code)
# builds the test programs that run the firmware: the unit tests, the protections', and
# the closed-loop, fault-matrix and hazard tests (the plant and harness in C++ at -O2);
# runs them two at a time, merges their profiles (llvm-profdata-19) and reports every
# file of firmware/src with llvm-cov-19 (--show-mcdc-summary) into
# BUILD/mcdc-firmware.txt, and every condition not shown into BUILD/mcdc-unshown.txt
# (tests/mcdc_unshown.py). Fails when a test program fails, or when the total MC/DC is
# under the floor kept in tests/coverage_floor.txt (key mcdc: a ratchet, like the line
# and branch floors).
# usage: tests/mcdc.sh            (BUILD is build/mcdc; MCDC_BUILD_DIR=DIR for another)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
floor=$(awk '$1 == "mcdc" { print $2 }' tests/coverage_floor.txt)
[ -n "$floor" ] || { echo "mcdc: tests/coverage_floor.txt lacks mcdc" >&2; exit 2; }
command -v clang-19 >/dev/null && command -v llvm-cov-19 >/dev/null || ./cmake/install-deps.sh
for tool in clang-19 llvm-profdata-19 llvm-cov-19; do
  command -v "$tool" >/dev/null || { echo "mcdc: $tool missing (cmake/install-deps.sh installs clang-19 and llvm-19)" >&2; exit 2; }
done
# the test programs that run the firmware, the longest first (the fault matrix is most
# of the time: about 100 s here at -O0)
programs=(tests/faults/test_fault_matrix tests/faults/test_hazards
          tests/closed_loop/test_closed_loop tests/closed_loop/test_auto_reference
          tests/closed_loop/test_emac_pedal_path tests/closed_loop/test_loop_driver
          tests/unit/test_abs_math tests/unit/test_messages tests/unit/test_control_laws tests/unit/test_etm
          tests/unit/test_bcu tests/unit/test_fault_output tests/unit/test_param_checks
          tests/unit/test_slip_reference tests/faults/test_protections)
build=${MCDC_BUILD_DIR:-build/mcdc}
py="$root/build/pyvenv/bin/python"  # the project's Python (cmake/install-deps.sh), as ctest_gated.sh
[ -x "$py" ] || py=/usr/bin/python3
cmake --preset mcdc -B "$build" >/dev/null
cmake --build "$build" --target $(for p in "${programs[@]}"; do basename "$p"; done)
rm -rf "$build/profiles"
mkdir -p "$build/profiles"
export build
printf '%s\n' "${programs[@]}" | xargs -P 2 -I{} sh -c \
  'LLVM_PROFILE_FILE="$build/profiles/$(basename {})-%p.profraw" "$build/{}" --gtest_brief=1 >/dev/null ||
   { echo "mcdc: {} failed (run it alone for its output)" >&2; exit 255; }' ||
  exit 1
objects=()
for p in "${programs[@]}"; do
  objects+=(-object "$build/$p")
done
llvm-profdata-19 merge -sparse "$build"/profiles/*.profraw -o "$build/firmware.profdata"
# the first -object is the binary, the others follow it
llvm-cov-19 report --show-mcdc-summary -instr-profile="$build/firmware.profdata" "${objects[@]:1}" \
  --sources "$root/firmware/src" > "$build/mcdc-firmware.txt"
cat "$build/mcdc-firmware.txt"
llvm-cov-19 show --show-mcdc -instr-profile="$build/firmware.profdata" "${objects[@]:1}" \
  --sources "$root/firmware/src" > "$build/mcdc-show.txt"
"$py" tests/mcdc_unshown.py "$build/mcdc-show.txt" "$root/firmware/src" > "$build/mcdc-unshown.txt"
echo "mcdc: the conditions not shown, with their source: $build/mcdc-unshown.txt"
# TOTAL row: ... MC/DC Conditions, Missed Conditions, Cover (the last three columns)
read -r conditions missed cover < <(awk '$1 == "TOTAL" { print $(NF-2), $(NF-1), $NF }' "$build/mcdc-firmware.txt")
[ -n "${cover:-}" ] || { echo "mcdc: no TOTAL row in $build/mcdc-firmware.txt" >&2; exit 1; }
echo "mcdc: firmware/src: $((conditions - missed)) of $conditions conditions shown independent ($cover), floor $floor % (tests/coverage_floor.txt)"
awk -v c="${cover%\%}" -v f="$floor" 'BEGIN { exit !(c + 0 >= f + 0) }' ||
  { echo "mcdc: $cover is under the floor of $floor %" >&2; exit 1; }
