"""Real-time factor of the in-process closed loop (a benchmark, not a test).

usage: build/pyvenv/bin/abs-bench-sim [--repeats 7]
Runs abs-sim (release build) on the dry, wet and icy scenarios, each `repeats`
times, and prints the median wall time and simulated seconds per wall second;
then times the whole 7 x 3 comparison (compare.py) once.
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from abs_tools.sim import ROOT, RUNWAYS, SCENARIOS

SIM = ROOT / "build" / "release" / "hil" / "abs-sim"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--skip-comparison", action="store_true")
    a = ap.parse_args()
    if not SIM.exists():
        sys.exit("build the release preset first: cmake --preset release && cmake --build --preset release")
    print(f"{'runway':8} {'sim s':>8} {'median wall s':>14} {'x real time':>12}")
    with tempfile.TemporaryDirectory() as tmp:
        js = Path(tmp) / "r.json"
        for rw in RUNWAYS:
            walls = []
            for _ in range(a.repeats):
                t0 = time.perf_counter()
                subprocess.run([str(SIM), str(SCENARIOS / f"{rw}.toml"), "--quiet", "--json", str(js)], check=False)
                walls.append(time.perf_counter() - t0)
            sim_s = json.loads(js.read_text())["stop_time_s"]
            med = statistics.median(walls)
            print(f"{rw:8} {sim_s:8.2f} {med:14.4f} {sim_s / med:12.0f}")
        if not a.skip_comparison:
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "abs_tools.compare", "--out", str(Path(tmp) / "cmp")],
                           check=True, capture_output=True)
            print(f"whole comparison (21 runs, traces, 8 figures): {time.perf_counter() - t0:.1f} s wall")


if __name__ == "__main__":
    main()
