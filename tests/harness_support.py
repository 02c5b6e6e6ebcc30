"""What the harness's Python tests share (tests/hil/hil_tests.py, tests/bus_tools/bus_tools_tests.py):
failing and skipping a case, running a command with its output shown, the
command line of a case script, and a private network namespace.

LCM's multicast must not leave a test: each test that puts frames on a bus
runs in a network namespace of its own, `unshare -n` as root and `unshare -rn`
(a user namespace too) otherwise, with the loopback up, multicast on and
224.0.0.0/4 routed to it. abs-hil does the same in C++ for its own runs
(hil/abs_hil/abs_hil_main.cpp); this is the one Python copy of those steps.
"""

import argparse
import os
import shlex
import shutil
import subprocess
import sys

SKIP = 77


def unshare_prefix():
    """The command prefix that runs a program in a new network namespace."""
    return ["unshare", "-n"] if os.geteuid() == 0 else ["unshare", "-rn"]


def loopback_commands(multicast_route=True):
    """The ip(8) commands that make a new namespace's loopback carry LCM: lo up, and
    (multicast_route) multicast on with 224.0.0.0/4 routed to lo."""
    cmds = [["ip", "link", "set", "lo", "up"]]
    if multicast_route:
        cmds += [["ip", "link", "set", "lo", "multicast", "on"], ["ip", "route", "add", "224.0.0.0/4", "dev", "lo"]]
    return cmds


def loopback_shell(multicast_route=True):
    """loopback_commands as one sh -c line (commands joined with &&)."""
    return " && ".join(shlex.join(c) for c in loopback_commands(multicast_route))


def fail(msg):
    """Ends the case as failed (exit 1)."""
    print("FAIL: " + msg, flush=True)
    sys.exit(1)


def skip(msg):
    """Ends the case as skipped (exit 77: ctest's SKIP_RETURN_CODE), never as passed. CI's skip
    gate (tests/check_skips.py) fails the run on it: a skip without a condition is never allowed."""
    print("SKIP: " + msg, flush=True)
    sys.exit(SKIP)


def skip_when(condition, msg):
    """Ends the case as skipped under a named condition: "SKIP(condition): msg". CI allows it only
    when tests/skip_allowlist.txt lists this test with this condition."""
    print("SKIP(%s): %s" % (condition, msg), flush=True)
    sys.exit(SKIP)


def run(cmd, timeout=120, env=None):
    """Runs cmd (printed first), prints its stdout and stderr, returns the CompletedProcess."""
    print("$ " + " ".join(str(c) for c in cmd), flush=True)
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=timeout, env=env)
    sys.stdout.write(p.stdout)
    sys.stdout.write(p.stderr)
    sys.stdout.flush()
    return p


def reexec_inside(mark):
    """Runs this Python program again in a private network namespace with LCM on lo, and
    exits with its status; inside (environment variable `mark` = "1") it sets the loopback
    up and returns. Exits 77 (skip) when no namespace can be made or its loopback cannot
    be set up."""
    if os.environ.get(mark) == "1":
        for cmd in loopback_commands():
            p = subprocess.run(cmd, capture_output=True, text=True)
            if p.returncode != 0:
                skip("cannot set up the namespace's loopback (%s): %s" % (" ".join(cmd), p.stderr.strip()))
        return
    if shutil.which("unshare") is None:
        skip("no unshare(1): cannot make a private network namespace")
    prefix = unshare_prefix()
    probe = subprocess.run(prefix + ["true"], capture_output=True, text=True)
    if probe.returncode != 0:
        skip("%s fails here (%s): no private network namespace" % (" ".join(prefix), probe.stderr.strip()))
    env = dict(os.environ, **{mark: "1"})
    sys.stdout.flush()
    p = subprocess.run(prefix + [sys.executable] + sys.argv, env=env)
    sys.exit(p.returncode)


def case_main(cases, make_env, prepare=None):
    """The command line of a case script: CASE --build BUILD_DIR --src SOURCE_DIR. Calls
    prepare(case) first (it may re-run the script elsewhere, or skip), then the case on
    make_env(build, src), whose temporary directory env.tmp is removed afterwards. A case
    ends by returning (PASS, exit 0) or through fail/skip."""
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=sorted(cases))
    ap.add_argument("--build", required=True)
    ap.add_argument("--src", required=True)
    a = ap.parse_args()
    if prepare is not None:
        prepare(a.case)
    env = make_env(a.build, a.src)
    try:
        cases[a.case](env)
    finally:
        shutil.rmtree(env.tmp, ignore_errors=True)
    print("PASS: " + a.case, flush=True)
    return 0
