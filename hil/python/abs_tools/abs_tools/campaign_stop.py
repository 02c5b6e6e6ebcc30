"""One stop of a dispersion campaign (docs/campaign.md): its scenario as TOML
text, its shrinking (the run: abs_tools.sim.run_abs_sim with --properties).

The Dask workers run it (shipped by value, cloudpickle, so that a worker runs
this checkout's shrinking) on abs_tools.sim, which a worker imports.
"""
from __future__ import annotations

from abs_tools.sim import run_abs_sim, toml_value

# ---------------------------------------------------------------- TOML writing


def scenario_toml(sc: dict, header: str = "") -> str:
    """TOML text of a scenario dict: {"scenario": {...}, "aircraft": {...}, "runway": [...],
    "controller": {...}, "sensors": {..., "wheel_speed": {...}}, "pilot": {...}, "fault": [...]}."""
    out = [header.rstrip("\n")] if header else []

    def table(name, d):
        scalars = {k: v for k, v in d.items() if not isinstance(v, dict)}
        subs = {k: v for k, v in d.items() if isinstance(v, dict)}
        out.append(f"\n[{name}]")
        out.extend(f"{k} = {toml_value(v)}" for k, v in scalars.items())
        for k, v in subs.items():
            table(f"{name}.{k}", v)

    for name in ("scenario", "aircraft", "controller", "sensors", "pilot"):
        if sc.get(name):
            table(name, sc[name])
    for name in ("runway", "fault"):
        for entry in sc.get(name, []):
            out.append(f"\n[[{name}]]")
            out.extend(f"{k} = {toml_value(v)}" for k, v in entry.items())
    return "\n".join(out).lstrip("\n") + "\n"


# ---------------------------------------------------------------- shrinking


def _candidates(sc: dict):
    """Simpler forms of a scenario, simplest step first."""
    if sc.get("fault"):
        yield "no fault", {**sc, "fault": []}
    rw = sc.get("runway", [])
    if len(rw) > 1:
        # the slickest surface alone, then each segment dropped
        slick = min(rw, key=lambda s: s["c1"])
        yield "slickest surface only", {**sc, "runway": [{**slick, "from": 0.0}]}
        for i in range(1, len(rw)):
            yield f"runway segment {i} dropped", {**sc, "runway": rw[:i] + rw[i + 1:]}
    pilot = sc.get("pilot", {})
    if "profile" in pilot:
        yield "full pedal", {**sc, "pilot": {}}
        peak = max(d for _, d in pilot["profile"])
        yield "constant pedal", {**sc, "pilot": {"demand_pa": float(peak)}}
    elif pilot:
        yield "full pedal", {**sc, "pilot": {}}
    sens = sc.get("sensors", {})
    tables = [k for k, v in sens.items() if isinstance(v, dict)]
    if tables:
        yield "no sensor noise", {**sc, "sensors": {k: v for k, v in sens.items() if not isinstance(v, dict)}}
        for k in tables:
            yield f"no {k} noise", {**sc, "sensors": {a: b for a, b in sens.items() if a != k}}
    v0 = sc["scenario"]["v0"]
    for f in (0.5, 0.75, 0.9):
        v = round(v0 * f, 3)
        if v >= 6.0:  # above the lock speed of P1 (5 m/s)
            yield f"v0 {v:g} m/s", {**sc, "scenario": {**sc["scenario"], "v0": v}}
    ac = sc.get("aircraft", {})
    if ac:
        yield "reference aircraft", {**sc, "aircraft": {}}


def shrink_stop(abs_sim: str, sc: dict, violated: list[str], time_limit_s: float, header: str = "",
                max_runs: int = 40) -> dict:
    """Greedy shrinking: takes the first simpler form that still violates one of the properties
    the stop violated, until no simpler form does or max_runs runs were spent.
    Returns {"scenario": dict, "steps": [...], "violated": [...], "runs": n}."""
    want = set(violated)
    cur, cur_violated, steps, runs = sc, list(violated), [], 0
    progress = True
    while progress and runs < max_runs:
        progress = False
        for what, cand in _candidates(cur):
            if runs >= max_runs:
                break
            runs += 1
            r = run_abs_sim(abs_sim, scenario_toml(cand, header), time_limit_s)
            still = [p for p in r["violated"] if p in want]
            if r["status"] == "ok" and still:
                cur, cur_violated, progress = cand, still, True
                steps.append(what)
                break
    return {"scenario": cur, "steps": steps, "violated": cur_violated, "runs": runs}
