#!/usr/bin/env python3
"""Check that docs/abs.dbc describes what firmware/include/abs/messages.h implements.

(plus the harness-only HIL_TICK / HIL_ACK of hal/common/include/hal_common/hil_frames.h)

Checks, for every message of the set:
  * it exists in the DBC with the ID and DLC of the ABS_ID_* / ABS_DLC_* macros
    (parsed from messages.h, not copied here), and no other message does;
  * its signals sit at the documented bit positions, with Intel byte order,
    the documented signedness, and the factor and valid range given in the
    "Resolutions" comment block of messages.h;
and then encodes EMAC_FB_1 with cantools, computes the CRC byte over the
DBC-described frame with an independent CRC-8 SAE J1850, and compares the
frame with the golden bytes asserted by tests/unit/test_messages.cpp
(Messages.GoldenEmacFb1Frame).

Usage: check_dbc.py [--dbc docs/abs.dbc] [--header firmware/include/abs/messages.h]
Exit status 0 when everything matches, 1 otherwise.
"""

import argparse
import math
import pathlib
import re
import sys

import cantools

REPO = pathlib.Path(__file__).resolve().parents[2]

# Layout of docs/messages.md: message -> (ID macro, ID offset, DLC macro, signals).
# A signal is (name, start bit, length, signed, quantity); quantity None means a
# raw integer with factor 1, offset 0 and range 0 .. 2^length - 1.
E2E = [("CRC", 0, 8, False, None), ("Counter", 8, 4, False, None)]


def _rdu(w0, w1):
    return E2E + [
        ("WeightOnWheels", 12, 1, False, None),
        ("WheelSpeed%dInvalid" % w0, 13, 1, False, None),
        ("WheelSpeed%dInvalid" % w1, 14, 1, False, None),
        ("GroundSpeedInvalid", 15, 1, False, None),
        ("WheelSpeed%d" % w0, 16, 16, False, "wheel speed"),
        ("WheelSpeed%d" % w1, 32, 16, False, "wheel speed"),
        ("GroundSpeed", 48, 16, False, "ground speed"),
    ]


def _cmd(e0, e1):
    return E2E + [
        ("Echo", 12, 4, False, None),
        ("MotorSpeed%d" % e0, 16, 16, True, "motor speed"),
        ("MotorSpeed%d" % e1, 32, 16, True, "motor speed"),
        ("Stamp", 48, 8, False, None),
    ]


EMAC_FB = E2E + [
    ("EmacFault", 12, 1, False, None),
    ("EmacSaturated", 13, 1, False, None),
    ("Pressure", 16, 16, False, "pressure"),
    ("CmdStamp", 32, 8, False, None),
]

LAYOUT = {
    "BCU_CMD_A": ("ABS_ID_BCU_CMD_A", 0, "ABS_DLC_BCU_CMD", _cmd(0, 1)),
    "BCU_CMD_B": ("ABS_ID_BCU_CMD_B", 0, "ABS_DLC_BCU_CMD", _cmd(2, 3)),
    "RDU_SENSOR_A": ("ABS_ID_RDU_SENSOR_A", 0, "ABS_DLC_RDU_SENSOR", _rdu(0, 1)),
    "RDU_SENSOR_B": ("ABS_ID_RDU_SENSOR_B", 0, "ABS_DLC_RDU_SENSOR", _rdu(2, 3)),
    "EMAC_FB_0": ("ABS_ID_EMAC_FB_BASE", 0, "ABS_DLC_EMAC_FB", EMAC_FB),
    "EMAC_FB_1": ("ABS_ID_EMAC_FB_BASE", 1, "ABS_DLC_EMAC_FB", EMAC_FB),
    "EMAC_FB_2": ("ABS_ID_EMAC_FB_BASE", 2, "ABS_DLC_EMAC_FB", EMAC_FB),
    "EMAC_FB_3": ("ABS_ID_EMAC_FB_BASE", 3, "ABS_DLC_EMAC_FB", EMAC_FB),
    "PILOT_DEMAND": ("ABS_ID_PILOT_DEMAND", 0, "ABS_DLC_PILOT_DEMAND", E2E + [
        ("Parking", 12, 1, False, None),
        ("EchoValid", 13, 1, False, None),
        ("Demand", 16, 16, False, "pressure"),
        ("CmdEcho", 32, 8, False, None),
    ]),
    "BCU_STATUS": ("ABS_ID_BCU_STATUS", 0, "ABS_DLC_BCU_STATUS", E2E + [
        ("FollowPedal0", 12, 1, False, None),
        ("FollowPedal1", 13, 1, False, None),
        ("FollowPedal2", 14, 1, False, None),
        ("FollowPedal3", 15, 1, False, None),
        ("StatusWord", 16, 16, False, None),
        ("FaultWord", 32, 16, False, None),
        ("WheelModes", 48, 8, False, None),
        ("BusErrors", 56, 8, False, None),
    ]),
}

# Harness-only frames of the HIL rig (docs/messages.md "Harness-only frames"),
# IDs and DLCs from hal/common/include/hal_common/hil_frames.h.
HARNESS_LAYOUT = {
    "HIL_TICK": ("ABS_ID_HIL_TICK", 0, "ABS_DLC_HIL_TICK", E2E + [
        ("Seq", 16, 16, False, None),
    ]),
    "HIL_ACK": ("ABS_ID_HIL_ACK", 0, "ABS_DLC_HIL_ACK", E2E + [
        ("Ready", 12, 1, False, None),
        ("Stale", 13, 1, False, None),
        ("Seq", 16, 16, False, None),
        ("Frames", 32, 8, False, None),
        ("DeadlineMisses", 48, 16, False, None),
    ]),
}

UNIT_SCALE = {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "rad/s": 1.0, "m/s": 1.0}


def parse_macros(text):
    """#define ABS_ID_* / ABS_DLC_* / ABS_MAX_WHEELS -> int."""
    macros = {}
    for m in re.finditer(r"^\s*#define\s+(ABS_(?:ID|DLC)_\w+|ABS_MAX_WHEELS)\s+(0[xX][0-9A-Fa-f]+|\d+)[uUlL]*\b",
                         text, re.MULTILINE):
        macros[m.group(1)] = int(m.group(2), 0)
    return macros


def parse_resolutions(text):
    """The 'Resolutions' comment block -> {quantity: (signed, factor, unit, lo, hi)}."""
    res = {}
    pat = re.compile(r"^\s*\*\s+(wheel speed|ground speed|pressure|motor speed)\s+(u?int16)\s*\*\s*"
                     r"([0-9.eE+-]+)\s*(\S+)\s+valid\s+([+-]?[0-9.]+)\s*\.\.\s*([+-]?[0-9.]+)\s*(\S+)",
                     re.MULTILINE)
    for m in pat.finditer(text):
        quantity, ctype, factor, unit, lo, hi, range_unit = m.groups()
        if unit not in UNIT_SCALE or range_unit not in UNIT_SCALE:
            raise ValueError("unknown unit in messages.h: %r" % m.group(0))
        k = UNIT_SCALE[range_unit] / UNIT_SCALE[unit]
        res[quantity] = (ctype == "int16", float(factor), unit, float(lo) * k, float(hi) * k)
    return res


def crc8_j1850(data):
    crc = 0xFF
    for b in data:
        crc ^= b & 0xFF
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def close(a, b):
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dbc", default=str(REPO / "docs" / "abs.dbc"))
    ap.add_argument("--header", default=str(REPO / "firmware" / "include" / "abs" / "messages.h"))
    ap.add_argument("--harness-header", default=str(REPO / "hal" / "common" / "include" / "hal_common" / "hil_frames.h"),
                    help="header defining the harness-only IDs (absent: harness frames not allowed)")
    args = ap.parse_args()

    errors = []

    def check(cond, what):
        if not cond:
            errors.append(what)

    header = pathlib.Path(args.header).read_text()
    macros = parse_macros(header)
    db = cantools.database.load_file(args.dbc, strict=True)
    layout = dict(LAYOUT)
    harness = pathlib.Path(args.harness_header)
    check(harness.exists(), "%s: no such harness header (its messages would go unchecked)" % harness)
    if harness.exists():
        hmacros = parse_macros(harness.read_text())
        clash = sorted(set(hmacros) & set(macros))
        check(not clash, "harness header redefines %s" % clash)
        macros.update(hmacros)
        layout.update(HARNESS_LAYOUT)
        for name in HARNESS_LAYOUT:
            try:
                check("HARNESS ONLY" in (db.get_message_by_name(name).comment or ""),
                      "%s: DBC comment must mark it HARNESS ONLY" % name)
            except KeyError:
                errors.append("%s: a harness message missing from the DBC" % name)
    resolutions = parse_resolutions(header)
    for q in ("wheel speed", "ground speed", "pressure", "motor speed"):
        check(q in resolutions, "messages.h: no resolution line for %r" % q)

    check(crc8_j1850(b"123456789") == 0x4B, "python CRC-8 J1850 fails its check value")
    check(sorted(m.name for m in db.messages) == sorted(layout),
          "message set differs: DBC %s, expected %s" % (sorted(m.name for m in db.messages), sorted(layout)))
    check(macros.get("ABS_MAX_WHEELS") == 4, "ABS_MAX_WHEELS is not 4 (EMAC_FB_0..3 assumed)")

    for name, (id_macro, id_offset, dlc_macro, signals) in layout.items():
        try:
            msg = db.get_message_by_name(name)
        except KeyError:
            continue  # already reported as a message-set difference
        if id_macro not in macros or dlc_macro not in macros:
            errors.append("%s: %s or %s not found in messages.h" % (name, id_macro, dlc_macro))
            continue
        check(msg.frame_id == macros[id_macro] + id_offset,
              "%s: ID 0x%03X, messages.h says 0x%03X" % (name, msg.frame_id, macros[id_macro] + id_offset))
        check(not msg.is_extended_frame, "%s: extended frame" % name)
        check(msg.length == macros[dlc_macro],
              "%s: DLC %d, messages.h says %d" % (name, msg.length, macros[dlc_macro]))
        check(sorted(s.name for s in msg.signals) == sorted(s[0] for s in signals),
              "%s: signals %s, expected %s" % (name, sorted(s.name for s in msg.signals), sorted(s[0] for s in signals)))
        for sig_name, start, length, signed, quantity in signals:
            try:
                s = msg.get_signal_by_name(sig_name)
            except KeyError:
                continue  # already reported: the signal sets of the message differ (checked above)
            where = "%s.%s" % (name, sig_name)
            check(s.byte_order == "little_endian", where + ": not Intel byte order")
            check((s.start, s.length) == (start, length),
                  "%s: bits %d|%d, expected %d|%d" % (where, s.start, s.length, start, length))
            check(s.offset == 0, where + ": offset %r" % s.offset)
            if quantity is None:
                check(not s.is_signed and s.scale == 1, where + ": expected an unsigned raw integer")
                check(s.minimum == 0 and s.maximum == (1 << length) - 1,
                      "%s: range [%r, %r], expected [0, %d]" % (where, s.minimum, s.maximum, (1 << length) - 1))
                continue
            if quantity not in resolutions:
                continue
            h_signed, factor, unit, lo, hi = resolutions[quantity]
            check(s.is_signed == signed == h_signed,
                  "%s: signed=%s, layout %s, messages.h %s" % (where, s.is_signed, signed, h_signed))
            check(close(s.scale, factor), "%s: factor %r, messages.h says %r" % (where, s.scale, factor))
            check(s.unit == unit, "%s: unit %r, messages.h says %r" % (where, s.unit, unit))
            check(s.minimum is not None and close(s.minimum, lo) and s.maximum is not None and close(s.maximum, hi),
                  "%s: range [%r, %r], messages.h says [%r, %r]" % (where, s.minimum, s.maximum, lo, hi))
            raw_hi = (1 << (length - 1)) - 1 if signed else (1 << length) - 1
            check(hi / factor <= raw_hi + 1e-6, "%s: valid range does not fit the raw type" % where)

    # Golden frame: EMAC_FB_1, 3.2 MPa, fault set, counter 5, command stamp 42 (see test_messages.cpp).
    try:
        msg = db.get_message_by_name("EMAC_FB_1")
        data = bytearray(msg.encode({"CRC": 0, "Counter": 5, "EmacFault": 1, "EmacSaturated": 0,
                                     "Pressure": 3.2e6, "CmdStamp": 42}, strict=True))
        crc_input = bytes([msg.frame_id & 0xFF, (msg.frame_id >> 8) & 0xFF]) + bytes(data[1:])
        data[0] = crc8_j1850(crc_input)
        golden = bytes([0x83, 0x15, 0x80, 0x3E, 0x2A])
        check(bytes(data) == golden, "EMAC_FB_1 golden frame: DBC gives %s, C codec gives %s"
              % (bytes(data).hex(" "), golden.hex(" ")))
        back = msg.decode(bytes(data))
        check(back["CRC"] == 0x83 and back["CmdStamp"] == 42 and back["Counter"] == 5 and close(back["Pressure"], 3.2e6),
              "EMAC_FB_1 golden frame does not decode back: %r" % (back,))
    except KeyError as e:
        errors.append("EMAC_FB_1 golden frame: %s missing from the DBC" % e)

    if errors:
        for e in errors:
            print("check_dbc: FAIL: " + e)
        return 1
    print("check_dbc: OK: %d messages, %d signals match %s" %
          (len(db.messages), sum(len(m.signals) for m in db.messages), pathlib.Path(args.header).name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
