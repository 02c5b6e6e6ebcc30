#!/usr/bin/env bash
# HIL benchmark (not a timed test; docs/performance.md "## HIL"):
#   - real-time runs of the dry stop at 1 kHz over LCM: p50 / p99 / max
#     sensor-to-command latency and deadline misses over the whole stop;
#   - lockstep runs: throughput in simulated seconds per wall second.
# Usage: hil/bench_hil.sh [RUNS (3)] [BUILD_DIR (build/release)]
# Prints each run and the medians; writes out/bench_hil/summary.json.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
runs=${1:-3}
build=${2:-build/release}
hil="$build/hil/abs_hil/abs-hil"
[ -x "$hil" ] || { echo "bench_hil: $hil missing; build first: cmake --preset release && cmake --build --preset release" >&2; exit 2; }
py=build/pyvenv/bin/python
[ -x "$py" ] || py=python3
out=out/bench_hil
rm -rf "$out"
mkdir -p "$out"
echo "bench_hil: $runs real-time + $runs lockstep runs of hil/scenarios/dry.toml over LCM ($(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg))"
for i in $(seq 1 "$runs"); do
  "$hil" run hil/scenarios/dry.toml --transport lcm --mode realtime --out "$out/rt$i" --no-plots --quiet >/dev/null 2>"$out/rt$i.log" \
    || { echo "bench_hil: real-time run $i failed:"; cat "$out/rt$i.log"; exit 1; }
  "$hil" run hil/scenarios/dry.toml --transport lcm --mode lockstep --out "$out/ls$i" --no-plots --quiet >/dev/null 2>"$out/ls$i.log" \
    || { echo "bench_hil: lockstep run $i failed:"; cat "$out/ls$i.log"; exit 1; }
done
"$py" - "$out" "$runs" <<'PY'
import json, statistics, sys, pathlib
out, runs = pathlib.Path(sys.argv[1]), int(sys.argv[2])
rt = [json.loads((out / ("rt%d" % i) / "timing.json").read_text()) for i in range(1, runs + 1)]
ls = [json.loads((out / ("ls%d" % i) / "timing.json").read_text()) for i in range(1, runs + 1)]
for i, t in enumerate(rt, 1):
    print("  real time %d: latency p50 %7.1f us  p99 %7.1f us  max %8.1f us  misses %5d / %d periods (%.3f %%)  "
          "wake-up late p99 %.1f us" % (i, t["latency_p50_us"], t["latency_p99_us"], t["latency_max_us"],
          t["deadline_misses"], t["periods"], 100 * t["miss_fraction"], t["wake_late_p99_us"]))
for i, t in enumerate(ls, 1):
    print("  lockstep  %d: %.2f s simulated in %.2f s wall: %.1f x real time" % (i, t["simulated_s"], t["wall_s"], t["speed_x_realtime"]))
med = lambda k, v: statistics.median(x[k] for x in v)
s = {"runs": runs, "latency_p50_us": med("latency_p50_us", rt), "latency_p99_us": med("latency_p99_us", rt),
     "latency_max_us": med("latency_max_us", rt), "deadline_misses": med("deadline_misses", rt),
     "miss_fraction": med("miss_fraction", rt), "lockstep_x_realtime": med("speed_x_realtime", ls)}
print("medians: latency p50 %.1f us, p99 %.1f us, max %.1f us; deadline misses %.0f (%.3f %%); lockstep %.1f x real time"
      % (s["latency_p50_us"], s["latency_p99_us"], s["latency_max_us"], s["deadline_misses"], 100 * s["miss_fraction"],
         s["lockstep_x_realtime"]))
print("goals:   p99 <= 200 us: %s; misses <= 0.1 %%: %s; lockstep >= 10 x: %s" % (
    "met" if s["latency_p99_us"] <= 200 else "NOT met", "met" if s["miss_fraction"] <= 0.001 else "NOT met",
    "met" if s["lockstep_x_realtime"] >= 10 else "NOT met"))
(out / "summary.json").write_text(json.dumps(s, indent=2) + "\n")
PY
