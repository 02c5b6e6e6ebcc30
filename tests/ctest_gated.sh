#!/usr/bin/env bash
# ctest, then the skip gate: a test that skipped (ctest's SKIP_RETURN_CODE) counts as a
# pass only when tests/skip_allowlist.txt names it and its output shows the condition
# the list allows (a line "SKIP(condition): ..."). Fails when ctest fails or when any
# other test skipped. usage: tests/ctest_gated.sh JUNIT_FILE CTEST_ARGS...
#   ABS_SKIP_ALLOWLIST  the allow-list (default tests/skip_allowlist.txt; the gate's own test sets it)
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
junit=$1; shift
py="$root/build/pyvenv/bin/python"
[ -x "$py" ] || py=/usr/bin/python3
mkdir -p "$(dirname "$junit")"
rm -f "$junit"
# the outputs in full in the JUnit file: the condition line of a skip can come late
ctest "$@" --output-junit "$(realpath -m "$junit")" --test-output-size-passed 4194304 --test-output-size-failed 4194304
rc=$?
"$py" "$root/tests/check_skips.py" "$junit" "${ABS_SKIP_ALLOWLIST:-$root/tests/skip_allowlist.txt}"
gate=$?
if [ "$rc" -ne 0 ]; then exit "$rc"; fi
exit "$gate"
