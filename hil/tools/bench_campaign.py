"""Benchmark of abs-campaign (docs/performance.md, "Dispersion campaign"): stops per second
on 1 and 2 local workers, and the campaign's overhead per stop over bare abs-sim runs.

usage: build/pyvenv/bin/python hil/tools/bench_campaign.py [--stops 60] [--repeats 3] [--campaign FILE]
Each figure is the median of --repeats campaigns (a new output folder each time, no shrinking or
plots, Dask start and stop included). The bare figure runs the same scenario files one after the
other with the same abs-sim command line as a campaign task, in this process.
"""
from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from abs_campaign import ROOT, find_abs_sim  # noqa: E402


def campaign(cfg: Path, stops: int, workers: int, out: Path) -> float:
    t0 = time.monotonic()
    subprocess.run([sys.executable, str(ROOT / "hil/tools/abs_campaign.py"), "run", str(cfg), "--stops", str(stops),
                    "--seed", "1", "--out", str(out), "--workers", str(workers), "--no-shrink", "--no-plots"],
                   check=False, capture_output=True)
    return time.monotonic() - t0


SPIN = "import time\nt = time.monotonic() + 3.0\nn = 0\nwhile time.monotonic() < t:\n    n += 1\nprint(n)"


def host_ceiling() -> float:
    """The host's own scaling from 1 to 2 busy processes (pure CPU, no I/O): the most any 2-worker
    campaign can reach here. A 2-core host with both cores free gives 2.0."""
    solo = int(subprocess.run([sys.executable, "-c", SPIN], capture_output=True, text=True).stdout)
    ps = [subprocess.Popen([sys.executable, "-c", SPIN], stdout=subprocess.PIPE, text=True) for _ in range(2)]
    pair = sum(int(p.communicate()[0]) for p in ps)
    return pair / solo


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stops", type=int, default=60)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--campaign", type=Path, default=ROOT / "hil/campaigns/envelope.toml")
    a = ap.parse_args()
    sim = find_abs_sim(None)
    with tempfile.TemporaryDirectory() as tmp:
        res = {}
        for w in (1, 2):
            walls = [campaign(a.campaign, a.stops, w, Path(tmp) / f"w{w}-{k}") for k in range(a.repeats)]
            res[w] = statistics.median(walls)
            print(f"{w} worker(s): {a.stops} stops in {res[w]:.1f} s (median of {a.repeats}: "
                  f"{', '.join(f'{x:.1f}' for x in walls)}), {a.stops / res[w]:.2f} stops/s", flush=True)
        files = sorted((Path(tmp) / "w1-0" / "scenarios").glob("stop-*.toml"))
        bare = []
        for k in range(a.repeats):
            t0 = time.monotonic()
            for f in files:
                subprocess.run([sim, str(f), "--quiet", "--json", str(Path(tmp) / "r.json"), "--properties",
                                str(Path(tmp) / "p.json"), "--reference-run"], check=False)
            bare.append(time.monotonic() - t0)
        b = statistics.median(bare)
    print(f"bare abs-sim, one after the other: {len(files)} stops in {b:.1f} s (median of {a.repeats})")
    print(f"scaling 1 -> 2 workers: {res[1] / res[2]:.2f} x (this host's own ceiling, two busy processes "
          f"against one: {host_ceiling():.2f} x)")
    print(f"campaign overhead per stop on 1 worker over bare abs-sim: {100 * (res[1] - b) / b:.1f} % "
          f"({(res[1] - b) / len(files) * 1000:.0f} ms per stop, Dask start and stop included)")


if __name__ == "__main__":
    main()
