"""The suite's messages as serialized bytes (CDR), packed and read with ``struct``.

Why: rclpy converts a message between Python and C field by field.  Building a
``WrenchStamped`` in Python and publishing it costs ~11 us, deserializing one into
Python objects ~15 us, a ``FluidPressure`` ~8 us: per sample (nine inputs, twelve
outputs) more than the computation.  Packing the same bytes with a precompiled
``struct.Struct`` and publishing them (``Publisher.publish(bytes)``) costs ~1.5 us, and a
subscription with ``raw=True`` hands over the bytes, of which ``unpack_from`` reads
the fields in ~0.3 us.

The bytes are plain CDR, little endian (encapsulation ``00 01 00 00``), as rmw_fastrtps
writes them (see :mod:`railload_ros.bagio.cdr` for the rules); deserializing them gives
the very values packed.  A payload of another encapsulation (big endian) is decoded
with ``rclpy.serialization.deserialize_message``; one that cannot be decoded gives
None, and the node drops it, as rclpy drops an undecodable message of a typed
subscription.
"""

from __future__ import annotations

import struct
from typing import Any, Sequence

from rclpy.serialization import deserialize_message

#: Encapsulation header of plain CDR, little endian.
CDR_LE = b"\x00\x01\x00\x00"

_HEAD = struct.Struct("<iII")      # stamp.sec, stamp.nanosec, frame_id length (with NUL)
_U32 = struct.Struct("<I")
_TWO = struct.Struct("<2d")
_SIX = struct.Struct("<6d")


def _pad(offset: int, size: int) -> int:
    """Bytes to add after ``offset`` (counted after the encapsulation header) so that
    the next field of ``size`` bytes is aligned."""
    return -offset % size


def _string(text: str) -> bytes:
    """A CDR string's bytes (UTF-8 and the terminating NUL; the length goes before)."""
    return text.encode() + b"\x00"


def _plain_le(raw: bytes) -> bool:
    return raw[:2] == b"\x00\x01"


def _after_header(raw: bytes) -> tuple[int, int, int]:
    """(sec, nanosec, offset after frame_id) of a plain little-endian payload."""
    sec, nanosec, length = _HEAD.unpack_from(raw, 4)
    end = 16 + length
    if end > len(raw):
        raise struct.error("frame_id beyond the payload")
    return sec, nanosec, end


# ----------------------------------------------------------------------------- wrench
class WrenchPacker:
    """Serialized ``geometry_msgs/WrenchStamped`` of one frame.

    ``pack(sec, nanosec, force, torque)`` gives the bytes of the message with that
    header stamp, ``frame_id`` and wrench (torque zero if not given).
    """

    def __init__(self, frame_id: str):
        self.frame_id = frame_id
        frame = _string(frame_id)
        pad = _pad(12 + len(frame), 8)
        self._prefix_struct = struct.Struct(f"<4siII{len(frame)}s{pad}x6d")
        self._frame = frame
        self._length = len(frame)

    def pack(self, sec: int, nanosec: int, force: Sequence[float],
             torque: Sequence[float] = (0.0, 0.0, 0.0)) -> bytes:
        """The serialized message."""
        return self._prefix_struct.pack(CDR_LE, sec, nanosec, self._length, self._frame,
                                        force[0], force[1], force[2],
                                        torque[0], torque[1], torque[2])


def wrench_from_cdr(raw: bytes) -> tuple[int, int, tuple[float, float, float],
                                         tuple[float, float, float]] | None:
    """(sec, nanosec, force, torque) of a serialized WrenchStamped (None: undecodable)."""
    try:
        if _plain_le(raw):
            sec, nanosec, at = _after_header(raw)
            at += _pad(at - 4, 8)
            values = _SIX.unpack_from(raw, at)
            return sec, nanosec, values[:3], values[3:]
    except struct.error:
        return None
    msg = _deserialized(raw, "geometry_msgs.msg", "WrenchStamped")
    if msg is None:
        return None
    force, torque = msg.wrench.force, msg.wrench.torque
    return (msg.header.stamp.sec, msg.header.stamp.nanosec, (force.x, force.y, force.z),
            (torque.x, torque.y, torque.z))


# ----------------------------------------------------------------------------- pressure
def fluid_pressure_from_cdr(raw: bytes) -> tuple[int, int, float] | None:
    """(sec, nanosec, fluid_pressure) of a serialized FluidPressure (None: undecodable)."""
    try:
        if _plain_le(raw):
            sec, nanosec, at = _after_header(raw)
            at += _pad(at - 4, 8)
            return sec, nanosec, _TWO.unpack_from(raw, at)[0]
    except struct.error:
        return None
    msg = _deserialized(raw, "sensor_msgs.msg", "FluidPressure")
    if msg is None:
        return None
    return msg.header.stamp.sec, msg.header.stamp.nanosec, msg.fluid_pressure


# ----------------------------------------------------------------------------- joint state
class JointStatePacker:
    """Serialized ``sensor_msgs/JointState`` with fixed ``names`` and one value per
    name in position, velocity and effort (``position_only``: velocity and effort empty,
    ``pack(..., position, (), ())``).

    ``pack(sec, nanosec, frame_id, position, velocity, effort)``; the layout of each
    ``frame_id`` is compiled once (a few distinct frames are kept).
    """

    MAX_FRAMES = 8

    def __init__(self, names: Sequence[str], *, position_only: bool = False):
        self.names = tuple(names)
        self.position_only = position_only
        self._structs: dict[str, tuple[struct.Struct, bytes]] = {}

    def _compile(self, frame_id: str) -> tuple[struct.Struct, tuple[Any, ...]]:
        frame = _string(frame_id)
        parts = ["<4siII", f"{len(frame)}s"]
        fixed: list[Any] = [len(frame), frame]
        offset = 12 + len(frame)
        parts.append(f"{_pad(offset, 4)}x")
        offset += _pad(offset, 4)
        names = b"".join(_U32.pack(len(_string(n))) + _string(n)
                         + b"\x00" * _pad(len(_string(n)), 4) for n in self.names)
        # name count, then the names (each 4-aligned, as offset is)
        parts.append(f"I{len(names)}s")
        fixed += [len(self.names), names]
        offset += 4 + len(names)
        counts = [len(self.names)] + [0 if self.position_only else len(self.names)] * 2
        for count in counts:  # position, velocity, effort: count, then the doubles
            pad = _pad(offset, 4)
            parts.append(f"{pad}xI")
            offset += pad + 4
            if count:
                pad = _pad(offset, 8)
                parts.append(f"{pad}x{count}d")
                offset += pad + 8 * count
        compiled = struct.Struct("".join(parts))
        return compiled, tuple(fixed)

    def pack(self, sec: int, nanosec: int, frame_id: str, position: Sequence[float],
             velocity: Sequence[float], effort: Sequence[float]) -> bytes:
        """The serialized message (each sequence has one value per name)."""
        entry = self._structs.get(frame_id)
        if entry is None:
            entry = self._compile(frame_id)
            if len(self._structs) < self.MAX_FRAMES:
                self._structs[frame_id] = entry
        compiled, (frame_length, frame, name_count, names) = entry
        count = len(self.names)
        if self.position_only:
            return compiled.pack(CDR_LE, sec, nanosec, frame_length, frame, name_count,
                                 names, count, *position, 0, 0)
        return compiled.pack(CDR_LE, sec, nanosec, frame_length, frame, name_count, names,
                             count, *position, count, *velocity, count, *effort)


class JointStateFields:
    """What a node reads of a JointState: stamp, frame, names, position and effort
    (velocity is skipped; ``velocity_count`` tells its length)."""

    __slots__ = ("sec", "nanosec", "frame_id", "names", "position", "velocity_count",
                 "effort")

    def __init__(self, sec: int, nanosec: int, frame_id: str, names: tuple[str, ...],
                 position: tuple[float, ...], velocity_count: int,
                 effort: tuple[float, ...]):
        self.sec, self.nanosec, self.frame_id = sec, nanosec, frame_id
        self.names, self.position = names, position
        self.velocity_count, self.effort = velocity_count, effort


def joint_state_from_cdr(raw: bytes, *, max_names: int = 64) -> JointStateFields | None:
    """The fields of a serialized JointState (None: undecodable).

    At most ``max_names`` names are read: a message with more gives ``names`` of
    length 0 and empty arrays (``max_names + 1`` in ``velocity_count`` marks it), read in
    O(1), so a huge message costs nothing.
    """
    if not _plain_le(raw):
        msg = _deserialized(raw, "sensor_msgs.msg", "JointState")
        if msg is None:
            return None
        return JointStateFields(msg.header.stamp.sec, msg.header.stamp.nanosec,
                                msg.header.frame_id, tuple(msg.name),
                                tuple(msg.position), len(msg.velocity), tuple(msg.effort))
    try:
        sec, nanosec, at = _after_header(raw)
        frame_id = raw[16:at - 1].decode()
        at += _pad(at - 4, 4)
        (count,) = _U32.unpack_from(raw, at)
        at += 4
        if count > max_names:
            return JointStateFields(sec, nanosec, frame_id, (), (), max_names + 1, ())
        names = []
        for _ in range(count):
            at += _pad(at - 4, 4)
            (length,) = _U32.unpack_from(raw, at)
            end = at + 4 + length
            if length < 1 or end > len(raw):
                return None
            names.append(raw[at + 4:end - 1].decode())
            at = end
        arrays = []
        for _ in range(3):
            at += _pad(at - 4, 4)
            (size,) = _U32.unpack_from(raw, at)
            at += 4
            if size:
                at += _pad(at - 4, 8)
                if at + 8 * size > len(raw):
                    return None
            arrays.append((at, size))
            at += 8 * size
        (p_at, p_size), (_, v_size), (e_at, e_size) = arrays
        position = struct.unpack_from(f"<{p_size}d", raw, p_at)
        effort = struct.unpack_from(f"<{e_size}d", raw, e_at)
    except (struct.error, UnicodeDecodeError):
        return None
    return JointStateFields(sec, nanosec, frame_id, tuple(names), position, v_size, effort)


# ----------------------------------------------------------------------------- fallback
_CLASSES: dict[str, Any] = {}


def _deserialized(raw: bytes, module: str, name: str) -> Any:
    """``deserialize_message`` of a payload in an encapsulation not read here (None if
    it cannot be decoded)."""
    kind = _CLASSES.get(name)
    if kind is None:
        import importlib
        kind = _CLASSES[name] = getattr(importlib.import_module(module), name)
    try:
        return deserialize_message(raw, kind)
    except Exception:  # noqa: BLE001 - whatever rmw makes of broken bytes
        return None
