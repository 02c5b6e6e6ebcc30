#!/usr/bin/env bash
# The main job (README command one): on a fresh Debian 12 machine, as root (or a
# user with sudo and unprivileged user namespaces), install what is missing,
# build the release preset and run NSMCR on the dry runway in real time over LCM
# (abs-bcu and abs-plant as two processes, in a private network namespace),
# printing the score table with its timing verdict and writing the report to
# out/main/. Exit 0: a valid run; 4: the run completed but the host did not keep
# real time (verdict degraded: not a clean result); 6: the BCU's own figures (its
# CPU time and answer time per period, its unanswered periods) missed their
# limits; other: the run failed.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"

cmake/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release

out="$here/out/main"
mkdir -p "$out"
echo "run_main: real-time HIL run, NSMCR, hil/scenarios/dry.toml, LCM udpm (private namespace)"
rc=0
build/release/hil/abs_hil/abs-hil run hil/scenarios/dry.toml --algorithm nsmcr \
  --transport lcm --mode realtime --out "$out" || rc=$?
if [ "$rc" -eq 0 ] && grep -q '"verdict": "degraded"' "$out/record.json"; then
  echo "run_main: THE RUN DID NOT HOLD REAL TIME: its timing verdict is 'degraded' (reasons under the" >&2
  echo "run_main: score table, details in $out/timing.json and floor.json). Its numbers are not a clean result;" >&2
  echo "run_main: run it again on a quieter machine (docs/performance.md, 'Real time on a shared host')." >&2
  exit 4
elif [ "$rc" -eq 0 ]; then
  echo "run_main: the host kept real time (timing verdict 'valid'); report in $out (record.json, summary.txt, trace.csv, timing.json, floor.json and plots)"
elif [ "$rc" -eq 6 ]; then
  echo "run_main: THE BCU MISSED ITS OWN LIMITS: its CPU time or answer time per period, or an unanswered" >&2
  echo "run_main: period (the 'BCU's own figures' line above; $out/bcu_own.json; docs/hil.md)." >&2
else
  echo "run_main: the HIL run failed (exit $rc); see the messages above; partial output in $out" >&2
fi
exit "$rc"
