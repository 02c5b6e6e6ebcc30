#!/usr/bin/env python3
"""Frama-C Eva over the BCU step (docs/verification.md "Run-time errors"): runs
frama-c on firmware/src and the driver tests/frama/eva_bcu_main.c, lists every
alarm by file, function and kind, and fails on an alarm the known list
(tests/frama/eva_alarms.txt) does not hold, on more alarms of a kind in a
function than it holds, or on a total above the floor `eva_alarms` of
tests/coverage_floor.txt. A known alarm that is gone is reported, so the list
and the floor can be lowered.

usage: check_eva.py --src DIR --out DIR [--frama-c frama-c] [--known FILE] [--precision N]
                    [--driver FILE] [--every-period]
  --known: another list of known alarms; --precision: Eva's (default 3);
  --driver: another driver (relative to --src); --every-period: the BCU
  driver's frames and step repeated for any number of periods (not gated:
  docs/verification.md). The detection test gives an empty list and
  tests/frama/eva_detects_main.c, which breaks the slip law's input contract,
  at precision 1 (faster).
"""
import argparse
import collections
import functools
import os
import pathlib
import re
import subprocess
import sys

ALARM = re.compile(r"^\[eva:alarm\] (\S+?):(\d+): Warning:\s*$")
DEF = re.compile(r"^(?:static\s+)?[A-Za-z_][\w\s\*]*?\b([A-Za-z_]\w*)\s*\([^;]*$")


@functools.lru_cache(maxsize=None)
def source_lines(path):
    return path.read_text(errors="replace").splitlines()


def function_at(path, line):
    """The name of the C function whose body holds line (the last definition above it)."""
    text = source_lines(path)
    for i in range(min(line, len(text)) - 1, -1, -1):
        m = DEF.match(text[i])
        if m and not text[i].startswith((" ", "\t", "/", "*", "#")):
            return m.group(1)
    return "?"


def kind_of(message):
    m = message.lower()
    for key, name in (("precondition", "libc precondition"), ("non-finite", "non-finite float"),
                      ("uninitialized", "uninitialised read"), ("out of bounds", "out of bounds"),
                      ("overflow", "overflow"), ("division by zero", "division by zero"),
                      ("invalid pointer", "invalid pointer")):
        if key in m:
            return name
    return message.strip()[:40]


def alarms_of(log_lines, src):
    out = collections.Counter()
    for i, line in enumerate(log_lines):
        m = ALARM.match(line)
        if not m:
            continue
        msg = log_lines[i + 1] if i + 1 < len(log_lines) else ""
        path = src / m.group(1)
        out[(m.group(1), function_at(path, int(m.group(2))), kind_of(msg))] += 1
    return out


def read_known(path):
    known = collections.Counter()
    for line in path.read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        n, file, func, kind = [w.strip() for w in line.split("|")[:4]]
        known[(file, func, kind)] = int(n)
    return known


def read_floor(path):
    for line in path.read_text().splitlines():
        w = line.split()
        if len(w) >= 2 and w[0] == "eva_alarms":
            return int(w[1])
    raise SystemExit("check_eva: no 'eva_alarms N' line in %s" % path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--src", required=True, type=pathlib.Path)
    ap.add_argument("--out", required=True, type=pathlib.Path)
    ap.add_argument("--frama-c", default="frama-c")
    ap.add_argument("--known", type=pathlib.Path)
    ap.add_argument("--precision", type=int, default=3)
    ap.add_argument("--driver", default="tests/frama/eva_bcu_main.c")
    ap.add_argument("--every-period", action="store_true",
                    help="the driver's frames and step for any number of periods (EVA_EVERY_PERIOD)")
    a = ap.parse_args()
    src = a.src.resolve()
    a.out.mkdir(parents=True, exist_ok=True)
    files = sorted(str(p.relative_to(src)) for p in (src / "firmware" / "src").glob("*.c"))
    cpp = "-Ifirmware/include -Ifirmware/src" + (" -DEVA_EVERY_PERIOD" if a.every_period else "")
    cmd = [a.frama_c, "-cpp-extra-args=" + cpp, "-machdep", "x86_64", *files,
           a.driver, "-eva", "-eva-precision", str(a.precision), "-eva-no-show-progress",
           # a decoder's states kept apart by what it returns: its fields are set on ABS_MSG_OK
           "-eva-split-return", "auto"]
    try:  # frama-c takes relative paths from $PWD, not from the working directory
        p = subprocess.run(cmd, cwd=src, env={**os.environ, "PWD": str(src)}, capture_output=True, text=True,
                           timeout=1200)
    except FileNotFoundError:
        print("check_eva: FAIL: %s not found (cmake/install-deps.sh installs frama-c-base)" % a.frama_c)
        return 1
    except subprocess.TimeoutExpired:
        print("check_eva: FAIL: frama-c did not finish within 1200 s (a lower --precision is faster)")
        return 1
    log = a.out / "eva.log"
    log.write_text(p.stdout + p.stderr)
    lines = (p.stdout + p.stderr).splitlines()
    if p.returncode != 0 or not any("ANALYSIS SUMMARY" in l for l in lines):
        print("check_eva: FAIL: frama-c exited %d without an analysis summary (%s)" % (p.returncode, log))
        print("\n".join(lines[-15:]))
        return 1
    errors = [l for l in lines if re.search(r"by the Eva analyzer:\s+(\d+) errors", l)]
    if errors and not re.search(r"\b0 errors", errors[0]):
        print("check_eva: FAIL: Eva reported errors: %s" % errors[0].strip())
        return 1
    found = alarms_of(lines, src)
    known = read_known(a.known or src / "tests" / "frama" / "eva_alarms.txt")
    floor = read_floor(src / "tests" / "coverage_floor.txt")
    total = sum(found.values())
    listing = ["%d | %s | %s | %s" % (n, f, fn, k) for (f, fn, k), n in sorted(found.items())]
    (a.out / "eva_alarms.txt").write_text("\n".join(listing) + "\n")
    for l in lines:
        if "statements reached" in l or "functions analyzed" in l:
            print("check_eva: " + l.strip())
    for row in listing:
        print("check_eva: alarm " + row)
    bad = ["check_eva: FAIL: new alarm: %d x %s in %s (%s), %d known" % (n - known.get(key, 0), key[2], key[1],
                                                                       key[0], known.get(key, 0))
           for key, n in sorted(found.items()) if n > known.get(key, 0)]
    gone = ["check_eva: gone: %s in %s (%s), known %d, now %d" % (key[2], key[1], key[0], n, found.get(key, 0))
            for key, n in sorted(known.items()) if found.get(key, 0) < n]
    print("\n".join(bad + gone))
    if total > floor:
        bad.append("over the floor")
        print("check_eva: FAIL: %d alarms, floor %d (tests/coverage_floor.txt)" % (total, floor))
    print("check_eva: %d alarms (floor %d; log %s); %s" % (total, floor, log, "FAIL" if bad else "ok"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
