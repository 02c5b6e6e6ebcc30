"""The ABS HIL in python-can: the "abs-lcm" interface (lcm_bus) and abs-replay (replay)."""

from .lcm_bus import LcmBus

__all__ = ["LcmBus"]
