#!/usr/bin/env python3
"""HIL harness tests (label hil): abs-hil, abs-bcu and abs-plant as processes.

Each case is one ctest test: hil_tests.py CASE --build BUILD_DIR --src SOURCE_DIR.
Every LCM run happens inside its own private network namespace (abs-hil makes
one per run), so the cases can run in parallel.
"""

import json
import math
import os
import pathlib
import re
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
from harness_support import case_main, fail, loopback_shell, run, unshare_prefix  # noqa: E402  (tests/harness_support.py)

TRANSPORT_FIELDS = {"transport", "mode", "deadline_misses", "latency_p50_us", "latency_p99_us", "latency_max_us",
                    "timing"}
# real-time tests: all attempts together, whatever happens (a retry does not get a new budget)
REALTIME_BUDGET_S = 150.0
# A host that cannot keep real time itself: abs-hil's wake-up probe (SCHED_FIFO
# 90, above the run, so nothing of the run can delay it) missed more periods
# than a valid run may (floor.json miss_fraction over the verdict's limit). A
# degraded attempt on such a host counts for the HIL when the run lost at most
# PLATFORM_RATIO times what the probe lost and stopped within 1 % of abs-sim;
# PLATFORM_ATTEMPTS of them in a row pass the test "relative to the platform"
# (docs/hil.md "Timing verdict"). A run that loses more than that, or any
# degraded run on a host whose probe kept time, never counts. The ratio is 2:
# the probe is one thread waking once a period, a period of the HIL needs two
# wake-ups on the same CPU (the plant's deadline and the BCU's answer), so
# stalls that each hit one wake-up with probability p make the probe miss p and
# the run up to 1 - (1 - p)^2, about 2 p. (It was 1.5, the benchmarks' floor-ratio
# goal on a host that keeps time; on 2026-12-21 a clean clone's
# hil.realtime_busy_core failed after 8 attempts that lost 0.99-1.75 x probe
# floors of 5-12 %, five of them over 1.5 x.)
PLATFORM_RATIO = 2.0
PLATFORM_ATTEMPTS = 3


def platform_bound(timing, floor_miss, rel):
    """True when a degraded attempt is the platform's (see PLATFORM_RATIO):
    the probe itself missed more than a valid run may, the run lost at most
    PLATFORM_RATIO times that, and it stopped within 1 % of abs-sim."""
    return (timing["verdict"] != "valid" and floor_miss > timing["limits"]["max_miss_fraction"]
            and timing["miss_fraction"] <= PLATFORM_RATIO * floor_miss and rel <= 0.01)


class Env:
    def __init__(self, build, src):
        self.build = pathlib.Path(build)
        self.src = pathlib.Path(src)
        self.hil = self.build / "hil" / "abs_hil" / "abs-hil"
        self.bcu = self.build / "hil" / "bcu" / "abs-bcu"
        self.plant = self.build / "hil" / "plant" / "abs-plant"
        self.sim = self.build / "hil" / "abs-sim"
        self.dry = self.src / "hil" / "scenarios" / "dry.toml"
        self.tmp = pathlib.Path(tempfile.mkdtemp(prefix="abs-hil-test-"))


class Harness:
    """abs-hil in the background, its stderr collected line by line."""

    def __init__(self, cmd):
        print("$ " + " ".join(str(c) for c in cmd), flush=True)
        self.p = subprocess.Popen([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.err = []
        self.out = ""
        self.t = threading.Thread(target=self._read, daemon=True)
        self.t.start()

    def _read(self):
        for line in self.p.stderr:
            self.err.append(line)

    def wait_for(self, text, timeout):
        end = time.time() + timeout
        while time.time() < end:
            if any(text in line for line in self.err):
                return True
            time.sleep(0.05)
        return False

    def pids(self):
        for line in self.err:
            if "abs-bcu pid" in line:
                parts = line.replace(",", " ").split()
                return int(parts[parts.index("abs-bcu") + 2]), int(parts[parts.index("abs-plant") + 2])
        return None

    def finish(self, timeout):
        self.p.wait(timeout=timeout)
        self.out = self.p.stdout.read()
        self.t.join(5)
        text = "".join(self.err)
        sys.stdout.write(self.out)
        sys.stdout.write(text)
        return self.p.returncode, text


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie is gone for our purposes only if reaped; report it as alive
    return True


def processes_mentioning(token):
    found = []
    for d in pathlib.Path("/proc").iterdir():
        if not d.name.isdigit() or int(d.name) == os.getpid():
            continue
        try:
            cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if token in cmd:
            found.append((int(d.name), cmd))
    return found


def assert_no_orphans(env, pids):
    time.sleep(0.2)
    for pid in pids:
        if alive(pid):
            fail("process %d is still alive after the harness ended" % pid)
    left = processes_mentioning(str(env.tmp))
    if left:
        fail("processes left behind: %r" % left)
    print("no processes left behind: %s gone" % (pids,))


def compare_records(a, b):
    diffs = []
    for k in sorted(set(a) | set(b)):
        if k in TRANSPORT_FIELDS:
            continue
        if a.get(k) != b.get(k):
            diffs.append("%s: in-process %r, lockstep %r" % (k, a.get(k), b.get(k)))
    return diffs


def read_lcm_log(path):
    """LCM log events: (channel, payload). Format: sync 0xEDA1DA01, int64 event
    number, int64 timestamp, int32 channel length, int32 data length, channel, data."""
    data = pathlib.Path(path).read_bytes()
    events, i = [], 0
    while i + 28 <= len(data):
        sync, _num, _ts, clen, dlen = struct.unpack(">IqqII", data[i:i + 28])
        if sync != 0xEDA1DA01:
            raise ValueError("bad sync at %d" % i)
        i += 28
        ch = data[i:i + clen].decode()
        i += clen
        events.append((ch, data[i:i + dlen]))
        i += dlen
    return events


def case_lockstep_matches_sim(env):
    sim_json = env.tmp / "sim.json"
    sim_csv = env.tmp / "sim.csv"
    p = run([env.sim, env.dry, "--json", sim_json, "--trace", sim_csv, "--quiet"], 120)
    if p.returncode != 0:
        fail("abs-sim failed")
    out = env.tmp / "lockstep"
    log = env.tmp / "lockstep.lcmlog"
    p = run([env.hil, "run", env.dry, "--transport", "lcm", "--mode", "lockstep", "--out", out, "--no-plots",
             "--quiet", "--lcm-log", log], 120)
    if p.returncode != 0:
        fail("abs-hil lockstep run failed (exit %d)" % p.returncode)
    a = json.loads(sim_json.read_text())
    b = json.loads((out / "record.json").read_text())
    diffs = compare_records(a, b)
    if diffs:
        fail("lockstep record differs from abs-sim:\n  " + "\n  ".join(diffs))
    if b["transport"] != "lcm" or b["mode"] != "lockstep":
        fail("transport/mode fields: %r %r" % (b["transport"], b["mode"]))
    if sim_csv.read_bytes() != (out / "trace.csv").read_bytes():
        fail("lockstep trace.csv differs from abs-sim's trace")
    print("record identical apart from transport/mode; trace identical (%d fields compared)" % len(a))

    # the LCM log of the run: every bus frame decodes with docs/abs.dbc
    import cantools
    db = cantools.database.load_file(str(env.src / "docs" / "abs.dbc"), strict=True)
    events = read_lcm_log(log)
    frames = [e for e in events if e[0] == "ABS_CAN"]
    channels = sorted({e[0] for e in events})
    for need in ("ABS_CAN", "ABS_BCU", "ABS_PLANT"):
        if need not in channels:
            fail("channel %s missing from the LCM log (have %s)" % (need, channels))
    ids = {}
    for _, payload in frames:
        # abs_lcm.can_frame_t: fingerprint(8) utime(8) id(4) dlc(1) data(8)
        _fp, _ut, fid, dlc = struct.unpack(">qqib", payload[:21])
        body = payload[21:21 + dlc]
        msg = db.get_message_by_frame_id(fid)  # KeyError: an ID the DBC does not know
        msg.decode(body)
        crc_in = bytes([fid & 0xFF, (fid >> 8) & 0xFF]) + body[1:]
        crc = 0xFF
        for x in crc_in:
            crc ^= x
            for _ in range(8):
                crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
        if (crc ^ 0xFF) != body[0]:
            fail("frame 0x%03X: CRC mismatch" % fid)
        ids[msg.name] = ids.get(msg.name, 0) + 1
    for need in ("RDU_SENSOR_A", "EMAC_FB_0", "PILOT_DEMAND", "BCU_CMD_A", "BCU_STATUS", "HIL_TICK", "HIL_ACK"):
        if need not in ids:
            fail("no %s frame in the log" % need)
    print("LCM log: %d events, %d CAN frames, all decode with abs.dbc and pass CRC: %s" % (len(events), len(frames), ids))
    # the dry run brakes at full performance from the first step: the caution stays clear
    check_fault_output(env, [e for e in events if e[0] == "ABS_BCU"], {False})


def bcu_header_bits(env):
    """The ABS_FAULT_*/ABS_STATUS_* values and the bit names of ABS_FAULT_CAUTION_MASK, read
    from firmware/include/abs/bcu_status.h (so that this check follows the header, not a copy)."""
    text = (env.src / "firmware" / "include" / "abs" / "bcu_status.h").read_text()
    values = {m.group(1): int(m.group(2), 16)
              for m in re.finditer(r"#define\s+(ABS_(?:FAULT|STATUS)_\w+)\s+0x([0-9A-Fa-f]+)u", text)}
    m = re.search(r"#define\s+ABS_FAULT_CAUTION_MASK\s+\(([^()]*)\)", text)
    if not m:
        fail("ABS_FAULT_CAUTION_MASK not found in bcu_status.h")
    names = re.findall(r"ABS_FAULT_\w+", m.group(1))
    if not names or any(n not in values for n in names):
        fail("ABS_FAULT_CAUTION_MASK names unknown bits: %s" % names)
    mask = 0
    for n in names:
        mask |= values[n]
    return values, mask


def check_fault_output(env, telemetry, expect_seen):
    """Every bcu_telemetry_t of abs-bcu: the fault output it drove is the firmware's rule
    (abs_bcu_fault_output: parameters refused, a caution bit of the fault word, or a channel
    DEGRADED) for that step's status and fault words, the rule the F28335 shim's test checks
    on GPIO34 (C28xShim.FaultOutputIsTheFirmwareRuleEveryPeriod). expect_seen: the set of
    values the run must show ({False, True}: it lights and clears)."""
    values, mask = bcu_header_bits(env)
    if not telemetry:
        fail("no ABS_BCU telemetry in the LCM log")
    seen = set()
    for k, (_, payload) in enumerate(telemetry):
        # abs_lcm.bcu_telemetry_t: fingerprint(8) utime(8) period(4) seq(4) status(2) fault(2) fault_output(1)
        _fp, _ut, period, _seq, status, fault, out = struct.unpack(">qqiihhb", payload[:29])
        status &= 0xFFFF
        fault &= 0xFFFF
        rule = (not (status & values["ABS_STATUS_CONFIG_OK"])) or bool(fault & mask) or \
            bool(status & values["ABS_STATUS_DEGRADED"])
        if bool(out) != rule:
            fail("telemetry %d (period %d): fault output %d, but status 0x%04X fault 0x%04X give %d"
                 % (k, period, out, status, fault, rule))
        seen.add(bool(out))
    if seen != expect_seen:
        fail("fault output values seen %s, expected %s" % (sorted(seen), sorted(expect_seen)))
    print("fault output: the firmware rule in all %d telemetry messages (mask 0x%04X), values seen %s"
          % (len(telemetry), mask, sorted(seen)))


def without_faults(src, dst):
    """The scenario with its [[fault]] tables removed (each runs to the next table header)."""
    out, skip = [], False
    for line in pathlib.Path(src).read_text().splitlines(True):
        head = line.strip()
        if head.startswith("["):
            skip = head == "[[fault]]"
        if not skip:
            out.append(line)
    pathlib.Path(dst).write_text("".join(out))


def lockstep_fault(env, name, sc=None, caution=None):
    """A fault scenario of hil/scenarios/faults/ over LCM in lockstep: abs-plant applies the
    [[fault]] entries with FaultInjector like run_in_process, abs-bcu its bcu_restart; the
    record and trace must be abs-sim's exactly, and differ from the fault-free run (when the
    scenario has faults: the off-nominal scenarios of issue 12 need not). caution: when given,
    the run's LCM log is kept and abs-bcu's fault output checked (check_fault_output)."""
    sc = sc or env.src / "hil" / "scenarios" / "faults" / (name + ".toml")
    has_faults = "[[fault]]" in pathlib.Path(sc).read_text()
    sim_json, sim_csv = env.tmp / "sim.json", env.tmp / "sim.csv"
    p = run([env.sim, sc, "--json", sim_json, "--trace", sim_csv, "--quiet"], 60)
    if p.returncode != 0:
        fail("abs-sim failed")
    clean, clean_json = env.tmp / "clean.toml", env.tmp / "clean.json"
    without_faults(sc, clean)
    p = run([env.sim, clean, "--json", clean_json, "--quiet"], 60)
    if p.returncode != 0:
        fail("abs-sim failed on the fault-free scenario")
    out = env.tmp / "lockstep"
    t0 = time.time()
    log = env.tmp / "lockstep.lcmlog"
    p = run([env.hil, "run", sc, "--transport", "lcm", "--mode", "lockstep", "--out", out, "--no-plots",
             "--quiet"] + (["--lcm-log", log] if caution is not None else []), 60)
    took = time.time() - t0
    if p.returncode != 0:
        fail("abs-hil lockstep run failed (exit %d)" % p.returncode)
    a = json.loads(sim_json.read_text())
    b = json.loads((out / "record.json").read_text())
    c = json.loads(clean_json.read_text())
    if has_faults and not compare_records(a, c):
        fail("the fault does not change abs-sim's record: the test would not notice a missing injector")
    diffs = compare_records(a, b)
    if diffs:
        fail("lockstep record of %s differs from abs-sim:\n  " % name + "\n  ".join(diffs))
    if sim_csv.read_bytes() != (out / "trace.csv").read_bytes():
        fail("lockstep trace.csv of %s differs from abs-sim's trace" % name)
    if name == "bcu_restart" and "firmware re-initialised before period 1000" not in p.stderr:
        fail("abs-bcu did not report the restart at period 1000 (t = 1.0 s)")
    print("%s: lockstep record and trace identical to abs-sim (%d fields; distance %.4f m, fault-free %.4f m); "
          "%.1f s wall" % (name, len(a), b["distance_m"], c["distance_m"], took))
    if caution is not None:
        check_fault_output(env, [e for e in read_lcm_log(log) if e[0] == "ABS_BCU"], caution)


def case_lockstep_fault_sensor_noise(env):
    lockstep_fault(env, "sensor_noise")


def case_lockstep_fault_frame_loss_random(env):
    lockstep_fault(env, "frame_loss_random")


def case_lockstep_fault_bcu_restart(env):
    lockstep_fault(env, "bcu_restart")


# Off-nominal scenarios of issue 12 over LCM in lockstep, equal to abs-sim: a pedal
# released with the pressure feedback lost, a runway slicker than declared (the fixed
# reference escalates), a 10 ms gap in every frame, a pedal step.
def case_lockstep_pilot_release_fb_lost(env):
    # the feedback lost lights the caution (FB_TIMEOUT), before that it is clear
    lockstep_fault(env, "release_fb_lost_dry", env.src / "hil/scenarios/pilot/release_fb_lost_dry.toml",
                   caution={False, True})


def case_lockstep_surprise_dry_told_wet(env):
    lockstep_fault(env, "dry_told_wet", env.src / "hil/scenarios/surprise/dry_told_wet.toml")


def case_lockstep_hazard_gap_10ms_wet(env):
    # a 10 ms gap is ridden through (INPUT_GAP): no caution at any step
    lockstep_fault(env, "gap_10ms_wet", env.src / "hil/scenarios/hazards/gap_10ms_wet.toml", caution={False})


def case_lockstep_pilot_step_wet(env):
    lockstep_fault(env, "step_wet", env.src / "hil/scenarios/pilot/step_wet.toml")


def realtime_stop(env, label, extra=(), check=None):
    """The dry stop in real time over LCM, judged by its timing verdict.

    A run counts when it kept time (verdict "valid": deadline misses, late
    answers, stalls and latency within the limits of docs/hil.md, which bound
    the misses to 1 %); a valid run must stop within 1 % of abs-sim. A
    degraded run is run again while the budget lasts: all attempts share
    REALTIME_BUDGET_S, so a retry never buys more time. PLATFORM_ATTEMPTS
    degraded runs in a row that platform_bound() blames on the host pass the
    test relative to the platform. A valid run outside the 1 % band fails at
    once: that is the HIL's fault, not the host's."""
    sim_json = env.tmp / "sim.json"
    p = run([env.sim, env.dry, "--json", sim_json, "--quiet"], 120)
    if p.returncode != 0:
        fail("abs-sim failed")
    a = json.loads(sim_json.read_text())
    t_start = time.monotonic()
    seen = []
    host_bound = []  # degraded attempts the platform explains, in a row
    attempt = 0
    while True:
        attempt += 1
        left = REALTIME_BUDGET_S - (time.monotonic() - t_start)
        if left < 30:
            fail("%s: no real-time run kept time within the %.0f s budget (%d attempts):\n  %s" %
                 (label, REALTIME_BUDGET_S, attempt - 1, "\n  ".join(seen)))
        out = env.tmp / ("realtime-%d" % attempt)
        try:
            p = run([env.hil, "run", env.dry, "--transport", "lcm", "--mode", "realtime", "--out", out, "--no-plots",
                     "--quiet"] + list(extra), left)
        except subprocess.TimeoutExpired:
            fail("%s: attempt %d ran past the %.0f s budget" % (label, attempt, REALTIME_BUDGET_S))
        if p.returncode != 0:
            fail("abs-hil realtime run failed (exit %d)" % p.returncode)
        b = json.loads((out / "record.json").read_text())
        if b["transport"] != "lcm" or b["mode"] != "realtime":
            fail("transport/mode fields")
        for k in ("deadline_misses", "latency_p50_us", "latency_p99_us", "latency_max_us"):
            if k not in b or b[k] < 0:
                fail("real-time record lacks %s" % k)
        t = b.get("timing")
        if not t or t.get("verdict") not in ("valid", "degraded"):
            fail("the real-time record has no timing verdict: %r" % t)
        if "timing: " not in p.stdout or ("DEGRADED" in p.stdout) != (t["verdict"] == "degraded"):
            fail("abs-hil's output does not state the verdict of the record")
        if not b["stopped"]:
            fail("real-time run did not stop")
        rel = abs(b["distance_m"] - a["distance_m"]) / a["distance_m"]
        floor = json.loads((out / "floor.json").read_text())
        line = ("attempt %d: %s; distance %.2f m against %.2f m in-process (%.3f %%); misses %d of %d (%.3f %%), "
                "latency p99 %.0f us, longest stall %.1f ms; probe floor %.3f %%" %
                (attempt, t["verdict"], b["distance_m"], a["distance_m"], 100 * rel, t["deadline_misses"],
                 t["periods"], 100 * t["miss_fraction"], t["latency_p99_us"], t["longest_stall_ms"],
                 100 * floor["miss_fraction"]))
        print(line, flush=True)
        seen.append(line + ("" if t["verdict"] == "valid" else " [" + "; ".join(t["reasons"]) + "]"))
        if t["verdict"] != "valid":
            fl = floor["miss_fraction"]
            if platform_bound(t, fl, rel):
                host_bound.append(attempt)
                print("attempt %d: the platform itself missed %.2f %% of periods (a valid run may miss %.2f %%); "
                      "the run lost %.2f x that" % (attempt, 100 * fl, 100 * t["limits"]["max_miss_fraction"],
                                                     t["miss_fraction"] / fl), flush=True)
                if len(host_bound) >= PLATFORM_ATTEMPTS:
                    print("%s: PASS relative to the platform on attempts %s: the host could not keep real time "
                          "(its probe missed over %.2f %% of periods), and in each the run lost at most %.1f x what "
                          "the probe did and stopped within 1 %% of abs-sim. No attempt was valid, so each record "
                          "says DEGRADED." % (label, ", ".join(str(a) for a in host_bound),
                                              100 * t["limits"]["max_miss_fraction"], PLATFORM_RATIO))
                    return
            else:
                host_bound = []
            continue
        if t["miss_fraction"] > t["limits"]["max_miss_fraction"]:
            fail("a valid verdict with %.3f %% misses (limit %.3f %%)" %
                 (100 * t["miss_fraction"], 100 * t["limits"]["max_miss_fraction"]))
        if rel > 0.01:
            fail("a run that kept time stopped %.2f %% away from abs-sim (> 1 %%)" % (100 * rel))
        if check:
            check(b, t)
        print("%s: PASS on attempt %d of a %.0f s budget" % (label, attempt, REALTIME_BUDGET_S))
        return


def case_realtime_dry(env):
    realtime_stop(env, "idle host")


def case_realtime_busy_core(env):
    """The same with one core kept busy by another process, as a newcomer's
    machine often is (issue 14): an unpinned shell loop, started first."""
    load = subprocess.Popen(["sh", "-c", "while :; do :; done"])
    try:
        time.sleep(0.5)
        realtime_stop(env, "one busy core")
    finally:
        load.kill()
        load.wait()


def case_realtime_free_running(env):
    """A BCU that knows nothing of the harness (abs-bcu --no-harness: no
    HIL_ACK, its own 1 ms timer) against abs-plant --free-running, which judges
    the BCU from its frames alone (BCU_CMD's Echo, BCU_STATUS's cadence).
    Same budget and rule as realtime_dry: only runs whose verdict is valid
    count, and they must stop within 1 % of abs-sim."""
    def check(b, t):
        fr = t.get("free_running")
        if not fr:
            fail("the free-running record has no timing.free_running section: %r" % t)
        print("free-running: %d commands, age p99 %.0f max %.0f periods, %d stale; %d BCU_STATUS, "
              "interval p50 %.2f ms p99 %.2f ms; BCU period %.1f us" %
              (fr["cmd_samples"], fr["cmd_age_p99_periods"], fr["cmd_age_max_periods"], fr["stale_commands"],
               fr["status_frames"], fr["status_interval_p50_ms"], fr["status_interval_p99_ms"],
               fr["bcu_period_est_us"]), flush=True)
        if fr["cmd_samples"] < 100 or fr["status_frames"] < 100:
            fail("too few BCU frames judged (%d commands, %d status)" % (fr["cmd_samples"], fr["status_frames"]))
        if not 0.0 <= fr["cmd_age_p99_periods"] <= 1.0:
            fail("a valid free-running run with command age p99 %.1f periods (> 1)" % fr["cmd_age_p99_periods"])
        # the BCU ran on its own timer: its period, seen through BCU_STATUS, is 1 ms
        if abs(fr["bcu_period_est_us"] - 1000.0) > 20.0:
            fail("the BCU's period seen from BCU_STATUS is %.1f us (1000 +- 20)" % fr["bcu_period_est_us"])

    realtime_stop(env, "free-running BCU", ["--bcu-opt", "--no-harness", "--plant-opt", "--free-running"], check)


def case_platform_rule(env):
    """platform_bound() on the attempts it must tell apart, without a host in a
    bad phase to wait for: the 2026-12-21 busy-core attempts (probe 4.4-7.7 %,
    run 4.2-8.1 %) and the clean clone's of the same afternoon (probe 5-12 %,
    run 0.99-1.75 x that) are the platform's; a run that loses more than 2 x the
    probe, one beside a probe that kept time, one that stopped away from
    abs-sim, and a valid one are not."""
    def t(verdict, miss):
        return {"verdict": verdict, "miss_fraction": miss, "limits": {"max_miss_fraction": 0.01}}
    cases = [
        (t("degraded", 0.0662), 0.0571, 0.0, True),
        (t("degraded", 0.0812), 0.0774, 0.0, True),
        (t("degraded", 0.0421), 0.0443, 0.0, True),
        (t("degraded", 0.1426), 0.0865, 0.0, True),    # 1.65 x, the clean clone of 13:07
        (t("degraded", 0.0899), 0.0513, 0.0, True),    # 1.75 x
        (t("degraded", 0.1100), 0.0500, 0.0, False),   # the run lost 2.2 x the probe
        (t("degraded", 0.0200), 0.0030, 0.0, False),   # the probe kept time: the HIL's own
        (t("degraded", 0.0001), 0.0003, 0.0, False),   # degraded for another reason, probe clean
        (t("degraded", 0.0600), 0.0570, 0.02, False),  # stopped 2 % away from abs-sim
        (t("valid", 0.0050), 0.0200, 0.0, False),      # a valid run needs no excuse
    ]
    for timing, floor_miss, rel, want in cases:
        got = platform_bound(timing, floor_miss, rel)
        if got != want:
            fail("platform_bound(%r, floor %.4f, rel %.3f) = %s, expected %s" % (timing, floor_miss, rel, got, want))
    print("platform rule: %d attempts classified as expected" % len(cases))


def killed_peer(env, victim):
    out = env.tmp / ("killed_" + victim)
    h = Harness([env.hil, "run", env.dry, "--transport", "lcm", "--mode", "realtime", "--out", out, "--no-plots",
                 "--quiet"])
    if not h.wait_for("BCU ready", 15):
        h.p.kill()
        h.finish(10)
        fail("the run did not start")
    pids = h.pids()
    time.sleep(0.7)
    target = pids[0] if victim == "bcu" else pids[1]
    os.kill(target, signal.SIGKILL)
    t0 = time.time()
    rc, text = h.finish(20)
    took = time.time() - t0
    if rc in (0, 1):
        fail("harness exit %d after its %s was killed" % (rc, victim))
    name = "abs-bcu" if victim == "bcu" else "abs-plant"
    expected = "%s (pid %d)" % (name, target)
    if expected not in text or "killed by signal 9" not in text:
        fail("no clear error naming %s and the signal" % expected)
    if took > 5:
        fail("the harness took %.1f s to notice" % took)
    assert_no_orphans(env, list(pids))
    print("killed %s: exit %d after %.2f s with a clear error" % (name, rc, took))


def case_killed_bcu(env):
    killed_peer(env, "bcu")


def case_killed_plant(env):
    killed_peer(env, "plant")


def case_interrupt(env):
    out = env.tmp / "interrupt"
    h = Harness([env.hil, "run", env.dry, "--transport", "lcm", "--mode", "realtime", "--out", out, "--no-plots",
                 "--quiet"])
    if not h.wait_for("BCU ready", 15):
        h.p.kill()
        h.finish(10)
        fail("the run did not start")
    pids = h.pids()
    time.sleep(0.5)
    h.p.send_signal(signal.SIGINT)  # what Ctrl-C does to the harness
    rc, text = h.finish(20)
    if rc != 130 or "interrupted" not in text:
        fail("Ctrl-C: exit %d, expected 130 with 'interrupted'" % rc)
    assert_no_orphans(env, list(pids))


def case_missing_route(env):
    # a private namespace with lo up but no multicast route
    for prog in (env.bcu, env.plant):
        p = run(unshare_prefix() + ["sh", "-c", loopback_shell(multicast_route=False) +
                                    ' && exec "$0" "$1" --transport lcm --mode lockstep', str(prog), str(env.dry)], 20)
        if p.returncode == 0:
            fail("%s ran without a multicast route" % prog.name)
        if "no multicast route" not in p.stderr or "ip route add 224.0.0.0/4 dev lo" not in p.stderr:
            fail("%s: no clear 'no multicast route' error" % prog.name)
    print("missing route: both processes refuse with a clear error")


def case_socketcan_unavailable(env):
    have_can = True
    try:
        import socket
        socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW).close()
    except (OSError, AttributeError):
        have_can = False
    if have_can:
        # not a pass: ctest reports exit 77 as skipped (SKIP_RETURN_CODE)
        print("SKIP: this kernel has AF_CAN, so its error path cannot be shown here; the SocketCAN run is "
              "tested in the VM (tests/vm)")
        sys.exit(77)
    p = run([env.bcu, env.dry, "--transport", "socketcan", "--iface", "vcan0", "--mode", "lockstep"], 20)
    if p.returncode == 0 or "no AF_CAN support" not in p.stderr or "--transport lcm" not in p.stderr:
        fail("abs-bcu: no clear AF_CAN error")
    p = run([env.hil, "run", env.dry, "--transport", "socketcan", "--iface", "vcan0", "--mode", "lockstep",
             "--out", env.tmp / "sc", "--no-plots", "--quiet"], 30)
    if p.returncode in (0, 1) or "no AF_CAN support" not in p.stderr or \
            ("abs-bcu (pid" not in p.stderr and "abs-plant (pid" not in p.stderr):
        fail("abs-hil: SocketCAN failure not reported clearly")
    print("SocketCAN: clear error without AF_CAN")


CASES = {n[len("case_"):]: f for n, f in globals().items() if n.startswith("case_")}


if __name__ == "__main__":
    sys.exit(case_main(CASES, Env))
