"""The campaign's report (docs/campaign.md): the summary, its plots and the markdown tables."""
from __future__ import annotations

import json
import math
from pathlib import Path


from abs_tools.campaign_file import CLASSES, CampaignError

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
