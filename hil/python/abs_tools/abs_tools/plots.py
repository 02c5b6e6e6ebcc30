"""Plots of one braking run from its trace CSV and JSON record.

usage: build/pyvenv/bin/abs-plots --trace T.csv --record R.json --out DIR
Writes DIR/run_overview.png (speeds, slip, friction, pressure, command,
disturbance estimates, trigger percentage).
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from abs_tools.sim import load_trace  # noqa: E402

R_G = 0.35  # only for the wheel linear speed axis; read from the record if present


def moving_mean(x: np.ndarray, n: int) -> np.ndarray:
    if n <= 1 or len(x) < n:
        return x
    c = np.cumsum(np.insert(np.nan_to_num(x), 0, 0.0))
    out = (c[n:] - c[:-n]) / n
    return np.concatenate([np.full(n - 1, out[0]), out])


def trigger_percent(t: np.ndarray, trig: np.ndarray, window_s: float = 0.1) -> np.ndarray:
    dt = np.median(np.diff(t)) if len(t) > 1 else 1e-3
    return 100.0 * moving_mean(trig.astype(float), max(1, int(round(window_s / dt))))


def wheels(tr: dict) -> list[int]:
    return sorted(int(k[4:]) for k in tr if k.startswith("slip") and k[4:].isdigit())


def plot_run(tr: dict, rec: dict, out: Path, radius: float = R_G) -> Path:
    t = tr["t"]
    ws = wheels(tr)
    fig, ax = plt.subplots(4, 2, figsize=(13, 12), sharex=False)
    title = f"{rec.get('scenario', '?')} / {rec.get('algorithm', '?')}  [{rec.get('transport', '')}/{rec.get('mode', '')}]"
    fig.suptitle(f"{title}: {rec.get('distance_m', float('nan')):.1f} m, "
                 f"{rec.get('oracle_ratio', float('nan')):.4f} x oracle, stop {rec.get('stop_time_s', 0):.2f} s")
    a = ax[0, 0]
    a.plot(t, tr["V"], "k", label="aircraft V")
    for w in ws:
        a.plot(t, tr[f"w{w}"] * radius, label=f"wheel {w} R w")
    a.set_ylabel("m/s"); a.legend(); a.set_title("speeds")
    a = ax[0, 1]
    for w in ws:
        a.plot(t, tr[f"slip{w}"], label=f"slip {w}")
        if f"lambda_ref{w}" in tr:
            a.plot(t, tr[f"lambda_ref{w}"], "--", lw=0.8, label=f"reference {w}")
    a.axhline(rec.get("lambda_p", np.nan), color="r", ls=":", label="lambda_p")
    a.set_ylim(-0.02, min(1.0, max(0.3, 1.5 * rec.get("lambda_p", 0.2))))
    a.set_title("slip"); a.legend(fontsize=7)
    a = ax[1, 0]
    for w in ws:
        a.plot(t, tr[f"mu{w}"], label=f"mu {w}")
    a.set_title("friction coefficient"); a.legend()
    a = ax[1, 1]
    if "demand" in tr:  # the pilot's pedal demand, an upper bound for every brake
        a.plot(t, tr["demand"] / 1e6, "k:", lw=0.8, label="pedal demand")
    for w in ws:
        a.plot(t, tr[f"P{w}"] / 1e6, label=f"P {w}")
        if f"x2d{w}" in tr:
            a.plot(t, tr[f"x2d{w}"] / 1e6, "--", lw=0.8, label=f"x2d {w}")
    a.set_ylabel("MPa"); a.set_title("brake pressure"); a.legend(fontsize=7)
    a = ax[2, 0]
    for w in ws:
        a.plot(t, tr[f"cmd{w}"], lw=0.6, label=f"w_m held {w}")
    a.set_ylabel("rad/s"); a.set_title("motor-speed command (EMAC held)"); a.legend()
    a = ax[2, 1]
    z = t <= 0.6
    for w in ws:
        a.plot(t[z], tr[f"cmd{w}"][z], label=f"held {w}")
        if f"u{w}" in tr:
            a.plot(t[z], tr[f"u{w}"][z], ":", lw=0.8, label=f"u(t) {w}")
    a.set_title("command, 0-0.6 s"); a.legend(fontsize=7)
    a = ax[3, 0]
    if "d1_hat0" in tr:
        n = max(1, int(0.05 / max(1e-4, np.median(np.diff(t)))))
        a.plot(t, moving_mean(tr["d1_true0"], n), color="0.6", label="d1 true (50 ms mean)")
        a.plot(t, tr["d1_hat0"], "b", label="d1_hat")
        a.set_ylabel("1/s")
        b = a.twinx()
        b.plot(t, moving_mean(tr["d2_true0"], n) / 1e6, color="#f4a", lw=0.6, label="d2 true (MPa/s)")
        b.plot(t, tr["d2_hat0"] / 1e6, "r", label="d2_hat (MPa/s)")
        a.legend(loc="upper left", fontsize=7); b.legend(loc="upper right", fontsize=7)
    a.set_title("lumped disturbances, wheel 0")
    a = ax[3, 1]
    if "trig0" in tr:
        a.plot(t, trigger_percent(t, tr["trig0"]), label="wheel 0 (100 ms window)")
    a.set_ylim(0, 105); a.set_ylabel("%"); a.set_title(f"trigger percentage (mean {100 * rec.get('trigger_ratio', 0):.1f} %)")
    for row in ax:
        for a in row:
            a.set_xlabel("t (s)"); a.grid(alpha=0.3)
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    path = out / "run_overview.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trace", required=True, type=Path)
    ap.add_argument("--record", required=True, type=Path)
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--wheel-radius", type=float, default=R_G)
    a = ap.parse_args()
    rec = json.loads(a.record.read_text())
    p = plot_run(load_trace(a.trace), rec, a.out, a.wheel_radius)
    print(f"wrote {p}")


if __name__ == "__main__":
    main()
