#!/usr/bin/env python3
"""The conditions MC/DC does not show (tests/mcdc.sh, docs/verification.md): reads
`llvm-cov show --show-mcdc` output and prints, for every decision below 100 %, its
source and each condition whose independence pair no test gave, as
`file:line:col: Cn: <the condition's text>`.

usage: mcdc_unshown.py SHOW_OUTPUT SRC_DIR
"""
import pathlib
import re
import sys

FILE = re.compile(r"^(/\S+?):$")
REGION = re.compile(r"MC/DC Decision Region \((\d+):(\d+)\) to \((\d+):(\d+)\)")
COND = re.compile(r"Condition (C\d+) --> \((\d+):(\d+)\)")
UNSHOWN = re.compile(r"(C\d+)-Pair: not covered")


def unshown(show_lines, src):
    """(file, decision line, decision text, [(Cn, line, col, text)]) of every decision with a condition unshown."""
    out = []
    path, region, conds, missing = None, None, {}, []
    for line in show_lines:
        m = FILE.match(line)
        if m:
            path = pathlib.Path(m.group(1))
            continue
        m = REGION.search(line)
        if m:
            if region and missing:
                out.append(region + (missing,))
            text = (src / path.name).read_text().splitlines() if path else []
            a, b = int(m.group(1)), int(m.group(3))
            region = (path.name, a, " ".join(t.strip() for t in text[a - 1:b]))
            conds, missing = {}, []
            continue
        m = COND.search(line)
        if m:
            conds[m.group(1)] = (int(m.group(2)), int(m.group(3)))
            continue
        m = UNSHOWN.search(line)
        if m and region:
            ln, col = conds[m.group(1)]
            text = (src / region[0]).read_text().splitlines()[ln - 1]
            missing.append((m.group(1), ln, col, text[col - 1:].strip()))
    if region and missing:
        out.append(region + (missing,))
    return out


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    show = pathlib.Path(sys.argv[1]).read_text().splitlines()
    decisions = unshown(show, pathlib.Path(sys.argv[2]))
    n = 0
    for f, line, text, missing in decisions:
        print("%s:%d: %s" % (f, line, text))
        for c, ln, col, t in missing:
            n += 1
            print("    %s:%d:%d: %s not shown: %s" % (f, ln, col, c, t[:70]))
    print("mcdc_unshown: %d conditions in %d decisions" % (n, len(decisions)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
