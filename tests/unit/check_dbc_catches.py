#!/usr/bin/env python3
"""check_dbc.py must be able to fail: run against copies of docs/abs.dbc with one message
taken out (the golden frame's EMAC_FB_1, a harness message HIL_TICK) and with a missing
harness header, it exits 1 naming what is missing; on the real files it exits 0."""
import pathlib
import shutil
import subprocess
import sys
import tempfile

import cantools

here = pathlib.Path(__file__).resolve().parent
repo = here.parents[1]
check = [sys.executable, str(here / "check_dbc.py")]
tmp = pathlib.Path(tempfile.mkdtemp(prefix="abs-dbc-"))
failed = False


def expect(args, rc, text, what):
    global failed
    p = subprocess.run(check + args, capture_output=True, text=True)
    out = p.stdout + p.stderr
    if p.returncode != rc or text not in out:
        print("FAIL %s: exit %d (want %d), %r %s in:\n%s" % (what, p.returncode, rc, text,
                                                             "found" if text in out else "not found", out))
        failed = True
    else:
        print("ok   %s: exit %d, '%s'" % (what, rc, text))


try:
    expect([], 0, "check_dbc: OK", "the real DBC and headers")
    for name in ("EMAC_FB_1", "HIL_TICK"):
        db = cantools.database.load_file(str(repo / "docs" / "abs.dbc"), strict=True)
        db.messages.remove(db.get_message_by_name(name))
        path = tmp / ("without_%s.dbc" % name)
        cantools.database.dump_file(db, str(path))
        expect(["--dbc", str(path)], 1, "golden frame: 'EMAC_FB_1' missing" if name == "EMAC_FB_1" else
               "HIL_TICK: a harness message missing from the DBC", "a DBC without %s" % name)
    expect(["--harness-header", str(tmp / "no_such_header.h")], 1, "no such harness header",
           "a missing harness header")
finally:
    shutil.rmtree(tmp, ignore_errors=True)  # the copies are this run's only
sys.exit(1 if failed else 0)
