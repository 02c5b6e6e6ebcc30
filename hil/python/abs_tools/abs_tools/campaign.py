"""abs-campaign: randomized stops across the envelope, judged by abs-sim --properties (docs/campaign.md).

usage:
  abs-campaign run CAMPAIGN.toml --stops N --seed S --out DIR [--workers K] [--scheduler tcp://HOST:PORT]
                   [--resume] [--abs-sim PATH] [--time-limit S] [--no-shrink] [--no-plots]
  abs-campaign replay DIR/failures/stop-XXXXX.toml [--abs-sim PATH]

Exit status: 0 every stop kept every property, 1 some stop did not (or failed), 2 bad input.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
import time
from pathlib import Path

from abs_tools import campaign_stop
from abs_tools.campaign_stop import scenario_toml, shrink_stop
from abs_tools.sim import run_abs_sim

# the campaign by job: the file (campaign_file), the generator (campaign_generate), this engine and
# the report (campaign_report); load_campaign, generate_stop and ROOT are also reached through here
from abs_tools.campaign_file import ROOT, CampaignError, find_abs_sim, load_campaign, table1  # noqa: F401
from abs_tools.campaign_generate import generate_stop, stop_header
from abs_tools.campaign_report import make_plots, make_summary, print_summary, table

# ---------------------------------------------------------------- engine


def expected_cost(params: dict) -> float:
    """A rough figure for how long stop's run takes, used only to order the work: v0 times the mean
    of 1 / c1 over the runway's segments (correlation 0.83 with the stop time over the 10,000 stops of
    docs/campaign.md). The longest stops go first, so that no long icy stop is left to run alone
    at the end while the other workers idle (docs/performance.md)."""
    surfaces = table1()
    inv = [1.0 / surfaces[s][0] for s in params["surfaces"]]
    return params["v0"] * sum(inv) / len(inv)


def _task(abs_sim: str, toml_text: str, limit: float, i: int) -> dict:
    r = run_abs_sim(abs_sim, toml_text, limit, i)
    r["stop"] = i
    return r


def _chunk_task(abs_sim: str, items: list, limit: float) -> list:
    """A few stops in one Dask task, one after the other: Dask's own cost is per task (about
    6 ms of client and scheduler CPU and as much on the worker), which on 100 ms stops took
    CPU from the other worker (docs/performance.md)."""
    return [_task(abs_sim, text, limit, i) for i, text in items]


def chunk_size(n_todo: int, workers: int) -> int:
    """Stops per task: up to 8, and at least 16 tasks per worker so that the longest-first
    order and a lost worker still cost little."""
    return max(1, min(8, n_todo // (16 * max(1, workers))))


def _shrink_task(abs_sim: str, sc: dict, violated: list, limit: float, header: str) -> dict:
    return shrink_stop(abs_sim, sc, violated, limit, header)


class Progress:
    """Stops done, violations so far and an ETA. The longest stops run first, so the ETA
    counts work by expected_cost, not by stops: the first stops done are the slowest."""

    def __init__(self, total: int, already: int, todo_cost: float, stream=sys.stderr):
        self.total, self.already, self.t0, self.stream = total, already, time.monotonic(), stream
        self.todo_cost, self.cost_done = todo_cost, 0.0
        self.last = 0.0
        self.tty = stream.isatty()

    def show(self, done: int, violations: int, final: bool = False, cost: float = 0.0):
        self.cost_done += cost
        now = time.monotonic()
        if not final and now - self.last < (0.5 if self.tty else 10.0):
            return
        self.last = now
        run = done - self.already
        rate = run / (now - self.t0) if now > self.t0 else 0.0
        cost_rate = self.cost_done / (now - self.t0) if now > self.t0 else 0.0
        left = self.todo_cost - self.cost_done
        eta = f"{max(0.0, left) / cost_rate:.0f} s" if cost_rate > 0 else "?"
        line = (f"abs-campaign: {done}/{self.total} stops done, {violations} violating, "
                f"{rate:.2f} stops/s, ETA {eta}")
        if self.tty:
            self.stream.write("\r" + line + ("\n" if final else ""))
        else:
            self.stream.write(line + "\n")
        self.stream.flush()


def _read_records(path: Path) -> dict[int, dict]:
    """Records of a campaign output (a torn last line, from an interrupted run, is dropped)."""
    out: dict[int, dict] = {}
    if not path.exists():
        return out
    for line in path.read_text().splitlines():
        try:
            r = json.loads(line)
        except ValueError:
            continue
        if isinstance(r, dict) and isinstance(r.get("stop"), int):
            out.setdefault(r["stop"], r)
    return out


def _make_client(args):
    from dask.distributed import Client, LocalCluster
    import cloudpickle
    # the stop's code as this checkout has it (a worker imports the rest of abs_tools: docs/campaign.md)
    cloudpickle.register_pickle_by_value(campaign_stop)
    if args.scheduler:
        return Client(args.scheduler, timeout=30), None
    n = args.workers or max(1, len(os.sched_getaffinity(0)))
    # The local cluster's own upkeep runs beside the stops on the same cores: its worker profiler
    # samples the worker's thread every 10 ms, and the event loops tick every 20 ms. None of it
    # is needed for one-task-at-a-time workers, and it cost CPU on every stop (docs/performance.md).
    import dask
    dask.config.set({"distributed.worker.profile.enabled": False,
                     "distributed.admin.tick.interval": "500ms",
                     "distributed.admin.system-monitor.interval": "2s",
                     "distributed.worker.memory.monitor-interval": "1s",
                     "distributed.scheduler.work-stealing-interval": "1s"})
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=40)
    return Client(cluster), cluster


def run_campaign(args) -> int:
    cfg_path = Path(args.campaign)
    abs_sim = find_abs_sim(args.abs_sim)  # first: the campaign file's algorithms are the ones it names
    cfg = load_campaign(cfg_path)
    if args.stops < 1:
        raise CampaignError(f"--stops: {args.stops} not allowed, need at least 1")
    if args.seed < 0:
        raise CampaignError(f"--seed: {args.seed} not allowed, need an integer >= 0")
    if args.workers is not None and args.workers < 1:
        raise CampaignError(f"--workers: {args.workers} not allowed, need at least 1")
    limit = args.time_limit if args.time_limit is not None else cfg["campaign"]["stop_time_limit_s"]
    if not (limit > 0):
        raise CampaignError(f"--time-limit: {limit} not allowed, need > 0 s")
    out = Path(args.out)
    meta = {"campaign": str(cfg_path), "campaign_sha256": hashlib.sha256(cfg_path.read_bytes()).hexdigest(),
            "seed": args.seed, "stops": args.stops, "config": cfg}
    meta_path = out / "campaign.json"
    rec_path = out / "records.jsonl"
    if args.resume:
        if not meta_path.exists():
            raise CampaignError(f"{meta_path}: --resume: no campaign in this folder")
        old = json.loads(meta_path.read_text())
        for k in ("campaign_sha256", "seed", "stops"):
            if old.get(k) != meta[k]:
                raise CampaignError(f"{meta_path}: --resume: {k} differs from this command's "
                                    f"({old.get(k)!r} there, {meta[k]!r} here)")
    elif rec_path.exists():
        raise CampaignError(f"{out}: holds a campaign already; use --resume or another --out")
    (out / "scenarios").mkdir(parents=True, exist_ok=True)
    (out / "failures").mkdir(exist_ok=True)
    meta_path.write_text(json.dumps(meta, indent=2) + "\n")

    done = _read_records(rec_path) if args.resume else {}
    if args.resume and rec_path.exists():
        # rewrite without a torn line, so that appends start on a fresh line
        rec_path.write_text("".join(json.dumps(done[k], sort_keys=True) + "\n" for k in sorted(done)))
    todo = []
    params_of: dict[int, dict] = {}
    scen_of: dict[int, dict] = {}
    for i in range(args.stops):
        sc, params = generate_stop(cfg, args.seed, i)
        params_of[i], scen_of[i] = params, sc
        text = scenario_toml(sc, stop_header(cfg_path, args.seed, i))
        f = out / "scenarios" / f"stop-{i:05d}.toml"
        if not f.exists() or f.read_text() != text:
            f.write_text(text)
        if i not in done:
            todo.append((i, text))

    prog = Progress(args.stops, len(done), sum(expected_cost(params_of[i]) for i, _ in todo))
    violations = sum(1 for r in done.values() if r["violated"])
    t0 = time.monotonic()
    timing = {"startup_s": 0.0, "run_s": 0.0, "abs_sim_s": 0.0, "abs_sim_cpu_s": 0.0, "workers": 0, "stops_per_task": 0}
    client = cluster = None
    try:
        if todo:
            client, cluster = _make_client(args)
            from dask.distributed import as_completed
            t_ready = time.monotonic()
            timing["startup_s"] = t_ready - t0
            timing["workers"] = len(client.scheduler_info().get("workers", {}))
            todo.sort(key=lambda it: -expected_cost(params_of[it[0]]))  # longest first (expected_cost)
            per = chunk_size(len(todo), max(1, timing["workers"]))
            chunks = [todo[k:k + per] for k in range(0, len(todo), per)]
            timing["stops_per_task"] = per
            futures = {client.submit(_chunk_task, abs_sim, ch, limit, pure=False, retries=2,
                                     key=f"stops-{args.seed}-" + "-".join(str(i) for i, _ in ch),
                                     priority=len(chunks) - k): [i for i, _ in ch] for k, ch in enumerate(chunks)}
            with rec_path.open("a") as rf:
                for fut in as_completed(list(futures)):
                    try:
                        rs = fut.result()
                    except Exception as e:  # the task itself failed on three workers: failed stops, not a crash
                        rs = [{"stop": i, "status": "crash", "exit": None, "record": None,
                               "properties": None, "violated": ["crash"],
                               "message": f"the stop's task failed: {type(e).__name__}: {e}"} for i in futures[fut]]
                    for r in rs:
                        i = r["stop"]
                        if i in done:  # a task run twice (worker lost after finishing): keep the first
                            continue
                        timing["abs_sim_s"] += r.pop("wall_s", 0.0)  # not in the record: they differ run to run
                        timing["abs_sim_cpu_s"] += r.pop("cpu_s", 0.0)
                        r["params"] = params_of[i]
                        r["scenario_file"] = f"scenarios/stop-{i:05d}.toml"
                        done[i] = r
                        rf.write(json.dumps(r, sort_keys=True) + "\n")
                        violations += 1 if r["violated"] else 0
                        prog.show(len(done), violations, cost=expected_cost(params_of[i]))
                    rf.flush()
            timing["run_s"] = time.monotonic() - t_ready
        prog.show(len(done), violations, final=True)
        run_wall = time.monotonic() - t0
        # every stop once, in order
        rec_path.write_text("".join(json.dumps(done[k], sort_keys=True) + "\n" for k in sorted(done)))
        failures = write_failures(args, cfg_path, out, done, scen_of, abs_sim, limit, client)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    summary = make_summary(meta, done, run_wall, failures)
    summary["timing"] = {k: round(v, 3) for k, v in timing.items()}
    (out / "summary.json").write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    if not args.no_plots:
        make_plots(out, done)
    print_summary(summary, out)
    return 1 if summary["violating_stops"] else 0


def write_failures(args, cfg_path, out, done, scen_of, abs_sim, limit, client) -> dict:
    """Every violating or failed stop as a scenario file in failures/, shrunk when it violated a property."""
    fail = {i: r for i, r in done.items() if r["violated"]}
    result = {}
    shrink = {i: r for i, r in fail.items() if r["status"] == "ok" and not args.no_shrink}
    futs = {}
    if shrink and client is not None:
        for i, r in shrink.items():
            futs[i] = client.submit(_shrink_task, abs_sim, scen_of[i], r["violated"], limit,
                                    stop_header(cfg_path, args.seed, i), key=f"shrink-{args.seed}-{i}", pure=False)
    for i, r in sorted(fail.items()):
        if i in shrink:
            s = futs[i].result() if i in futs else shrink_stop(abs_sim, scen_of[i], r["violated"], limit,
                                                               stop_header(cfg_path, args.seed, i))
            note = (f"shrunk from scenarios/stop-{i:05d}.toml ({', '.join(s['steps']) or 'no simpler form'}); "
                    f"violates {' '.join(s['violated'])}")
            text = scenario_toml(s["scenario"], stop_header(cfg_path, args.seed, i, note))
            result[i] = {"violated": r["violated"], "shrunk_violates": s["violated"], "steps": s["steps"],
                         "shrink_runs": s["runs"]}
        else:
            note = f"{r['status']}: {r['message']}" if r["status"] != "ok" else f"violates {' '.join(r['violated'])}"
            text = scenario_toml(scen_of[i], stop_header(cfg_path, args.seed, i, note))
            result[i] = {"violated": r["violated"], "status": r["status"], "message": r["message"]}
        (out / "failures" / f"stop-{i:05d}.toml").write_text(text)
    return result


# ---------------------------------------------------------------- replay


def replay(args) -> int:
    path = Path(args.scenario)
    if not path.is_file():
        raise CampaignError(f"{path}: no such file")
    abs_sim = find_abs_sim(args.abs_sim)
    r = run_abs_sim(abs_sim, path.read_text(), args.time_limit or 3600.0)
    if r["status"] != "ok":
        print(f"{path}: {r['status']}: {r['message']}")
        return 2 if r["status"] == "error" else 1
    rec = r["record"]
    print(f"{path}: {rec['scenario']} {rec['algorithm']} {'stopped' if rec['stopped'] else 'NOT STOPPED'} in "
          f"{rec['distance_m']:.1f} m ({rec['oracle_ratio']:.3f} x oracle)")
    for pid, p in r["properties"].items():
        print(f"  {pid} {p['name']:<34} {p['verdict']:<10} {p['reason']}")
    print("violated: " + (" ".join(r["violated"]) or "none"))
    return 1 if r["violated"] else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="abs-campaign", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("run", help="run a campaign")
    a.add_argument("campaign")
    a.add_argument("--stops", type=int, required=True)
    a.add_argument("--seed", type=int, required=True)
    a.add_argument("--out", required=True)
    a.add_argument("--workers", type=int, help="local worker processes (default: one per core)")
    a.add_argument("--scheduler", help="address of an existing Dask scheduler, tcp://HOST:PORT")
    a.add_argument("--resume", action="store_true", help="continue the campaign in --out")
    a.add_argument("--abs-sim", help="abs-sim binary (default: build/release, else build/host)")
    a.add_argument("--time-limit", type=float, help="s per stop (default: campaign.stop_time_limit_s)")
    a.add_argument("--no-shrink", action="store_true")
    a.add_argument("--no-plots", action="store_true")
    b = sub.add_parser("replay", help="abs-sim on one stop's scenario file, judged")
    b.add_argument("scenario")
    b.add_argument("--abs-sim")
    b.add_argument("--time-limit", type=float)
    t = sub.add_parser("table", help="markdown tables of a campaign's summary.json (docs/campaign.md)")
    t.add_argument("out", help="the campaign's output folder")
    args = ap.parse_args(argv)
    try:
        if args.cmd == "table":
            return table(args)
        return run_campaign(args) if args.cmd == "run" else replay(args)
    except CampaignError as e:
        print(f"abs-campaign: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
