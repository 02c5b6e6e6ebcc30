"""abs-replay: a recorded bus log replayed into a fresh host build of the firmware.

    abs-replay LOG [--params BCU.toml | --scenario S.toml] [--algorithm NAME] [--set KEY=VALUE]...
               [--stepper PATH] [--dbc PATH] [--max-report N]

LOG is a candump log (.log), BLF (.blf) or ASC (.asc), read through python-can's
can.LogReader. The frames the BCU receives (RDU_SENSOR_A/B, EMAC_FB_0..3,
PILOT_DEMAND, HIL_TICK) go, in log order, to abs-replay-bcu (hil/bcu/), which is
abs-bcu's period loop without a clock: every HIL_TICK is one period. Its
BCU_CMD_A/B and BCU_STATUS frames of each period are compared with the ones
recorded after that period's tick (and before the next). A repeated tick (the
lockstep plant's re-send) is not stepped again, and what the BCU re-sent after
it is not compared. A log without any HIL_TICK (a real BCU's bus) is cut into
periods at each RDU_SENSOR_A, the last sensor frame of a plant period.

The firmware's parameters come from a BCU parameter file (docs/bcu-params.md):
--params, the one the run was made with (abs-hil leaves it in OUT/bcu_params.toml),
or the one the rig gives the BCU of --scenario (abs-plant --write-bcu-params;
default hil/scenarios/dry.toml of this checkout); --set KEY=VALUE overrides one
tuning key of its [gains].

Exit status: 0 every period's frames identical, 1 a divergence (the first one
and the largest difference per signal are reported), 2 bad input (unreadable or
corrupt log, unknown format, no BCU input in it, bad parameter file, scenario or option).
"""

import argparse
import os
import pathlib
import subprocess
import sys
import tempfile

import can

ID_CMD_A, ID_CMD_B, ID_RDU_A, ID_RDU_B = 0x0A0, 0x0A1, 0x100, 0x101
ID_FB = (0x110, 0x111, 0x112, 0x113)
ID_DEMAND, ID_STATUS, ID_TICK, ID_ACK = 0x180, 0x200, 0x7F0, 0x7F1
BCU_INPUTS = {ID_RDU_A, ID_RDU_B, ID_DEMAND, ID_TICK, *ID_FB}
BCU_OUTPUTS = {ID_CMD_A, ID_CMD_B, ID_STATUS}
E2E = ("CRC", "Counter")  # differ whenever anything does: not listed as signals
NAMES = {ID_CMD_A: "BCU_CMD_A", ID_CMD_B: "BCU_CMD_B", ID_STATUS: "BCU_STATUS"}

SRC = pathlib.Path(__file__).resolve().parents[4]  # hil/python/abs_can/abs_can -> the checkout


class BadInput(Exception):
    pass


def crc8(fid, body):
    """CRC-8 SAE J1850 of docs/messages.md: over ID low, ID high, bytes 1..DLC-1."""
    crc = 0xFF
    for x in bytes([fid & 0xFF, (fid >> 8) & 0xFF]) + bytes(body[1:]):
        crc ^= x
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def tick_frame(seq, counter):
    body = bytearray([0, counter & 0xF, seq & 0xFF, (seq >> 8) & 0xFF])
    body[0] = crc8(ID_TICK, body)
    return bytes(body)


def read_log(path):
    """[(id, data)] of the log's classic data frames, in order."""
    p = pathlib.Path(path)
    if not p.is_file():
        raise BadInput("%s: no such file" % path)
    try:
        reader = can.LogReader(str(p))
    except ValueError as e:
        raise BadInput("%s: %s (readable: .log candump, .blf, .asc)" % (path, e)) from None
    except Exception as e:  # noqa: BLE001 - a reader that cannot open it
        raise BadInput("%s: cannot open as a bus log: %s" % (path, e)) from None
    frames = []
    try:
        with reader:
            for m in reader:
                if m.is_error_frame or m.is_remote_frame or m.is_extended_id or m.is_fd:
                    continue
                frames.append((m.arbitration_id, bytes(m.data)))
    except Exception as e:  # noqa: BLE001 - corrupt contents, from whichever reader
        raise BadInput("%s: corrupt or unreadable log after %d frames: %s: %s"
                       % (path, len(frames), type(e).__name__, e)) from None
    return frames


def find_stepper(explicit):
    if explicit:
        return pathlib.Path(explicit)
    env = os.environ.get("ABS_REPLAY_BCU")
    if env:
        return pathlib.Path(env)
    for preset in ("release", "host"):
        c = SRC / "build" / preset / "hil" / "bcu" / "abs-replay-bcu"
        if c.is_file():
            return c
    raise BadInput("abs-replay-bcu not found in build/release or build/host; build it "
                   "(cmake --build --preset release --target abs-replay-bcu) or pass --stepper")


def bcu_params_of(stepper, scenario, algorithm, tmpdir):
    """The BCU parameter file the rig gives the scenario's BCU, written by the
    abs-plant of the stepper's build tree (or $ABS_PLANT)."""
    plant = pathlib.Path(os.environ.get("ABS_PLANT") or stepper.parent.parent / "plant" / "abs-plant")
    if not plant.is_file():
        raise BadInput("%s not found: --scenario needs the build's abs-plant (or pass --params)" % plant)
    out = pathlib.Path(tmpdir) / "bcu_params.toml"
    cmd = [str(plant), str(scenario), "--write-bcu-params", str(out)] + (["--algorithm", algorithm] if algorithm else [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise BadInput((p.stderr.strip() or "abs-plant --write-bcu-params failed") + " (exit %d)" % p.returncode)
    return out


def run_stepper(stepper, params, algorithm, sets, frames):
    cmd = [str(stepper), str(params)]
    if algorithm:
        cmd += ["--algorithm", algorithm]
    for s in sets:
        cmd += ["--set", s]
    text = "".join("%X %d %s\n" % (fid, len(d), d.hex()) for fid, d in frames)
    p = subprocess.run(cmd, input=text, capture_output=True, text=True)
    if p.returncode != 0:
        raise BadInput((p.stderr.strip() or "abs-replay-bcu failed") + " (exit %d)" % p.returncode)
    return p.stdout.splitlines(), p.stderr.strip()


def parse_steps(lines):
    """One entry per tick fed: ("STEP", seq, [(id, data)]) or (kind, seq, None)."""
    out = []
    for line in lines:
        w = line.split()
        if w[0] == "STEP":
            out.append(["STEP", int(w[1]), []])
        elif w[0] == "F":
            out[-1][2].append((int(w[1], 16), bytes.fromhex(w[3]) if len(w) > 3 else b""))
        elif w[0] in ("REPEAT", "OLD"):
            out.append([w[0], int(w[1]), None])
        elif w[0] == "BAD":
            out.append(["BAD", None, None])
    return out


def recorded_periods(frames, synthetic_ticks):
    """(inputs to feed, [[(id, data)] recorded per tick fed], BCU frames before the first tick)."""
    feed, per_tick, before = [], [], 0
    counter = 0
    seq = 0
    for fid, d in frames:
        if fid in BCU_INPUTS:
            feed.append((fid, d))
            if fid == ID_TICK:
                per_tick.append([])
            elif synthetic_ticks and fid == ID_RDU_A:
                feed.append((ID_TICK, tick_frame(seq, counter)))
                per_tick.append([])
                seq = (seq + 1) & 0xFFFF
                counter = (counter + 1) & 0xF
        elif fid in BCU_OUTPUTS:
            if per_tick:
                per_tick[-1].append((fid, d))
            else:
                before += 1
    return feed, per_tick, before


def fmt(frames):
    return " ".join("%s#%s" % (NAMES.get(fid, "%03X" % fid), d.hex()) for fid, d in frames) or "(none)"


def decode(db, fid, data):
    try:
        return db.get_message_by_frame_id(fid).decode(data, decode_choices=False, scaling=True)
    except Exception:  # noqa: BLE001 - a frame the DBC cannot decode: compare raw only
        return None


def compare(periods, db, max_report):
    """periods: [(period index, seq, recorded, replayed)]. Returns (first divergence or None, report lines)."""
    first = None
    worst = {}     # (message, signal) -> (abs diff, period, recorded value, replayed value)
    missing = {}   # message -> [recorded only, replayed only]
    diverging = 0
    for k, seq, rec, rep in periods:
        if rec == rep:
            continue
        diverging += 1
        if first is None:
            first = (k, seq, rec, rep)
        for fid in sorted({f for f, _ in rec} | {f for f, _ in rep}):
            a = [d for f, d in rec if f == fid]
            b = [d for f, d in rep if f == fid]
            n = missing.setdefault(NAMES.get(fid, hex(fid)), [0, 0])
            if len(a) > len(b):
                n[0] += len(a) - len(b)
            elif len(b) > len(a):
                n[1] += len(b) - len(a)
            for da, dbb in zip(a, b):
                sa, sb = decode(db, fid, da), decode(db, fid, dbb)
                if sa is None or sb is None:
                    continue
                for sig in sa:
                    if sig in E2E or sig not in sb:
                        continue
                    diff = abs(float(sa[sig]) - float(sb[sig]))
                    key = (NAMES.get(fid, hex(fid)), sig)
                    if diff > worst.get(key, (0.0,))[0]:
                        worst[key] = (diff, k, sa[sig], sb[sig])
    lines = []
    if first is not None:
        k, seq, rec, rep = first
        lines.append("first divergence at period %d (HIL_TICK seq %s):" % (k, seq))
        lines.append("  recorded: %s" % fmt(rec))
        lines.append("  replayed: %s" % fmt(rep))
        lines.append("%d of %d periods differ" % (diverging, len(periods)))
        if worst:
            lines.append("largest difference per signal (physical units, DBC scaling):")
            items = sorted(worst.items(), key=lambda kv: (kv[0][0], kv[0][1]))
            for (msg, sig), (diff, kk, va, vb) in items[:max_report]:
                lines.append("  %-10s %-14s %12g at period %d (recorded %g, replayed %g)" % (msg, sig, diff, kk, va, vb))
        for msg, (ro, po) in sorted(missing.items()):
            if ro or po:
                lines.append("  %-10s frames only in the log: %d, only in the replay: %d" % (msg, ro, po))
    return first, lines


def main(argv=None):
    ap = argparse.ArgumentParser(prog="abs-replay", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log", help="candump .log, .blf or .asc")
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--params", help="the BCU parameter file the log was recorded with (OUT/bcu_params.toml)")
    src.add_argument("--scenario", help="the scenario the log was recorded with: its BCU's parameter file "
                     "(default hil/scenarios/dry.toml)")
    ap.add_argument("--algorithm", help="control law, instead of the parameter file's")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override one tuning key of the parameter file's [gains] in the replaying firmware")
    ap.add_argument("--stepper", help="abs-replay-bcu to use (default: build/release, then build/host)")
    ap.add_argument("--dbc", default=str(SRC / "docs" / "abs.dbc"))
    ap.add_argument("--max-report", type=int, default=40, help="signals listed in a divergence report")
    a = ap.parse_args(argv)
    try:
        import cantools
        frames = read_log(a.log)
        if a.params is None and a.scenario is None:
            a.scenario = str(SRC / "hil" / "scenarios" / "dry.toml")
        given = a.params or a.scenario
        if not pathlib.Path(given).is_file():
            raise BadInput("%s: no such %s file" % (given, "parameter" if a.params else "scenario"))
        try:
            db = cantools.database.load_file(a.dbc, strict=True)
        except Exception as e:  # noqa: BLE001
            raise BadInput("%s: cannot load the DBC: %s" % (a.dbc, e)) from None
        has_ticks = any(fid == ID_TICK for fid, _ in frames)
        feed, per_tick, before = recorded_periods(frames, not has_ticks)
        if not any(fid != ID_TICK for fid, _ in feed) or not per_tick:
            raise BadInput("%s: no frames the BCU receives (RDU_SENSOR, EMAC_FB, PILOT_DEMAND, HIL_TICK) in %d frames"
                           % (a.log, len(frames)))
        stepper = find_stepper(a.stepper)
        with tempfile.TemporaryDirectory(prefix="abs-replay-") as tmp:
            params = a.params or bcu_params_of(stepper, a.scenario, a.algorithm, tmp)
            lines, stderr = run_stepper(stepper, params, a.algorithm, a.set, feed)
        steps = parse_steps(lines)
    except BadInput as e:
        print("abs-replay: error: %s" % e, file=sys.stderr)
        return 2
    if len(steps) != len(per_tick):
        print("abs-replay: error: the stepper answered %d of %d ticks" % (len(steps), len(per_tick)), file=sys.stderr)
        return 2
    periods = []
    ignored = 0
    for (kind, seq, rep), rec in zip(steps, per_tick):
        if kind == "STEP":
            periods.append((len(periods), seq, rec, rep))
        else:
            ignored += len(rec)
    n_rec = sum(len(p[2]) for p in periods)
    print("abs-replay: %s: %d frames, %d periods (%s), %d recorded BCU frames compared%s" % (
        a.log, len(frames), len(periods), "HIL_TICK" if has_ticks else "no HIL_TICK: cut at RDU_SENSOR_A",
        n_rec, ", %d after repeated ticks not compared" % ignored if ignored else ""))
    if before:
        print("abs-replay: %d BCU frames before the first period, not compared" % before)
    print("abs-replay: scenario %s%s; %s" % (a.scenario, "".join(" --set " + s for s in a.set), stderr))
    first, report = compare(periods, db, a.max_report)
    if first is None:
        print("abs-replay: MATCH: every period's BCU_CMD and BCU_STATUS frames are identical")
        return 0
    print("abs-replay: DIVERGENCE")
    for line in report:
        print("  " + line)
    return 1


if __name__ == "__main__":
    sys.exit(main())
