#!/usr/bin/env python3
"""Processor in the loop: the Cortex-M4F image under QEMU against abs-plant.

  run_pil.py --build HOST_BUILD --elf abs_bcu_m4f_pil.elf --scenario S.toml [--out DIR] [--qemu qemu-system-arm]

QEMU (mps2-an386, -icount shift=6: 64 ns of virtual time per instruction)
runs abs_bcu_m4f_pil.elf, whose UART0 is a Unix socket; abs-plant runs the
scenario in lockstep over that socket with the SLCAN transport, after
handing the target the scenario's parameter set (--pil-params). When the
plant closes the link the image prints its per-period SysTick counts over
semihosting and exits. The test then checks, against abs-sim (which host
lockstep reproduces exactly, hil.lockstep_matches_sim):
  * the stop: distance within 0.1 %, max slip within 0.005;
  * every plant period stepped once on the target, no malformed line, the
    parameter set taken from the plant;
and reports the instructions per period (SysTick ticks / ticks per
instruction of a calibration loop) against the BCU's budget: at most
15 000 Cortex-M4F instructions in any period, 10 % of the F28335's 150 000
cycles per 1 ms period (the rest is the target's: four wheels, the other
tasks); a maximum above it fails.
With --refusal-check instead: starts the image, sends it a parameter set
announced with a size other than its own and checks that it refuses it
with the reason and exit status 1 (nothing runs on a foreign layout).
Exit 0 pass, 1 fail (QEMU missing too), 2 bad input.
"""
import argparse
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time

BUDGET_CYCLES = 150000  # the F28335's cycles per 1 ms period at 150 MHz
BUDGET_INSNS = 15000    # the BCU's share: 10 % of them, in M4F instructions (docs/performance.md)
CALIB_INSNS = 2 * 4096  # subs + bne per pass of m4f_pil_main.c's calibrate()


def refusal_check(qemu, elf):
    import socket
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="abs-pil-"))
    sock = tmp / "uart0.sock"
    q = subprocess.Popen([qemu, "-M", "mps2-an386", "-nographic", "-monitor", "none", "-semihosting",
                          "-serial", f"unix:{sock},server=on,wait=on", "-kernel", elf],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        s = None
        for _ in range(200):
            try:
                s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                s.connect(str(sock))
                break
            except OSError:
                s.close()
                s = None
                time.sleep(0.05)
        if s is None:
            print("run_pil: FAIL: QEMU's UART socket did not appear")
            return 1
        # PIL_PARAM_BEGIN (0x7F2), size 12 (little endian), any layout and sum
        s.sendall(b"S8\rO\rt7F280C0001020304AABB\r")
        try:
            out, _ = q.communicate(timeout=30)
        finally:
            s.close()
        print(out.strip())
        if q.returncode == 1 and "PIL parameter set refused: size differs" in out:
            print("run_pil: PASS (a foreign parameter set is refused, exit 1)")
            return 0
        print(f"run_pil: FAIL: expected the refusal and exit 1, got exit {q.returncode}")
        return 1
    finally:
        if q.poll() is None:
            q.kill()
            q.wait()
        shutil.rmtree(tmp, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build")
    ap.add_argument("--elf", required=True)
    ap.add_argument("--scenario")
    ap.add_argument("--refusal-check", action="store_true")
    ap.add_argument("--out")
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--max-rel-distance", type=float, default=0.001)
    ap.add_argument("--max-slip-diff", type=float, default=0.005)
    ap.add_argument("--timeout", type=float, default=600.0)
    a = ap.parse_args()

    if a.refusal_check:
        qemu = shutil.which(a.qemu)
        if not qemu:
            print(f"run_pil: FAIL: {a.qemu} not found (cmake/install-deps.sh installs qemu-system-arm)", file=sys.stderr)
            return 1
        if not pathlib.Path(a.elf).exists():
            print(f"run_pil: {a.elf}: not found", file=sys.stderr)
            return 2
        return refusal_check(qemu, a.elf)
    if not a.build or not a.scenario:
        print("run_pil: --build and --scenario are required (or --refusal-check)", file=sys.stderr)
        return 2
    build = pathlib.Path(a.build)
    plant = build / "hil" / "plant" / "abs-plant"
    sim = build / "hil" / "abs-sim"
    for p in (plant, sim, pathlib.Path(a.elf), pathlib.Path(a.scenario)):
        if not p.exists():
            print(f"run_pil: {p}: not found", file=sys.stderr)
            return 2
    qemu = shutil.which(a.qemu)
    if not qemu:
        print(f"run_pil: FAIL: {a.qemu} not found (cmake/install-deps.sh installs qemu-system-arm)", file=sys.stderr)
        return 1
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="abs-pil-"))
    out = pathlib.Path(a.out) if a.out else tmp
    out.mkdir(parents=True, exist_ok=True)
    sock = tmp / "uart0.sock"
    name = pathlib.Path(a.scenario).stem
    try:
        p = subprocess.run([str(sim), a.scenario, "--json", str(out / f"{name}-sim.json"), "--quiet"],
                           capture_output=True, text=True, timeout=300)
        if p.returncode not in (0, 1):
            print(f"run_pil: abs-sim failed ({p.returncode}): {p.stderr}", file=sys.stderr)
            return 1
        ref = json.loads((out / f"{name}-sim.json").read_text())

        qlog = open(out / f"{name}-qemu.log", "w")
        q = subprocess.Popen([qemu, "-M", "mps2-an386", "-nographic", "-monitor", "none", "-semihosting",
                              "-icount", "shift=6,align=off,sleep=off",
                              "-serial", f"unix:{sock},server=on,wait=on", "-kernel", a.elf],
                             stdout=qlog, stderr=subprocess.STDOUT)
        t0 = time.monotonic()
        try:
            pr = subprocess.run([str(plant), a.scenario, "--transport", "slcan", "--iface", f"unix:{sock}",
                                 "--mode", "lockstep", "--pil-params", "--no-state",
                                 "--json", str(out / f"{name}-pil.json")],
                                capture_output=True, text=True, timeout=a.timeout)
            qrc = q.wait(timeout=30)
        finally:
            if q.poll() is None:
                q.kill()
                q.wait()
            qlog.close()
        wall = time.monotonic() - t0
        qtext = (out / f"{name}-qemu.log").read_text()
        sys.stdout.write(pr.stderr)
        if pr.returncode not in (0, 1):
            print(f"run_pil: FAIL: abs-plant exit {pr.returncode}\n{qtext}")
            return 1
        vals = dict(re.findall(r'^PIL (\w+) (-?\d+)$', qtext, re.M))
        if "END" not in qtext or "periods" not in vals:
            print(f"run_pil: FAIL: the image printed no report (QEMU exit {qrc}):\n{qtext}")
            return 1
        rec = json.loads((out / f"{name}-pil.json").read_text())
        v = {k: int(x) for k, x in vals.items()}
        tpi = v["calib_ticks_8192"] / CALIB_INSNS
        insn = {k: v[f"ticks_{k}"] / tpi for k in ("max", "p99", "p50", "mean")}
        rel = abs(rec["distance_m"] - ref["distance_m"]) / ref["distance_m"]
        dslip = abs(rec["max_slip"] - ref["max_slip"])
        summary = {
            "scenario": name, "wall_s": round(wall, 1), "qemu_exit": qrc,
            "distance_m": rec["distance_m"], "distance_m_host": ref["distance_m"], "distance_rel": rel,
            "max_slip": rec["max_slip"], "max_slip_host": ref["max_slip"], "max_slip_diff": dslip,
            "stop_time_s": rec["stop_time_s"], "stop_time_s_host": ref["stop_time_s"],
            "periods_plant": rec["periods"], "periods_target": v["periods"],
            "ticks_per_instruction": tpi,
            "instructions_per_period": {k: round(x) for k, x in insn.items()},
            "budget_cycles_per_period_f28335": BUDGET_CYCLES,
            "budget_instructions_per_period": BUDGET_INSNS,
            "target": v,
        }
        (out / f"{name}-pil-summary.json").write_text(json.dumps(summary, indent=1) + "\n")
        print(f"run_pil: {name}: distance {rec['distance_m']:.4f} m against {ref['distance_m']:.4f} m host "
              f"({100 * rel:.4f} %), max slip {rec['max_slip']:.5f} against {ref['max_slip']:.5f} "
              f"(diff {dslip:.5f}), stop {rec['stop_time_s']:.4f} s against {ref['stop_time_s']:.4f} s")
        print(f"run_pil: {name}: {v['periods']} target periods for {rec['periods']} plant periods; "
              f"instructions per period max {insn['max']:.0f}, p99 {insn['p99']:.0f}, p50 {insn['p50']:.0f}, "
              f"mean {insn['mean']:.0f} (SysTick {tpi:.4f} ticks per instruction) against the budget of "
              f"{BUDGET_INSNS} ({100 * insn['max'] / BUDGET_INSNS:.1f} % at the maximum; the F28335's "
              f"{BUDGET_CYCLES} cycles per period: {100 * insn['max'] / BUDGET_CYCLES:.1f} %); "
              f"wall {wall:.1f} s")
        bad = []
        if not rec["stopped"]:
            bad.append("the PIL run did not stop")
        if rel > a.max_rel_distance:
            bad.append(f"distance {100 * rel:.4f} % from host (limit {100 * a.max_rel_distance:.3f} %)")
        if dslip > a.max_slip_diff:
            bad.append(f"max slip differs by {dslip:.5f} (limit {a.max_slip_diff})")
        # The plant checks the stop before period k's frames: the last tick is period periods - 1.
        if v["periods"] != rec["periods"]:
            bad.append(f"the target stepped {v['periods']} periods for the plant's {rec['periods']}")
        if v["bad_lines"] != 0 or v["rx_dropped"] != 0 or v["tx_refused"] != 0:
            bad.append(f"link errors: bad lines {v['bad_lines']}, rx dropped {v['rx_dropped']}, "
                       f"tx refused {v['tx_refused']}")
        if v.get("params_from_plant") != 1 or v.get("bcu_ok") != 1:
            bad.append("the target did not run the plant's parameter set")
        if v["ticks_over_hist"] != 0 or insn["max"] > BUDGET_INSNS:
            bad.append(f"a period took {insn['max']:.0f} instructions, over the budget of {BUDGET_INSNS}")
        if not 1.5 < tpi < 1.7:
            bad.append(f"SysTick calibration {tpi:.4f} ticks per instruction, expected 1.6 "
                       f"(25 MHz at 64 ns per instruction)")
        if qrc != 0:
            bad.append(f"QEMU exit status {qrc}")
        for b in bad:
            print(f"run_pil: FAIL: {b}")
        print("run_pil: " + ("PASS" if not bad else "FAIL"))
        return 0 if not bad else 1
    except subprocess.TimeoutExpired as e:
        print(f"run_pil: FAIL: timed out: {e}")
        return 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
