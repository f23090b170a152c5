"""Fast CDR encoders for the sensor messages the run log writes on every tick.

mcap-ros2-support's encoder interprets the message definition field by field
for every message (about 90 µs for a ``WrenchStamped``), which alone would
make logging at the tick rate cost more than the tick. The types written on
every tick have fixed layouts, so here each one is a few ``struct`` packs
(about 5 µs). The bytes are the same as mcap-ros2-support's encoder writes
(little-endian CDR, alignment counted after the 4-byte encapsulation header):
``tests/trees/test_cdr.py`` checks it for every type here. Other types (point
clouds, HMM posteriors, gains) use mcap-ros2-support's encoder.
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from typing import Any

__all__ = ["FAST_ENCODERS"]

_HEADER = b"\x00\x01\x00\x00"  # CDR, little endian


class _Out:
    """A CDR byte buffer; offsets for alignment start after the encapsulation header."""

    __slots__ = ("buf",)

    def __init__(self) -> None:
        self.buf = bytearray(_HEADER)

    def align(self, size: int) -> None:
        pad = -(len(self.buf) - 4) % size
        if pad:
            self.buf += b"\x00" * pad

    def u32(self, value: int) -> None:
        self.align(4)
        self.buf += struct.pack("<I", value)

    def u8(self, value: int) -> None:
        self.buf.append(value)

    def string(self, value: str) -> None:
        data = value.encode()
        self.u32(len(data) + 1)
        self.buf += data + b"\x00"

    def header(self, h: dict[str, Any]) -> None:
        stamp = h["stamp"]
        self.buf += struct.pack("<iI", stamp["sec"], stamp["nanosec"])  # offset 0: aligned
        self.string(h["frame_id"])

    def f64s(self, *values: float) -> None:
        self.align(8)
        self.buf += struct.pack(f"<{len(values)}d", *values)

    def f64_seq(self, values: list[float]) -> None:
        self.u32(len(values))
        if values:
            self.f64s(*values)


def _xyz(v: dict[str, float]) -> tuple[float, float, float]:
    return v["x"], v["y"], v["z"]


def _wrench_stamped(m: dict[str, Any]) -> bytes:
    out = _Out()
    out.header(m["header"])
    w = m["wrench"]
    out.f64s(*_xyz(w["force"]), *_xyz(w["torque"]))
    return bytes(out.buf)


def _pose_stamped(m: dict[str, Any]) -> bytes:
    out = _Out()
    out.header(m["header"])
    p, q = m["pose"]["position"], m["pose"]["orientation"]
    out.f64s(*_xyz(p), q["x"], q["y"], q["z"], q["w"])
    return bytes(out.buf)


def _joint_state(m: dict[str, Any]) -> bytes:
    out = _Out()
    out.header(m["header"])
    out.u32(len(m["name"]))
    for name in m["name"]:
        out.string(name)
    for key in ("position", "velocity", "effort"):
        out.f64_seq(m[key])
    return bytes(out.buf)


def _range(m: dict[str, Any]) -> bytes:
    out = _Out()
    out.header(m["header"])
    out.u8(m["radiation_type"])
    out.align(4)
    out.buf += struct.pack("<4f", m["field_of_view"], m["min_range"], m["max_range"], m["range"])
    return bytes(out.buf)


def _tactile_array(m: dict[str, Any]) -> bytes:
    out = _Out()
    out.header(m["header"])
    out.u32(m["rows"])
    out.u32(m["cols"])
    out.f64s(m["pitch"])
    out.f64_seq(m["voltages"])
    out.f64s(m["indicator"])
    return bytes(out.buf)


FAST_ENCODERS: dict[str, Callable[[dict[str, Any]], bytes]] = {
    "geometry_msgs/WrenchStamped": _wrench_stamped,
    "geometry_msgs/PoseStamped": _pose_stamped,
    "sensor_msgs/JointState": _joint_state,
    "sensor_msgs/Range": _range,
    "tactree_msgs/TactileArray": _tactile_array,
}
"""Datatype → encoder of a message given as a dict, for the per-tick sensor types."""
