"""The project's python-can logger: every frame of a bus into a BLF and an ASC file.

One loop for every place that logs a run with python-can: the VM's client on
vcan0 (hil/vm/pycan_client.py, python-can's socketcan interface) and the
bus_tools tests on the LCM bus (abs-lcm). From the command line:

  python -m abs_can.recorder [--interface abs-lcm] [--channel ABS_CAN] [--rcvbuf BYTES]
                             BLF ASC READY [--plant-asc FILE --periods N]

record() writes READY once the bus is open (a line with the Python and
python-can versions and the bus class), then hands every frame to python-can's
own BLFWriter and ASCWriter until SIGTERM or SIGINT, then what the socket still
has queued (it stops at the first empty receive after the signal), then closes
the files. With a plant ASC file, the plant-side frames (the BCU's inputs and
HIL_TICK) of the first N periods also go into that file, for
`python -m can.player` to play into a fresh abs-bcu. The command prints one
JSON object: the frame count, the wall time and the socket's receive buffer.
"""

import argparse
import json
import signal
import socket
import sys
import time

import can

# the frames abs-bcu consumes (docs/messages.md): RDU_SENSOR_A/B, EMAC_FB_0..3, PILOT_DEMAND, HIL_TICK
PLANT_SIDE = frozenset({0x100, 0x101, 0x110, 0x111, 0x112, 0x113, 0x180, 0x7F0})
HIL_TICK = 0x7F0


def _socket(bus):
    return getattr(bus, "socket", None)  # socketcan's; the abs-lcm bus sizes its own (LcmBus rcvbuf)


def raise_rcvbuf(bus, nbytes):
    """Raises the receive queue of the bus's socket to nbytes (SO_RCVBUFFORCE as root, else
    SO_RCVBUF, capped by the kernel); nothing when the bus has no socket of its own."""
    sock = _socket(bus)
    if sock is None:
        return
    for opt in (getattr(socket, "SO_RCVBUFFORCE", 33), socket.SO_RCVBUF):
        try:
            sock.setsockopt(socket.SOL_SOCKET, opt, int(nbytes))
            return
        except OSError:
            continue


def record(bus, blf, asc, ready, plant_asc=None, periods=0, recv_timeout=0.5):
    """Logs `bus` as the module says until SIGTERM/SIGINT; returns {"frames", "wall_s"}."""
    stop = []
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, lambda *a: stop.append(1))
    writers = [can.BLFWriter(blf), can.ASCWriter(asc)]
    plant = can.ASCWriter(plant_asc) if plant_asc else None
    ticks_left = int(periods)
    with open(ready, "w") as f:
        f.write("python %s, python-can %s, interface %s\n" % (sys.version.split()[0], can.__version__,
                                                               type(bus).__name__))
    n, t0 = 0, time.monotonic()
    while True:
        m = bus.recv(recv_timeout)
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
    return {"frames": n, "wall_s": round(time.monotonic() - t0, 3)}


def log_to_files(interface, channel, blf, asc, ready, plant_asc=None, periods=0, rcvbuf=None):
    """Opens the bus, logs it (record), shuts it; returns record's dict with "rcvbuf" (the
    socket's receive buffer in bytes, None when the bus has no socket of its own)."""
    bus = can.Bus(interface=interface, channel=channel)
    try:
        if rcvbuf:
            raise_rcvbuf(bus, rcvbuf)
        res = record(bus, blf, asc, ready, plant_asc, periods)
        sock = _socket(bus)
        res["rcvbuf"] = sock.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF) if sock is not None else None
    finally:
        bus.shutdown()
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m abs_can.recorder", description=__doc__.split("\n")[0])
    ap.add_argument("--interface", default="abs-lcm", help="python-can interface (default abs-lcm)")
    ap.add_argument("--channel", default="ABS_CAN", help="its channel (default ABS_CAN)")
    ap.add_argument("--rcvbuf", type=int, default=None, help="raise the socket's receive queue to BYTES")
    ap.add_argument("blf")
    ap.add_argument("asc")
    ap.add_argument("ready")
    ap.add_argument("--plant-asc", default=None)
    ap.add_argument("--periods", type=int, default=0)
    a = ap.parse_args(argv)
    if a.periods < 0 or (a.periods and not a.plant_asc):
        ap.error("--periods N needs --plant-asc and N >= 0")
    print(json.dumps(log_to_files(a.interface, a.channel, a.blf, a.asc, a.ready, a.plant_asc, a.periods,
                                  a.rcvbuf)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
