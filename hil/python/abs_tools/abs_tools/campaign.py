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
import math
import os
import random
import sys
import time
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    import tomli as tomllib  # type: ignore

from abs_tools import campaign_stop
from abs_tools import sim as abs_tools
from abs_tools.campaign_stop import run_stop, scenario_toml, shrink_stop

ROOT = abs_tools.ROOT
REFERENCES = ("auto", "fixed", "paper")
CLASSES = ("dry", "wet", "icy")
# the paper's slip settings per declared runway (the algorithms and Table 1, the runway classes'
# Burckhardt c1, c2, c3, come from abs-sim --describe: algorithms(), table1())
DECLARED = {"dry": (0.12, 0.17), "wet": (0.10, 0.13), "icy": (0.05, 0.08)}
FAMILIES = ("full", "partial", "step", "pumping", "release_reapply")
FAULT_KINDS = ("sensor_dropout", "sensor_stuck", "sensor_noise", "sensor_bitflip", "frame_loss", "frame_delay",
               "frame_duplicate", "frame_reorder", "frame_corrupt", "emac_saturation", "actuator_stuck",
               "bcu_restart", "runway_patch", "sensor_bias", "sensor_gain", "sensor_drift", "sensor_stuck_bit",
               "emac_status", "sensor_freeze_noise", "bcu_hang")
# "emac_status" is the generator's name for a wrong EMAC_FB status bit: a
# sensor_stuck entry on signal emac_saturated or emac_fault, held set or clear;
# "sensor_freeze_noise" for a sensor_stuck frozen at its value with noise on it
# (a failed transducer, a stuck ADC with dither), at the noise_std of FREEZE_NOISE_MAX.
# Gross ends of the issue-25 kinds' draws, per signal (signal units): a bias,
# a drift rate per second; gains are drawn in [1 - GAIN_SPAN, 1 + GAIN_SPAN].
BIAS_MAX = {"wheel_speed": 20.0, "ground_speed": 5.0, "pressure": 2.0e6}
DRIFT_MAX = {"wheel_speed": 20.0, "ground_speed": 3.0, "pressure": 2.0e6}
GAIN_SPAN = 0.2
FREEZE_NOISE_MAX = {"wheel_speed": 0.5, "ground_speed": 0.2, "pressure": 5.0e4}
P_MAX = 10.0e6  # Pa, the reference aircraft's (the campaign does not vary it)
N_WHEELS = 2


class CampaignError(Exception):
    """A bad campaign file: exit 2 with 'FILE: KEY: what is allowed'."""


_SIM: list[str] = []  # the abs-sim of this run (find_abs_sim), the one abs-sim --describe is asked


def _described(what):
    try:
        return what(_SIM[0] if _SIM else find_abs_sim(None))
    except RuntimeError as e:
        raise CampaignError(str(e))


def algorithms() -> tuple[str, ...]:
    """The firmware's algorithms (abs-sim --describe)."""
    return _described(abs_tools.algorithms)


def table1() -> dict[str, tuple[float, float, float]]:
    """Table 1 of the paper, runway class -> Burckhardt (c1, c2, c3) (abs-sim --describe)."""
    return _described(abs_tools.table1)


# ---------------------------------------------------------------- campaign file

# key: (kind, default, lo, hi); kind "range" = [lo_value, hi_value] within [lo, hi];
# "irange" the same with integers; "num" one number in [lo, hi]
SCHEMA = {
    "campaign": {
        "name": ("str", None, None, None),
        "algorithms": ("list", ["nsmcr"], None, None),  # allowed: algorithms()
        "references": ("list", ["auto", "fixed"], REFERENCES, None),
        "stop_time_limit_s": ("num", 120.0, 0.001, 86400.0),
        "t_max": ("num", 300.0, 1.0, 86400.0),
    },
    "aircraft": {
        "v0": ("range", [30.0, 80.0], 5.0, 200.0),
        "mass": ("range", [9000.0, 13000.0], 100.0, 1e6),
        "a": ("range", [0.6, 0.6], 0.01, 100.0),
        "hc": ("range", [1.4, 1.4], 0.0, 20.0),
        "wheelbase": ("num", 6.0, 0.1, 200.0),
    },
    "runway": {
        "classes": ("weights", {"dry": 1.0, "wet": 1.0, "icy": 1.0}, CLASSES, None),
        "segments": ("irange", [1, 1], 1, 10),
        "segment_length": ("range", [100.0, 600.0], 1.0, 1e5),
        "c1_scale": ("range", [1.0, 1.0], 0.5, 1.5),
        "wrong_declared": ("num", 0.0, 0.0, 1.0),
    },
    "pilot": {
        "families": ("weights", {"full": 1.0}, FAMILIES, None),
        "partial_demand": ("range", [3.0e6, 9.0e6], 0.2e6, P_MAX),
        "step_time": ("range", [0.5, 4.0], 0.0, 100.0),
        "pumping_cycles": ("irange", [2, 4], 1, 20),
        "pumping_half_period": ("range", [0.3, 0.8], 0.05, 10.0),
        "release_time": ("range", [1.5, 5.0], 0.1, 100.0),
        "release_gap": ("range", [0.3, 2.0], 0.05, 100.0),
    },
    "sensors": {
        "wheel_speed_noise": ("range", [0.0, 0.0], 0.0, 10.0),
        "wheel_speed_quant": ("range", [0.0, 0.0], 0.0, 1.0),
        "ground_speed_noise": ("range", [0.0, 0.0], 0.0, 5.0),
        "pressure_noise": ("range", [0.0, 0.0], 0.0, 1e6),
        "pressure_quant": ("range", [0.0, 0.0], 0.0, 1e6),
    },
    "faults": {
        "probability": ("num", 0.0, 0.0, 1.0),
        "kinds": ("list", list(FAULT_KINDS), FAULT_KINDS, None),
        # double faults: with this probability a stop with a fault has a second one,
        # latent (drawn from latent_kinds, present from the start to the end)
        "double": ("num", 0.0, 0.0, 1.0),
        "latent_kinds": ("list", list(FAULT_KINDS), FAULT_KINDS, None),
        "start": ("range", [0.2, 8.0], 0.0, 1000.0),
        "duration": ("range", [0.005, 3.0], 0.001, 1000.0),
    },
}


def _is_num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def load_campaign(path: Path) -> dict:
    """Reads and checks a campaign file; raises CampaignError naming file, key and range."""
    where = str(path)
    try:
        raw = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise CampaignError(f"{where}: no such file")
    except OSError as e:
        raise CampaignError(f"{where}: cannot read: {e.strerror}")
    except tomllib.TOMLDecodeError as e:
        raise CampaignError(f"{where}: invalid TOML: {e}")
    for t in raw:
        if t not in SCHEMA:
            raise CampaignError(f"{where}: {t}: unknown table, allowed: {', '.join(SCHEMA)}")
        if not isinstance(raw[t], dict):
            raise CampaignError(f"{where}: {t}: expected a table")
    cfg: dict = {}
    for t, keys in SCHEMA.items():
        given = raw.get(t, {})
        for k in given:
            if k not in keys:
                raise CampaignError(f"{where}: {t}.{k}: unknown key, allowed: {', '.join(keys)}")
        out = {}
        for k, (kind, default, lo, hi) in keys.items():
            key = f"{t}.{k}"
            v = given.get(k, default)
            if kind == "str":
                if v is None:
                    v = path.stem
                if not isinstance(v, str) or not v:
                    raise CampaignError(f"{where}: {key}: expected a non-empty string")
            elif kind == "num":
                if not _is_num(v) or not (lo <= v <= hi):
                    raise CampaignError(f"{where}: {key}: value {v!r} out of range, allowed a number in [{lo:g}, {hi:g}]")
                v = float(v)
            elif kind in ("range", "irange"):
                ok_type = (lambda x: isinstance(x, int) and not isinstance(x, bool)) if kind == "irange" else _is_num
                if not (isinstance(v, list) and len(v) == 2 and all(ok_type(x) for x in v)):
                    what = "integers" if kind == "irange" else "numbers"
                    raise CampaignError(f"{where}: {key}: expected [min, max], two {what} in [{lo:g}, {hi:g}]")
                if not (lo <= v[0] <= v[1] <= hi):
                    raise CampaignError(f"{where}: {key}: range {v!r} not allowed: need {lo:g} <= min <= max <= {hi:g}")
                v = [int(x) for x in v] if kind == "irange" else [float(x) for x in v]
            elif kind == "list":
                allowed = lo if lo is not None else algorithms()
                if not (isinstance(v, list) and v and all(isinstance(x, str) for x in v)):
                    raise CampaignError(f"{where}: {key}: expected a non-empty list of: {' '.join(allowed)}")
                for x in v:
                    if x not in allowed:
                        raise CampaignError(f"{where}: {key}: '{x}' not allowed, allowed: {' '.join(allowed)}")
                if len(set(v)) != len(v):
                    raise CampaignError(f"{where}: {key}: an entry appears twice")
            elif kind == "weights":
                if not (isinstance(v, dict) and v):
                    raise CampaignError(f"{where}: {key}: expected a table of weights over: {' '.join(lo)}")
                for x, w in v.items():
                    if x not in lo:
                        raise CampaignError(f"{where}: {key}.{x}: not allowed, allowed: {' '.join(lo)}")
                    if not _is_num(w) or w < 0:
                        raise CampaignError(f"{where}: {key}.{x}: weight {w!r} out of range, allowed a number >= 0")
                if sum(v.values()) <= 0:
                    raise CampaignError(f"{where}: {key}: the weights sum to 0, need at least one > 0")
                v = {x: float(v[x]) for x in lo if x in v}
            out[k] = v
        cfg[t] = out
    ac = cfg["aircraft"]
    if ac["a"][1] >= ac["wheelbase"]:
        raise CampaignError(f"{where}: aircraft.a: range {ac['a']!r} not allowed: the main gear must be within the "
                            f"wheelbase {ac['wheelbase']:g} m (a < wheelbase)")
    return cfg


# ---------------------------------------------------------------- generation


def _pick(rng: random.Random, weights: dict) -> str:
    keys = [k for k, w in weights.items() if w > 0]
    return rng.choices(keys, weights=[weights[k] for k in keys])[0]


def _u(rng: random.Random, r) -> float:
    return r[0] if r[0] == r[1] else rng.uniform(r[0], r[1])


def _r(x: float, nd: int = 6) -> float:
    """Rounded so that the scenario file is short and reads back exactly."""
    return float(round(x, nd))


def fault_class(f: dict) -> str:
    """What a [[fault]] entry hits: the signal of a sensor fault (status: an EMAC_FB status bit),
    frames, the actuator, the BCU or the runway (the double-fault table of docs/campaign.md)."""
    k = f["kind"]
    if k.startswith("sensor_"):
        sig = f.get("signal", "wheel_speed")
        return "status" if sig in ("emac_saturated", "emac_fault") else sig
    if k.startswith("frame_"):
        return "frames"
    if k in ("emac_saturation", "actuator_stuck"):
        return "actuator"
    return "bcu" if k.startswith("bcu_") else "runway"


def _draw_fault(rng: random.Random, fl: dict, fault_kind: str) -> dict:
    """One [[fault]] entry of the given kind (a generator kind: emac_status and
    sensor_freeze_noise become sensor_stuck entries), its start and duration
    drawn from the campaign's ranges."""
    status = fault_kind == "emac_status"
    freeze_noise = fault_kind == "sensor_freeze_noise"
    lo, hi = fl["duration"]
    dur = _r(math.exp(rng.uniform(math.log(lo), math.log(hi))) if hi > lo else lo, 4)
    f = {"kind": "sensor_stuck" if (status or freeze_noise) else fault_kind, "start": _r(_u(rng, fl["start"]), 3),
         "duration": dur}
    wheel = rng.choice([-1] + list(range(N_WHEELS)))
    prob = 1.0 if rng.random() < 0.5 else _r(rng.uniform(0.05, 0.5), 3)
    if status:
        f["signal"] = rng.choice(["emac_saturated", "emac_fault"])
        f["wheel"] = wheel
        f["value"] = float(rng.randint(0, 1))
    elif fault_kind.startswith("sensor_"):
        sig = rng.choice(["wheel_speed", "ground_speed", "pressure"])
        f["signal"] = sig
        if sig != "ground_speed":
            f["wheel"] = wheel
        if fault_kind == "sensor_dropout":
            f["probability"] = prob
        elif fault_kind == "sensor_stuck":
            if rng.random() < 0.5:
                f["value"] = 0.0
        elif fault_kind == "sensor_noise":
            f["noise_std"] = _r(rng.uniform(0.0, {"wheel_speed": 5.0, "ground_speed": 2.0,
                                                  "pressure": 5.0e5}[sig]), 3)
        elif fault_kind == "sensor_bitflip":
            f["bit"] = rng.randint(0, 15)
        # the issue-25 kinds (drawn only by campaigns that list them:
        # the draws of the kinds above are unchanged)
        elif fault_kind == "sensor_bias":
            f["bias"] = _r(rng.uniform(-1.0, 1.0) * BIAS_MAX[sig], 3)
        elif fault_kind == "sensor_gain":
            f["gain"] = _r(1.0 + rng.uniform(-GAIN_SPAN, GAIN_SPAN), 4)
        elif fault_kind == "sensor_drift":
            f["rate"] = _r(rng.uniform(-1.0, 1.0) * DRIFT_MAX[sig], 3)
        elif fault_kind == "sensor_stuck_bit":
            f["bit"] = rng.randint(0, 15)
            f["level"] = rng.randint(0, 1)
        elif freeze_noise:
            f["noise_std"] = _r(rng.uniform(0.1, 1.0) * FREEZE_NOISE_MAX[sig], 4)
    elif fault_kind.startswith("frame_"):
        f["frame"] = rng.choice(["rdu", "emac_fb", "demand", "cmd", "status", "all"])
        if fault_kind == "frame_delay":
            # The BCU-EMAC loop's round trip is supervised (docs/safety.md): any delay
            # there is detected. The RDU's own delay is not (no room for a stamp in
            # RDU_SENSOR): the design bound is 16 periods (docs/campaign.md).
            f["delay_periods"] = rng.randint(1, 16 if f["frame"] == "rdu" else 20)
        else:
            f["probability"] = prob
        if fault_kind == "frame_corrupt":
            f["bit"] = rng.randint(0, 63)
    elif fault_kind == "emac_saturation":
        f["wheel"] = wheel
        f["fraction"] = _r(rng.uniform(0.3, 1.0), 3)
    elif fault_kind == "actuator_stuck":
        f["wheel"] = wheel
    elif fault_kind == "bcu_hang":
        # overruns shorter than the watchdog's 4.37 ms and hangs it ends
        # (docs/scenarios.md), log-uniformly over 1-50 ms
        f["duration"] = _r(math.exp(rng.uniform(math.log(0.001), math.log(0.05))), 4)
    elif fault_kind == "runway_patch":
        p0 = _r(rng.uniform(20.0, 400.0), 1)
        f["patch_from"], f["patch_to"] = p0, _r(p0 + rng.uniform(10.0, 200.0), 1)
        f["c1"], f["c2"], f["c3"] = table1()["icy"]
    return f


def generate_stop(cfg: dict, seed: int, i: int) -> tuple[dict, dict]:
    """Scenario dict and the sampled parameters of stop i of seed s: a function of (cfg, seed, i) only."""
    rng = random.Random(f"abs-campaign:{seed}:{i}")  # string seeds hash with SHA-512: same on every machine
    c, ac, rw, pl, se, fl = (cfg[k] for k in ("campaign", "aircraft", "runway", "pilot", "sensors", "faults"))
    algorithm = rng.choice(c["algorithms"])
    reference = rng.choice(c["references"])
    v0 = _r(_u(rng, ac["v0"]), 3)
    mass = _r(_u(rng, ac["mass"]), 1)
    a = _r(_u(rng, ac["a"]), 4)
    hc = _r(_u(rng, ac["hc"]), 4)
    aircraft = {"mass": mass, "a": a, "b": _r(ac["wheelbase"] - a, 4), "hc": hc}

    # runway: a sequence of surfaces
    n_seg = rng.randint(*rw["segments"])
    classes = [_pick(rng, rw["classes"]) for _ in range(n_seg)]
    segments, pos = [], 0.0
    surfaces = table1()
    for k, cls in enumerate(classes):
        c1, c2, c3 = surfaces[cls]
        scale = _r(_u(rng, rw["c1_scale"]), 4)
        segments.append({"from": _r(pos, 1), "model": "burckhardt", "name": cls, "c1": _r(c1 * scale, 6),
                         "c2": c2, "c3": c3})
        pos += _u(rng, rw["segment_length"])
    runway_class = "icy" if "icy" in classes else ("wet" if "wet" in classes else "dry")

    controller = {"algorithm": algorithm}
    declared = classes[0]
    wrong = rng.random() < rw["wrong_declared"]
    if reference == "auto":
        controller["lambda_d"] = "auto"
        declared = None
    else:
        if wrong:
            declared = rng.choice([x for x in CLASSES if x != classes[0]])
        controller["lambda_d"], controller["lambda_p"] = DECLARED[declared]
        controller["declared_runway"] = declared
        if reference == "paper":
            controller["escalate"] = 0  # the paper's fixed reference, never escalated (P7)

    # pedal
    family = _pick(rng, pl["families"])
    pilot: dict = {}
    if family == "partial":
        pilot["demand_pa"] = _r(_u(rng, pl["partial_demand"]), 0)
    elif family == "step":
        d1, ts = _r(_u(rng, pl["partial_demand"]), 0), _r(_u(rng, pl["step_time"]), 3)
        pilot["profile"] = [[0.0, d1], [ts, d1], [_r(ts + 0.01, 3), P_MAX]]
    elif family == "pumping":
        n, h = rng.randint(*pl["pumping_cycles"]), _r(_u(rng, pl["pumping_half_period"]), 3)
        prof, t = [[0.0, P_MAX]], 0.0
        for _ in range(n):
            t += h
            prof += [[_r(t, 3), P_MAX], [_r(t + 0.02, 3), 0.0]]
            t += h
            prof += [[_r(t, 3), 0.0], [_r(t + 0.02, 3), P_MAX]]
        pilot["profile"] = prof
    elif family == "release_reapply":
        tr, gap = _r(_u(rng, pl["release_time"]), 3), _r(_u(rng, pl["release_gap"]), 3)
        pilot["profile"] = [[0.0, P_MAX], [tr, P_MAX], [_r(tr + 0.02, 3), 0.0], [_r(tr + 0.02 + gap, 3), 0.0],
                            [_r(tr + 0.04 + gap, 3), P_MAX]]

    # sensors
    sensors: dict = {"seed": rng.randrange(0, 2**31)}
    ws = {"noise_std": _r(_u(rng, se["wheel_speed_noise"]), 5), "quant_step": _r(_u(rng, se["wheel_speed_quant"]), 5)}
    gs = {"noise_std": _r(_u(rng, se["ground_speed_noise"]), 5)}
    ps = {"noise_std": _r(_u(rng, se["pressure_noise"]), 1), "quant_step": _r(_u(rng, se["pressure_quant"]), 1)}
    for name, d in (("wheel_speed", ws), ("ground_speed", gs), ("pressure", ps)):
        d = {k: v for k, v in d.items() if v > 0}
        if d:
            sensors[name] = d

    # at most one fault; with [faults] double a latent one beside it
    faults = []
    fault_kind = None
    latent_kind = None
    if rng.random() < fl["probability"]:
        fault_kind = rng.choice(fl["kinds"])
        faults.append(_draw_fault(rng, fl, fault_kind))
        # no draw at all when double is 0: the single-fault campaigns' stops are unchanged
        if fl["double"] > 0.0 and rng.random() < fl["double"]:
            latent_kind = rng.choice(fl["latent_kinds"])
            latent = _draw_fault(rng, fl, latent_kind)
            latent["start"], latent["duration"] = 0.0, 0.0  # present from the start, to the end
            faults.insert(0, latent)

    name = f"{c['name']}-s{seed}-{i:05d}"
    sc = {"scenario": {"name": name, "v0": v0, "t_max": c["t_max"]}, "aircraft": aircraft, "runway": segments,
          "controller": controller, "sensors": sensors, "pilot": pilot, "fault": faults}
    params = {"algorithm": algorithm, "reference": reference, "law": f"{algorithm}/{reference}", "v0": v0,
              "mass": mass, "a": a, "hc": hc, "segments": n_seg, "surfaces": classes, "runway_class": runway_class,
              "declared": declared, "declared_wrong": bool(declared and declared != classes[0]),
              "pedal": family, "fault": fault_kind, "latent": latent_kind,
              "fault_class": fault_class(faults[-1]) if faults else None,
              "latent_class": fault_class(faults[0]) if latent_kind else None, "wheel_speed_noise": ws["noise_std"],
              "ground_speed_noise": gs["noise_std"], "pressure_noise": ps["noise_std"]}
    return sc, params


def stop_header(cfg_path: Path, seed: int, i: int, note: str = "") -> str:
    return (f"# stop {i} of seed {seed} of campaign {cfg_path.name} (abs-campaign, docs/campaign.md)\n"
            f"# reproduce: build/release/hil/abs-sim THIS.toml --properties p.json --reference-run --json r.json\n"
            + (f"# {note}\n" if note else ""))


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
    r = run_stop(abs_sim, toml_text, limit, i)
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
    cloudpickle.register_pickle_by_value(campaign_stop)  # workers need the build, not this folder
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


def find_abs_sim(given: str | None) -> str:
    if given:
        p = Path(given)
        if not (p.is_file() and os.access(p, os.X_OK)):
            raise CampaignError(f"{given}: --abs-sim: not an executable file")
        _SIM[:] = [str(p.resolve())]
        return _SIM[0]
    p = abs_tools.built_abs_sim()
    if p is None:
        raise CampaignError("abs-sim not built: run cmake --preset release && cmake --build --preset release")
    return str(p)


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


# ---------------------------------------------------------------- report


def _pct(xs: list[float]) -> dict:
    if not xs:
        return {"n": 0}
    s = sorted(xs)

    def q(p):  # linear interpolation between order statistics
        k = (len(s) - 1) * p
        lo, hi = math.floor(k), math.ceil(k)
        return s[lo] + (s[hi] - s[lo]) * (k - lo)
    return {"n": len(s), "p50": q(0.5), "p95": q(0.95), "p99": q(0.99), "max": s[-1]}


SCORES = ("oracle_ratio", "slip_efficiency", "trigger_ratio", "max_slip", "locked_wheel_s", "release_time_s")


def double_fault_table(done: dict) -> dict:
    """The stops with a latent fault, by the latent fault's class and the active one's
    ("pressure + wheel_speed"): stops, violating stops, violations per property and the
    violating stops' numbers (docs/campaign.md, double faults). Empty without any."""
    pairs: dict = {}
    for i, r in sorted(done.items()):
        prm = r["params"]
        if not prm.get("latent"):
            continue
        g = pairs.setdefault(f"{prm['latent_class']} + {prm['fault_class']}",
                             {"stops": 0, "violating": 0, "properties": {}, "violating_stops": []})
        g["stops"] += 1
        if r["violated"]:
            g["violating"] += 1
            g["violating_stops"].append(i)
            for pid in r["violated"]:
                g["properties"][pid] = g["properties"].get(pid, 0) + 1
    return pairs


def make_summary(meta: dict, done: dict, wall: float, failures: dict) -> dict:
    props: dict = {}
    by: dict = {}
    status: dict = {}
    for i, r in done.items():
        status[r["status"]] = status.get(r["status"], 0) + 1
        law, cls = r["params"]["law"], r["params"]["runway_class"]
        g = by.setdefault(law, {}).setdefault(cls, {"stops": 0, "violating": 0, "values": {k: [] for k in SCORES},
                                                    "properties": {}})
        g["stops"] += 1
        g["violating"] += 1 if r["violated"] else 0
        if r["status"] != "ok":
            continue
        rec = r["record"]
        for k in SCORES:
            v = rec.get(k)
            if isinstance(v, (int, float)) and v is not None and math.isfinite(v):
                g["values"][k].append(float(v))
        for pid, p in r["properties"].items():
            for d in (props.setdefault(pid, {"name": p["name"], "holds": 0, "violated": 0, "not_judged": 0}),
                      g["properties"].setdefault(pid, {"holds": 0, "violated": 0, "not_judged": 0})):
                d[p["verdict"]] += 1
    pairs = double_fault_table(done)
    for d in props.values():
        judged = d["holds"] + d["violated"]
        d["pass_rate"] = d["holds"] / judged if judged else None
    for law in by.values():
        for g in law.values():
            g["scores"] = {k: _pct(v) for k, v in g.pop("values").items()}
    return {"campaign": meta["campaign"], "seed": meta["seed"], "stops": meta["stops"], "done": len(done),
            "status": status, "violating_stops": sum(1 for r in done.values() if r["violated"]),
            "properties": props, "by_law_and_runway": by, "wall_time_s": round(wall, 3),
            **({"by_fault_pair": pairs} if pairs else {}),
            "failures": {f"stop-{i:05d}": v for i, v in sorted(failures.items())}}


def print_summary(s: dict, out: Path) -> None:
    print(f"campaign {s['campaign']}, seed {s['seed']}: {s['done']} stops, {s['violating_stops']} violating "
          f"({', '.join(f'{k} {v}' for k, v in sorted(s['status'].items()))}), {s['wall_time_s']:.1f} s")
    for pid, d in sorted(s["properties"].items()):
        rate = "-" if d["pass_rate"] is None else f"{100 * d['pass_rate']:.2f} %"
        print(f"  {pid} {d['name']:<34} holds {d['holds']:>6}  violated {d['violated']:>5}  "
              f"not judged {d['not_judged']:>6}  pass rate {rate}")
    for law, classes in sorted(s["by_law_and_runway"].items()):
        for cls, g in sorted(classes.items()):
            o = g["scores"]["oracle_ratio"]
            if o["n"]:
                print(f"  {law:<12} {cls:<4} {g['stops']:>5} stops, {g['violating']} violating; distance/oracle "
                      f"p50 {o['p50']:.3f} p95 {o['p95']:.3f} p99 {o['p99']:.3f} max {o['max']:.3f}")
    print(f"report in {out}/ (records.jsonl, summary.json, failures/, plots)")


def make_plots(out: Path, done: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = [r for r in done.values() if r["status"] == "ok"]
    laws = sorted({r["params"]["law"] for r in ok})
    for key, label, fname in (("oracle_ratio", "distance / oracle", "cdf_oracle_ratio.png"),
                              ("release_time_s", "release time (s)", "cdf_release_time.png")):
        fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
        for j, cls in enumerate(CLASSES):
            for law in laws:
                xs = sorted(r["record"][key] for r in ok if r["params"]["runway_class"] == cls
                            and r["params"]["law"] == law and r["record"].get(key) is not None)
                if xs:
                    ax[j].step(xs, [(k + 1) / len(xs) for k in range(len(xs))], where="post", label=f"{law} ({len(xs)})")
            ax[j].set_title(cls); ax[j].set_xlabel(label); ax[j].set_ylabel("fraction of stops"); ax[j].grid(alpha=0.3)
            if ax[j].has_data():
                ax[j].legend(fontsize=7)
        fig.suptitle(f"CDF of {label} per runway class")
        fig.tight_layout(); fig.savefig(out / fname, dpi=80); plt.close(fig)
    runs = list(done.values())
    bad = [r for r in runs if r["violated"]]
    good = [r for r in runs if not r["violated"]]
    fig, ax = plt.subplots(2, 3, figsize=(15, 8.4))
    for a, (x, y) in zip(ax[0], (("v0", "mass"), ("v0", "ground_speed_noise"), ("wheel_speed_noise", "pressure_noise"))):
        a.scatter([r["params"][x] for r in good], [r["params"][y] for r in good], s=4, c="0.7", label="kept")
        a.scatter([r["params"][x] for r in bad], [r["params"][y] for r in bad], s=14, c="r", label="violating")
        a.set_xlabel(x); a.set_ylabel(y); a.grid(alpha=0.3); a.legend(fontsize=7)
    for a, key in zip(ax[1], ("pedal", "fault", "runway_class")):
        groups: dict = {}
        for r in runs:
            g = groups.setdefault(str(r["params"][key]), [0, 0])
            g[0] += 1
            g[1] += 1 if r["violated"] else 0
        names = sorted(groups)
        a.bar(range(len(names)), [groups[k][1] / groups[k][0] for k in names], color="r")
        a.set_xticks(range(len(names)), [f"{k} ({groups[k][0]})" for k in names], rotation=40, ha="right", fontsize=7)
        a.set_ylabel("fraction violating"); a.set_title(key); a.set_ylim(0, 1); a.grid(alpha=0.3, axis="y")
    fig.suptitle("violations against the sampled parameters")
    fig.tight_layout(); fig.savefig(out / "violations.png", dpi=80); plt.close(fig)


# ---------------------------------------------------------------- replay


def replay(args) -> int:
    path = Path(args.scenario)
    if not path.is_file():
        raise CampaignError(f"{path}: no such file")
    abs_sim = find_abs_sim(args.abs_sim)
    r = run_stop(abs_sim, path.read_text(), args.time_limit or 3600.0)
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


def table(args) -> int:
    """Markdown tables of a campaign's summary.json: per law and reference the stops, the violating
    stops and the violations per property; then distance / oracle per law and runway class."""
    path = Path(args.out) / "summary.json"
    try:
        s = json.loads(path.read_text())
        by = s["by_law_and_runway"]
    except (OSError, ValueError, KeyError) as e:
        raise CampaignError(f"{path}: not a campaign summary ({e})")
    pids = sorted({pid for law in by.values() for g in law.values() for pid in g["properties"]})
    print(f"{s['done']} stops of campaign {s['campaign']}, seed {s['seed']}: {s['violating_stops']} violating\n")
    print("| law/reference | stops | violating | " + " | ".join(pids) + " |")
    print("|---|---|---|" + "---|" * len(pids))
    for law in sorted(by):
        gs = by[law].values()
        cells = []
        for pid in pids:
            v = sum(g["properties"].get(pid, {}).get("violated", 0) for g in gs)
            j = sum(g["properties"].get(pid, {}).get("holds", 0) for g in gs) + v
            cells.append(f"{v}" if j else "-")
        print(f"| {law} | {sum(g['stops'] for g in gs)} | {sum(g['violating'] for g in gs)} | " +
              " | ".join(cells) + " |")
    pairs = s.get("by_fault_pair")
    if pairs:
        print("\ndouble faults: latent (from the start) + active\n")
        print("| latent + active | stops | violating | properties | stops violating |")
        print("|---|---|---|---|---|")
        for k in sorted(pairs):
            g = pairs[k]
            pr = ", ".join(f"{pid} {n}" for pid, n in sorted(g["properties"].items())) or "-"
            st = ", ".join(str(x) for x in g["violating_stops"][:8]) + (" ..." if len(g["violating_stops"]) > 8 else "")
            print(f"| {k} | {g['stops']} | {g['violating']} | {pr} | {st or '-'} |")
    classes = [c for c in ("dry", "wet", "icy") if any(c in law for law in by.values())]
    print("\ndistance / oracle, p50 / p95 / p99 / max\n")
    print("| law/reference | " + " | ".join(classes) + " |")
    print("|---|" + "---|" * len(classes))
    for law in sorted(by):
        cells = []
        for c in classes:
            o = by[law].get(c, {}).get("scores", {}).get("oracle_ratio", {"n": 0})
            cells.append(f"{o['p50']:.3f} / {o['p95']:.3f} / {o['p99']:.3f} / {o['max']:.2f}" if o["n"] else "-")
        print(f"| {law} | " + " | ".join(cells) + " |")
    return 0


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
