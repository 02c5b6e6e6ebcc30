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
the frame count and the kernel's drop count of the socket (SO_RXQ_OVFL is not
read by python-can, so the drops are judged by the host against the candump
log instead).
"""

import json
import signal
import socket
import sys
import time


# the frames abs-bcu consumes (docs/messages.md): RDU_SENSOR_A/B, EMAC_FB_0..3, PILOT_DEMAND, HIL_TICK
PLANT_SIDE = {0x100, 0x101, 0x110, 0x111, 0x112, 0x113, 0x180, 0x7F0}
HIL_TICK = 0x7F0


def cmd_log(iface, blf, asc, ready, plant_asc=None, periods="0"):
    import can
    stop = []
    signal.signal(signal.SIGTERM, lambda *a: stop.append(1))
    signal.signal(signal.SIGINT, lambda *a: stop.append(1))
    bus = can.Bus(interface="socketcan", channel=iface)
    sock = getattr(bus, "socket", None)
    if sock is not None:
        for opt in (getattr(socket, "SO_RCVBUFFORCE", 33), socket.SO_RCVBUF):
            try:
                sock.setsockopt(socket.SOL_SOCKET, opt, 64 << 20)
                break
            except OSError:
                continue
    writers = [can.BLFWriter(blf), can.ASCWriter(asc)]
    plant = can.ASCWriter(plant_asc) if plant_asc else None
    ticks_left = int(periods)
    with open(ready, "w") as f:
        f.write("python %s, python-can %s, interface %s\n" % (sys.version.split()[0], can.__version__,
                                                               type(bus).__name__))
    n, t0 = 0, time.monotonic()
    while True:
        m = bus.recv(0.5)
        if m is None:
            if stop:
                break
            continue
        n += 1
        for w in writers:
            w.on_message_received(m)
        if plant is not None and ticks_left > 0 and m.arbitration_id in PLANT_SIDE:
            plant.on_message_received(m)
            ticks_left -= m.arbitration_id == HIL_TICK
    for w in writers + ([plant] if plant is not None else []):
        w.stop()
    rcvbuf = sock.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF) if sock is not None else None
    bus.shutdown()
    print(json.dumps({"frames": n, "wall_s": round(time.monotonic() - t0, 3), "rcvbuf": rcvbuf}))
    return 0


def main(argv):
    if len(argv) in (5, 7) and argv[0] == "log":
        return cmd_log(*argv[1:])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
