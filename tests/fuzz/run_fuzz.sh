#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (-fsanitize=fuzzer,address,undefined)
# and runs them side by side (one per core), each for N seconds (default 60) on
# its corpus in tests/fuzz/corpus/.
# Fails on any crash, leak, sanitizer report or input that runs longer than 10 s
# (-timeout: one BCU period or decode takes microseconds, so a slow input is a
# hang). usage: tests/fuzz/run_fuzz.sh [seconds]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
secs=${1:-60}
out="$root/build/fuzz"
cc=${CLANG:-$(command -v clang || command -v clang-14 || true)}
[ -n "$cc" ] || { echo "run_fuzz: clang not found (cmake/install-deps.sh installs it)" >&2; exit 1; }
mkdir -p "$out"
fw=("$root"/firmware/src/*.c)
flags=(-std=c99 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
       -fno-omit-frame-pointer -I"$root/firmware/include")
status=0
targets=(decode bcu)
for t in "${targets[@]}"; do
  "$cc" "${flags[@]}" "$root/tests/fuzz/fuzz_$t.c" "${fw[@]}" -lm -o "$out/fuzz_$t"
done
# the targets run side by side, one per core (the machines have two), each for secs
pids=()
for t in "${targets[@]}"; do
  work="$out/corpus_$t"          # grows during the run; the seeds in the tree stay as they are
  mkdir -p "$work"
  echo "run_fuzz: fuzz_$t for $secs s"
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$out/fuzz_$t" -max_total_time="$secs" -timeout=10 -detect_leaks=1 -print_final_stats=1 \
    -artifact_prefix="$out/crash_${t}_" "$work" "$root/tests/fuzz/corpus/$t" >"$out/fuzz_$t.log" 2>&1 &
  pids+=($!)
done
for k in "${!targets[@]}"; do
  t=${targets[$k]}
  log="$out/fuzz_$t.log"
  if ! wait "${pids[$k]}"; then
    echo "run_fuzz: fuzz_$t FAILED (log $log)" >&2
    tail -40 "$log" >&2
    status=1
  fi
  if grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|ALARM: working on the last Unit' "$log"; then
    echo "run_fuzz: fuzz_$t sanitizer report (log $log)" >&2
    status=1
  fi
  grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' "$log" | sed "s/^/run_fuzz: fuzz_$t /" || true
done
exit $status
