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
from harness_support import case_main, fail, loopback_shell, run, skip_when, unshare_prefix  # noqa: E402  (tests/harness_support.py)

TRANSPORT_FIELDS = {"transport", "mode", "deadline_misses", "latency_p50_us", "latency_p99_us", "latency_max_us",
                    "timing"}
# real-time tests: all attempts together, whatever happens (a retry does not get a new budget)
REALTIME_BUDGET_S = 150.0
# The end-to-end timing of a real-time run is judged only on a host that could keep
# real time itself (docs/hil.md "Timing verdict"): its wake-up probe (SCHED_FIFO 90,
# above the run, on the run's CPU, over the same seconds) missed at most HOST_ABLE_SHARE
# of the verdict's 1 % limit. A HIL period needs two wake-ups on that CPU (the plant's
# deadline and the BCU's answer), so a host whose probe misses p makes the run miss up
# to about 2 p: only with 2 p within the limit is a degraded run the HIL's own doing.
HOST_ABLE_SHARE = 0.5
# On a host judged able, at most this many degraded attempts per test (the rate is
# printed); one more fails the test. A probe without SCHED_FIFO (or none) excuses nothing:
# its degraded attempts count here too.
MAX_DEGRADED_ON_ABLE_HOST = 1
# this many inconclusive attempts (the host could not keep time) end the test as skipped, before
# the budget is spent: three runs of 12 s beside a probe in a bad phase are enough to say so
MAX_INCONCLUSIVE = 3
# a valid run stops this close to abs-sim (valid runs land within 0.004 %)
VALID_DISTANCE_BAND = 0.001


def host_used(floor, limits):
    """The limits of the verdict the probe itself used more than HOST_ABLE_SHARE of: its
    missed wake-ups, its longest stall, the time it lost (a list of phrases, empty when the
    host kept time). The probe counts a stall as one late wake-up, so a host that stalls
    100 ms now and then shows in the stall and the paused time, not in the misses."""
    used = []
    if floor["miss_fraction"] > HOST_ABLE_SHARE * limits["max_miss_fraction"]:
        used.append("probe missed %.2f %% of periods" % (100 * floor["miss_fraction"]))
    if floor["wake_late_max_us"] / 1000.0 > HOST_ABLE_SHARE * limits["max_stall_ms"]:
        used.append("probe stalled %.1f ms" % (floor["wake_late_max_us"] / 1000.0))
    if floor.get("paused_fraction", 0.0) > HOST_ABLE_SHARE * limits["max_paused_fraction"]:
        used.append("probe lost %.2f %% of the time" % (100 * floor["paused_fraction"]))
    return used


def classify_attempt(timing, floor):
    """What one real-time attempt says: "valid"; "host-unable" (degraded, and the probe,
    at SCHED_FIFO, used over HOST_ABLE_SHARE of a limit it can measure: inconclusive); or
    "degraded" (degraded on a host that kept time, or beside a probe that is not
    comparable: the run's own failure). floor: floor.json's object, or None."""
    if timing["verdict"] == "valid":
        return "valid"
    if not floor or not floor.get("sched_fifo", False):
        return "degraded"
    return "host-unable" if host_used(floor, timing["limits"]) else "degraded"


def realtime_outcome(classes, budget_spent):
    """The test's decision after the attempts so far (their classify_attempt values):
    ("pass", why) on a valid attempt with at most MAX_DEGRADED_ON_ABLE_HOST degraded
    ones; ("fail", why) when more were degraded on an able host; after MAX_INCONCLUSIVE
    inconclusive attempts, or with the budget spent, ("skip", why) when an attempt was the
    host's, else ("fail", why); otherwise ("again", "")."""
    degraded = classes.count("degraded")
    if degraded > MAX_DEGRADED_ON_ABLE_HOST:
        return "fail", ("%d of %d attempts degraded on a host that kept time (at most %d may be)" %
                        (degraded, len(classes), MAX_DEGRADED_ON_ABLE_HOST))
    if classes and classes[-1] == "valid":
        return "pass", "valid on attempt %d; %d of %d degraded on a host that kept time" % (
            len(classes), degraded, len(classes))
    if not budget_spent and classes.count("host-unable") < MAX_INCONCLUSIVE:
        return "again", ""
    if classes and "host-unable" in classes:
        return "skip", ("the host could not keep real time in %d of %d attempts; %d degraded beside a probe that "
                        "kept time" % (classes.count("host-unable"), len(classes), degraded))
    return "fail", "no attempt was valid within the budget (%d attempts: %s)" % (len(classes), ", ".join(classes))


class Env:
    def __init__(self, build, src):
        self.build = pathlib.Path(build)
        self.src = pathlib.Path(src)
        self.hil = self.build / "hil" / "abs_hil" / "abs-hil"
        self.bcu = self.build / "hil" / "bcu" / "abs-bcu"
        self.plant = self.build / "hil" / "plant" / "abs-plant"
        self.sim = self.build / "hil" / "abs-sim"
        self.dry = self.src / "hil" / "scenarios" / "dry.toml"
        self.bcu_params = self.src / "hil" / "bcu" / "params" / "reference.toml"  # what abs-bcu is given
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


def status_words(events):
    """The StatusWord (b2-b3, little-endian) of every BCU_STATUS frame (0x200) of an LCM log."""
    words = []
    for ch, payload in events:
        if ch != "ABS_CAN":
            continue
        _fp, _ut, fid, dlc = struct.unpack(">qqib", payload[:21])
        if fid == 0x200 and dlc >= 4:
            words.append(payload[21 + 2] | (payload[21 + 3] << 8))
    return words


def case_lockstep_bcu_overruns(env):
    """abs-bcu over LCM in lockstep, its step burning 1.2 ms of CPU per 1 ms period (--test-burn-us
    1200): every step overruns. It counts each one, every BCU_STATUS frame after the first shows
    ABS_STATUS_OVERRUN, and nothing else changes: the record is abs-sim's. Without the hook no
    frame shows it."""
    over = bcu_header_bits(env)[0]["ABS_STATUS_OVERRUN"]
    sc = short_dry(env)
    sim_json = env.tmp / "sim.json"
    if run([env.sim, sc, "--json", sim_json, "--quiet"], 60).returncode != 0:
        fail("abs-sim failed")
    for burn in (0, 1200):
        out, log = env.tmp / ("burn%d" % burn), env.tmp / ("burn%d.lcmlog" % burn)
        p = run([env.hil, "run", sc, "--transport", "lcm", "--mode", "lockstep", "--out", out, "--no-plots",
                 "--quiet", "--lcm-log", log] + (["--bcu-opt", "--test-burn-us", "--bcu-opt", str(burn)] if burn else []),
                120)
        if p.returncode != 0:
            fail("burn %d us: abs-hil lockstep run failed (exit %d)" % (burn, p.returncode))
        diffs = compare_records(json.loads(sim_json.read_text()), json.loads((out / "record.json").read_text()))
        if diffs:
            fail("burn %d us: the record differs from abs-sim's:\n  %s" % (burn, "\n  ".join(diffs)))
        m = re.search(r"abs-bcu: stopped after (\d+) steps.* (\d+) overruns", p.stdout + p.stderr)
        if not m:
            fail("burn %d us: no abs-bcu stop line with its overruns" % burn)
        steps, overruns = int(m.group(1)), int(m.group(2))
        words = status_words(read_lcm_log(log))
        shown = sum(1 for w in words if w & over)
        if burn == 0:
            if overruns != 0 or shown != 0:
                fail("no burn: %d overruns counted, %d of %d status frames show OVERRUN" % (overruns, shown, len(words)))
        else:
            if overruns != steps:
                fail("burn %d us: %d overruns counted in %d steps, expected every step" % (burn, overruns, steps))
            if len(words) < 100 or shown != len(words) - 1 or words[0] & over:
                fail("burn %d us: %d of %d status frames show OVERRUN, expected all but the first"
                     % (burn, shown, len(words)))
        print("burn %4d us: %d steps, %d overruns, %d of %d status frames show OVERRUN; record is abs-sim's"
              % (burn, steps, overruns, shown, len(words)))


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
    (abs_bcu_fault_output: parameters refused, or the caution the step decided, ABS_STATUS_CAUTION
    of the status word) for that step's status word, the rule the F28335 shim's test checks on
    GPIO34 (C28xShim.FaultOutputIsTheFirmwareRuleEveryPeriod); once lit it stays lit (latched
    for the landing), and it is lit only while a caution bit of the fault word stood or has stood
    (ABS_FAULT_CAUTION_MASK, the conditions). expect_seen: the set of values the run must show
    ({False, True}: clear, then lit)."""
    values, mask = bcu_header_bits(env)
    if not telemetry:
        fail("no ABS_BCU telemetry in the LCM log")
    seen, lit, cond_seen = set(), False, False
    for k, (_, payload) in enumerate(telemetry):
        # abs_lcm.bcu_telemetry_t: fingerprint(8) utime(8) period(4) seq(4) status(2) fault(2) fault_output(1)
        _fp, _ut, period, _seq, status, fault, out = struct.unpack(">qqiihhb", payload[:29])
        status &= 0xFFFF
        fault &= 0xFFFF
        cond_seen = cond_seen or bool(fault & (mask | values["ABS_FAULT_INPUT_GAP"]))
        rule = (not (status & values["ABS_STATUS_CONFIG_OK"])) or bool(status & values["ABS_STATUS_CAUTION"])
        if bool(out) != rule:
            fail("telemetry %d (period %d): fault output %d, but status 0x%04X gives %d"
                 % (k, period, out, status, rule))
        if out and not cond_seen:
            fail("telemetry %d (period %d): the caution is lit but no caution condition has stood (fault 0x%04X)"
                 % (k, period, fault))
        if lit and not out:
            fail("telemetry %d (period %d): the caution went off (it is latched for the landing)" % (k, period))
        lit = lit or bool(out)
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


def bcu_own_of(b, label, attempt):
    """The BCU's own figures of a real-time record (abs-bcu --self-timing, judged by abs-hil):
    asserted on every attempt, whatever the host did."""
    own = (b.get("timing") or {}).get("bcu_own")
    if not own:
        fail("%s: attempt %d: the record has no timing.bcu_own" % (label, attempt))
    if own["verdict"] != "valid":
        fail("%s: attempt %d: the BCU's own figures failed: %s" % (label, attempt, "; ".join(own["reasons"])))
    return own


def realtime_stop(env, label, extra=(), check=None):
    """The dry stop in real time over LCM, judged by its timing verdict and the BCU's own figures.

    Every attempt: the BCU's own figures (its CPU time per period, its answer time, no period
    unanswered) must hold, or the test fails at once: they do not depend on the host. The
    end-to-end verdict: a valid attempt must stop within VALID_DISTANCE_BAND of abs-sim and pass
    check(); a degraded attempt is classified by classify_attempt() and the attempts so far by
    realtime_outcome(): more than MAX_DEGRADED_ON_ABLE_HOST degraded on a host that kept time
    fails; attempts whose probe says the host could not keep time are retried within the one
    REALTIME_BUDGET_S; MAX_INCONCLUSIVE of them, or a budget spent on them, end the test as
    skipped (exit 77, with the condition tests/skip_allowlist.txt allows), never as passed."""
    sim_json = env.tmp / "sim.json"
    p = run([env.sim, env.dry, "--json", sim_json, "--quiet"], 120)
    if p.returncode != 0:
        fail("abs-sim failed")
    a = json.loads(sim_json.read_text())
    if os.environ.get("ABS_INSTRUMENTED") == "1":
        return instrumented_stop(env, label, extra, a)
    t_start = time.monotonic()
    seen, classes, owns = [], [], []
    attempt = 0
    while True:
        left = REALTIME_BUDGET_S - (time.monotonic() - t_start)
        decision, why = realtime_outcome(classes, left < 30)
        if decision != "again":
            break
        attempt += 1
        out = env.tmp / ("realtime-%d" % attempt)
        try:
            p = run([env.hil, "run", env.dry, "--transport", "lcm", "--mode", "realtime", "--out", out, "--no-plots",
                     "--quiet"] + list(extra), left)
        except subprocess.TimeoutExpired:
            fail("%s: attempt %d ran past the %.0f s budget" % (label, attempt, REALTIME_BUDGET_S))
        if p.returncode == 6:
            fail("%s: attempt %d: abs-hil exit 6: the BCU's own figures failed their limits" % (label, attempt))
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
        own = bcu_own_of(b, label, attempt)
        owns.append(own)
        rel = abs(b["distance_m"] - a["distance_m"]) / a["distance_m"]
        floor_path = out / "floor.json"
        floor = json.loads(floor_path.read_text()) if floor_path.exists() else None
        cls = classify_attempt(t, floor)
        classes.append(cls)
        line = ("attempt %d: %s (%s); distance %.2f m against %.2f m in-process (%.4f %%); misses %d of %d (%.3f %%), "
                "latency p99 %.0f us, longest stall %.1f ms; probe %s; BCU's own: cost p99 %.0f us, answer p50 "
                "%.0f us (p99 %.0f), %d unanswered" %
                (attempt, t["verdict"], cls, b["distance_m"], a["distance_m"], 100 * rel, t["deadline_misses"],
                 t["periods"], 100 * t["miss_fraction"], t["latency_p99_us"], t["longest_stall_ms"],
                 "missing" if floor is None else "%s%.3f %% late, p99 %.0f us, max %.1f ms" % (
                     "" if floor.get("sched_fifo") else "NOT COMPARABLE (no SCHED_FIFO) ", 100 * floor["miss_fraction"],
                     floor["wake_late_p99_us"], floor["wake_late_max_us"] / 1000.0),
                 own["cost_p99_us"], own["answer_p50_us"], own["answer_p99_us"], own["unanswered"]))
        print(line, flush=True)
        seen.append(line + ("" if t["verdict"] == "valid" else " [" + "; ".join(t["reasons"]) + "]"))
        if cls == "valid":
            if rel > VALID_DISTANCE_BAND:
                fail("%s: a run that kept time stopped %.4f %% away from abs-sim (> %.1f %%)" %
                     (label, 100 * rel, 100 * VALID_DISTANCE_BAND))
            if check:
                check(b, t)
    summary = "\n  ".join(seen)
    if decision == "pass":
        print("%s: PASS, the host judged able (%s); the BCU's own figures held in every attempt:\n  %s" %
              (label, why, summary))
        return
    if decision == "skip":
        skip_when("host-could-not-keep-time", "%s: %s: the end-to-end timing could not be judged; the BCU's own "
                  "figures held in all %d attempts (cost p99 up to %.0f us, answer p50 up to %.0f us):\n  %s" %
                  (label, why, len(owns), max(o["cost_p99_us"] for o in owns),
                   max(o["answer_p50_us"] for o in owns), summary))
    fail("%s: %s:\n  %s" % (label, why, summary))


def instrumented_stop(env, label, extra, a):
    """The sanitizer tree's run (ABS_INSTRUMENTED=1, set by tests/hil/CMakeLists.txt under
    ABS_SANITIZE): one real-time attempt through the same code paths, judged on what the
    instrumentation does not change: it completes with no sanitizer report (ASan and UBSan
    abort the process, and abs-hil reports a dead peer), its record has the timing verdict and
    the BCU's own figures, the aircraft stops within 1 % of abs-sim. Its timing and the BCU's
    own figures measure the 2-3 x slower instrumented code and are printed, not judged: the
    host tree's hil.realtime_* judge them."""
    out = env.tmp / "instrumented"
    p = run([env.hil, "run", env.dry, "--transport", "lcm", "--mode", "realtime", "--out", out, "--no-plots",
             "--quiet"] + list(extra), REALTIME_BUDGET_S)
    if p.returncode not in (0, 6):
        fail("%s (instrumented): abs-hil exit %d" % (label, p.returncode))
    b = json.loads((out / "record.json").read_text())
    t, own = b.get("timing") or {}, (b.get("timing") or {}).get("bcu_own")
    if t.get("verdict") not in ("valid", "degraded") or not own or own.get("verdict") not in ("valid", "failed"):
        fail("%s (instrumented): the record lacks the timing verdict or the BCU's own figures" % label)
    if not b["stopped"]:
        fail("%s (instrumented): the real-time run did not stop" % label)
    rel = abs(b["distance_m"] - a["distance_m"]) / a["distance_m"]
    if rel > 0.01:
        fail("%s (instrumented): stopped %.3f %% away from abs-sim (> 1 %%)" % (label, 100 * rel))
    print("%s: PASS (instrumented build): the run completed with no sanitizer report and stopped %.4f %% from "
          "abs-sim; timing %s, BCU's own figures %s (cost p99 %.0f us, answer p50 %.0f us): printed, not judged "
          "here, as the instrumentation sets them; the host tree's run judges them" %
          (label, 100 * rel, t["verdict"], own["verdict"], own["cost_p99_us"], own["answer_p50_us"]))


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


def case_timing_rule(env):
    """classify_attempt() and realtime_outcome() on the attempts they must tell apart, without
    waiting for a host in a bad phase: the 2026-12-21 attempts beside probes of 4-12 % are
    inconclusive; a degraded run beside a probe that kept time, or beside one without
    SCHED_FIFO, is the run's own; one such attempt is tolerated, two fail; a budget spent on
    a host that could not keep time skips, never passes."""
    def t(verdict, miss):
        return {"verdict": verdict, "miss_fraction": miss,
                "limits": {"max_miss_fraction": 0.01, "max_stall_ms": 50.0, "max_paused_fraction": 0.01}}

    def fl(miss, fifo=True, stall_ms=2.0, paused=0.0):
        return {"miss_fraction": miss, "sched_fifo": fifo, "wake_late_p99_us": 40.0,
                "wake_late_max_us": 1000.0 * stall_ms, "paused_fraction": paused}
    cases = [
        (t("valid", 0.0005), fl(0.0002), "valid"),
        (t("valid", 0.0050), fl(0.0200), "valid"),            # a valid run needs no excuse
        (t("degraded", 0.0662), fl(0.0571), "host-unable"),
        (t("degraded", 0.1426), fl(0.0865), "host-unable"),   # the clean clone of 2026-12-21, 1.65 x
        (t("degraded", 0.0246), fl(0.0126), "host-unable"),   # beside a busy core, this session
        (t("degraded", 0.0200), fl(0.0030), "degraded"),      # the probe kept time: the HIL's own
        (t("degraded", 0.0120), fl(0.0050), "degraded"),      # at the able share exactly
        (t("degraded", 0.0120), fl(0.0051), "host-unable"),   # just over it
        (t("degraded", 0.0001), fl(0.0003), "degraded"),      # degraded for another reason
        (t("degraded", 0.0900), fl(0.0900, fifo=False), "degraded"),  # no SCHED_FIFO: excuses nothing
        (t("degraded", 0.0900), None, "degraded"),            # no probe at all
        (t("degraded", 0.0025), fl(0.0019, stall_ms=100.5), "host-unable"),  # this session, beside a compile
        (t("degraded", 0.0025), fl(0.0019, stall_ms=25.0), "degraded"),        # a stall at the able share
        (t("degraded", 0.0025), fl(0.0019, paused=0.0051), "host-unable"),     # lost over half the paused limit
    ]
    for timing, floor, want in cases:
        got = classify_attempt(timing, floor)
        if got != want:
            fail("classify_attempt(%r, %r) = %s, expected %s" % (timing, floor, got, want))
    outcomes = [
        ([], False, "again"),
        (["valid"], False, "pass"),
        (["degraded", "valid"], False, "pass"),
        (["host-unable", "host-unable", "valid"], False, "pass"),
        (["degraded", "degraded"], False, "fail"),
        (["degraded", "host-unable", "degraded", "valid"], False, "fail"),
        (["degraded"], False, "again"),
        (["host-unable"] * 9, True, "skip"),
        (["host-unable"] * 2, False, "again"),
        (["host-unable", "degraded", "host-unable"], False, "again"),
        (["host-unable"] * 3, False, "skip"),                 # MAX_INCONCLUSIVE: no need to spend the budget
        (["degraded", "host-unable", "host-unable"], True, "skip"),
        (["degraded"], True, "fail"),
        ([], True, "fail"),
    ]
    for classes, spent, want in outcomes:
        got, why = realtime_outcome(classes, spent)
        if got != want:
            fail("realtime_outcome(%r, spent=%s) = %s (%s), expected %s" % (classes, spent, got, why, want))
    print("timing rule: %d attempts classified and %d sequences decided as expected" % (len(cases), len(outcomes)))


def short_dry(env):
    """dry.toml from 25 m/s (about 3,400 periods), ending by t = 8 s stopped or not: a real-time
    run of a few seconds whatever a broken BCU does to the stop (one that answers late can leave
    the aircraft rolling on released brakes)."""
    text = env.dry.read_text()
    text, n = re.subn(r"(?m)^v0\s*=\s*80\.0", "v0    = 25.0", text)
    text, m = re.subn(r"(?m)^t_max\s*=\s*300\.0", "t_max = 8.0", text)
    if n != 1 or m != 1:
        fail("cannot make the short scenario: no 'v0 = 80.0' or 't_max = 300.0' line in %s" % env.dry)
    f = env.tmp / "short_dry.toml"
    f.write_text(text)
    return f


def broken_bcu(env, name, hook, want_reasons):
    """A BCU with a test hook (abs-bcu --test-burn-us / --test-drop-every) must fail its own
    figures on an idle host and beside a busy core alike: abs-hil exits 6, bcu_own.json and the
    record's timing.bcu_own say "failed" with the reasons want_reasons."""
    sc = short_dry(env)
    for where in ("idle host", "one busy core"):
        load = subprocess.Popen(["sh", "-c", "while :; do :; done"]) if where == "one busy core" else None
        try:
            if load:
                time.sleep(0.5)
            out = env.tmp / ("%s-%s" % (name, where.replace(" ", "_")))
            bcu_opts = []
            for h in hook:
                bcu_opts += ["--bcu-opt", h]
            p = run([env.hil, "run", sc, "--transport", "lcm", "--mode", "realtime", "--out", out, "--no-plots",
                     "--quiet"] + bcu_opts, 90)
        finally:
            if load:
                load.kill()
                load.wait()
        if p.returncode != 6:
            fail("%s, %s: abs-hil exit %d, expected 6 (the BCU's own figures failed)" % (name, where, p.returncode))
        own = json.loads((out / "bcu_own.json").read_text())
        rec = json.loads((out / "record.json").read_text())
        if own["verdict"] != "failed" or rec["timing"]["bcu_own"]["verdict"] != "failed":
            fail("%s, %s: verdicts %r / %r, expected failed" % (name, where, own["verdict"],
                                                                 rec["timing"]["bcu_own"]["verdict"]))
        for want in want_reasons:
            if not any(want in r for r in own["reasons"]):
                fail("%s, %s: no reason '%s' in %r" % (name, where, want, own["reasons"]))
        if "FAILED - the BCU itself missed its limits" not in p.stdout:
            fail("%s, %s: abs-hil's output does not say the BCU failed its own figures" % (name, where))
        yield where, own, rec


def case_bcu_slow(env):
    """A BCU that burns 600 us of CPU per period fails its cost and answer-time limits, idle or not."""
    for where, own, _ in broken_bcu(env, "slow BCU", ["--test-burn-us", "600"],
                                    ["BCU cost per period p99", "BCU answer time p50"]):
        if own["cost_p50_us"] < 600:
            fail("slow BCU, %s: cost p50 %.0f us, under the 600 us it burns" % (where, own["cost_p50_us"]))
        print("slow BCU, %s: FAILED as it must: cost p99 %.0f us, answer p50 %.0f us" %
              (where, own["cost_p99_us"], own["answer_p50_us"]))


def case_bcu_drops_answers(env):
    """A BCU that leaves one period in 50 unanswered fails, idle or not; the count is exact."""
    for where, own, rec in broken_bcu(env, "dropping BCU", ["--test-drop-every", "50"],
                                      ["periods stepped without their answer sent"]):
        if own["unanswered"] != own["periods"] // 50:
            fail("dropping BCU, %s: %d unanswered of %d periods, expected %d" %
                 (where, own["unanswered"], own["periods"], own["periods"] // 50))
        if own["periods"] < rec["periods"] - 1:
            fail("dropping BCU, %s: %d periods judged, the plant ran %d" % (where, own["periods"], rec["periods"]))
        print("dropping BCU, %s: FAILED as it must: %d of %d periods unanswered" %
              (where, own["unanswered"], own["periods"]))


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
    for prog, given in ((env.bcu, env.bcu_params), (env.plant, env.dry)):
        p = run(unshare_prefix() + ["sh", "-c", loopback_shell(multicast_route=False) +
                                    ' && exec "$0" "$1" --transport lcm --mode lockstep', str(prog), str(given)], 20)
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
        # not a pass: ctest reports exit 77 as skipped (SKIP_RETURN_CODE), allowed under this condition
        skip_when("kernel-has-af-can", "this kernel has AF_CAN, so its error path cannot be shown here; the "
                  "SocketCAN run is tested in the VM (tests/vm)")
    p = run([env.bcu, env.bcu_params, "--transport", "socketcan", "--iface", "vcan0", "--mode", "lockstep"], 20)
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
