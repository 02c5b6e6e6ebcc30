#!/usr/bin/env bash
# The CI gates, shown to catch what they are for (label unit, a few seconds):
#   skips   tests/ctest_gated.sh on a fixture project (tests/ci/fixture): fails while a
#           test skips without an allow-list entry, or with one but not its condition;
#           passes when only the allowed skip is left
#   phases  .ci/run with the sanitizer configure broken on purpose (ABS_CI_ASAN_PRESET names
#           no preset) exits non-zero, says which phase failed, and stops that phase at its
#           first failing command (the build step after the configure never runs)
# usage: test_ci_gates.sh SOURCE_DIR WORK_DIR
set -u
src=$1; work=$2
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }
rm -rf "$work"; mkdir -p "$work"
cmake -S "$src/tests/ci/fixture" -B "$work/fx" >/dev/null || { echo "FAIL: fixture configure"; exit 1; }
gate() { ABS_SKIP_ALLOWLIST="$src/tests/ci/fixture/allowlist.txt" "$src/tests/ctest_gated.sh" "$work/j.xml" \
           --test-dir "$work/fx" "$@" >"$work/gate.out" 2>&1; }

gate; rc=$?
cat "$work/gate.out"
[ "$rc" -ne 0 ] && ok "an unlisted skip fails the gate (exit $rc)" || bad "the gate passed with an unlisted skip"
grep -q "NOT ALLOWED: fx.skip_unlisted: skipped, and the allow-list has no entry" "$work/gate.out" \
  && ok "names the unlisted test" || bad "no NOT ALLOWED line for fx.skip_unlisted"
grep -q "NOT ALLOWED: fx.skip_other_condition: skipped, but not with the allowed condition host-could-not-keep-time" \
  "$work/gate.out" && ok "a listed test skipping for another reason fails" || bad "fx.skip_other_condition not refused"
grep -q "allowed skip: fx.skip_listed: SKIP(host-could-not-keep-time)" "$work/gate.out" \
  && ok "the allowed skip is allowed, with its line" || bad "fx.skip_listed not allowed"

gate -E 'unlisted|other_condition'; rc=$?
[ "$rc" -eq 0 ] && ok "only the allowed skip left: the gate passes" || { cat "$work/gate.out"; bad "exit $rc with only the allowed skip"; }

gate -R 'fx.passes'; rc=$?
[ "$rc" -eq 0 ] && grep -q "0 allowed skip(s), 0 not allowed" "$work/gate.out" && ok "no skip: passes" \
  || { cat "$work/gate.out"; bad "no skip: exit $rc"; }

ABS_CI_PHASES=sanitizers ABS_CI_ASAN_PRESET=ci-gate-test-no-such-preset "$src/.ci/run" >"$work/ci.out" 2>&1; rc=$?
cat "$work/ci.out"
[ "$rc" -ne 0 ] && ok ".ci/run exits non-zero ($rc) when the sanitizer configure fails" \
  || bad ".ci/run exited 0 with a broken sanitizer configure"
grep -q "phase 'sanitizers' FAILED" "$work/ci.out" && ok "it names the failed phase" || bad "no 'phase sanitizers FAILED'"
grep -q 'No such preset in .*ci-gate-test-no-such-preset' "$work/ci.out" && ok "the configure error is shown" \
  || bad "the configure error is not in the output"
if grep -q 'No such build preset' "$work/ci.out"; then bad "the phase ran on to the build after its configure failed"
else ok "the phase stopped at its failing configure (no build step ran)"; fi
ABS_CI_PHASES=no-such-phase "$src/.ci/run" >"$work/ci2.out" 2>&1; rc=$?
[ "$rc" -eq 2 ] && ok "an unknown phase is refused (exit 2)" || bad "unknown phase: exit $rc"
exit $fail
