#!/usr/bin/env python3
"""The HAL by role (docs/hal.md): no target includes another target's header,
and no build file compiles a source of a target's folder into another target.

The targets are the folders of hal/ that implement the HAL: c28x, linux,
arm_m4f, loop. A target may include its own headers, the HAL's (hal/include),
the application's (hal/app/include), the shared code's (hal/common) and the
firmware's, and the interfaces one target publishes for another, listed in
PUBLISHED below (the F28335 shim's PIL port, for the M4F PIL image). Any
other header of another target's folder, its include/ folder too (hal/linux's
headers are the Linux processes', not the other targets'), is a violation.
In every CMakeLists.txt below --src, a path into a target's folder outside that
target's own CMakeLists.txt (hal/<target>/... named from elsewhere, or a
"../<target>/" step out of a sibling) that names a .c/.cpp source is a
violation too.

usage: check_hal_roles.py --src DIR
Exit 0: none; 1: the violations, one per line, file:line first.
"""
import argparse
import pathlib
import re
import sys

TARGETS = ("c28x", "linux", "arm_m4f", "loop")
# header (as included) -> the target that publishes it for the others, and why
PUBLISHED = {
    "c28x/pil_port.h": ("c28x", "the F28335 shim on its register model, as the M4F PIL image drives it"),
}
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
SOURCE_PATH = re.compile(r'(?:hal/|\.\./)(' + "|".join(TARGETS) + r')/[^\s)"]*\.(?:c|cpp)\b')


def headers_by_target(hal):
    """header path-suffix -> the targets whose folder holds a header of that name."""
    owners = {}
    for t in TARGETS:
        root = hal / t
        for h in root.rglob("*.h"):
            rel = h.relative_to(root)
            for k in range(len(rel.parts)):
                owners.setdefault("/".join(rel.parts[k:]), set()).add(t)
    return owners


def check_includes(src, hal):
    owners = headers_by_target(hal)
    bad = []
    for t in TARGETS:
        for f in sorted((hal / t).rglob("*")):
            if f.suffix not in (".c", ".h", ".cpp"):
                continue
            for n, line in enumerate(f.read_text(errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                inc = m.group(1)
                norm = inc
                while norm.startswith("../"):
                    norm = norm[3:]
                held = owners.get(norm, set())
                if not held or t in held or (inc in PUBLISHED and PUBLISHED[inc][0] in held):
                    continue
                bad.append("%s:%d: %s includes %s, a header of hal/%s" % (
                    f.relative_to(src), n, t, inc, "/".join(sorted(held))))
    return bad


def check_build_files(src, hal):
    bad = []
    # build/ and .git are never walked: a build tree changes under the walk
    # (the vm tests unpack a kernel into build/vm-cache while ctest runs this)
    tops = [d for d in src.iterdir() if d.is_dir() and d.name not in ("build", ".git")]
    files = [src / "CMakeLists.txt"] + [cm for d in tops for cm in d.rglob("CMakeLists.txt")]
    for cm in sorted(f for f in files if f.is_file()):
        rel = cm.relative_to(src)
        if ".git" in rel.parts:
            continue
        own = rel.parts[1] if len(rel.parts) > 2 and rel.parts[0] == "hal" else None
        for n, line in enumerate(cm.read_text(errors="replace").splitlines(), 1):
            code = line.split("#", 1)[0]
            for m in SOURCE_PATH.finditer(code):
                if m.group(1) != own and rel.parts[0] == "hal":
                    bad.append("%s:%d: compiles %s, a source of hal/%s" % (rel, n, m.group(0), m.group(1)))
    return bad


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--src", required=True, type=pathlib.Path)
    a = ap.parse_args()
    src = a.src.resolve()
    hal = src / "hal"
    bad = check_includes(src, hal) + check_build_files(src, hal)
    for b in bad:
        print(b)
    n_files = sum(1 for t in TARGETS for f in (hal / t).rglob("*") if f.suffix in (".c", ".h", ".cpp"))
    print("check_hal_roles: %d target files, %d violations; %s" % (n_files, len(bad), "FAIL" if bad else "ok"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
