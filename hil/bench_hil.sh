#!/usr/bin/env bash
# HIL benchmark (not a timed test; docs/performance.md "## HIL"):
#   - real-time runs of the dry stop at 1 kHz over LCM: p50 / p99 / max
#     sensor-to-command latency and deadline misses over the whole stop, against
#     the platform's floor measured beside each run (abs-hil's wake-up probe:
#     a bare SCHED_FIFO thread on the same CPU, DIR/floor.json) and their ratio;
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
fl = [json.loads((out / ("rt%d" % i) / "floor.json").read_text()) for i in range(1, runs + 1)]
ls = [json.loads((out / ("ls%d" % i) / "timing.json").read_text()) for i in range(1, runs + 1)]
ratios = []
for i, (t, f) in enumerate(zip(rt, fl), 1):
    v = t["timing"]
    # the floor: a bare SCHED_FIFO thread on the same CPU during the same run
    # (abs-hil's wake-up probe); the ratio is the HIL's misses over the floor's
    ratio = v["miss_fraction"] / f["miss_fraction"] if f["miss_fraction"] > 0 else float("inf") if v["miss_fraction"] > 0 else 1.0
    ratios.append(ratio)
    print("  real time %d: %-8s latency p50 %6.1f us  p99 %6.1f us  max %8.1f us  misses %4d / %d (%.3f %%)  "
          "floor %.3f %% (probe p99 %.0f us)  ratio %.2f  longest stall %.1f ms" % (
          i, v["verdict"], v["latency_p50_us"], v["latency_p99_us"], v["latency_max_us"], v["deadline_misses"],
          v["periods"], 100 * v["miss_fraction"], 100 * f["miss_fraction"], f["wake_late_p99_us"], ratio,
          v["longest_stall_ms"]))
for i, t in enumerate(ls, 1):
    print("  lockstep  %d: %.2f s simulated in %.2f s wall: %.1f x real time" % (i, t["simulated_s"], t["wall_s"], t["speed_x_realtime"]))
med = lambda xs: statistics.median(xs)
s = {"runs": runs,
     "latency_p50_us": med(t["timing"]["latency_p50_us"] for t in rt),
     "latency_p99_us": med(t["timing"]["latency_p99_us"] for t in rt),
     "latency_max_us": med(t["timing"]["latency_max_us"] for t in rt),
     "deadline_misses": med(t["timing"]["deadline_misses"] for t in rt),
     "miss_fraction": med(t["timing"]["miss_fraction"] for t in rt),
     "floor_miss_fraction": med(f["miss_fraction"] for f in fl),
     "floor_ratio": med(ratios),
     "valid_runs": sum(t["timing"]["verdict"] == "valid" for t in rt),
     "lockstep_x_realtime": med(t["speed_x_realtime"] for t in ls)}
print("medians: latency p50 %.1f us, p99 %.1f us, max %.1f us; deadline misses %.0f (%.3f %%), floor %.3f %%, "
      "ratio %.2f; %d of %d runs valid; lockstep %.1f x real time"
      % (s["latency_p50_us"], s["latency_p99_us"], s["latency_max_us"], s["deadline_misses"], 100 * s["miss_fraction"],
         100 * s["floor_miss_fraction"], s["floor_ratio"], s["valid_runs"], runs, s["lockstep_x_realtime"]))
print("goals:   p99 <= 100 us: %s; misses <= 1.5 x the floor: %s; lockstep >= 10 x: %s" % (
    "met" if s["latency_p99_us"] <= 100 else "NOT met", "met" if s["floor_ratio"] <= 1.5 else "NOT met",
    "met" if s["lockstep_x_realtime"] >= 10 else "NOT met"))
(out / "summary.json").write_text(json.dumps(s, indent=2) + "\n")
PY
