#!/usr/bin/env python3
"""python-can and abs-replay tests (label bus_tools; docs/hil.md "python-can", "abs-replay").

Each case is one ctest test: bus_tools_tests.py CASE --build BUILD_DIR --src SOURCE_DIR.
Cases with a bus re-run themselves in a private network namespace of their own
(unshare -n as root, unshare -rn otherwise) with multicast routed on lo, then
run abs-hil there with --no-netns, so a python-can client can listen to the
run; parallel cases cannot hear each other. Every run is a lockstep run of a
short stop (dry.toml from 25 m/s, about 3400 periods, half a second).
"""

import os
import pathlib
import re
import signal
import struct
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
from harness_support import case_main, fail, reexec_inside, run  # noqa: E402  (tests/harness_support.py)

NETNS_MARK = "ABS_BUS_TOOLS_NETNS"
LCM_PORT = 7667
# the harness's default URL; recv_buf_size for liblcm's lcm-logger (the harness's own log), which
# otherwise loses frames of a lockstep run on a loaded machine (its socket's queue overflows)
LCM_URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"


class Env:
    def __init__(self, build, src):
        self.build = pathlib.Path(build)
        self.src = pathlib.Path(src)
        self.hil = self.build / "hil" / "abs_hil" / "abs-hil"
        self.sim = self.build / "hil" / "abs-sim"
        self.stepper = self.build / "hil" / "bcu" / "abs-replay-bcu"
        self.py = sys.executable
        self.dbc = self.src / "docs" / "abs.dbc"
        self.tmp = pathlib.Path(tempfile.mkdtemp(prefix="abs-bus-tools-"))
        self.scenario = self.tmp / "short.toml"
        text = (self.src / "hil" / "scenarios" / "dry.toml").read_text()
        text, n = re.subn(r"(?m)^v0\s*=\s*80\.0", "v0    = 25.0", text)
        if n != 1:
            fail("cannot make the short scenario: no 'v0 = 80.0' line in hil/scenarios/dry.toml")
        self.scenario.write_text(text)


def need_python_can():
    try:
        import can  # noqa: F401
        import cantools  # noqa: F401
        import abs_can  # noqa: F401
    except ImportError as e:
        # a missing dependency is a defect of the machine's setup, never a skip
        fail("python-can / cantools / abs_can not in this Python (%s): run cmake/install-deps.sh (%s)"
             % (sys.executable, e))


def udp_queues(port=LCM_PORT):
    """[(rx_queue bytes, drops)] of this namespace's UDP sockets bound to port."""
    out = []
    for line in pathlib.Path("/proc/net/udp").read_text().splitlines()[1:]:
        w = line.split()
        if int(w[1].split(":")[1], 16) == port:
            out.append((int(w[4].split(":")[1], 16), int(w[-1])))
    return out


def wait_drained(timeout=30.0):
    """Waits until every socket on the LCM port has read its queue (three looks in a row)."""
    end, calm = time.time() + timeout, 0
    while time.time() < end:
        calm = calm + 1 if all(q == 0 for q, _ in udp_queues()) else 0
        if calm >= 3:
            return
        time.sleep(0.1)
    fail("the loggers did not read their queues within %.0f s: %r" % (timeout, udp_queues()))


def read_lcm_log(path):
    """ABS_CAN events of an LCM log as [(id, data)]."""
    data = pathlib.Path(path).read_bytes()
    frames, i = [], 0
    while i + 28 <= len(data):
        sync, _num, _ts, clen, dlen = struct.unpack(">IqqII", data[i:i + 28])
        if sync != 0xEDA1DA01:
            fail("%s: bad LCM log sync at byte %d" % (path, i))
        i += 28
        ch = data[i:i + clen].decode()
        i += clen
        if ch == "ABS_CAN":
            _fp, _ut, fid, dlc = struct.unpack(">qqib", data[i:i + 21])
            frames.append((fid, bytes(data[i + 21:i + 21 + dlc])))
        i += dlen
    return frames


def read_can_log(path):
    import can
    return [(m.arbitration_id, bytes(m.data)) for m in can.LogReader(str(path))]


def start_recorder(env, blf, asc, ready):
    """The project's python-can logger (abs_can.recorder, also the VM's) on the LCM bus, BLF and ASC."""
    return subprocess.Popen([env.py, "-m", "abs_can.recorder", "--interface", "abs-lcm", "--channel", "ABS_CAN",
                             str(blf), str(asc), str(ready)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)


class Recording:
    """A lockstep run of the short stop with python-can listening (inside the namespace)."""

    def __init__(self, env, extra_logger=True):
        self.blf = env.tmp / "run.blf"
        self.asc = env.tmp / "run.asc"
        self.candump = env.tmp / "run.log"
        self.lcmlog = env.tmp / "run.lcmlog"
        self.out = env.tmp / "out"
        ready = env.tmp / "client.ready"
        client = start_recorder(env, self.blf, self.asc, ready)
        # python-can's own logger, candump format (SIGINT ends it and closes the file)
        logger = None
        if extra_logger:
            logger = subprocess.Popen([env.py, "-m", "can.logger", "-i", "abs-lcm", "-c", "ABS_CAN",
                                       "-f", str(self.candump)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                      text=True)
        end = time.time() + 20
        while not ready.exists() or len(udp_queues()) < (2 if extra_logger else 1):
            if time.time() > end or client.poll() is not None:
                client.kill()
                if logger:
                    logger.kill()
                fail("the python-can clients did not start: %s" % (client.stdout.read() if client.poll() else ""))
            time.sleep(0.05)
        t0 = time.time()
        p = run([env.hil, "run", env.scenario, "--transport", "lcm", "--mode", "lockstep", "--out", self.out,
                 "--no-plots", "--quiet", "--no-netns", "--lcm-log", self.lcmlog, "--lcm-url", LCM_URL])
        self.hil_s = time.time() - t0
        self.hil_err = p.stdout + p.stderr
        wait_drained()
        self.drops = udp_queues()
        client.send_signal(signal.SIGTERM)
        if logger:
            logger.send_signal(signal.SIGINT)
        try:
            cout, _ = client.communicate(timeout=20)
            lout = logger.communicate(timeout=20)[0] if logger else ""
        except subprocess.TimeoutExpired:
            client.kill()
            if logger:
                logger.kill()
            fail("a python-can client did not stop")
        print(cout + lout)
        if p.returncode != 0:
            fail("abs-hil lockstep run failed (exit %d)" % p.returncode)
        if client.returncode != 0:
            fail("the python-can client failed (exit %d)" % client.returncode)
        if logger and logger.returncode not in (0, 130):
            fail("python -m can.logger failed (exit %d)" % logger.returncode)
        m = re.search(r"abs-bcu: stopped after (\d+) steps", self.hil_err)
        if not m:
            fail("abs-bcu's exit line is missing from the harness output")
        self.bcu_steps = int(m.group(1))
        print("lockstep run %.2f s wall, %d BCU steps; socket drops %r" % (self.hil_s, self.bcu_steps, self.drops))
        if any(d for _, d in self.drops):
            fail("a socket on the LCM port dropped datagrams: %r" % self.drops)


def counts(frames):
    c = {}
    for fid, _ in frames:
        c[fid] = c.get(fid, 0) + 1
    return c


# --- cases ---------------------------------------------------------------


def case_fingerprint(env):
    """The interface's can_frame_t fingerprint is lcm-gen's (from the C it generated)."""
    from abs_can import lcm_bus
    gen = list(env.build.rglob("abs_lcm_can_frame_t.c"))
    if not gen:
        fail("abs_lcm_can_frame_t.c (lcm-gen output) not found under %s" % env.build)
    m = re.search(r"hash = \(uint64_t\)0x([0-9a-fA-F]+)LL\s*\+ __int64_t_hash_recursive\(&cp\)\s*"
                  r"\+ __int32_t_hash_recursive\(&cp\)\s*\+ __int8_t_hash_recursive\(&cp\)\s*"
                  r"\+ __byte_hash_recursive\(&cp\)\s*;", gen[0].read_text())
    if not m:
        fail("%s: the generated hash is not of the expected form (primitive members only)" % gen[0])
    base = int(m.group(1), 16)
    want = ((base << 1) | (base >> 63)) & 0xFFFFFFFFFFFFFFFF
    if lcm_bus.FINGERPRINT != want:
        fail("fingerprint 0x%016x, lcm-gen's is 0x%016x" % (lcm_bus.FINGERPRINT, want))
    # encode/decode round trip of the payload layout (29 bytes: 8 + 8 + 4 + 1 + 8)
    pl = lcm_bus.encode_frame(0x100, b"\x01\x02\x03", 123456789)
    if len(pl) != 29 or lcm_bus.decode_frame(pl) != (123456789, 0x100, b"\x01\x02\x03"):
        fail("payload round trip: %r" % pl)
    if lcm_bus.decode_frame(b"\0" * 8 + pl[8:]) is not None:
        fail("a payload with a wrong fingerprint was accepted")
    print("fingerprint 0x%016x matches %s; payload layout round-trips" % (want, gen[0].name))


def decode_all(env, frames, what):
    import cantools
    from abs_can.replay import crc8
    db = cantools.database.load_file(str(env.dbc), strict=True)
    for i, (fid, data) in enumerate(frames):
        try:
            db.get_message_by_frame_id(fid).decode(data)
        except Exception as e:  # noqa: BLE001
            fail("%s frame %d (ID 0x%03X, %s): cantools cannot decode it: %s" % (what, i, fid, data.hex(), e))
        if data[0] != crc8(fid, data):
            fail("%s frame %d (ID 0x%03X, %s): CRC does not check" % (what, i, fid, data.hex()))
    print("%s: all %d frames decode with docs/abs.dbc and every CRC checks" % (what, len(frames)))


# the frames the BCU sends (BCU_CMD_A/B, BCU_STATUS, HIL_ACK); every other one is the plant's
BCU_SENT = frozenset({0x0A0, 0x0A1, 0x200, 0x7F1})


def is_subsequence(small, big):
    it = iter(big)
    return all(any(x == y for y in it) for x in small)


def case_lockstep_logs(env):
    """python-can logs a lockstep run to BLF, ASC and candump; all decode; counts = the harness's record and log."""
    import json
    r = Recording(env)
    rec = json.loads((r.out / "record.json").read_text())
    periods, commands = rec["periods"], rec["command_frames"]
    if periods != r.bcu_steps:
        fail("record.json: %d periods, abs-bcu stepped %d" % (periods, r.bcu_steps))
    # the harness's counts: one tick, RDU_SENSOR_A and EMAC_FB_0/1 per period (two braked wheels), its
    # command frames; one HIL_ACK per period plus the READY acks before the first tick
    want = {0x7F0: periods, 0x100: periods, 0x110: periods, 0x111: periods, 0x0A0: commands,
            0x180: (periods + 9) // 10, 0x200: (periods + 9) // 10}  # PILOT_DEMAND, BCU_STATUS: every 10 ms
    ref = read_lcm_log(r.lcmlog)
    logs = {}
    for path in (r.blf, r.asc, r.candump):
        frames = read_can_log(path)
        decode_all(env, frames, path.name)
        c = counts(frames)
        bad = {"%03X" % k: (c.get(k, 0), v) for k, v in want.items() if c.get(k, 0) != v}
        if bad:
            fail("%s: counts per ID differ from the harness's record.json (log, harness): %r" % (path.name, bad))
        if not periods <= c.get(0x7F1, 0) <= periods + 100:
            fail("%s: %d HIL_ACK for %d periods" % (path.name, c.get(0x7F1, 0), periods))
        if set(c) != {0x0A0, 0x100, 0x110, 0x111, 0x180, 0x200, 0x7F0, 0x7F1}:
            fail("%s: unexpected set of IDs %s" % (path.name, sorted("%03X" % k for k in c)))
        # the harness's LCM log (lcm-logger): the same frames in the same order, sender by sender;
        # lcm-logger (liblcm, a subscription queue) can lose frames of a lockstep run on a loaded host,
        # never add any or reorder one sender's. Two senders' frames have no order common to every
        # receiver of the multicast group: one run in twelve here, this log had a BCU's HIL_ACK before
        # the tick it answers, where the harness's log had the tick first.
        for who, bcu in (("the BCU", True), ("the plant", False)):
            mine = [f for f in ref if (f[0] in BCU_SENT) == bcu]
            theirs = [f for f in frames if (f[0] in BCU_SENT) == bcu]
            if not is_subsequence(mine, theirs):
                fail("%s: the harness's LCM log of %s's frames is not a subsequence of it" % (path.name, who))
        rc = counts(ref)
        print("%s: %d frames, %s; the harness's LCM log has %d of them%s" % (
            path.name, len(frames), ", ".join("%03X:%d" % (k, v) for k, v in sorted(c.items())), len(ref),
            "" if rc == c else " (lcm-logger lost %d: %s)" % (len(frames) - len(ref), ", ".join(
                "%03X:-%d" % (k, c[k] - rc.get(k, 0)) for k in sorted(c) if c[k] != rc.get(k, 0)))))
        logs[path.name] = frames
    # two python-can clients on one bus: the same frames, each sender's in the same order (two
    # senders' frames interleave as each receiver got them, above)
    names = list(logs)
    for n in names[1:]:
        for bcu in (True, False):
            if [f for f in logs[n] if (f[0] in BCU_SENT) == bcu] != \
                    [f for f in logs[names[0]] if (f[0] in BCU_SENT) == bcu]:
                fail("%s and %s differ in %s frames (two python-can clients on one bus)" % (
                    names[0], n, "the BCU's" if bcu else "the plant's"))
    print("BLF, ASC (one client) and candump (python -m can.logger) hold the same %d frames" % len(logs[names[0]]))


def case_player_into_bcu(env):
    """python -m can.player plays a run's plant-side frames into a fresh abs-bcu over LCM: same answers."""
    import can
    r = Recording(env, extra_logger=False)
    frames = list(can.LogReader(str(r.asc)))
    inputs = env.tmp / "plant_side.asc"
    from abs_can.recorder import PLANT_SIDE as ids_in  # what abs-bcu consumes
    ids_out = {0x0A0, 0x0A1, 0x200}
    with can.ASCWriter(str(inputs)) as w:
        for m in frames:
            if m.arbitration_id in ids_in:
                w.on_message_received(m)
    sent = [(m.arbitration_id, bytes(m.data)) for m in frames if m.arbitration_id in ids_in]
    answers = [(m.arbitration_id, bytes(m.data)) for m in frames if m.arbitration_id in ids_out]
    # a python-can client logs the live bus; then abs-bcu alone, fed by can.player
    live_blf, live_asc, ready = env.tmp / "live.blf", env.tmp / "live.asc", env.tmp / "live.ready"
    client = start_recorder(env, live_blf, live_asc, ready)
    bcu = None
    try:
        end = time.time() + 20
        while not ready.exists():
            if time.time() > end or client.poll() is not None:
                fail("the python-can client did not start")
            time.sleep(0.05)
        bcu = subprocess.Popen([env.build / "hil" / "bcu" / "abs-bcu", r.out / "bcu_params.toml", "--transport", "lcm",
                                "--mode", "lockstep", "--no-telemetry"], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
        while len(udp_queues()) < 2:
            if time.time() > end or bcu.poll() is not None:
                fail("abs-bcu did not start")
            time.sleep(0.05)
        time.sleep(0.3)  # past its self-test
        p = run([env.py, "-m", "can.player", "-i", "abs-lcm", "-c", "ABS_CAN", "--ignore-timestamps", "-g", "0", inputs], 120)
        if p.returncode != 0:
            fail("can.player failed (exit %d)" % p.returncode)
        wait_drained()
        drops = udp_queues()
    finally:
        for proc in (bcu, client):
            if proc is not None and proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
        bout = bcu.communicate(timeout=20)[0] if bcu else ""
        cout = client.communicate(timeout=20)[0]
        print(bout + cout)
    if any(d for _, d in drops):
        fail("datagrams dropped: %r" % drops)
    live = read_can_log(live_asc)
    got_in = [f for f in live if f[0] in ids_in]
    got_out = [f for f in live if f[0] in ids_out]
    if got_in != sent:
        fail("the client heard %d of can.player's %d frames (first difference at %s)" % (
            len(got_in), len(sent), next((i for i, (a, b) in enumerate(zip(got_in, sent)) if a != b), "the end")))
    m = re.search(r"abs-bcu: stopped after (\d+) steps", bout)
    if not m or int(m.group(1)) != r.bcu_steps:
        fail("abs-bcu fed by can.player stepped %s times, the run had %d periods" % (
            m.group(1) if m else "?", r.bcu_steps))
    if got_out != answers:
        fail("abs-bcu answered %d BCU_CMD/BCU_STATUS frames, the run recorded %d; first difference at %s" % (
            len(got_out), len(answers),
            next((i for i, (a, b) in enumerate(zip(got_out, answers)) if a != b), "the end")))
    print("can.player -> abs-lcm -> abs-bcu: %d frames in, %d steps, all %d BCU_CMD/BCU_STATUS frames "
          "identical to the run's" % (len(sent), r.bcu_steps, len(answers)))


class Result:
    def __init__(self, returncode, stdout, stderr):
        self.returncode, self.stdout, self.stderr = returncode, stdout, stderr


def replay(env, log, *extra):
    """abs-replay in this process (its main(), as the console script calls it): one import of python-can
    and cantools for all the replays of a case. The BCU's parameters: those the rig gives the scenario's."""
    return replay_argv([str(log), "--scenario", str(env.scenario), "--stepper", str(env.stepper)] +
                       [str(x) for x in extra])


def replay_params(env, log, params):
    """abs-replay with the BCU parameter file given (--params)."""
    return replay_argv([str(log), "--params", str(params), "--stepper", str(env.stepper)])


def replay_argv(argv):
    import contextlib
    import io
    from abs_can import replay as rp
    print("$ abs-replay " + " ".join(argv), flush=True)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = rp.main(argv)
        except SystemExit as e:  # argparse
            rc = e.code
    sys.stdout.write(out.getvalue())
    sys.stdout.write(err.getvalue())
    return Result(rc, out.getvalue(), err.getvalue())


def case_replay_exact(env):
    """The lockstep run's BLF, ASC and candump logs replay into a fresh firmware exactly."""
    r = Recording(env)
    for path in (r.blf, r.asc, r.candump):
        p = replay(env, path)
        if p.returncode != 0:
            fail("%s: abs-replay exit %d, expected 0 (exact match)" % (path.name, p.returncode))
        m = re.search(r"(\d+) periods \(HIL_TICK\), (\d+) recorded BCU frames compared", p.stdout)
        if not m or "MATCH" not in p.stdout:
            fail("%s: no match line in abs-replay's output" % path.name)
        periods, compared = int(m.group(1)), int(m.group(2))
        if periods != r.bcu_steps:
            fail("%s: %d periods replayed, abs-bcu stepped %d" % (path.name, periods, r.bcu_steps))
        rec = counts(read_can_log(path))
        bcu_frames = rec.get(0x0A0, 0) + rec.get(0x0A1, 0) + rec.get(0x200, 0)
        if compared != bcu_frames or compared == 0:
            fail("%s: %d BCU frames compared, the log has %d" % (path.name, compared, bcu_frames))
        print("%s: %d periods, %d BCU frames, exact" % (path.name, periods, compared))
    # a "foreign" log: the same run without the harness's HIL_TICK / HIL_ACK (what a real bus would
    # carry); cut at each RDU_SENSOR_A, the last sensor frame of a period, it replays exactly as well
    import can
    foreign = env.tmp / "foreign.asc"
    with can.ASCWriter(str(foreign)) as w:
        for m in can.LogReader(str(r.asc)):
            if m.arbitration_id not in (0x7F0, 0x7F1):
                w.on_message_received(m)
    p = replay(env, foreign)
    m = re.search(r"(\d+) periods \(no HIL_TICK: cut at RDU_SENSOR_A\)", p.stdout)
    if p.returncode != 0 or not m or int(m.group(1)) != r.bcu_steps:
        fail("the log without HIL frames: exit %d, %s periods (expected 0 and %d)" % (
            p.returncode, m.group(1) if m else "?", r.bcu_steps))
    print("foreign.asc (no HIL_TICK/HIL_ACK): %s periods cut at RDU_SENSOR_A, exact" % m.group(1))
    # the same BLF with 64 bytes in its middle overwritten (inside a compressed container): exit 2
    data = bytearray(r.blf.read_bytes())
    mid = len(data) // 2
    data[mid:mid + 64] = bytes((b ^ 0x5A) for b in data[mid:mid + 64])
    broken = env.tmp / "broken.blf"
    broken.write_bytes(bytes(data))
    p = replay(env, broken)
    if p.returncode != 2 or "broken.blf" not in p.stderr:
        fail("a BLF damaged in its middle: exit %d, expected 2 naming the file" % p.returncode)
    print("broken.blf (64 bytes damaged at %d of %d): exit 2" % (mid, len(data)))


def first_cmd_difference(a_csv, b_csv):
    """First trace row (period) where the EMAC-held commands (cmd*) differ."""
    a = a_csv.read_text().splitlines()
    b = b_csv.read_text().splitlines()
    head = a[0].split(",")
    cols = [i for i, h in enumerate(head) if re.fullmatch(r"cmd\d", h)]
    for k, (ra, rb) in enumerate(zip(a[1:], b[1:])):
        fa, fb = ra.split(","), rb.split(",")
        if any(fa[i] != fb[i] for i in cols):
            return k
    return None


def case_replay_changed_gain(env):
    """A replay with a changed gain diverges at the period where abs-sim's command first changes."""
    r = Recording(env, extra_logger=False)
    key, value = "handover_speed_mps", "12"
    # the oracle: abs-sim with and without the change, the first period whose held command differs
    changed = env.tmp / "changed.toml"
    text = env.scenario.read_text()
    text, n = re.subn(r"(?m)^\[controller\]\n", "[controller]\n%s = %s\n" % (key, value), text)
    if n != 1:
        fail("no [controller] table in the short scenario")
    changed.write_text(text)
    for sc, csv in ((env.scenario, env.tmp / "a.csv"), (changed, env.tmp / "b.csv")):
        p = run([env.sim, sc, "--trace", csv, "--quiet"], 120)
        if p.returncode not in (0, 1):
            fail("abs-sim failed on %s" % sc)
    k_sim = first_cmd_difference(env.tmp / "a.csv", env.tmp / "b.csv")
    if k_sim is None:
        fail("%s = %s does not change abs-sim's commands: not a test of the replay" % (key, value))
    p = replay(env, r.blf, "--set", "%s=%s" % (key, value))
    if p.returncode != 1:
        fail("abs-replay with %s=%s exit %d, expected 1 (divergence)" % (key, value, p.returncode))
    m = re.search(r"first divergence at period (\d+)", p.stdout)
    if not m:
        fail("no 'first divergence at period' in the report")
    k = int(m.group(1))
    if k != k_sim:
        fail("replay diverges at period %d, abs-sim's held command first changes at period %d" % (k, k_sim))
    if "largest difference per signal" not in p.stdout or not re.search(r"BCU_CMD_A\s+MotorSpeed0", p.stdout):
        fail("the report lacks the largest difference per signal")
    # without the change, from the parameter file the run was made with (abs-hil's
    # OUT/bcu_params.toml, what abs-bcu was started with), it matches
    p = replay_params(env, r.blf, r.out / "bcu_params.toml")
    if p.returncode != 0:
        fail("%s with --params %s: abs-replay exit %d, expected 0" % (r.blf.name, r.out / "bcu_params.toml",
                                                                     p.returncode))
    # the unchanged replay of the same log still matches (the divergence is the gain's)
    p = replay(env, r.blf)
    if p.returncode != 0:
        fail("the same log without the change: exit %d" % p.returncode)
    print("%s=%s: divergence reported at period %d, where abs-sim's command first changes" % (key, value, k))


def case_replay_bad_input(env):
    """Corrupt, unknown, missing or foreign-less logs exit 2 with the file named."""
    import can
    bad = []
    garbage = env.tmp / "corrupt.blf"
    garbage.write_bytes(b"LOGG" + os.urandom(200))
    bad.append((garbage, "corrupt BLF"))
    notblf = env.tmp / "text.blf"
    notblf.write_text("this is not a BLF file\n" * 20)
    bad.append((notblf, "text named .blf"))
    unknown = env.tmp / "run.xyz"
    unknown.write_text("(1.0) vcan0 100#00\n")
    bad.append((unknown, "unknown format"))
    cd = env.tmp / "broken.log"
    cd.write_text("(1700000000.000000) vcan0 100#0011223344556677\n(1700000000.000100) vcan0 10Z#zz\n")
    bad.append((cd, "malformed candump line"))
    bad.append((env.tmp / "missing.blf", "missing file"))
    empty = env.tmp / "other.asc"
    with can.ASCWriter(str(empty)) as w:
        for i in range(10):
            w.on_message_received(can.Message(arbitration_id=0x321, data=b"\x01\x02", is_extended_id=False,
                                              timestamp=1.0 + i * 0.001))
    bad.append((empty, "no BCU input"))
    for path, what in bad:
        p = replay(env, path)
        if p.returncode != 2:
            fail("%s (%s): exit %d, expected 2" % (path.name, what, p.returncode))
        if path.name not in p.stderr or "abs-replay: error:" not in p.stderr:
            fail("%s (%s): the error does not name the file: %r" % (path.name, what, p.stderr))
        if "Traceback" in p.stderr:
            fail("%s (%s): a traceback instead of a message" % (path.name, what))
        print("%s (%s): exit 2: %s" % (path.name, what, p.stderr.strip()))
    # a gain out of its range through --set: exit 2 naming it
    from abs_can.replay import tick_frame
    tiny = env.tmp / "tiny.log"
    tiny.write_text("(1.000000) vcan0 100#0000000000000000\n(1.000100) vcan0 7F0#%s\n" % tick_frame(0, 0).hex())
    p = replay(env, tiny, "--set", "c1=-5")
    if p.returncode != 2 or "--set c1" not in p.stderr:
        fail("--set c1=-5: exit %d, expected 2 naming --set c1: %r" % (p.returncode, p.stderr))
    p = replay(env, tiny)
    if p.returncode not in (0, 1):
        fail("tiny.log without the bad --set: exit %d, expected a comparison (0 or 1)" % p.returncode)
    print("--set c1=-5: exit 2 naming --set c1; the same log without it replays (exit %d)" % p.returncode)


def case_recorder_plant_side(env):
    """abs_can.recorder on python-can's in-process virtual bus: every frame into BLF and ASC,
    the plant-side frames of the first N periods into the plant ASC, what was sent before
    SIGTERM still logged after it."""
    import threading
    import can
    from abs_can import recorder
    chan = "abs-recorder-%d" % os.getpid()
    rx = can.Bus(interface="virtual", channel=chan, receive_own_messages=False)
    tx = can.Bus(interface="virtual", channel=chan)
    blf, asc, plant, ready = (env.tmp / n for n in ("v.blf", "v.asc", "v-plant.asc", "v.ready"))
    period = [0x100, 0x110, 0x0A0, 0x200, 0x7F0]  # sensor, feedback, command, status, tick
    sent = []

    def sender():
        end = time.time() + 10
        while not ready.exists() and time.time() < end:
            time.sleep(0.01)
        for k in range(5):
            for i in period:
                m = can.Message(arbitration_id=i, data=bytes([k, i & 0xFF]), is_extended_id=False)
                tx.send(m)
                sent.append((i, bytes(m.data)))
        os.kill(os.getpid(), signal.SIGTERM)  # record() drains, then stops

    th = threading.Thread(target=sender)
    th.start()
    res = recorder.record(rx, str(blf), str(asc), str(ready), str(plant), periods=2, recv_timeout=0.2)
    th.join()
    rx.shutdown()
    tx.shutdown()
    if res["frames"] != len(sent):
        fail("recorder counted %d frames, %d were sent" % (res["frames"], len(sent)))
    for path in (blf, asc):
        got = [(m.arbitration_id, bytes(m.data)) for m in can.LogReader(str(path))]
        if got != sent:
            fail("%s: %d frames, not the %d sent in order" % (path.name, len(got), len(sent)))
    want = [f for f in sent[:2 * len(period)] if f[0] in recorder.PLANT_SIDE]
    got = [(m.arbitration_id, bytes(m.data)) for m in can.LogReader(str(plant))]
    if got != want:
        fail("plant ASC: %r, expected the plant-side frames of 2 periods %r" % (got, want))
    if "python-can" not in ready.read_text():
        fail("READY does not name python-can: %r" % ready.read_text())
    print("recorder: %d frames in BLF and ASC, %d plant-side frames of 2 periods" % (len(sent), len(want)))


CASES = {
    "fingerprint": (case_fingerprint, False),
    "recorder_plant_side": (case_recorder_plant_side, False),
    "lockstep_logs": (case_lockstep_logs, True),
    "player_into_bcu": (case_player_into_bcu, True),
    "replay_exact": (case_replay_exact, True),
    "replay_changed_gain": (case_replay_changed_gain, True),
    "replay_bad_input": (case_replay_bad_input, False),
}


def prepare(case):
    need_python_can()
    if CASES[case][1]:  # a case with a bus: in a network namespace of its own
        reexec_inside(NETNS_MARK)


if __name__ == "__main__":
    sys.exit(case_main({name: fn for name, (fn, _) in CASES.items()}, Env, prepare))
