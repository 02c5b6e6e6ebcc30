#!/usr/bin/env python3
"""A python-can client on the VM's vcan0 (docs/hil.md "python-can", "SocketCAN in a VM").

Run inside the VM by hil/vm/init.sh, with the project venv's python from the
host's root filesystem (virtio-9p, read-only, entered through chroot):

  pycan_client.py log IFACE BLF ASC READY [PLANT_ASC PERIODS]
        python-can's stock "socketcan" interface; every frame into a BLF and an
        ASC file (python-can's own writers) until SIGTERM, then what is still
        queued, then the files are closed. READY is written once the bus is open
        (versions and the bus class). With PLANT_ASC, the plant-side frames (the
        BCU's inputs and HIL_TICK) of the first PERIODS periods also go into an
        ASC file of their own, for `python -m can.player` to play into a fresh
        abs-bcu after the run.

The socket's receive queue is raised to 64 MB (SO_RCVBUFFORCE, root in the VM):
a lockstep run goes faster than a Python logger under TCG, which then catches up
from the queue after the run. The last line on stdout is one JSON object with
the frame count, the wall time and the socket's receive buffer (the kernel's
drop count, SO_RXQ_OVFL, is not read by python-can, so the drops are judged by
the host against the candump log instead). The loop is abs_can.recorder's, the one the bus_tools tests run
on the LCM bus.
"""

import json
import sys

from abs_can.recorder import log_to_files


def cmd_log(iface, blf, asc, ready, plant_asc=None, periods="0"):
    res = log_to_files("socketcan", iface, blf, asc, ready, plant_asc, int(periods), rcvbuf=64 << 20)
    print(json.dumps(res))
    return 0


def main(argv):
    if len(argv) in (5, 7) and argv[0] == "log":
        return cmd_log(*argv[1:])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
