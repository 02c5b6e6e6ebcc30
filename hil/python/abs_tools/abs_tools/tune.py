"""Gain tuning with the same effort for every algorithm (docs/tuning.md).

Each algorithm gets one 3 x 3 grid over its two main gains, centred on the
firmware defaults (x1/3, x1, x3), run on the dry, wet and icy runways of
Table 1. The score of a gain pair is the mean distance ratio to the oracle,
plus 1.0 for every runway where a wheel locked above 5 m/s, plus 0.05 for
every runway where the slip exceeded lambda_p after the first 0.3 s.
The event-triggered variants keep NSMC's gains and tune their trigger; their
score adds 0.01 x the mean trigger ratio, so that fewer frames break ties.

usage: build/pyvenv/bin/abs-tune [--out FILE.md]
"""
from __future__ import annotations

import argparse
import itertools
from concurrent.futures import ThreadPoolExecutor

from abs_tools.sim import RUNWAYS, SCENARIOS, algorithms, cpu_count, run_sim

# algorithm -> ((key, default), (key, default)); defaults are the firmware's
GRIDS = {
    "pid":   (("kp", 1.0e7), ("ki", 3.0e8)),
    "qlf":   (("c1", 20.0), ("eps1", 80.0)),
    "blf":   (("c1", 0.05), ("pi_kp", 240.0)),
    "bsmc":  (("c1", 0.05), ("smc_k", 5.0e6)),
    "nsmc":  (("c1", 0.05), ("eps1", 80.0)),
    "nsmcf": (("etm_zeta", 20.0), ("heartbeat_s", 0.02)),
    "nsmcr": (("etm_gamma", 10.0), ("etm_theta", 0.5)),
}
FACTORS = (1.0 / 3.0, 1.0, 3.0)


def score(records: list[dict]) -> float:
    s = sum(r["oracle_ratio"] for r in records) / len(records)
    if records[0]["algorithm"] in ("nsmcf", "nsmcr"):  # fewer frames break the tie
        s += 0.01 * sum(r["trigger_ratio"] for r in records) / len(records)
    s += sum(1.0 for r in records if r["locked_wheel_s"] > 0.0)
    s += sum(0.05 for r in records if r["max_slip_after_onset"] > r["lambda_p"])
    return s


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="write the Markdown table here")
    ap.add_argument("--algorithms", nargs="*", default=list(algorithms()))
    args = ap.parse_args()

    jobs = []
    for alg in args.algorithms:
        (k1, d1), (k2, d2) = GRIDS[alg]
        for f1, f2 in itertools.product(FACTORS, FACTORS):
            gains = {k1: d1 * f1, k2: d2 * f2}
            for rw in RUNWAYS:
                jobs.append((alg, f1, f2, gains, rw))

    def work(job):
        alg, f1, f2, gains, rw = job
        try:
            return job, run_sim(SCENARIOS / f"{rw}.toml", alg, gains)
        except RuntimeError as e:
            return job, {"error": str(e)}

    with ThreadPoolExecutor(max_workers=cpu_count()) as ex:
        results = list(ex.map(work, jobs))

    lines = ["| algorithm | gains | dry | wet | icy | score |", "|---|---|---|---|---|---|"]
    best = {}
    by_point: dict = {}
    for (alg, f1, f2, gains, rw), rec in results:
        by_point.setdefault((alg, f1, f2), (gains, {}))[1][rw] = rec
    for (alg, f1, f2), (gains, recs) in by_point.items():
        if any("error" in r for r in recs.values()):
            cells = ["refused"] * 3
            sc = float("inf")
        else:
            ordered = [recs[rw] for rw in RUNWAYS]
            sc = score(ordered)
            cells = [f"{r['oracle_ratio']:.4f}{' L' if r['locked_wheel_s'] > 0 else ''}"
                     f"{' >p' if r['max_slip_after_onset'] > r['lambda_p'] else ''}" for r in ordered]
        g = ", ".join(f"{k}={v:.4g}" for k, v in gains.items())
        mark = " (default)" if f1 == 1.0 and f2 == 1.0 else ""
        lines.append(f"| {alg} | {g}{mark} | {' | '.join(cells)} | {sc:.4f} |")
        if alg not in best or sc < best[alg][0]:
            best[alg] = (sc, g)
    lines.append("")
    lines.append("Best point per algorithm: " + "; ".join(f"{a}: {g} ({s:.4f})" for a, (s, g) in best.items()))
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(text)


if __name__ == "__main__":
    main()
