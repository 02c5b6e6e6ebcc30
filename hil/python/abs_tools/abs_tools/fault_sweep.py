#!/usr/bin/env python3
"""Single sensor faults of the issue-25 vocabulary on the Table 1 runways.

    build/pyvenv/bin/abs-fault-sweep [--abs-sim PATH] [--only TEXT] [--out DIR]

Each fault of FAULTS is appended as a [[fault]] (from START s to the end of
the run) to hil/scenarios/{dry,wet,icy}.toml and to auto/{dry,wet,icy}.toml
(the automatic reference, shown as adry, awet, aicy). Every run is judged by
abs-sim's property checker against the same stop without the fault
(--reference-run). One line per run: the violated properties, the distance
against the fault-free stop (ground-speed faults, where P5 needs it), the
time a wheel was locked and when the caution and manual braking came on.
The figures of docs/safety.md section 2 ("Analytical redundancy") were
measured with it.
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import json
import sys
import tempfile
from pathlib import Path

from abs_tools.sim import run_abs_sim
from abs_tools.sim import SCENARIOS, cpu_count, find_abs_sim, toml_value

START_S = 2.0
TIME_LIMIT_S = 900.0  # per run: an icy stop takes seconds of wall time
BASES = {"dry": "dry.toml", "wet": "wet.toml", "icy": "icy.toml",
         "adry": "auto/dry.toml", "awet": "auto/wet.toml", "aicy": "auto/icy.toml"}
# name -> the [[fault]] keys (kind first); w_ one wheel speed, g_ the ground speed, p_ one pressure
FAULTS = {
    "w_freeze_n": {"kind": "sensor_stuck", "signal": "wheel_speed", "wheel": 0, "noise_std": 0.2},
    "w_bias_lo": {"kind": "sensor_bias", "signal": "wheel_speed", "wheel": 0, "bias": -8.0},
    "w_bias_hi": {"kind": "sensor_bias", "signal": "wheel_speed", "wheel": 0, "bias": 8.0},
    "w_gain_lo": {"kind": "sensor_gain", "signal": "wheel_speed", "wheel": 0, "gain": 0.85},
    "w_gain_hi": {"kind": "sensor_gain", "signal": "wheel_speed", "wheel": 0, "gain": 1.15},
    "w_drift_lo": {"kind": "sensor_drift", "signal": "wheel_speed", "wheel": 0, "rate": -10.0},
    "w_drift_hi": {"kind": "sensor_drift", "signal": "wheel_speed", "wheel": 0, "rate": 10.0},
    "w_bit1": {"kind": "sensor_stuck_bit", "signal": "wheel_speed", "wheel": 0, "bit": 10, "level": 1},
    "w_bit0": {"kind": "sensor_stuck_bit", "signal": "wheel_speed", "wheel": 0, "bit": 12, "level": 0},
    "w_lost": {"kind": "sensor_dropout", "signal": "wheel_speed", "wheel": 0},
    "w_all_freeze_n": {"kind": "sensor_stuck", "signal": "wheel_speed", "wheel": -1, "noise_std": 0.2},
    "g_freeze_n": {"kind": "sensor_stuck", "signal": "ground_speed", "noise_std": 0.1},
    "g_bias_hi": {"kind": "sensor_bias", "signal": "ground_speed", "bias": 3.0},
    "g_bias_lo": {"kind": "sensor_bias", "signal": "ground_speed", "bias": -3.0},
    "g_gain_hi": {"kind": "sensor_gain", "signal": "ground_speed", "gain": 1.08},
    "g_gain_lo": {"kind": "sensor_gain", "signal": "ground_speed", "gain": 0.92},
    "g_drift_hi": {"kind": "sensor_drift", "signal": "ground_speed", "rate": 2.0},
    "g_drift_lo": {"kind": "sensor_drift", "signal": "ground_speed", "rate": -2.0},
    "g_bit1": {"kind": "sensor_stuck_bit", "signal": "ground_speed", "bit": 9, "level": 1},
    "g_lost": {"kind": "sensor_dropout", "signal": "ground_speed"},
    "p_freeze_n": {"kind": "sensor_stuck", "signal": "pressure", "wheel": 0, "noise_std": 20000.0},
    "p_bias_hi": {"kind": "sensor_bias", "signal": "pressure", "wheel": 0, "bias": 1.5e6},
    "p_bias_lo": {"kind": "sensor_bias", "signal": "pressure", "wheel": 0, "bias": -1.5e6},
    "p_gain_hi": {"kind": "sensor_gain", "signal": "pressure", "wheel": 0, "gain": 1.3},
    "p_gain_lo": {"kind": "sensor_gain", "signal": "pressure", "wheel": 0, "gain": 0.7},
    "p_drift_hi": {"kind": "sensor_drift", "signal": "pressure", "wheel": 0, "rate": 1.0e6},
    "p_bit1": {"kind": "sensor_stuck_bit", "signal": "pressure", "wheel": 0, "bit": 12, "level": 1},
}


def run_one(sim: Path, out: Path, base: str, fault: str) -> str:
    keys = dict(FAULTS[fault], start=START_S)
    text = (SCENARIOS / BASES[base]).read_text() + "\n[[fault]]\n" + \
        "".join(f"{k} = {toml_value(v)}\n" for k, v in keys.items())
    path = out / f"{base}_{fault}.toml"
    path.write_text(text)  # kept in --out, beside its record, for a rerun by hand
    res = run_abs_sim(str(sim), text, TIME_LIMIT_S)
    if res["status"] != "ok":
        return f"error: {res['message'][-200:]}"
    r = res["record"]
    path.with_suffix(".json").write_text(json.dumps(r, indent=2))
    ref = r.get("reference_distance_m")
    ratio = f"{r['distance_m'] / ref:6.3f}" if ref else "     -"
    return (f"violated {','.join(res['violated']) or '-':12s} x fault-free {ratio}  "
            f"locked {r['locked_wheel_s']:.3f} s  caution {r['caution_first_s']}  manual {r['manual_first_s']}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--abs-sim", help="the abs-sim binary (default: build/release or build/host)")
    ap.add_argument("--only", default="", help="only the faults whose name contains this, or one base")
    ap.add_argument("--out", help="directory for the scenarios and records (default: a temporary one)")
    a = ap.parse_args()
    sim = Path(a.abs_sim) if a.abs_sim else find_abs_sim()
    if not sim.is_file():
        print(f"fault_sweep: {sim}: not a file", file=sys.stderr)
        return 2
    jobs = [(b, f) for b in BASES for f in FAULTS if not a.only or a.only in f or a.only == b]
    if not jobs:
        print(f"fault_sweep: --only {a.only}: no fault or base of that name", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(a.out) if a.out else Path(tmp)
        out.mkdir(parents=True, exist_ok=True)
        with cf.ThreadPoolExecutor(cpu_count()) as ex:
            for (b, f), line in zip(jobs, ex.map(lambda j: run_one(sim, out, *j), jobs)):
                print(f"{b:5s} {f:11s} {line}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
