"""python-can interface "abs-lcm": the HIL's LCM bus (docs/hil.md).

Every classic CAN frame of the HIL travels as one abs_lcm.can_frame_t
(hal/linux/lcm/can_frame_t.lcm) on one LCM channel, ABS_CAN by default, which plays
the bus. This module speaks LCM's udpm wire format itself (Debian has no Python
bindings for LCM 1.3): each frame is one UDP datagram to the multicast group,

    "LC02"  uint32 sequence number  channel  NUL  payload        (big-endian)

and the payload is lcm-gen's encoding of can_frame_t:

    int64 fingerprint  int64 utime  int32 id  int8 dlc  byte data[8]

which is what hal/linux/src/lcm_transport.c and liblcm send. Only short
messages (LC02) are read: a can_frame_t is 29 bytes, far below the fragment
limit; fragmented messages (LC03) of other channels are skipped.

    bus = can.Bus(interface="abs-lcm", channel="ABS_CAN")      # default URL
    bus = can.Bus(interface="abs-lcm", channel="ABS_CAN", lcm_url="udpm://239.255.76.67:7667?ttl=0")

Multicast only inside a private network namespace (abs-hil makes one per run).
"""

import errno
import os
import select
import socket
import struct
import time
import urllib.parse

import can

DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"
DEFAULT_CHANNEL = "ABS_CAN"

LC02 = 0x4C433032
# lcm-gen's hash of can_frame_t (its member types are all primitive, so the
# fingerprint is the base hash rotated left by one bit); checked against the
# generated C in tests/bus_tools (fingerprint case).
_BASE_HASH = 0x410C1AB7C090FE01
FINGERPRINT = ((_BASE_HASH << 1) | (_BASE_HASH >> 63)) & 0xFFFFFFFFFFFFFFFF

_PAYLOAD = struct.Struct(">Qqib8s")
_HEADER = struct.Struct(">II")
_SO_RCVBUFFORCE = getattr(socket, "SO_RCVBUFFORCE", 33)  # Linux


def parse_udpm(url):
    """udpm://A.B.C.D:PORT?ttl=N -> (group, port, ttl), LCM's defaults for missing parts."""
    if not url.startswith("udpm://"):
        raise ValueError("abs-lcm: only udpm:// URLs are supported, got %r" % url)
    rest = url[len("udpm://"):]
    query = ""
    if "?" in rest:
        rest, query = rest.split("?", 1)
    host, port = "239.255.76.67", 7667
    if rest:
        if ":" in rest:
            h, p = rest.split(":", 1)
            host = h or host
            try:
                port = int(p)
            except ValueError:
                raise ValueError("abs-lcm: bad port in %r" % url) from None
        else:
            host = rest
    try:
        socket.inet_aton(host)
    except OSError:
        raise ValueError("abs-lcm: bad group address %r in %r" % (host, url)) from None
    if not 0 < port < 65536:
        raise ValueError("abs-lcm: bad port %d in %r" % (port, url))
    ttl = 0
    q = urllib.parse.parse_qs(query)
    if "ttl" in q:
        try:
            ttl = int(q["ttl"][0])
        except ValueError:
            raise ValueError("abs-lcm: bad ttl in %r" % url) from None
    return host, port, max(0, min(255, ttl))


def encode_frame(arbitration_id, data, utime_us):
    """The LCM payload of one frame (can_frame_t)."""
    dlc = len(data)
    return _PAYLOAD.pack(FINGERPRINT, utime_us, arbitration_id, dlc, bytes(data).ljust(8, b"\0"))


def decode_frame(payload):
    """(utime_us, id, data) of a can_frame_t payload, or None if it is not one."""
    if len(payload) < _PAYLOAD.size:
        return None
    fp, utime, fid, dlc, data = _PAYLOAD.unpack_from(payload)
    if fp != FINGERPRINT or not 0 <= fid <= 0x7FF or not 0 <= dlc <= 8:
        return None
    return utime, fid, data[:dlc]


def packet(seqno, channel, payload):
    return _HEADER.pack(LC02, seqno & 0xFFFFFFFF) + channel.encode() + b"\0" + payload


def unpack_packet(buf):
    """(channel, payload) of a short LCM message, or None."""
    if len(buf) < 10 or _HEADER.unpack_from(buf)[0] != LC02:
        return None
    nul = buf.find(b"\0", 8)
    if nul < 0:
        return None
    return buf[8:nul].decode("ascii", "replace"), buf[nul + 1:]


class LcmBus(can.BusABC):
    """The HIL's LCM bus as a python-can bus.

    :param channel: the LCM channel that carries the frames (default ABS_CAN).
    :param lcm_url: LCM udpm URL (default udpm://239.255.76.67:7667?ttl=0).
    :param receive_own_messages: also receive the frames this bus sent.
    :param timestamps: "wall" (default): time.time() at reception, as other
        python-can interfaces; "sender": the sender's utime (its
        CLOCK_MONOTONIC, s) carried in each frame.
    :param rcvbuf: receive buffer of the socket, bytes (default 64 MB: a lockstep
        run outpaces a Python logger, which catches up from the queue).
    """

    def __init__(self, channel=DEFAULT_CHANNEL, can_filters=None, lcm_url=DEFAULT_URL,
                 receive_own_messages=False, timestamps="wall", rcvbuf=64 * 1024 * 1024, **kwargs):
        channel = channel or DEFAULT_CHANNEL
        if not isinstance(channel, str) or not channel or len(channel) > 63 or "\0" in channel:
            raise can.CanInitializationError("abs-lcm: bad LCM channel name %r" % (channel,))
        if timestamps not in ("wall", "sender"):
            raise can.CanInitializationError("abs-lcm: timestamps must be 'wall' or 'sender', got %r" % timestamps)
        try:
            group, port, ttl = parse_udpm(str(lcm_url))
        except ValueError as e:
            raise can.CanInitializationError(str(e)) from None
        self.channel = channel
        self.channel_info = "LCM %s on %s" % (channel, lcm_url)
        self._dest = (group, port)
        self._own = bool(receive_own_messages)
        self._sender_time = timestamps == "sender"
        self._seq = 0
        self._rx = None
        self._tx = None
        try:
            rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
            self._rx = rx
            rx.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            # a logger slower than a lockstep run catches up afterwards from the socket's queue:
            # ask for a large one (SO_RCVBUFFORCE as root, else SO_RCVBUF up to rmem_max)
            try:
                rx.setsockopt(socket.SOL_SOCKET, _SO_RCVBUFFORCE, int(rcvbuf))
            except OSError:
                try:
                    rx.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, int(rcvbuf))
                except OSError:
                    pass
            rx.bind(("", port))
            mreq = struct.pack("4s4s", socket.inet_aton(group), socket.inet_aton("0.0.0.0"))
            rx.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, mreq)
            rx.setblocking(False)
            # a socket of its own to send from (as liblcm does): its port tells our own frames apart
            tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
            self._tx = tx
            tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, ttl)
            tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
            tx.bind(("", 0))
            self._tx_port = tx.getsockname()[1]
        except OSError as e:
            self._close()
            hint = ""
            if e.errno in (errno.ENODEV, errno.ENETUNREACH, errno.EADDRNOTAVAIL):
                hint = (" (no multicast route: inside a private network namespace run 'ip link set lo up; "
                        "ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo')")
            raise can.CanInitializationError("abs-lcm: cannot open %s: %s%s" % (lcm_url, e, hint)) from None
        super().__init__(channel=channel, can_filters=can_filters, **kwargs)

    def _close(self):
        for s in (self._rx, self._tx):
            if s is not None:
                s.close()
        self._rx = self._tx = None

    def _recv_internal(self, timeout):
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            try:
                buf, addr = self._rx.recvfrom(65536)
            except BlockingIOError:
                left = None if deadline is None else deadline - time.monotonic()
                if left is not None and left <= 0:
                    return None, False
                try:
                    r, _, _ = select.select([self._rx], [], [], left)
                except InterruptedError:
                    continue
                if not r:
                    return None, False
                continue
            except OSError as e:
                raise can.CanOperationError("abs-lcm: receive failed: %s" % e) from None
            stamp = time.time()
            m = unpack_packet(buf)
            if m is None or m[0] != self.channel:
                continue
            f = decode_frame(m[1])
            if f is None:
                continue
            own = addr[1] == self._tx_port
            if own and not self._own:
                continue
            utime, fid, data = f
            msg = can.Message(timestamp=utime / 1e6 if self._sender_time else stamp, arbitration_id=fid,
                              is_extended_id=False, dlc=len(data), data=data, channel=self.channel,
                              is_rx=not own)
            return msg, False

    def send(self, msg, timeout=None):
        if msg.is_extended_id or msg.arbitration_id > 0x7FF:
            raise can.CanOperationError("abs-lcm: the bus is classic CAN 2.0A: 11-bit identifiers only, got 0x%X"
                                        % msg.arbitration_id)
        if msg.is_fd or msg.is_remote_frame or msg.is_error_frame or len(msg.data) > 8:
            raise can.CanOperationError("abs-lcm: only classic data frames of up to 8 bytes")
        utime = time.clock_gettime_ns(time.CLOCK_MONOTONIC) // 1000
        pkt = packet(self._seq, self.channel, encode_frame(msg.arbitration_id, msg.data, utime))
        self._seq += 1
        try:
            self._tx.sendto(pkt, self._dest)
        except OSError as e:
            raise can.CanOperationError("abs-lcm: send failed: %s" % e) from None

    def fileno(self):
        return self._rx.fileno()

    def shutdown(self):
        super().shutdown()
        self._close()

    @staticmethod
    def _detect_available_configs():
        return [{"interface": "abs-lcm", "channel": DEFAULT_CHANNEL}]
