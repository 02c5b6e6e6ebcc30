#!/usr/bin/env python3
"""SocketCAN-in-a-VM tests (label vm): abs-bcu and abs-plant over vcan0 inside
QEMU with Debian's stock kernel (hil/vm/abs_vm.py, docs/hil.md).

  vm_tests.py CASE --src SRC --build DIR --out DIR --cache DIR [--tool abs-vm-tool]

  DIR is the build tree whose abs-bcu, abs-plant, abs-sim and abs-replay-bcu the VM runs and the
  tests compare with (ctest passes its own: the host preset's, optimised at -O2).
  kernel                fetch the kernel into the cache and extract its PVH vmlinux (no VM)
  smoke                 boot (the extracted PVH vmlinux), vcan0, a 2000-frame CAN_RAW ping-pong at 1 kHz
  run                   boot, lockstep and real time over vcan0: must all finish within 180 s, a second
                        boot included (one is allowed when the first real-time run is not valid)
  lockstep_matches_sim  the lockstep record equals abs-sim's in-process record (all but transport fields)
  realtime_distance     the real-time run kept time (verdict valid, misses within the limits) and
                        stops within 1 % of abs-sim's distance
  realtime_busy_core    boot and a real-time run with one host core kept busy by another process:
                        valid verdict, within 1 % of abs-sim, its candump log decodes (issue 14)
  candump_decodes       both candump logs decode completely with docs/abs.dbc (cantools):
                        every frame a known message of the right length, CRC-8 SAE J1850 valid,
                        alive counter +1 mod 16 per identifier
  free_running          boot and abs-bcu --no-harness against abs-plant --free-running over vcan0
                        (issue 15): valid verdict, within 1 % of abs-sim, the BCU judged from its
                        frames alone, no harness frame on the bus, the candump log decodes
  bad_options           abs_vm.py's options refused with exit 2 and a clear message, no VM booted
  python_can            boot with the host's root over 9p; during a lockstep run a python-can client
                        (stock socketcan interface) logs vcan0 to BLF and ASC (issue 16): cantools
                        decodes every frame of both, counts per ID equal the candump log's and the
                        record's, the three logs hold the same frames; python -m can.player plays the
                        first 1000 periods into a fresh abs-bcu: identical answers; BLF and ASC replay
                        exactly (abs-replay)
"""

import argparse
import json
import os
import pathlib
import re
import subprocess
import sys
import time

# fields that depend on the transport and the run mode, not on the physics
TRANSPORT_FIELDS = {"transport", "mode", "deadline_misses", "latency_p50_us", "latency_p99_us", "latency_max_us",
                    "timing"}
BUDGET_S = 180.0
# vm.python_can: one boot, no retry; the Python logger under TCG sets its pace (38-135 s measured)
PYCAN_BUDGET_S = 240.0
LINE = re.compile(r"^\((\d+)\.(\d{6})\) (\S+) ([0-9A-F]{3})#([0-9A-F]{0,16})$")


def fail(msg):
    print("FAIL: " + msg, flush=True)
    sys.exit(1)


def skip_when(condition, msg):
    """Skipped under a named condition (exit 77; CI allows it only as tests/skip_allowlist.txt says)."""
    print("SKIP(%s): %s" % (condition, msg), flush=True)
    sys.exit(77)


def run(cmd, timeout):
    print("$ " + " ".join(str(c) for c in cmd), flush=True)
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=timeout)
    sys.stdout.write(p.stdout)
    sys.stdout.write(p.stderr)
    sys.stdout.flush()
    return p


class Env:
    def __init__(self, a):
        self.src = pathlib.Path(a.src)
        self.tree = pathlib.Path(a.build)
        self.out = pathlib.Path(a.out)
        self.cache = pathlib.Path(a.cache)
        self.tool = a.tool
        self.runner = self.src / "hil" / "vm" / "abs_vm.py"
        self.dry = self.src / "hil" / "scenarios" / "dry.toml"
        self.sim = self.tree / "hil" / "abs-sim"
        self.run_dir = self.out / "run"

    def vm(self, sub, out, extra, timeout):
        cmd = [sys.executable, self.runner, sub, "--build", self.tree, "--cache", self.cache, "--out", out]
        if self.tool:
            cmd += ["--tool", self.tool]
        return run(cmd + extra, timeout)

    def record(self, mode):
        f = self.run_dir / mode / "record.json"
        if not f.exists():
            fail("%s is missing: did vm.run pass?" % f)
        return json.loads(f.read_text())

    def sim_record(self):
        # one file per process: the cases that compare with abs-sim run in parallel
        out = self.out / ("sim-%d.json" % os.getpid())
        p = run([self.sim, self.dry, "--json", out, "--quiet"], 120)
        if p.returncode != 0:
            fail("abs-sim failed (exit %d)" % p.returncode)
        return json.loads(out.read_text())


def case_kernel(env):
    """Fetches Debian's kernel into the cache and extracts its PVH vmlinux: network and disk, no
    VM, so ctest runs it beside other tests instead of inside the first serial VM test."""
    p = run([sys.executable, env.runner, "kernel", "--cache", env.cache], 600)
    lines = p.stdout.split()
    if p.returncode != 0 or len(lines) != 4:
        fail("abs_vm.py kernel failed (exit %d)" % p.returncode)
    if not pathlib.Path(lines[3]).name.startswith("vmlinux-pvh-"):
        fail("the kernel %s has no PVH vmlinux: %s" % (lines[0], lines[3]))
    print("kernel %s ready: %s" % (lines[0], lines[3]))


def case_smoke(env):
    out = env.out / "smoke"
    p = env.vm("smoke", out, ["--count", "2000", "--timeout", "150"], 170)
    if p.returncode != 0:
        fail("the VM smoke test failed (exit %d)" % p.returncode)
    s = json.loads((out / "vm.json").read_text())
    # Debian's amd64 kernel has a PVH note: the VM boots its extracted vmlinux (docs/hil.md)
    if not str(s.get("kernel_image", "")).startswith("vmlinux-pvh-"):
        fail("the VM booted %r, not the extracted PVH vmlinux" % s.get("kernel_image"))
    ping = s.get("ping", {})
    if ping.get("received") != 2000 or ping.get("lost") != 0:
        fail("CAN_RAW ping over vcan0: %r" % ping)
    print("CAN_RAW over vcan0 in the VM: %d frames, RTT p50 %.0f us, p99 %.0f us, max %.0f us; VM %.1f s" %
          (ping["received"], ping["rtt_p50_us"], ping["rtt_p99_us"], ping["rtt_max_us"], s["vm_wall_s"]))


def realtime_judgement(env, run_dir, rt_mode="realtime"):
    """(kept time, relative distance error against abs-sim) of a real-time run, or None."""
    try:
        a = env.sim_record()
        b = json.loads((run_dir / rt_mode / "record.json").read_text())
        return b["timing"]["verdict"] == "valid", abs(b["distance_m"] - a["distance_m"]) / a["distance_m"]
    except (OSError, KeyError, ValueError, TypeError):
        return None


def boot_and_run(env, run_dir, modes, label, rt_mode="realtime", scenario=None, extra=(), budget=BUDGET_S):
    """Boots the VM for modes; one more boot when the real-time run (rt_mode) did
    not keep time or missed the 1 % band. Both boots share the budget: the second
    gets what the first left, and the test fails if the whole exceeds it."""
    t0 = time.monotonic()
    for attempt in (1, 2):
        left = budget - (time.monotonic() - t0)
        if left < 40:
            fail("%s: %.0f s left of the %.0f s budget: no time for boot %d" % (label, left, budget, attempt))
        p = env.vm("run", run_dir, ["--scenario", scenario or env.dry, "--modes", modes,
                                    "--timeout", "%.0f" % (left - 5)] + list(extra), left + 10)
        if p.returncode != 0:
            fail("%s: the VM run failed (exit %d); console: %s" % (label, p.returncode, run_dir / "console.log"))
        j = realtime_judgement(env, run_dir, rt_mode) if rt_mode in modes.split(",") else (True, 0.0)
        if j is not None and j[0] and j[1] <= 0.01:
            break
        if attempt == 1:
            print("%s: first real-time run %s; booting the VM once more within the same budget" %
                  (label, "unreadable" if j is None else "%s, %.2f %% off" % ("valid" if j[0] else "degraded",
                                                                           100 * j[1])))
    took = time.monotonic() - t0
    s = json.loads((run_dir / "vm.json").read_text())
    runs = s["runs"]
    for mode in modes.split(","):
        if mode not in runs:
            fail("no %s run in vm.json" % mode)
    print("%s: guest clock %s; initramfs %.1f s, boot to init %.1f s, %s, VM %.1f s, total %.1f s (budget %.0f s)" %
          (label, s.get("guest_clock", "?"), s["prepare_s"], s["boot_to_init_s"],
           ", ".join("%s %.1f s" % (m, runs[m]["wall_s"]) for m in modes.split(",")), s["vm_wall_s"], took,
           budget))
    if rt_mode in modes.split(","):
        t = json.loads((run_dir / rt_mode / "timing.json").read_text())["timing"]
        print("real time in the VM (guest time): %s; latency p50 %.0f us, p99 %.0f us, max %.0f us; "
              "deadline misses %d (%.2f %%)" % (t["verdict"], t["latency_p50_us"], t["latency_p99_us"],
                                                 t["latency_max_us"], t["deadline_misses"], 100 * t["miss_fraction"]))
    if took > budget:
        fail("%s: boot plus runs took %.1f s, more than %.0f s" % (label, took, budget))
    return s


def case_run(env):
    boot_and_run(env, env.run_dir, "lockstep,realtime", "vm.run")


def case_lockstep_matches_sim(env):
    a = env.sim_record()
    b = env.record("lockstep")
    if b.get("transport") != "socketcan" or b.get("mode") != "lockstep":
        fail("lockstep record: transport %r, mode %r" % (b.get("transport"), b.get("mode")))
    diffs = ["%s: in-process %r, vcan0 lockstep %r" % (k, a.get(k), b.get(k))
             for k in sorted(set(a) | set(b)) if k not in TRANSPORT_FIELDS and a.get(k) != b.get(k)]
    if diffs:
        fail("the lockstep record over vcan0 differs from abs-sim:\n  " + "\n  ".join(diffs))
    print("lockstep over vcan0 in the VM == abs-sim in-process: %d fields identical (distance %.7f m, %d periods)" %
          (len([k for k in a if k not in TRANSPORT_FIELDS]), b["distance_m"], b["periods"]))


def check_realtime(env, b, label):
    a = env.sim_record()
    if b.get("transport") != "socketcan" or b.get("mode") != "realtime":
        fail("real-time record: transport %r, mode %r" % (b.get("transport"), b.get("mode")))
    if not b["stopped"]:
        fail("the real-time run over vcan0 did not stop")
    for k in ("deadline_misses", "latency_p50_us", "latency_p99_us", "latency_max_us"):
        if b.get(k) is None or b[k] < 0:
            fail("the real-time record lacks %s" % k)
    t = b.get("timing") or {}
    rel = abs(b["distance_m"] - a["distance_m"]) / a["distance_m"]
    print("%s: distance real time over vcan0 %.2f m, in-process %.2f m: %.3f %% (limit 1 %%); timing %s: "
          "deadline misses %d of %d periods (limit %.1f %%), latency p50 %.0f us p99 %.0f us" %
          (label, b["distance_m"], a["distance_m"], 100 * rel, t.get("verdict"), b["deadline_misses"], b["periods"],
           100 * t.get("limits", {}).get("max_miss_fraction", 0), b["latency_p50_us"], b["latency_p99_us"]))
    if t.get("verdict") != "valid":
        fail("%s: the real-time run did not keep time: %s" % (label, "; ".join(t.get("reasons", ["no verdict"]))))
    if rel > 0.01:
        fail("%s: real-time distance differs by %.2f %% (> 1 %%)" % (label, 100 * rel))


def case_realtime_distance(env):
    check_realtime(env, env.record("realtime"), "vm.realtime_distance")


def case_realtime_busy_core(env):
    import cantools
    sys.path.insert(0, str(env.src / "tests" / "unit"))
    from check_dbc import crc8_j1850
    run_dir = env.out / "busy"
    load = subprocess.Popen(["sh", "-c", "while :; do :; done"])
    try:
        time.sleep(0.5)
        boot_and_run(env, run_dir, "realtime", "vm.realtime_busy_core")
    finally:
        load.kill()
        load.wait()
    check_realtime(env, json.loads((run_dir / "realtime" / "record.json").read_text()), "vm.realtime_busy_core")
    db = cantools.database.load_file(str(env.src / "docs" / "abs.dbc"), strict=True)
    n, counts, errors = check_log(db, crc8_j1850, run_dir / "realtime" / "bus.log")
    if errors:
        fail("busy core: bus.log: %d problems in %d frames:\n  %s" % (len(errors), n, "\n  ".join(errors[:20])))
    print("busy core: bus.log: %d frames, CRC and counters valid" % n)


def check_log(db, crc8, path, resend_ok=False):
    """Every line a candump frame of a known message with valid CRC and counter.
    resend_ok (lockstep): a frame identical to the previous frame of its ID is
    the plant's documented re-send of an unanswered period, not a stale counter."""
    last_counter, counts, errors = {}, {}, []
    last_data, resends = {}, 0
    n, last_t, iface = 0, None, None
    for lineno, line in enumerate(path.read_text().splitlines(), 1):
        m = LINE.match(line)
        if not m:
            errors.append("%s:%d: not a candump log line: %r" % (path.name, lineno, line))
            continue
        t = int(m.group(1)) + int(m.group(2)) / 1e6
        iface = iface or m.group(3)
        if m.group(3) != iface:
            errors.append("%s:%d: interface %s after %s" % (path.name, lineno, m.group(3), iface))
        if last_t is not None and t < last_t:
            errors.append("%s:%d: time goes backwards" % (path.name, lineno))
        last_t = t
        fid, data = int(m.group(4), 16), bytes.fromhex(m.group(5))
        n += 1
        try:
            msg = db.get_message_by_frame_id(fid)
        except KeyError:
            errors.append("%s:%d: ID 0x%03X is not in abs.dbc" % (path.name, lineno, fid))
            continue
        if len(data) != msg.length:
            errors.append("%s:%d: %s with %d bytes, DBC says %d" % (path.name, lineno, msg.name, len(data), msg.length))
            continue
        sig = msg.decode(data, decode_choices=False)
        if crc8(bytes([fid & 0xFF, (fid >> 8) & 0xFF]) + data[1:]) != data[0]:
            errors.append("%s:%d: %s CRC 0x%02X is wrong" % (path.name, lineno, msg.name, data[0]))
        c = sig["Counter"]
        if resend_ok and last_data.get(fid) == data:
            resends += 1
            continue
        last_data[fid] = data
        if fid in last_counter and c != (last_counter[fid] + 1) % 16:
            errors.append("%s:%d: %s counter %d after %d" % (path.name, lineno, msg.name, c, last_counter[fid]))
        last_counter[fid] = c
        counts[msg.name] = counts.get(msg.name, 0) + 1
    if resends:
        print("%s: %d frames repeated unchanged (lockstep re-send after a time-out)" % (path.name, resends))
    return n, counts, errors


def case_candump_decodes(env):
    import cantools
    sys.path.insert(0, str(env.src / "tests" / "unit"))
    from check_dbc import crc8_j1850
    db = cantools.database.load_file(str(env.src / "docs" / "abs.dbc"), strict=True)
    for mode in ("lockstep", "realtime"):
        path = env.run_dir / mode / "bus.log"
        if not path.exists():
            fail("%s is missing: did vm.run pass?" % path)
        n, counts, errors = check_log(db, crc8_j1850, path, resend_ok=(mode == "lockstep"))
        if errors:
            fail("%s: %d problems in %d frames:\n  %s" % (path, len(errors), n, "\n  ".join(errors[:20])))
        periods = env.record(mode)["periods"]
        for need in ("RDU_SENSOR_A", "EMAC_FB_0", "EMAC_FB_1", "PILOT_DEMAND", "BCU_CMD_A", "BCU_STATUS",
                     "HIL_TICK", "HIL_ACK"):
            if need not in counts:
                fail("%s: no %s frame" % (path, need))
        if counts["HIL_TICK"] < periods:
            fail("%s: %d HIL_TICK frames for %d periods" % (path, counts["HIL_TICK"], periods))
        print("%s: %d frames, all known to abs.dbc, CRC and counters valid: %s" %
              (path.relative_to(env.out), n, ", ".join("%s %d" % kv for kv in sorted(counts.items()))))


def replay_candump(env, mode):
    """The VM's candump log of one run (vcan0, kernel timestamps) replayed into a fresh host firmware
    (abs-replay): every period's recorded BCU frames must come out exactly."""
    stepper = env.tree / "hil" / "bcu" / "abs-replay-bcu"
    path = env.run_dir / mode / "bus.log"
    if not path.exists():
        fail("%s is missing: did vm.run pass?" % path)
    rec = env.record(mode)
    timing = rec.get("timing") or {}
    if mode == "realtime" and (timing.get("late_answers", 1) or timing.get("bcu_timer_steps", 1)):
        # an answer outside its period has no boundary in the log to be replayed against
        skip_when("answers-outside-period", "%s: not replayed: %s late answers, %s BCU timer steps (answers "
                  "outside their period); the lockstep log is replayed by vm.replay_candump_lockstep" % (
                      path.relative_to(env.out), timing.get("late_answers"), timing.get("bcu_timer_steps")))
    p = run([sys.executable, "-m", "abs_can.replay", path, "--scenario", env.dry, "--stepper", stepper], 300)
    if p.returncode != 0:
        fail("abs-replay of %s: exit %d, expected 0 (exact)" % (path, p.returncode))
    m = re.search(r"(\d+) periods \(HIL_TICK\), (\d+) recorded BCU frames compared", p.stdout)
    if not m or int(m.group(1)) != rec["periods"] or int(m.group(2)) == 0:
        fail("abs-replay compared %s periods, the VM's record has %d" % (m.group(1) if m else "?", rec["periods"]))
    print("%s: %s periods, %s BCU frames replayed exactly" % (path.relative_to(env.out), m.group(1), m.group(2)))


def case_replay_candump_lockstep(env):
    replay_candump(env, "lockstep")


def case_replay_candump_realtime(env):
    """The real-time log replays when every answer came within its period (no late answers, no BCU
    timer steps); otherwise the test says SKIP(answers-outside-period) with the counts."""
    replay_candump(env, "realtime")


def check_free_running(fr, label):
    """The BCU judged from its frames alone (the checks of hil.realtime_free_running)."""
    if not fr:
        fail("%s: the record has no timing.free_running section" % label)
    print("%s: %d commands, age p99 %.0f max %.0f periods, %d stale; %d BCU_STATUS, interval p50 %.2f ms "
          "p99 %.2f ms; BCU period %.1f us (guest time)" %
          (label, fr["cmd_samples"], fr["cmd_age_p99_periods"], fr["cmd_age_max_periods"], fr["stale_commands"],
           fr["status_frames"], fr["status_interval_p50_ms"], fr["status_interval_p99_ms"],
           fr["bcu_period_est_us"]), flush=True)
    if fr["cmd_samples"] < 100 or fr["status_frames"] < 100:
        fail("%s: too few BCU frames judged (%d commands, %d status)" % (label, fr["cmd_samples"],
                                                                         fr["status_frames"]))
    if not 0.0 <= fr["cmd_age_p99_periods"] <= 1.0:
        fail("%s: command age p99 %.1f periods (> 1)" % (label, fr["cmd_age_p99_periods"]))
    if abs(fr["bcu_period_est_us"] - 1000.0) > 20.0:
        fail("%s: the BCU's period seen from BCU_STATUS is %.1f us (1000 +- 20)" % (label, fr["bcu_period_est_us"]))


def case_free_running(env):
    """Issue 15 over vcan0: abs-bcu --no-harness (its own 1 ms clock, no HIL_ACK, ticks ignored) against
    abs-plant --free-running (no HIL_TICK; the BCU judged from BCU_CMD.Echo and BCU_STATUS), both in the
    VM. Only a valid run counts (one more boot within the budget otherwise); it must stop within 1 % of
    abs-sim, as hil.realtime_free_running over LCM."""
    import cantools
    sys.path.insert(0, str(env.src / "tests" / "unit"))
    from check_dbc import crc8_j1850
    label = "vm.free_running"
    run_dir = env.out / "free"
    boot_and_run(env, run_dir, "free_running", label, rt_mode="free_running")
    b = json.loads((run_dir / "free_running" / "record.json").read_text())
    check_realtime(env, b, label)
    check_free_running((b.get("timing") or {}).get("free_running"), label)
    db = cantools.database.load_file(str(env.src / "docs" / "abs.dbc"), strict=True)
    path = run_dir / "free_running" / "bus.log"
    n, counts, errors = check_log(db, crc8_j1850, path)
    if errors:
        fail("%s: %s: %d problems in %d frames:\n  %s" % (label, path, len(errors), n, "\n  ".join(errors[:20])))
    harness = {k: counts[k] for k in ("HIL_TICK", "HIL_ACK") if k in counts}
    if harness:
        fail("%s: harness frames on a bus without a harness: %r" % (label, harness))
    for need in ("RDU_SENSOR_A", "EMAC_FB_0", "EMAC_FB_1", "PILOT_DEMAND", "BCU_CMD_A", "BCU_STATUS"):
        if need not in counts:
            fail("%s: %s: no %s frame" % (label, path, need))
    if counts["RDU_SENSOR_A"] != b["periods"]:
        fail("%s: %d RDU_SENSOR_A frames for %d plant periods" % (label, counts["RDU_SENSOR_A"], b["periods"]))
    print("%s: %s: %d frames, CRC and counters valid, no HIL_TICK/HIL_ACK: %s" %
          (label, path.relative_to(env.out), n, ", ".join("%s %d" % kv for kv in sorted(counts.items()))))


def short_scenario(env, d):
    """dry.toml from 25 m/s (about 3400 periods), as the bus_tools tests use."""
    text = env.dry.read_text()
    text, n = re.subn(r"(?m)^v0\s*=\s*80\.0", "v0    = 25.0", text)
    if n != 1:
        fail("cannot make the short scenario: no 'v0 = 80.0' line in %s" % env.dry)
    d.mkdir(parents=True, exist_ok=True)
    f = d / "short.toml"
    f.write_text(text)
    return f


PLAYER_PERIODS = 1000
PLANT_SIDE = {0x100, 0x101, 0x110, 0x111, 0x112, 0x113, 0x180, 0x7F0}
BCU_ANSWERS = {0x0A0, 0x0A1, 0x200}


def check_player(label, run_dir, dump, summary):
    """python -m can.player -i socketcan played the run's plant-side frames of its first PLAYER_PERIODS periods
    into a fresh abs-bcu (lockstep): the bus carried exactly those frames, the BCU stepped once per period, and
    its BCU_CMD/BCU_STATUS frames equal the run's answers to those periods (recorded before the next tick)."""
    import can
    pl = run_dir / "player"
    played = [(m.arbitration_id, bytes(m.data)) for m in can.LogReader(str(run_dir / "lockstep" / "pycan-plant.asc"))]
    ticks = [i for i, (fid, _) in enumerate(dump) if fid == 0x7F0]
    if len(ticks) <= PLAYER_PERIODS:
        fail("%s: the run has %d ticks, fewer than the %d periods to play" % (label, len(ticks), PLAYER_PERIODS))
    # in lockstep the answers to period k lie between tick k and the next period's first frame
    head = dump[:ticks[PLAYER_PERIODS]]
    if played != [f for f in dump[:ticks[PLAYER_PERIODS - 1] + 1] if f[0] in PLANT_SIDE]:
        fail("%s: pycan-plant.asc (%d frames) is not the run's plant-side frames of its first %d periods" %
             (label, len(played), PLAYER_PERIODS))
    live = [(int(m.group(4), 16), bytes.fromhex(m.group(5)))
            for m in map(LINE.match, (pl / "bus.log").read_text().splitlines())]
    got_in = [f for f in live if f[0] in PLANT_SIDE]
    if got_in != played:
        fail("%s: vcan0 carried %d plant-side frames, can.player had %d to play (first difference at %s)" % (
            label, len(got_in), len(played),
            next((i for i, (a, b) in enumerate(zip(got_in, played)) if a != b), "the end")))
    want = [f for f in head if f[0] in BCU_ANSWERS]
    got = [f for f in live if f[0] in BCU_ANSWERS]
    if got != want:
        fail("%s: the BCU fed by can.player sent %d BCU_CMD/BCU_STATUS frames, the run %d in those periods; first "
             "difference at %s" % (label, len(got), len(want),
                                   next((i for i, (a, b) in enumerate(zip(got, want)) if a != b), "the end")))
    m = re.search(r"abs-bcu: stopped after (\d+) steps", (pl / "bcu.err").read_text())
    if not m or int(m.group(1)) != PLAYER_PERIODS:
        fail("%s: the BCU fed by can.player stepped %s times, %d periods were played" %
             (label, m.group(1) if m else "?", PLAYER_PERIODS))
    print("%s: python -m can.player -i socketcan -> vcan0 -> fresh abs-bcu: %d frames played, %d steps, all %d "
          "BCU_CMD/BCU_STATUS frames identical to the run's (%.1f s wall)" %
          (label, len(played), PLAYER_PERIODS, len(want), summary.get("player_wall_s", -1)))


def case_python_can(env):
    """Issue 16 over vcan0: python-can's stock socketcan interface, run by the project venv's python (the
    host's root over virtio-9p, read-only), logs a lockstep run to BLF and ASC. cantools decodes every frame
    of both; the counts per ID equal the candump log's and the harness record's; BLF, ASC and candump hold
    the same frames in the same order; python -m can.player plays the first periods into a fresh abs-bcu with
    identical answers; the BLF and the ASC replay exactly into a fresh firmware (abs-replay)."""
    import can
    import cantools
    sys.path.insert(0, str(env.src / "tests" / "unit"))
    from check_dbc import crc8_j1850
    label = "vm.python_can"
    run_dir = env.out / "pycan"
    scenario = short_scenario(env, env.out / "pycan-scenario")
    s = boot_and_run(env, run_dir, "lockstep", label, scenario=scenario,
                     extra=["--python-can", "--python", sys.executable, "--player-periods", str(PLAYER_PERIODS)],
                     budget=PYCAN_BUDGET_S)
    print("%s: boot to python-can imported %.1f s (wall)" % (label, s.get("boot_to_python_s", -1)))
    d = run_dir / "lockstep"
    rec = json.loads((d / "record.json").read_text())
    periods, commands = rec["periods"], rec["command_frames"]
    db = cantools.database.load_file(str(env.src / "docs" / "abs.dbc"), strict=True)
    n, _, errors = check_log(db, crc8_j1850, d / "bus.log", resend_ok=True)
    if errors:
        fail("%s: bus.log: %d problems in %d frames:\n  %s" % (label, len(errors), n, "\n  ".join(errors[:20])))
    dump = [(int(m.group(4), 16), bytes.fromhex(m.group(5)))
            for m in map(LINE.match, (d / "bus.log").read_text().splitlines())]
    # the harness's own counts (as bus_tools.lockstep_logs): one tick, RDU_SENSOR_A, EMAC_FB_0/1 per period,
    # its command frames, PILOT_DEMAND and BCU_STATUS every 10 ms
    want = {0x7F0: periods, 0x100: periods, 0x110: periods, 0x111: periods, 0x0A0: commands,
            0x180: (periods + 9) // 10, 0x200: (periods + 9) // 10}
    for path in (d / "pycan.blf", d / "pycan.asc"):
        if not path.exists():
            fail("%s: %s is missing" % (label, path))
        msgs = list(can.LogReader(str(path)))
        frames = [(m.arbitration_id, bytes(m.data)) for m in msgs]
        for i, (m, (fid, data)) in enumerate(zip(msgs, frames)):
            if m.is_extended_id or m.is_remote_frame or m.is_error_frame:
                fail("%s: %s frame %d: not a classic 11-bit data frame: %r" % (label, path.name, i, m))
            try:
                db.get_message_by_frame_id(fid).decode(data)
            except Exception as e:  # noqa: BLE001
                fail("%s: %s frame %d (ID 0x%03X, %s): cantools cannot decode it: %s" %
                     (label, path.name, i, fid, data.hex(), e))
            if crc8_j1850(bytes([fid & 0xFF, (fid >> 8) & 0xFF]) + data[1:]) != data[0]:
                fail("%s: %s frame %d (ID 0x%03X): CRC does not check" % (label, path.name, i, fid))
        c = {}
        for fid, _ in frames:
            c[fid] = c.get(fid, 0) + 1
        total = {fid: sum(1 for f, _ in dump if f == fid) for fid in set(f for f, _ in dump)}
        if c != total:
            fail("%s: %s: counts per ID %r, the candump log %r" % (label, path.name, c, total))
        bad = {"%03X" % k: (c.get(k, 0), v) for k, v in want.items() if c.get(k, 0) != v}
        if bad:
            fail("%s: %s: counts per ID differ from record.json (log, harness): %r" % (label, path.name, bad))
        # HIL_ACK: one per period plus the Ready acks before the first tick
        if not periods <= c.get(0x7F1, 0) <= periods + 100:
            fail("%s: %s: %d HIL_ACK for %d periods" % (label, path.name, c.get(0x7F1, 0), periods))
        if set(c) != set(want) | {0x7F1}:
            fail("%s: %s: unexpected set of IDs %s" % (label, path.name, sorted("%03X" % k for k in c)))
        if any(b.timestamp < a.timestamp for a, b in zip(msgs, msgs[1:])):
            fail("%s: %s: time goes backwards" % (label, path.name))
        if frames != dump:
            i = next((i for i, (x, y) in enumerate(zip(frames, dump)) if x != y), min(len(frames), len(dump)))
            fail("%s: %s and bus.log differ from frame %d on" % (label, path.name, i))
        print("%s: %s: %d frames, every one decoded by cantools, CRC valid; counts per ID equal the candump "
              "log's and the record's: %s" % (label, path.name, len(frames),
                                              ", ".join("%03X:%d" % kv for kv in sorted(c.items()))))
    check_player(label, run_dir, dump, s)
    stepper = env.tree / "hil" / "bcu" / "abs-replay-bcu"
    for path in (d / "pycan.blf", d / "pycan.asc"):
        p = run([sys.executable, "-m", "abs_can.replay", path, "--scenario", scenario, "--stepper", stepper], 300)
        if p.returncode != 0:
            fail("%s: abs-replay of %s: exit %d, expected 0 (exact)" % (label, path.name, p.returncode))
        m = re.search(r"(\d+) periods \(HIL_TICK\), (\d+) recorded BCU frames compared", p.stdout)
        if not m or int(m.group(1)) != periods or int(m.group(2)) == 0:
            fail("%s: abs-replay of %s compared %s periods, the record has %d" %
                 (label, path.name, m.group(1) if m else "?", periods))
        print("%s: %s: %s periods, %s BCU frames replayed exactly" % (label, path.name, m.group(1), m.group(2)))


def case_bad_options(env):
    """abs_vm.py's new options refuse bad values with exit 2 and a message naming the option or file, before
    any VM is booted or OUT is touched."""
    out = env.out / "bad-options"
    cases = [(["--modes", "lockstep,bogus"], "--modes"),
             (["--scenario", env.out / "no-such.toml"], "no-such.toml"),
             (["--player-periods", "5"], "--player-periods needs --python-can"),
             (["--python-can", "--python", env.out / "no-such-python"], "no-such-python"),
             (["--python-can", "--player-periods", "-1"], "--player-periods"),
             (["--python-can", "--modes", "free_running", "--player-periods", "10"], "--modes must include lockstep")]
    for extra, want in cases:
        p = env.vm("run", out, extra, 60)
        if p.returncode != 2 or want not in p.stderr or "Traceback" in p.stderr:
            fail("abs_vm.py run %s: exit %d, expected 2 with %r in: %s" %
                 (" ".join(map(str, extra)), p.returncode, want, p.stderr.strip()))
        if out.exists():
            fail("abs_vm.py run %s created %s" % (" ".join(map(str, extra)), out))
    print("%d bad option sets refused with exit 2, each naming its option or file, no VM booted" % len(cases))


CASES = {n[len("case_"):]: f for n, f in globals().items() if n.startswith("case_")}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--src", required=True)
    ap.add_argument("--build", required=True, help="the build tree the VM runs (abs-bcu, abs-plant, abs-sim)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--cache", required=True, help="kernel cache")
    ap.add_argument("--tool", default="", help="abs-vm-tool (static)")
    args = ap.parse_args()
    env = Env(args)
    env.out.mkdir(parents=True, exist_ok=True)
    CASES[args.case](env)
    print("PASS: " + args.case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
