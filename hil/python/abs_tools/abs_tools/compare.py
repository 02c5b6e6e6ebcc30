"""The paper's Section 4 comparison: seven algorithms on the dry, wet and icy
runways of Table 1, with a report folder of tables and figures.

usage: build/pyvenv/bin/abs-compare [--out out/comparison]
Writes OUT/table.md, OUT/table.json and OUT/fig06..fig13 PNG files, and
OUT/table_auto.md / .json: NSMCR with lambda_d = "auto" against fixed lambda_d
told the right and the wrong runway, on Table 1 and on switching runways, and
OUT/table_properties.md / .json: the properties P1-P8 (abs-sim --properties)
each law breaks per runway, on the nominal stop and on the off-nominal
scenario files (pedal steps, lost ground speed, short gaps, no wheel speed).
"""
from __future__ import annotations

import argparse
import json
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from abs_tools.plots import moving_mean, trigger_percent  # noqa: E402
from abs_tools.sim import RUNWAYS, SCENARIOS, algorithms, cpu_count, load_trace, run_sim  # noqa: E402

COLUMNS = [
    ("distance_m", "distance (m)", "{:.1f}"),
    ("oracle_ratio", "x oracle", "{:.4f}"),
    ("actuator_bound_ratio", "x actuator bound", "{:.4f}"),
    ("stop_time_s", "stop (s)", "{:.2f}"),
    ("max_slip_after_onset", "max slip >0.3 s", "{:.4f}"),
    ("lambda_p", "lambda_p", "{:.2f}"),
    ("slip_efficiency", "slip eff.", "{:.3f}"),
    ("trigger_ratio", "trigger", "{:.3f}"),
    ("chattering", "chatter (rad/s^2)", "{:.0f}"),
    ("bus_load", "bus load", "{:.1%}"),
    ("locked_wheel_s", "locked (s)", "{:.3f}"),
]
TRACE_EVERY = {"dry": 1, "wet": 1, "icy": 5}
ALGORITHMS = algorithms()  # the firmware's, as abs-sim --describe names them
COLOURS = dict(zip(ALGORITHMS, plt.get_cmap("tab10").colors))


def markdown_table(records: list[dict]) -> str:
    head = "| runway | algorithm | " + " | ".join(c[1] for c in COLUMNS) + " |"
    lines = [head, "|" + "---|" * (len(COLUMNS) + 2)]
    for r in records:
        cells = []
        for key, _, fmt in COLUMNS:
            v = r[key]
            cell = fmt.format(v)
            if key == "max_slip_after_onset" and v >= r["lambda_p"]:
                cell += " (over)"
            cells.append(cell)
        lines.append(f"| {r['runway']} | {r['algorithm']} | " + " | ".join(cells) + " |")
    o = records[0]
    del o
    oracle = {r["runway"]: r["oracle_distance_m"] for r in records}
    lines.append("")
    lines.append("Oracle (every wheel at the runway's peak friction): " +
                 ", ".join(f"{k} {v:.1f} m" for k, v in oracle.items()) + ".")
    return "\n".join(lines) + "\n"


def figure_grid(traces, key_fn, title, ylabel, path, ylim=None, extra=None):
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.5))
    for j, rw in enumerate(RUNWAYS):
        a = ax[j]
        for alg in ALGORITHMS:
            tr = traces[(rw, alg)]
            a.plot(tr["t"], key_fn(tr), lw=0.8, color=COLOURS[alg], label=alg)
        if extra:
            extra(a, rw)
        a.set_title(f"{rw}"); a.set_xlabel("t (s)"); a.set_ylabel(ylabel); a.grid(alpha=0.3)
        if ylim:
            a.set_ylim(*ylim(rw) if callable(ylim) else ylim)
    ax[0].legend(fontsize=7, ncol=2)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


# Settings of Table 1 per declared runway (the paper's controller is told the runway)
DECLARED = {"dry": {"lambda_d": 0.12, "lambda_p": 0.17, "declared_runway": "dry"},
            "wet": {"lambda_d": 0.10, "lambda_p": 0.13, "declared_runway": "wet"},
            "icy": {"lambda_d": 0.05, "lambda_p": 0.08, "declared_runway": "icy"}}
SWITCHING = {"dry_to_wet": "dry", "wet_to_ice": "wet", "ice_to_dry": "icy", "mixed": "dry"}
AUTO_COLUMNS = [("distance_m", "distance (m)", "{:.1f}"), ("oracle_ratio", "x oracle", "{:.4f}"),
                ("actuator_bound_ratio", "x actuator bound", "{:.4f}"),
                ("max_slip_after_onset", "max slip >0.3 s", "{:.3f}"),
                ("max_time_over_peak_s", "longest >peak+0.03 (s)", "{:.3f}"),
                ("locked_wheel_s", "locked (s)", "{:.3f}"), ("slip_efficiency", "slip eff.", "{:.3f}"),
                ("trigger_ratio", "trigger", "{:.3f}")]


def auto_section(out: Path) -> str:
    """NSMCR with lambda_d = "auto" against fixed lambda_d given the right and the wrong runway."""
    jobs = []
    for rw in RUNWAYS:
        jobs.append((f"{rw}", f"auto", SCENARIOS / "auto" / f"{rw}.toml", None))
        for decl in RUNWAYS:
            label = f"fixed, told {decl}" + (" (correct)" if decl == rw else "")
            jobs.append((rw, label, SCENARIOS / f"{rw}.toml", DECLARED[decl]))
    for sw, first in SWITCHING.items():
        jobs.append((sw, "auto", SCENARIOS / "auto" / f"{sw}.toml", None))
        jobs.append((sw, f"fixed, told {first}", SCENARIOS / "auto" / f"{sw}.toml",
                     {**DECLARED[first]}))

    def work(job):
        rw, label, path, ctrl = job
        if ctrl is not None:
            # a fixed reference on the same runway file: replace "auto" by the declared settings
            rec = run_sim(path, "nsmcr", ctrl)
        else:
            rec = run_sim(path, "nsmcr")
        return rw, label, rec

    with ThreadPoolExecutor(max_workers=cpu_count()) as ex:
        rows = list(ex.map(work, jobs))
    head = "| runway | reference | " + " | ".join(c[1] for c in AUTO_COLUMNS) + " |"
    lines = [head, "|" + "---|" * (len(AUTO_COLUMNS) + 2)]
    for rw, label, r in rows:
        lines.append(f"| {rw} | {label} | " + " | ".join(fmt.format(r[k]) for k, _, fmt in AUTO_COLUMNS) + " |")
    text = "\n".join(lines) + "\n"
    (out / "table_auto.md").write_text(text)
    (out / "table_auto.json").write_text(json.dumps([{"runway": a, "reference": b, **r} for a, b, r in rows], indent=2))
    return text


# Off-nominal stops judged per runway class (hil/scenarios/, docs/safety.md): (label, file, [controller] overrides)
OFF_NOMINAL = {
    "dry": [("step", "pilot/step_dry", None), ("partial", "pilot/partial_dry", None),
            ("release", "pilot/release_reapply_dry", None), ("ground lost", "hazards/ground_lost_dry", None),
            ("10 ms gap", "hazards/gap_10ms_dry", None), ("no RDU", "hazards/no_rdu_dry", None),
            ("told wet", "dry", DECLARED["wet"])],
    "wet": [("step", "pilot/step_wet", None), ("pumping", "pilot/pumping_wet", None),
            ("ground lost", "hazards/ground_lost_wet", None), ("10 ms gap", "hazards/gap_10ms_wet", None),
            ("no RDU", "hazards/no_rdu_wet", None), ("told dry", "wet", DECLARED["dry"]),
            ("dry-to-wet told dry", "auto/dry_to_wet", DECLARED["dry"])],
    "icy": [("ground lost", "hazards/ground_lost_icy", None), ("told dry", "icy", DECLARED["dry"]),
            ("told wet", "icy", DECLARED["wet"]), ("wet-to-ice told wet", "auto/wet_to_ice", DECLARED["wet"])],
}


def broken(props: dict) -> list[str]:
    return sorted(k for k, v in props.items() if v["verdict"] == "violated")


def properties_section(out: Path, nominal: list[dict]) -> str:
    """Which properties each law breaks, per runway: on the nominal stop, and on the off-nominal files."""
    jobs = [(rw, alg, case) for rw in RUNWAYS for alg in ALGORITHMS for case in OFF_NOMINAL[rw]]

    def work(job):
        rw, alg, (label, f, ctrl) = job
        return (rw, alg, label), run_sim(SCENARIOS / f"{f}.toml", alg, ctrl, properties=True)

    with ThreadPoolExecutor(max_workers=cpu_count()) as ex:
        off = list(ex.map(work, jobs))
    nom = {(r["runway"], r["algorithm"]): broken(r["properties"]) for r in nominal}
    rows, data = [], []
    for alg in ALGORITHMS:
        cells = []
        for rw in RUNWAYS:
            n = nom[(rw, alg)]
            hits: dict[str, list[str]] = {}
            for (r2, a2, label), rec in off:
                if r2 == rw and a2 == alg:
                    for pid in broken(rec["properties"]):
                        hits.setdefault(pid, []).append(label)
                    data.append({"runway": rw, "algorithm": alg, "case": label, "scenario": rec["scenario"],
                                 "violated": broken(rec["properties"]), "properties": rec["properties"]})
            off_txt = ", ".join(f"{pid} ({', '.join(v)})" for pid, v in sorted(hits.items()))
            cells.append((" ".join(n) or "none") + " / " + (off_txt or "none"))
        rows.append(f"| {alg} | " + " | ".join(cells) + " |")
    head = ("| law | " + " | ".join(f"{rw}: nominal / off-nominal ({len(OFF_NOMINAL[rw])} stops)" for rw in RUNWAYS)
            + " |")
    text = "\n".join([head, "|---|" + "---|" * len(RUNWAYS)] + rows) + "\n"
    text += ("\nOff-nominal stops: " + "; ".join(f"{rw}: " + ", ".join(f"{lab} ({f}.toml)" for lab, f, _ in OFF_NOMINAL[rw])
                                                  for rw in RUNWAYS)
             + ". \"told X\": a fixed reference with the Table 1 settings of runway X. Each cell lists the properties"
             " broken and, for the off-nominal stops, on which.\n")
    (out / "table_properties.md").write_text(text)
    (out / "table_properties.json").write_text(json.dumps(
        {"nominal": [{"runway": r["runway"], "algorithm": r["algorithm"], "violated": broken(r["properties"]),
                      "properties": r["properties"]} for r in nominal], "off_nominal": data}, indent=2))
    return text


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out/comparison"))
    ap.add_argument("--skip-auto", action="store_true", help="no table of the runway-agnostic reference")
    ap.add_argument("--skip-properties", action="store_true", help="no table of the properties per law")
    args = ap.parse_args()
    out = args.out
    out.mkdir(parents=True, exist_ok=True)

    t0 = time.monotonic()
    with tempfile.TemporaryDirectory() as tmp:
        jobs = [(rw, alg) for rw in RUNWAYS for alg in ALGORITHMS]

        def work(job):
            rw, alg = job
            tr = Path(tmp) / f"{rw}_{alg}.csv"
            rec = run_sim(SCENARIOS / f"{rw}.toml", alg, trace=tr, trace_every=TRACE_EVERY[rw], properties=True)
            rec["runway"] = rw
            return job, rec, load_trace(tr)

        with ThreadPoolExecutor(max_workers=cpu_count()) as ex:
            results = list(ex.map(work, jobs))
    wall = time.monotonic() - t0
    records = [r for _, r, _ in results]
    traces = {job: tr for job, _, tr in results}
    lam = {r["runway"]: (r["lambda_d"], r["lambda_p"]) for r in records}

    (out / "table.md").write_text(markdown_table(records))
    (out / "table.json").write_text(json.dumps({"records": [{k: v for k, v in r.items() if k != "properties"}
                                                            for r in records], "wall_time_s": wall}, indent=2))

    # Fig. 6: aircraft speed and wheel linear speed
    fig, ax = plt.subplots(len(ALGORITHMS), 3, figsize=(15, 2.0 * len(ALGORITHMS)), sharex="col")
    for i, alg in enumerate(ALGORITHMS):
        for j, rw in enumerate(RUNWAYS):
            tr = traces[(rw, alg)]
            a = ax[i, j]
            a.plot(tr["t"], tr["V"], "k", lw=1, label="V")
            a.plot(tr["t"], tr["w0"] * 0.35, color=COLOURS[alg], lw=0.8, label="R w (wheel 0)")
            a.set_ylabel(alg); a.grid(alpha=0.3)
            if i == 0:
                a.set_title(rw)
    ax[0, 0].legend(fontsize=7)
    fig.suptitle("Fig. 6: aircraft and wheel speed (m/s)")
    fig.tight_layout(); fig.savefig(out / "fig06_speeds.png", dpi=80); plt.close(fig)

    def slip_lines(a, rw):
        a.axhline(lam[rw][0], color="k", ls="--", lw=0.8, label="lambda_d")
        a.axhline(lam[rw][1], color="r", ls=":", lw=1, label="lambda_p")

    figure_grid(traces, lambda tr: tr["slip0"], "Fig. 7: slip tracking, wheel 0", "slip",
                out / "fig07_slip.png", ylim=lambda rw: (0, 2.2 * lam[rw][1]), extra=slip_lines)
    figure_grid(traces, lambda tr: tr["mu0"], "Fig. 8: friction coefficient, wheel 0", "mu", out / "fig08_mu.png")

    # Fig. 9: control output, whole stop and 0-0.6 s
    fig, ax = plt.subplots(2, 3, figsize=(16, 8))
    for j, rw in enumerate(RUNWAYS):
        for alg in ALGORITHMS:
            tr = traces[(rw, alg)]
            ax[0, j].plot(tr["t"], tr["cmd0"], lw=0.5, color=COLOURS[alg], label=alg)
            z = tr["t"] <= 0.6
            ax[1, j].plot(tr["t"][z], tr["cmd0"][z], lw=0.9, color=COLOURS[alg], label=alg)
        ax[0, j].set_title(f"{rw}: w_m held by the EMAC (rad/s)")
        ax[1, j].set_title(f"{rw}: 0-0.6 s")
        for a in ax[:, j]:
            a.grid(alpha=0.3); a.set_xlabel("t (s)")
    ax[0, 0].legend(fontsize=7, ncol=2)
    fig.suptitle("Fig. 9: control output")
    fig.tight_layout(); fig.savefig(out / "fig09_control.png", dpi=80); plt.close(fig)

    # Fig. 10: disturbance estimates of NSMCR against the true lumped disturbances
    fig, ax = plt.subplots(2, 3, figsize=(16, 7))
    for j, rw in enumerate(RUNWAYS):
        tr = traces[(rw, "nsmcr")]
        n = max(1, int(0.05 / np.median(np.diff(tr["t"]))))
        ax[0, j].plot(tr["t"], moving_mean(tr["d1_true0"], n), color="0.6", label="d1 true (50 ms mean)")
        ax[0, j].plot(tr["t"], tr["d1_hat0"], "b", label="d1_hat")
        ax[1, j].plot(tr["t"], moving_mean(tr["d2_true0"], n) / 1e6, color="0.6", label="d2 true (50 ms mean)")
        ax[1, j].plot(tr["t"], tr["d2_hat0"] / 1e6, "r", label="d2_hat")
        ax[0, j].set_title(f"{rw}: d1 (1/s)"); ax[1, j].set_title(f"{rw}: d2 (MPa/s)")
        for a in ax[:, j]:
            a.grid(alpha=0.3); a.legend(fontsize=7); a.set_xlabel("t (s)")
    fig.suptitle("Fig. 10: NSMCR disturbance estimates against the true lumped disturbances")
    fig.tight_layout(); fig.savefig(out / "fig10_disturbances.png", dpi=80); plt.close(fig)

    # Fig. 11: trigger percentage
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.5))
    for j, rw in enumerate(RUNWAYS):
        for alg in ("nsmc", "nsmcf", "nsmcr"):
            tr = traces[(rw, alg)]
            ax[j].plot(tr["t"], trigger_percent(tr["t"], tr["trig0"]), color=COLOURS[alg], label=alg)
        ax[j].set_title(rw); ax[j].set_ylim(0, 105); ax[j].set_ylabel("% of periods (100 ms window)")
        ax[j].grid(alpha=0.3); ax[j].set_xlabel("t (s)")
    ax[0].legend()
    fig.suptitle("Fig. 11: event-trigger percentage")
    fig.tight_layout(); fig.savefig(out / "fig11_trigger.png", dpi=80); plt.close(fig)

    # Fig. 12/13: bars
    for key, name, fname in (("oracle_ratio", "distance / oracle", "fig12_distance.png"),
                             ("slip_efficiency", "slip efficiency", "fig13_efficiency.png")):
        fig, a = plt.subplots(figsize=(11, 4.5))
        x = np.arange(len(RUNWAYS))
        wdt = 0.8 / len(ALGORITHMS)
        for i, alg in enumerate(ALGORITHMS):
            vals = [next(r[key] for r in records if r["runway"] == rw and r["algorithm"] == alg) for rw in RUNWAYS]
            a.bar(x + i * wdt, vals, wdt, color=COLOURS[alg], label=alg)
        a.set_xticks(x + 0.4 - wdt / 2, RUNWAYS)
        lo = min(r[key] for r in records)
        hi = max(r[key] for r in records)
        a.set_ylim(lo - 0.1 * (hi - lo) - 1e-3, hi + 0.1 * (hi - lo) + 1e-3)
        a.set_ylabel(name); a.grid(alpha=0.3, axis="y"); a.legend(ncol=7, fontsize=8)
        fig.suptitle(f"Fig. {fname[3:5]}: {name}")
        fig.tight_layout(); fig.savefig(out / fname, dpi=80); plt.close(fig)

    print(markdown_table(records))
    print(f"21 runs in {wall:.1f} s wall on {cpu_count()} workers")
    if not args.skip_auto:
        print("\nRunway-agnostic reference (lambda_d = \"auto\") against fixed lambda_d told the right or the wrong runway:\n")
        print(auto_section(out))
    if not args.skip_properties:
        print("\nProperties broken per law and runway (abs-sim --properties; docs/scenarios.md):\n")
        print(properties_section(out, records))
    print(f"report in {out}/")


if __name__ == "__main__":
    main()
