#!/usr/bin/env python3
"""The skip gate of every ctest run in CI (tests/ctest_gated.sh): reads ctest's JUnit
file and the allow-list, and fails when a test skipped without leave.

A skipped test (ctest's SKIP_RETURN_CODE, JUnit status "notrun" with a <skipped>
element) is allowed only when an allow-list entry's pattern matches its whole name and
its output holds a line "SKIP(<condition>): ..." with the entry's condition. A
disabled test is never allowed. A missing dependency is never a condition: a machine
where cmake/install-deps.sh ran has every one.

Allow-list lines: PATTERN CONDITION WHY..., '#' starts a comment.

usage: check_skips.py JUNIT_FILE ALLOWLIST_FILE   (exit 0: every skip allowed; 1: not; 2: bad input)
"""

import re
import sys
import xml.etree.ElementTree as ET


def read_allowlist(path):
    entries = []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            parts = line.split(None, 2)
            if len(parts) < 3:
                raise ValueError("%s:%d: want PATTERN CONDITION WHY, got %r" % (path, n, line))
            if not re.fullmatch(r"[a-z0-9-]+", parts[1]):
                raise ValueError("%s:%d: condition %r: lower-case words joined by '-'" % (path, n, parts[1]))
            entries.append((re.compile(parts[0]), parts[1], parts[2]))
    return entries


def judge(junit_path, entries):
    """(allowed, refused): lists of (test name, explanation)."""
    root = ET.parse(junit_path).getroot()
    allowed, refused = [], []
    for case in root.iter("testcase"):
        name = case.get("name", "?")
        status = case.get("status", "")
        if status == "disabled":
            refused.append((name, "disabled"))
            continue
        if case.find("skipped") is None:
            continue
        out = case.findtext("system-out") or ""
        shown = set(re.findall(r"^SKIP\(([a-z0-9-]+)\):", out, re.M))
        entry = [e for e in entries if e[0].fullmatch(name)]
        if not entry:
            refused.append((name, "skipped, and the allow-list has no entry for it%s" %
                            (" (it said SKIP(%s))" % ", ".join(sorted(shown)) if shown else "")))
        elif not any(e[1] in shown for e in entry):
            refused.append((name, "skipped, but not with the allowed condition %s (its output shows %s)" %
                            (" or ".join(e[1] for e in entry), ", ".join(sorted(shown)) or "no SKIP(condition) line")))
        else:
            cond = next(e[1] for e in entry if e[1] in shown)
            line = next(l for l in out.splitlines() if l.startswith("SKIP(%s):" % cond))
            allowed.append((name, line))
    return allowed, refused


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    try:
        entries = read_allowlist(argv[2])
        allowed, refused = judge(argv[1], entries)
    except (OSError, ValueError, ET.ParseError) as e:
        print("check_skips: %s" % e, file=sys.stderr)
        return 2
    for name, line in allowed:
        print("check_skips: allowed skip: %s: %s" % (name, line))
    for name, why in refused:
        print("check_skips: NOT ALLOWED: %s: %s" % (name, why))
    print("check_skips: %d allowed skip(s), %d not allowed (allow-list %s)" % (len(allowed), len(refused), argv[2]))
    return 1 if refused else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
