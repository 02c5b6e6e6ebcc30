"""Benchmark of abs-campaign (docs/performance.md, "Dispersion campaign"): stops per second
on 1 and 2 local workers, and the campaign's overhead per stop over bare abs-sim runs.

usage: build/pyvenv/bin/abs-bench-campaign [--stops 600] [--repeats 3] [--campaign FILE]
One round is: a campaign on 1 worker, one on 2 workers (a new output folder each, no shrinking
or plots), the same scenario files run one after the other with the campaign task's abs-sim
command line, and this host's own ceiling (two busy processes against one). The rounds are
interleaved so that a change in the shared host's load falls on every figure alike; every
figure is the median over the rounds.

Two kinds of figure: the whole command (Dask start and stop included: a fixed cost of a few
seconds), and the run alone (from the workers being up to the last result; summary.json
"timing"), which is what a stop costs once the cluster runs.
"""
from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from abs_tools.campaign import ROOT, find_abs_sim


def child_cpu() -> float:
    """CPU seconds (user + system) of every waited-for descendant so far: the campaign's client,
    scheduler, nannies, workers and their abs-sim runs are all reaped by their parents."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def campaign(cfg: Path, stops: int, workers: int, out: Path) -> dict:
    t0, c0 = time.monotonic(), child_cpu()
    subprocess.run([sys.executable, "-m", "abs_tools.campaign", "run", str(cfg), "--stops", str(stops),
                    "--seed", "1", "--out", str(out), "--workers", str(workers), "--no-shrink", "--no-plots"],
                   check=False, capture_output=True)
    whole, cpu = time.monotonic() - t0, child_cpu() - c0
    timing = json.loads((out / "summary.json").read_text())["timing"]
    if timing["workers"] != workers:
        raise SystemExit(f"bench_campaign: asked for {workers} workers, the campaign had {timing['workers']}")
    return {"whole": whole, "cpu": cpu, **timing}


def bare(sim: str, files: list[Path], tmp: Path) -> tuple[float, float]:
    t0, c0 = time.monotonic(), child_cpu()
    for f in files:
        subprocess.run([sim, str(f), "--quiet", "--json", str(tmp / "r.json"), "--properties",
                        str(tmp / "p.json"), "--reference-run"], check=False)
    return time.monotonic() - t0, child_cpu() - c0


SPIN = "import time\nt = time.monotonic() + 3.0\nn = 0\nwhile time.monotonic() < t:\n    n += 1\nprint(n)"


def host_ceiling() -> float:
    """The host's own scaling from 1 to 2 busy processes (pure CPU, no I/O): the most any 2-worker
    campaign can reach here. A 2-core host with both cores free gives 2.0."""
    solo = int(subprocess.run([sys.executable, "-c", SPIN], capture_output=True, text=True).stdout)
    ps = [subprocess.Popen([sys.executable, "-c", SPIN], stdout=subprocess.PIPE, text=True) for _ in range(2)]
    pair = sum(int(p.communicate()[0]) for p in ps)
    return pair / solo


def med(xs: list[float]) -> float:
    return statistics.median(xs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stops", type=int, default=600)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--campaign", type=Path, default=ROOT / "hil/campaigns/envelope.toml")
    a = ap.parse_args()
    sim = find_abs_sim(None)
    rounds = []
    n = a.stops
    with tempfile.TemporaryDirectory() as tmp_s:
        tmp = Path(tmp_s)
        for k in range(a.repeats):
            r = {}
            for w in (1, 2):
                r[f"w{w}"] = campaign(a.campaign, n, w, tmp / f"w{w}-{k}")
                r[f"f{w}"] = campaign(a.campaign, 1, w, tmp / f"f{w}-{k}")  # the fixed cost: a 1-stop campaign
            files = sorted((tmp / f"w1-{k}" / "scenarios").glob("stop-*.toml"))
            r["bare"], r["bare_cpu"] = bare(sim, files, tmp)
            r["ceiling"] = host_ceiling()
            rounds.append(r)
            print(f"round {k + 1}: 1 worker {r['w1']['whole']:.1f} s whole / {r['w1']['run_s']:.1f} s run; 2 workers "
                  f"{r['w2']['whole']:.1f} s / {r['w2']['run_s']:.1f} s; bare {r['bare']:.1f} s; "
                  f"host ceiling {r['ceiling']:.2f} x", flush=True)

    def m(f) -> float:
        return med([f(r) for r in rounds])

    def each(f) -> str:
        return ", ".join("%.2f" % f(r) for r in rounds)

    print(f"{n} stops of {a.campaign.name}, seed 1; medians of {a.repeats} interleaved rounds:")
    for w in (1, 2):
        whole, run = m(lambda r: r[f"w{w}"]["whole"]), m(lambda r: r[f"w{w}"]["run_s"])
        print(f"  {w} worker(s): {whole:.1f} s whole command ({n / whole:.2f} stops/s), {run:.1f} s from the "
              f"workers up to the last result ({n / run:.2f} stops/s); a 1-stop campaign takes "
              f"{m(lambda r: r[f'f{w}']['whole']):.1f} s (Dask start and stop)")
    b, bc = m(lambda r: r["bare"]), m(lambda r: r["bare_cpu"])
    print(f"  bare abs-sim, one after the other: {b:.1f} s ({n / b:.2f} stops/s), {bc:.1f} s CPU")
    print(f"  scaling 1 -> 2 workers: {m(lambda r: r['w1']['run_s'] / r['w2']['run_s']):.2f} x run "
          f"({each(lambda r: r['w1']['run_s'] / r['w2']['run_s'])}), "
          f"{m(lambda r: r['w1']['whole'] / r['w2']['whole']):.2f} x whole command; this host's own ceiling "
          f"{m(lambda r: r['ceiling']):.2f} x ({each(lambda r: r['ceiling'])}); scaling over ceiling "
          f"{m(lambda r: r['w1']['run_s'] / r['w2']['run_s'] / r['ceiling']):.2f}")
    print(f"  2 workers busy: abs-sim time over 2 x run time {m(lambda r: r['w2']['abs_sim_s'] / (2 * r['w2']['run_s'])):.3f}")
    # per stop, the fixed cost of a campaign (a 1-stop campaign less one average bare stop) taken off
    for w in (1, 2):
        def per_stop(r, w=w):
            fixed = r[f"f{w}"]["cpu"] - r["bare_cpu"] / n
            return (r[f"w{w}"]["cpu"] - fixed - r["bare_cpu"]) / r["bare_cpu"]
        print(f"  CPU overhead per stop on {w} worker(s) over bare abs-sim: {100 * m(per_stop):.1f} % "
              f"({', '.join('%.1f' % (100 * per_stop(r)) for r in rounds)}); the fixed CPU cost of a campaign "
              f"{m(lambda r: r[f'f{w}']['cpu'] - r['bare_cpu'] / n):.1f} s")
    print(f"  abs-sim's own CPU inside the 1-worker campaign over bare: "
          f"{100 * m(lambda r: (r['w1']['abs_sim_cpu_s'] - r['bare_cpu']) / r['bare_cpu']):.1f} %")
    print(f"  wall overhead per stop on 1 worker (run time over bare): "
          f"{100 * m(lambda r: (r['w1']['run_s'] - r['bare']) / r['bare']):.1f} % "
          f"({each(lambda r: 100 * (r['w1']['run_s'] - r['bare']) / r['bare'])})")


if __name__ == "__main__":
    main()
