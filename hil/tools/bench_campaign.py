"""Benchmark of abs-campaign (docs/performance.md, "Dispersion campaign"): stops per second
on 1 and 2 local workers, and the campaign's overhead per stop over bare abs-sim runs.

usage: build/pyvenv/bin/python hil/tools/bench_campaign.py [--stops 600] [--repeats 3] [--campaign FILE]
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
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from abs_campaign import ROOT, find_abs_sim  # noqa: E402


def campaign(cfg: Path, stops: int, workers: int, out: Path) -> dict:
    t0 = time.monotonic()
    subprocess.run([sys.executable, str(ROOT / "hil/tools/abs_campaign.py"), "run", str(cfg), "--stops", str(stops),
                    "--seed", "1", "--out", str(out), "--workers", str(workers), "--no-shrink", "--no-plots"],
                   check=False, capture_output=True)
    whole = time.monotonic() - t0
    timing = json.loads((out / "summary.json").read_text())["timing"]
    if timing["workers"] != workers:
        raise SystemExit(f"bench_campaign: asked for {workers} workers, the campaign had {timing['workers']}")
    return {"whole": whole, **timing}


def bare(sim: str, files: list[Path], tmp: Path) -> float:
    t0 = time.monotonic()
    for f in files:
        subprocess.run([sim, str(f), "--quiet", "--json", str(tmp / "r.json"), "--properties",
                        str(tmp / "p.json"), "--reference-run"], check=False)
    return time.monotonic() - t0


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
    with tempfile.TemporaryDirectory() as tmp_s:
        tmp = Path(tmp_s)
        for k in range(a.repeats):
            w1 = campaign(a.campaign, a.stops, 1, tmp / f"w1-{k}")
            w2 = campaign(a.campaign, a.stops, 2, tmp / f"w2-{k}")
            files = sorted((tmp / f"w1-{k}" / "scenarios").glob("stop-*.toml"))
            b = bare(sim, files, tmp)
            c = host_ceiling()
            rounds.append({"w1": w1, "w2": w2, "bare": b, "ceiling": c})
            print(f"round {k + 1}: 1 worker {w1['whole']:.1f} s whole / {w1['run_s']:.1f} s run; 2 workers "
                  f"{w2['whole']:.1f} s / {w2['run_s']:.1f} s; bare {b:.1f} s; host ceiling {c:.2f} x", flush=True)
    n = a.stops
    w1w, w2w = med([r["w1"]["whole"] for r in rounds]), med([r["w2"]["whole"] for r in rounds])
    w1r, w2r = med([r["w1"]["run_s"] for r in rounds]), med([r["w2"]["run_s"] for r in rounds])
    b = med([r["bare"] for r in rounds])
    start = med([r["w1"]["startup_s"] for r in rounds] + [r["w2"]["startup_s"] for r in rounds])
    print(f"{n} stops of {a.campaign.name}, seed 1; medians of {a.repeats} interleaved rounds:")
    print(f"  1 worker : {w1w:.1f} s whole command ({n / w1w:.2f} stops/s), {w1r:.1f} s run ({n / w1r:.2f} stops/s)")
    print(f"  2 workers: {w2w:.1f} s whole command ({n / w2w:.2f} stops/s), {w2r:.1f} s run ({n / w2r:.2f} stops/s)")
    print(f"  Dask start (cluster up, workers ready): {start:.1f} s")
    print(f"  bare abs-sim, one after the other: {b:.1f} s ({n / b:.2f} stops/s)")
    print(f"  scaling 1 -> 2 workers: {w1w / w2w:.2f} x whole command, {w1r / w2r:.2f} x run "
          f"(round by round: {', '.join('%.2f' % (r['w1']['run_s'] / r['w2']['run_s']) for r in rounds)}); "
          f"this host's own ceiling: {med([r['ceiling'] for r in rounds]):.2f} x "
          f"({', '.join('%.2f' % r['ceiling'] for r in rounds)})")
    print(f"  overhead per stop on 1 worker over bare abs-sim: {100 * (w1r - b) / b:.1f} % run "
          f"({(w1r - b) / n * 1000:.1f} ms a stop), {100 * (w1w - b) / b:.1f} % whole command")
    print(f"  abs-sim's own time inside the 1-worker campaign over bare: "
          f"{100 * (med([r['w1']['abs_sim_s'] for r in rounds]) - b) / b:.1f} %")


if __name__ == "__main__":
    main()
