"""The campaign file (docs/campaign.md): its schema and loader, the constants of its draws, and the
abs-sim whose --describe names the algorithms and Table 1 (abs-campaign, abs_tools.campaign)."""
from __future__ import annotations

import math
import os
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    import tomli as tomllib  # type: ignore

from abs_tools import sim as abs_tools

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
