"""The campaign's generator (docs/campaign.md): one stop's scenario and parameters, a function of
(campaign file, seed, stop) only."""
from __future__ import annotations

import math
import random
from pathlib import Path


from abs_tools.campaign_file import (BIAS_MAX, CLASSES, DECLARED, DRIFT_MAX, FREEZE_NOISE_MAX, GAIN_SPAN, N_WHEELS,
                                     P_MAX, table1)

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
