#!/usr/bin/env python3
"""abs_tools.sim.run_sim (the comparison's and the tuning's runner) on a
scenario that names its BCU parameter file relative to itself: run from a
temporary directory, it still gives abs-sim that file (label campaign).

usage: tools_tests.py run_sim_bcu_parameters --sim ABS_SIM
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path


def t_run_sim_bcu_parameters(sim: Path, tmp: Path) -> list[str]:
    from abs_tools.sim import run_sim
    fails = []
    d = tmp / "aircraft"
    d.mkdir()
    (d / "bcu.toml").write_text('algorithm = "blf"\n[gains]\nc1 = 40.0\n')
    scen = d / "short.toml"
    scen.write_text('[scenario]\nv0 = 20.0\n[controller]\nparameters = "bcu.toml"\n')
    direct = tmp / "direct.json"
    p = subprocess.run([str(sim), str(scen), "--quiet", "--json", str(direct)], capture_output=True, text=True)
    if p.returncode != 0:
        return ["abs-sim on the scenario itself: exit %d: %s" % (p.returncode, p.stderr.strip())]
    want = json.loads(direct.read_text())
    os.environ["ABS_SIM"] = str(sim)
    got = run_sim(scen)
    if got.get("algorithm") != "blf":
        fails.append("run_sim: algorithm %r, the parameter file says blf" % got.get("algorithm"))
    if got.get("distance_m") != want.get("distance_m"):
        fails.append("run_sim: distance %r, abs-sim on the file gives %r" % (got.get("distance_m"),
                                                                               want.get("distance_m")))
    changed = run_sim(scen, controller={"c1": 60.0})
    if changed.get("algorithm") != "blf" or changed.get("distance_m") == want.get("distance_m"):
        fails.append("run_sim with c1 = 60 over the file: algorithm %r, distance %r (the file's gives %r)" % (
            changed.get("algorithm"), changed.get("distance_m"), want.get("distance_m")))
    print("run_sim from a temporary directory: blf from the scenario's own parameter file, distance %.6f m "
          "as abs-sim gives; c1 = 60 over the file's 40: %.6f m" % (got["distance_m"], changed["distance_m"]))
    return fails


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--sim", type=Path, required=True)
    a = ap.parse_args()
    fn = globals().get("t_" + a.case)
    if fn is None:
        print("unknown case %s" % a.case)
        return 2
    with tempfile.TemporaryDirectory(prefix="tools-") as tmp:
        fails = fn(a.sim.resolve(), Path(tmp))
    for f in fails:
        print("FAIL: " + f)
    print("%s: %s" % (a.case, "FAIL" if fails else "PASS"))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
