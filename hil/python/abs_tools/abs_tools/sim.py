"""Shared helpers of the project's Python tools (run with build/pyvenv/bin/python).

The one abs-sim runner (run_abs_sim: the campaign's stops, the fault sweep, and
through run_sim the comparison and the tuning, with [controller] overrides written
into a temporary copy of a scenario file), its TOML value writer, and what abs-sim
--describe says.
"""
from __future__ import annotations

import json
import math
import os
import resource
import subprocess
import tempfile
import time
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    import tomli as tomllib  # type: ignore

ROOT = Path(__file__).resolve().parents[4]  # hil/python/abs_tools/abs_tools/sim.py
SCENARIOS = ROOT / "hil" / "scenarios"
RUNWAYS = ("dry", "wet", "icy")
_DESCRIBED: dict[str, dict] = {}


def built_abs_sim() -> Path | None:
    """abs-sim of the release build, else of the host build; None if neither is built."""
    for preset in ("release", "host"):
        p = ROOT / "build" / preset / "hil" / "abs-sim"
        if p.exists():
            return p
    return None


def find_abs_sim() -> Path:
    p = built_abs_sim()
    if p is None:
        raise SystemExit("abs-sim not built: run cmake --preset release && cmake --build --preset release")
    return p


def describe(sim: Path | str | None = None) -> dict:
    """What abs-sim --describe prints (cached per binary): "algorithms", the firmware's
    algorithm names in order, and "table1", Table 1's Burckhardt coefficients per runway
    class ({"dry": {"name", "c1", "c2", "c3"}, ...}). The tools read them here rather
    than keep copies. Raises RuntimeError when abs-sim cannot say."""
    path = str(sim if sim is not None else find_abs_sim())
    if path not in _DESCRIBED:
        p = subprocess.run([path, "--describe"], capture_output=True, text=True)
        try:
            info = json.loads(p.stdout) if p.returncode == 0 else None
        except json.JSONDecodeError:
            info = None
        if not (isinstance(info, dict) and info.get("algorithms") and info.get("table1")):
            raise RuntimeError(f"{path} --describe: no description (exit {p.returncode}): {p.stderr.strip()}")
        _DESCRIBED[path] = info
    return _DESCRIBED[path]


def algorithms(sim: Path | str | None = None) -> tuple[str, ...]:
    """The firmware's algorithms, as abs-sim names them."""
    return tuple(describe(sim)["algorithms"])


def table1(sim: Path | str | None = None) -> dict[str, tuple[float, float, float]]:
    """Table 1 of the paper: runway class -> Burckhardt (c1, c2, c3), as abs-sim has it."""
    return {k: (float(v["c1"]), float(v["c2"]), float(v["c3"])) for k, v in describe(sim)["table1"].items()}


def toml_value(v) -> str:
    """One value as TOML text (the one writer of the tools: scenario_with here, the campaign's
    scenario_toml): a float as the shortest text that reads back as the same double."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"non-finite value {v!r} in a scenario")
        return repr(v)  # shortest text that reads back as the same double
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def scenario_with(base: Path, controller: dict | None = None, name: str | None = None) -> str:
    """Text of scenario `base` with [controller] keys replaced or added."""
    text = base.read_text()
    data = tomllib.loads(text)  # validates the base file
    del data
    out, in_ctrl, done = [], False, set()
    controller = dict(controller or {})
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("["):
            if in_ctrl:
                out += [f"{k} = {toml_value(v)}" for k, v in controller.items() if k not in done]
                done.update(controller)
            in_ctrl = s == "[controller]"
        elif in_ctrl and "=" in s and not s.startswith("#"):
            key = s.split("=", 1)[0].strip()
            if key in controller:
                line = f"{key} = {toml_value(controller[key])}"
                done.add(key)
        elif name and s.startswith("name") and "=" in s and not in_ctrl:
            line = f"name = {toml_value(name)}"
        out.append(line)
    if in_ctrl:
        out += [f"{k} = {toml_value(v)}" for k, v in controller.items() if k not in done]
    elif any(k not in done for k in controller):
        out.append("[controller]")
        out += [f"{k} = {toml_value(v)}" for k, v in controller.items() if k not in done]
    return "\n".join(out) + "\n"


def run_abs_sim(abs_sim: str, toml_text: str, time_limit_s: float | None = None, stop: int | None = None,
                algorithm: str | None = None, trace: Path | None = None, trace_every: int = 1,
                properties: bool = True, extra: list[str] | None = None) -> dict:
    """The tools' one abs-sim runner: abs-sim on the scenario text, from a temporary directory,
    with --properties --reference-run unless properties is False.
    Returns {"status": ok | timeout | crash | error, "exit": rc, "record": ..., "properties": ...,
    "violated": [...], "message": ...} (and "wall_s", "cpu_s" when ok); never raises for a
    misbehaving abs-sim. stop: the campaign's stop number, in $ABS_CAMPAIGN_STOP for test hooks."""
    with tempfile.TemporaryDirectory(prefix="abs-stop-") as tmp:
        sc = Path(tmp) / "stop.toml"
        sc.write_text(toml_text)
        rec, props = Path(tmp) / "record.json", Path(tmp) / "properties.json"
        cmd = [abs_sim, str(sc), "--quiet", "--json", str(rec)]
        if properties:
            cmd += ["--properties", str(props), "--reference-run"]
        if algorithm:
            cmd += ["--algorithm", algorithm]
        if trace:
            cmd += ["--trace", str(trace), "--trace-every", str(trace_every)]
        cmd += extra or []
        t0 = time.monotonic()
        ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=time_limit_s,
                               env={**os.environ, "ABS_CAMPAIGN_STOP": str(stop if stop is not None else -1)})
        except subprocess.TimeoutExpired:
            return {"status": "timeout", "exit": None, "record": None, "properties": None,
                    "violated": ["time_limit"],
                    "message": f"abs-sim still running after the {time_limit_s:g} s limit per stop; killed"}
        except OSError as e:
            return {"status": "crash", "exit": None, "record": None, "properties": None,
                    "violated": ["crash"], "message": f"abs-sim could not start: {e}"}
        wall = time.monotonic() - t0
        ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)  # one task at a time per worker: this run's
        cpu = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
        err = (p.stderr or "").strip().splitlines()
        msg = err[-1] if err else ""
        if p.returncode == 2:
            return {"status": "error", "exit": 2, "record": None, "properties": None, "violated": ["refused"],
                    "message": f"abs-sim refused the scenario: {msg}"}
        if p.returncode not in (0, 1) or not rec.exists() or (properties and not props.exists()):
            sig = f" (signal {-p.returncode})" if p.returncode < 0 else ""
            return {"status": "crash", "exit": p.returncode, "record": None, "properties": None,
                    "violated": ["crash"], "message": f"abs-sim exited {p.returncode}{sig}: {msg}"}
        try:
            record = json.loads(rec.read_text())
            verdicts = json.loads(props.read_text()) if properties else {"properties": None, "violated": []}
        except (ValueError, OSError) as e:
            return {"status": "crash", "exit": p.returncode, "record": None, "properties": None,
                    "violated": ["crash"], "message": f"abs-sim wrote an unreadable record: {e}"}
        return {"status": "ok", "exit": p.returncode, "record": record, "properties": verdicts["properties"],
                "violated": list(verdicts["violated"]), "message": "", "wall_s": wall, "cpu_s": cpu}


def run_sim(scenario: Path, algorithm: str | None = None, controller: dict | None = None,
            trace: Path | None = None, trace_every: int = 1, name: str | None = None,
            extra: list[str] | None = None, properties: bool = False) -> dict:
    """abs-sim on a scenario file with [controller] overrides (run_abs_sim); its JSON record.
    Raises RuntimeError with abs-sim's message on failure. properties: judge the run
    (--properties --reference-run); the record then has "properties"."""
    # the scenario runs from a temporary directory: the files it names by their full paths
    rel = tomllib.loads(scenario.read_text()).get("controller", {}).get("parameters")
    if isinstance(rel, str) and not Path(rel).is_absolute() and "parameters" not in (controller or {}):
        controller = {**(controller or {}), "parameters": str((scenario.parent / rel).resolve())}
    text = scenario_with(scenario, controller, name)
    text = text.replace('aircraft_file = "', f'aircraft_file = "{scenario.parent}/')
    r = run_abs_sim(str(find_abs_sim()), text, algorithm=algorithm, trace=trace, trace_every=trace_every,
                    properties=properties, extra=extra)
    if r["status"] != "ok":
        raise RuntimeError(r["message"])
    return r["record"]


def load_trace(path: Path) -> dict:
    """CSV trace of abs-sim / abs-plant as a dict of numpy arrays."""
    import numpy as np
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {k: data[k] for k in data.dtype.names}


def cpu_count() -> int:
    return max(1, len(os.sched_getaffinity(0)))
