"""Tests of abs-campaign (label campaign; docs/campaign.md).

usage: campaign_tests.py CASE --sim ABS_SIM --src SOURCE_DIR
CASE: determinism bad_files shrink resume hang cluster envelope
Exit 0 pass, 1 fail (a missing dependency too: cmake/install-deps.sh installs every one).
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ARGS = None
FAILS: list[str] = []


def check(cond: bool, what: str) -> None:
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILS.append(what)


def tool() -> list[str]:
    return [sys.executable, "-m", "abs_tools.campaign"]


def campaign(out: Path, stops: int, seed: int, file: str = "tests/campaign/small.toml", extra=(), sim=None,
             check_rc=None, env=None, **kw) -> subprocess.CompletedProcess:
    cmd = tool() + ["run", str(ARGS.src / file), "--stops", str(stops), "--seed", str(seed), "--out", str(out),
                    "--abs-sim", str(sim or ARGS.sim), "--no-plots", *extra]
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, **(env or {})}, **kw)
    print(f"     ({' '.join(cmd[2:])}: exit {p.returncode}, {time.monotonic() - t0:.1f} s)", flush=True)
    if check_rc is not None and p.returncode not in check_rc:
        print(p.stdout[-3000:], p.stderr[-3000:])
    return p


def records(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / "records.jsonl").read_text().splitlines()]


def wait_for_records(rec: Path, proc: subprocess.Popen, n: int, timeout: float = 120.0) -> None:
    """Waits until records.jsonl `rec` has n lines, `proc` has ended, or `timeout` s have passed."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout and proc.poll() is None:
        if rec.exists() and len(rec.read_text().splitlines()) >= n:
            return
        time.sleep(0.05)


def scenario_files(out: Path) -> dict[str, str]:
    return {f.name: f.read_text() for f in sorted((out / "scenarios").glob("stop-*.toml"))}


# ---------------------------------------------------------------- cases


def t_determinism(tmp: Path) -> None:
    """Same seed on 1 and 2 workers: identical scenario files and records; abs-sim alone on a stop's
    file gives its record exactly; another seed gives other stops."""
    n = 24
    a, b, c = tmp / "w1", tmp / "w2", tmp / "s2"
    pa = campaign(a, n, 5, extra=["--workers", "1", "--no-shrink"], check_rc=(0, 1))
    pb = campaign(b, n, 5, extra=["--workers", "2", "--no-shrink"], check_rc=(0, 1))
    check(pa.returncode in (0, 1) and pb.returncode in (0, 1), "both campaigns ran (exit 0 or 1)")
    check(len(scenario_files(a)) == n and scenario_files(a) == scenario_files(b),
          f"{n} scenario files, identical on 1 and 2 workers")
    ra, rb = records(a), records(b)
    check([r["stop"] for r in ra] == list(range(n)), "records.jsonl: every stop once, in order")
    check(ra == rb, "records identical on 1 and 2 workers")
    ta, tb = (json.loads((d / "summary.json").read_text())["timing"] for d in (a, b))
    check(ta["workers"] == 1 and tb["workers"] == 2, f"summary.json timing: 1 and 2 workers ({ta}, {tb})")
    check(all(t["startup_s"] > 0 and t["run_s"] > 0 and t["abs_sim_s"] > 0 for t in (ta, tb)),
          "summary.json timing: start, run and abs-sim times measured")
    # two workers ran stops side by side: their abs-sim times add up to more than the run's wall time
    check(tb["abs_sim_s"] > tb["run_s"], f"2 workers overlapped: {tb['abs_sim_s']} s of abs-sim in {tb['run_s']} s")
    check(len({json.dumps(r["params"], sort_keys=True) for r in ra}) == n, "the stops differ from each other")
    check(all(r["status"] == "ok" for r in ra), "abs-sim accepted every generated scenario and ran it: "
          + str(sorted({r["status"] for r in ra})))
    # abs-sim alone reproduces a record exactly
    k = next((r for r in ra if r["status"] == "ok" and r["params"]["fault"]), ra[0])["stop"]
    rec, props = tmp / "r.json", tmp / "p.json"
    subprocess.run([str(ARGS.sim), str(a / "scenarios" / f"stop-{k:05d}.toml"), "--quiet", "--json", str(rec),
                    "--properties", str(props), "--reference-run"], check=False)
    check(json.loads(rec.read_text()) == ra[k]["record"], f"abs-sim alone on stop {k}'s file gives its record exactly")
    campaign(c, 4, 6, extra=["--no-shrink", "--workers", "1"], check_rc=(0, 1))
    check(all(scenario_files(c)[f] != scenario_files(a)[f] for f in scenario_files(c)),
          "another seed gives other scenario files")


BAD = {  # file text -> text the one-line message must contain (besides the file name)
    "unknown_table.toml": ("[planet]\nx = 1\n", "planet: unknown table"),
    "unknown_key.toml": ("[aircraft]\nspeed = [1.0, 2.0]\n", "aircraft.speed: unknown key"),
    "range_order.toml": ("[aircraft]\nv0 = [80.0, 30.0]\n", "aircraft.v0: range [80.0, 30.0] not allowed"),
    "range_out.toml": ("[aircraft]\nv0 = [1.0, 30.0]\n", "aircraft.v0: range [1.0, 30.0] not allowed: need 5 <= min"),
    "range_type.toml": ("[aircraft]\nmass = 12000.0\n", "aircraft.mass: expected [min, max]"),
    "int_range.toml": ("[runway]\nsegments = [1.5, 2]\n", "runway.segments: expected [min, max], two integers"),
    "num_out.toml": ("[faults]\nprobability = 1.5\n", "faults.probability: value 1.5 out of range, allowed a number in [0, 1]"),
    "algorithm.toml": ("[campaign]\nalgorithms = [\"nsmcx\"]\n", "campaign.algorithms: 'nsmcx' not allowed"),
    "reference.toml": ("[campaign]\nreferences = [\"told\"]\n", "campaign.references: 'told' not allowed"),
    "fault_kind.toml": ("[faults]\nkinds = [\"meteor\"]\n", "faults.kinds: 'meteor' not allowed"),
    "weights_zero.toml": ("[runway]\nclasses = { dry = 0.0 }\n", "runway.classes: the weights sum to 0"),
    "weights_key.toml": ("[pilot]\nfamilies = { stomp = 1.0 }\n", "pilot.families.stomp: not allowed"),
    "weights_neg.toml": ("[pilot]\nfamilies = { full = -1.0 }\n", "pilot.families.full: weight -1.0 out of range"),
    "cg.toml": ("[aircraft]\na = [0.0, 0.5]\n", "aircraft.a: range [0.0, 0.5] not allowed: need 0.01 <= min <= max <= 100"),
    "cg_wheelbase.toml": ("[aircraft]\na = [0.5, 6.5]\n", "aircraft.a: range [0.5, 6.5] not allowed: the main gear must be within the wheelbase"),
    "time_limit.toml": ("[campaign]\nstop_time_limit_s = 0.0\n", "campaign.stop_time_limit_s: value 0.0 out of range"),
    "invalid.toml": ("[campaign\nname = 1\n", "invalid TOML"),
    "not_table.toml": ("campaign = 3\n", "campaign: expected a table"),
}


def t_bad_files(tmp: Path) -> None:
    """Every broken campaign file exits 2 with one line naming the file, the key and the range."""
    for name, (text, want) in BAD.items():
        f = tmp / name
        f.write_text(text)
        p = subprocess.run(tool() + ["run", str(f), "--stops", "3", "--seed", "1", "--out", str(tmp / "o"),
                                     "--abs-sim", str(ARGS.sim)], capture_output=True, text=True)
        lines = [x for x in p.stderr.splitlines() if x.strip()]
        check(p.returncode == 2 and len(lines) == 1 and str(f) in lines[0] and want in lines[0],
              f"{name}: exit {p.returncode}, {lines!r} (want 2 and '{want}')")
    check(not (tmp / "o" / "records.jsonl").exists(), "no records written for a bad file")
    small = str(ARGS.src / "tests/campaign/small.toml")
    for args, want in ((["--stops", "0", "--seed", "1"], "--stops: 0 not allowed"),
                       (["--stops", "2", "--seed", "-1"], "--seed: -1 not allowed"),
                       (["--stops", "2", "--seed", "1", "--workers", "0"], "--workers: 0 not allowed"),
                       (["--stops", "2", "--seed", "1", "--time-limit", "0"], "--time-limit: 0.0 not allowed"),
                       (["--stops", "2", "--seed", "1", "--resume"], "--resume: no campaign in this folder")):
        p = subprocess.run(tool() + ["run", small, "--out", str(tmp / "o2"), "--abs-sim", str(ARGS.sim), *args],
                           capture_output=True, text=True)
        check(p.returncode == 2 and want in p.stderr, f"{' '.join(args)}: exit {p.returncode}, {p.stderr.strip()!r}")
    p = subprocess.run(tool() + ["run", str(tmp / "missing.toml"), "--stops", "2", "--seed", "1", "--out",
                                 str(tmp / "o3")], capture_output=True, text=True)
    check(p.returncode == 2 and "missing.toml: no such file" in p.stderr, f"missing file: {p.stderr.strip()!r}")
    p = subprocess.run(tool() + ["replay", str(tmp / "missing.toml")], capture_output=True, text=True)
    check(p.returncode == 2 and "missing.toml" in p.stderr, f"replay of a missing file: exit {p.returncode}")
    # the algorithms and Table 1 come from abs-sim --describe: an abs-sim that cannot say is a clear error
    mute = tmp / "mute-sim"
    mute.write_text("#!/bin/sh\nexit 0\n")
    mute.chmod(0o755)
    p = subprocess.run(tool() + ["run", small, "--stops", "2", "--seed", "1", "--out", str(tmp / "o4"),
                                 "--abs-sim", str(mute)], capture_output=True, text=True)
    check(p.returncode == 2 and "--describe: no description" in p.stderr and "Traceback" not in p.stderr,
          f"an abs-sim without --describe: exit {p.returncode}, {p.stderr.strip()!r}")
    d = json.loads(subprocess.run([str(ARGS.sim), "--describe"], capture_output=True, text=True, check=True).stdout)
    check(d["algorithms"] == ["pid", "qlf", "blf", "bsmc", "nsmc", "nsmcf", "nsmcr"], f"algorithms {d['algorithms']}")
    check([d["table1"][k]["c1"] for k in ("dry", "wet", "icy")] == [1.2801, 0.857, 0.05], f"table1 {d['table1']}")


def t_shrink(tmp: Path) -> None:
    """A fixed reference that never escalates (reference "paper"), told the wrong runway on ice breaks P1 on every stop; each failure file is
    shrunk (no fault, one surface, full pedal, no noise, lower speed) and still breaks P1 when replayed."""
    out = tmp / "broken"
    p = campaign(out, 2, 1, file="tests/campaign/broken.toml", extra=["--workers", "2"], check_rc=(1,))
    check(p.returncode == 1, f"a violating campaign exits 1 (got {p.returncode})")
    recs = records(out)
    check(all("P1" in r["violated"] for r in recs), "every stop breaks P1: " + str([r["violated"] for r in recs]))
    summary = json.loads((out / "summary.json").read_text())
    check(summary["properties"]["P1"]["violated"] == len(recs) and summary["violating_stops"] == len(recs),
          "summary.json counts them")
    # `table` (the markdown of docs/campaign.md) counts the same
    tb = subprocess.run(tool() + ["table", str(out)], capture_output=True, text=True)
    laws = {r["params"]["law"] for r in recs}
    head = next((ln for ln in tb.stdout.splitlines() if ln.startswith("| law/reference | stops")), "")
    cols = [c.strip() for c in head.strip("|").split("|")]
    first = tb.stdout.split("distance / oracle")[0]  # the property table, not the distance one
    rows = {c[0]: c for c in ([x.strip() for x in ln.strip("|").split("|")] for ln in first.splitlines()
                              if ln.startswith("| ") and not ln.startswith("| law/"))}
    ok = tb.returncode == 0 and "P1" in cols and all(
        law in rows and int(rows[law][1]) == sum(r["params"]["law"] == law for r in recs)
        and int(rows[law][2]) == int(rows[law][cols.index("P1")]) == sum(r["params"]["law"] == law for r in recs)
        for law in laws)
    check(ok, f"table: stops, violating and P1 per law as in records.jsonl (exit {tb.returncode})")
    tb = subprocess.run(tool() + ["table", str(tmp / "nothing")], capture_output=True, text=True)
    check(tb.returncode == 2 and "summary.json" in tb.stderr, f"table of a folder without a summary: exit {tb.returncode}")
    for r in recs:
        f = out / "failures" / f"stop-{r['stop']:05d}.toml"
        check(f.exists(), f"{f.name} written")
        if not f.exists():
            continue
        import tomllib
        orig = tomllib.loads((out / r["scenario_file"]).read_text())
        small = tomllib.loads(f.read_text())
        check("fault" not in small and "pilot" not in small and len(small["runway"]) == 1
              and small["scenario"]["v0"] < orig["scenario"]["v0"] and "wheel_speed" not in small.get("sensors", {}),
              f"{f.name} shrunk: no fault, full pedal, one surface, no noise, v0 {small['scenario']['v0']} < "
              f"{orig['scenario']['v0']} m/s ({summary['failures'][f.stem]['steps']})")
        rp = subprocess.run(tool() + ["replay", str(f), "--abs-sim", str(ARGS.sim)], capture_output=True, text=True)
        check(rp.returncode == 1 and "violated: P1" in rp.stdout, f"replay of {f.name}: exit {rp.returncode}, "
              + (rp.stdout.strip().splitlines() or ["-"])[-1])


def t_resume(tmp: Path) -> None:
    """A campaign killed (SIGKILL, whole process group) part-way and resumed gives the records of an
    uninterrupted one, every stop once."""
    n = 20
    ref, cut = tmp / "ref", tmp / "cut"
    campaign(ref, n, 11, extra=["--workers", "2", "--no-shrink"], check_rc=(0, 1))
    cmd = tool() + ["run", str(ARGS.src / "tests/campaign/small.toml"), "--stops", str(n), "--seed", "11", "--out",
                    str(cut), "--abs-sim", str(ARGS.sim), "--no-plots", "--no-shrink", "--workers", "2"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    rec = cut / "records.jsonl"
    wait_for_records(rec, proc, 6)
    killed = proc.poll() is None
    if killed:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    done_before = len(rec.read_text().splitlines()) if rec.exists() else 0
    check(killed and 0 < done_before < n, f"interrupted after {done_before} of {n} stops")
    # a torn last line, as a kill in the middle of a write leaves it
    with rec.open("a") as f:
        f.write('{"stop": 3, "status": "o')
    p = campaign(cut, n, 11, extra=["--workers", "2", "--no-shrink", "--resume"], check_rc=(0, 1))
    check(p.returncode in (0, 1), "--resume finished")
    check(records(cut) == records(ref), "resumed records identical to the uninterrupted campaign's, every stop once")
    p = campaign(cut, n + 1, 11, extra=["--resume"])
    check(p.returncode == 2 and "stops differs" in p.stderr, "--resume with another --stops refused (exit 2)")
    p = campaign(ref, n, 11)
    check(p.returncode == 2 and "--resume" in p.stderr, "a second run into a campaign folder refused (exit 2)")


FAKE = """#!/bin/sh
# fake abs-sim of the hang test: stop 2 hangs, stop 4 crashes, the others are the real abs-sim
case "$ABS_CAMPAIGN_STOP" in
  2) exec sleep 600 ;;
  4) kill -SEGV $$ ;;
esac
exec "$REAL_ABS_SIM" "$@"
"""


def t_hang(tmp: Path) -> None:
    """A hanging stop (past the time limit) and a crashing one are recorded as failures with their
    scenario files, and the campaign goes on."""
    fake = tmp / "fake-abs-sim"
    fake.write_text(FAKE)
    fake.chmod(0o755)
    out = tmp / "hang"
    t0 = time.monotonic()
    p = campaign(out, 8, 2, sim=fake, extra=["--workers", "2", "--time-limit", "5"],
                 env={"REAL_ABS_SIM": str(ARGS.sim)}, timeout=300)
    wall = time.monotonic() - t0
    recs = {r["stop"]: r for r in records(out)}
    check(sorted(recs) == list(range(8)), "all 8 stops recorded")
    check(recs[2]["status"] == "timeout" and recs[2]["violated"] == ["time_limit"], f"stop 2: {recs[2]['message']}")
    check(recs[4]["status"] == "crash" and "signal 11" in recs[4]["message"], f"stop 4: {recs[4]['message']}")
    check(all(recs[i]["status"] == "ok" for i in recs if i not in (2, 4)), "the other stops ran")
    check((out / "failures" / "stop-00002.toml").exists() and (out / "failures" / "stop-00004.toml").exists(),
          "failures/ holds the hanging and the crashing stop's scenario files")
    check(p.returncode == 1, f"exit 1 (got {p.returncode})")
    check(wall < 120, f"the hanging stop cost its time limit, not the campaign ({wall:.1f} s)")


def t_cluster(tmp: Path) -> None:
    """dask scheduler and two dask worker processes on localhost: the records of a local run; one
    worker killed part-way still gives every stop, once."""
    dask = Path(sys.executable).parent / "dask"
    if not dask.exists():
        # a missing dependency is a defect of the machine's setup, never a skip
        print("FAIL: no dask command in the venv %s (cmake/install-deps.sh installs it)" % dask.parent)
        sys.exit(1)
    n = 30
    local = tmp / "local"
    campaign(local, n, 21, extra=["--workers", "2", "--no-shrink"], check_rc=(0, 1))
    sfile = tmp / "scheduler.json"
    procs = []
    logs = tmp / "logs"
    logs.mkdir()
    try:
        procs.append(subprocess.Popen([str(dask), "scheduler", "--host", "127.0.0.1", "--port", "0",
                                       "--scheduler-file", str(sfile), "--no-dashboard"],
                                      stdout=open(logs / "s.log", "w"), stderr=subprocess.STDOUT,
                                      start_new_session=True))
        t0 = time.monotonic()
        while not sfile.exists() and time.monotonic() - t0 < 60:
            time.sleep(0.2)
        address = json.loads(sfile.read_text())["address"]
        for k in range(2):
            procs.append(subprocess.Popen([str(dask), "worker", "--scheduler-file", str(sfile), "--nthreads", "1",
                                           "--nworkers", "1", "--no-dashboard", "--no-nanny"],
                                          stdout=open(logs / f"w{k}.log", "w"), stderr=subprocess.STDOUT,
                                          start_new_session=True))
        from dask.distributed import Client
        with Client(address, timeout=30) as c:
            c.wait_for_workers(2, timeout=60)
        out = tmp / "cluster"
        # stops slowed down by 0.2 s each (same records), so that the kill lands mid-campaign
        slow = tmp / "slow-abs-sim"
        slow.write_text(f'#!/bin/sh\nsleep 0.2\nexec "{ARGS.sim}" "$@"\n')
        slow.chmod(0o755)
        cmd = tool() + ["run", str(ARGS.src / "tests/campaign/small.toml"), "--stops", str(n), "--seed", "21",
                        "--out", str(out), "--abs-sim", str(slow), "--no-plots", "--no-shrink",
                        "--scheduler", address]
        run = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        rec = out / "records.jsonl"
        wait_for_records(rec, run, 6)
        victim = procs[2]
        killed = run.poll() is None
        at_kill = len(rec.read_text().splitlines()) if rec.exists() else 0
        if killed:
            os.killpg(victim.pid, signal.SIGKILL)
            victim.wait()
        so, se = run.communicate(timeout=300)
        check(killed and at_kill < n - 6, f"one worker killed after {at_kill} of {n} stops")
        check(run.returncode in (0, 1), f"the campaign finished on the remaining worker (exit {run.returncode})")
        if run.returncode not in (0, 1):
            print(se[-3000:])
        r = records(out)
        check([x["stop"] for x in r] == list(range(n)), f"all {n} stops, once each")
        check(r == records(local), "records identical to the local cluster's")
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()


def t_envelope(tmp: Path) -> None:
    """The issue's 300-stop fixed-seed campaign over hil/campaigns/envelope.toml: zero property
    violations for NSMCR with the automatic reference and with the fixed one."""
    out = tmp / "envelope"
    t0 = time.monotonic()
    p = campaign(out, 300, 13, file="hil/campaigns/envelope.toml", extra=["--workers", "2", "--no-shrink"])
    wall = time.monotonic() - t0
    print(p.stdout)
    recs = records(out)
    check(len(recs) == 300, "300 stops recorded")
    check(all(r["status"] == "ok" for r in recs), "abs-sim accepted every generated scenario and ran it within the "
          "time limit: " + str({s: sum(r["status"] == s for r in recs) for s in {r["status"] for r in recs}}))
    for ref in ("auto", "fixed"):
        mine = [r for r in recs if r["params"]["reference"] == ref]
        bad = [r for r in mine if r["violated"]]
        kinds: dict[str, int] = {}
        for r in bad:
            for v in r["violated"]:
                kinds[v] = kinds.get(v, 0) + 1
        check(mine and not bad, f"nsmcr/{ref}: {len(bad)} of {len(mine)} stops violate {kinds or 'nothing'}"
              + (": " + ", ".join(f"stop {r['stop']} {r['violated']}" for r in bad[:12]) if bad else ""))
    print(f"     300 stops in {wall:.1f} s")


def t_double(tmp: Path) -> None:
    """hil/campaigns/double_faults.toml: every stop has a latent fault (from brake application to
    the end, first in the file) and an active one; abs-sim accepts and runs every stop; the
    summary's double-fault table counts each stop once, under its latent + active classes; with
    [faults] double = 0 the generator draws the single-fault stop of the same seed unchanged."""
    out = tmp / "double"
    p = campaign(out, 20, 3, file="hil/campaigns/double_faults.toml", extra=["--workers", "1", "--no-shrink"])
    recs = records(out)
    check(len(recs) == 20 and all(r["status"] == "ok" for r in recs), "20 double-fault stops run: " + p.stdout[-300:])
    for r in recs:
        text = (out / r["scenario_file"]).read_text()
        faults = tomllib.loads(text).get("fault", [])
        check(len(faults) == 2 and faults[0]["start"] == 0.0 and faults[0]["duration"] == 0.0,
              f"stop {r['stop']}: a latent fault from the start to the end, then the active one: {faults}")
        check(r["params"]["latent"] is not None and r["params"]["fault_class"] and r["params"]["latent_class"],
              f"stop {r['stop']}: latent kind and classes recorded")
    pairs = json.loads((out / "summary.json").read_text())["by_fault_pair"]
    check(sum(g["stops"] for g in pairs.values()) == 20, f"each stop once in by_fault_pair: {pairs}")
    from abs_tools import campaign as ac
    cfg = ac.load_campaign(ARGS.src / "hil" / "campaigns" / "double_faults.toml")
    single = {**cfg, "faults": {**cfg["faults"], "double": 0.0}}
    for i in range(50):
        a, pa = ac.generate_stop(cfg, 3, i)
        b, pb = ac.generate_stop(single, 3, i)
        check(a["fault"][-1] == b["fault"][0] and len(b["fault"]) == 1 and pb["latent"] is None,
              f"stop {i}: the active fault is the single-fault draw")


def main() -> int:
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--sim", type=Path, required=True)
    ap.add_argument("--src", type=Path, required=True)
    ARGS = ap.parse_args()
    ARGS.sim = ARGS.sim.resolve()
    try:
        import dask.distributed  # noqa: F401
    except ImportError:
        print("FAIL: dask.distributed not in this Python %s (cmake/install-deps.sh installs it)" % sys.executable)
        return 1
    fn = globals().get(f"t_{ARGS.case}")
    if fn is None:
        print(f"unknown case {ARGS.case}")
        return 2
    with tempfile.TemporaryDirectory(prefix=f"campaign-{ARGS.case}-") as tmp:
        fn(Path(tmp))
    print(f"{ARGS.case}: {'FAIL' if FAILS else 'PASS'} ({len(FAILS)} failed checks)")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
