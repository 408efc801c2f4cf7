# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""One message at a time with ``struct``: the nodes' packers and parsers.

Why: rclpy converts a message between Python and C field by field.  Building a
``WrenchStamped`` in Python and publishing it costs ~11 us, deserializing one into
Python objects ~15 us, a ``FluidPressure`` ~8 us: per sample (nine inputs, twelve
outputs) more than the computation.  Packing the same bytes with a precompiled
``struct.Struct`` and publishing them (``Publisher.publish(bytes)``) costs ~1.5 us, and a
subscription with ``raw=True`` hands over the bytes, of which ``unpack_from`` reads
the fields in ~0.3 us.

The bytes are plain CDR, little endian (encapsulation ``00 01 00 00``), as rmw_fastrtps
writes them; deserializing them gives the very values packed.  The parsers read plain
little-endian payloads only (check :func:`~railload_ros.cdr.layout.is_plain_le` first;
:mod:`railload_ros.nodes.wire` hands the others to rclpy) and give None for one that does
not parse.
"""

from __future__ import annotations

import struct
from typing import Any, Sequence

from railload_ros.cdr.layout import CDR_LE_HEADER, frame_end, HDR, pad, U32

_TWO = struct.Struct('<2d')
_SIX = struct.Struct('<6d')


def _string(text: str) -> bytes:
    """A CDR string's bytes (UTF-8 and the terminating NUL; the length goes before)."""
    return text.encode() + b'\x00'


# ----------------------------------------------------------------------------- wrench
class WrenchPacker:
    """Serialized ``geometry_msgs/WrenchStamped`` of one frame.

    ``pack(sec, nanosec, force, torque)`` gives the bytes of the message with that
    header stamp, ``frame_id`` and wrench (torque zero if not given).
    """

    def __init__(self, frame_id: str):
        self.frame_id = frame_id
        frame = _string(frame_id)
        gap = pad(12 + len(frame), 8)
        self._prefix_struct = struct.Struct(f'<4siII{len(frame)}s{gap}x6d')
        self._frame = frame
        self._length = len(frame)

    def pack(self, sec: int, nanosec: int, force: Sequence[float],
             torque: Sequence[float] = (0.0, 0.0, 0.0)) -> bytes:
        """The serialized message."""
        return self._prefix_struct.pack(CDR_LE_HEADER, sec, nanosec, self._length,
                                        self._frame, force[0], force[1], force[2],
                                        torque[0], torque[1], torque[2])


def read_wrench(raw: bytes) -> tuple[int, int, tuple[float, float, float],
                                     tuple[float, float, float]] | None:
    """(sec, nanosec, force, torque) of a plain little-endian WrenchStamped (None: it
    does not parse)."""
    try:
        sec, nanosec, at = frame_end(raw)
        at += pad(at - HDR, 8)
        values = _SIX.unpack_from(raw, at)
    except struct.error:
        return None
    return sec, nanosec, values[:3], values[3:]


# ----------------------------------------------------------------------------- pressure
def read_fluid_pressure(raw: bytes) -> tuple[int, int, float] | None:
    """(sec, nanosec, fluid_pressure) of a plain little-endian FluidPressure (None: it
    does not parse)."""
    try:
        sec, nanosec, at = frame_end(raw)
        at += pad(at - HDR, 8)
        return sec, nanosec, _TWO.unpack_from(raw, at)[0]
    except struct.error:
        return None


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
        parts = ['<4siII', f'{len(frame)}s']
        fixed: list[Any] = [len(frame), frame]
        offset = 12 + len(frame)
        parts.append(f'{pad(offset, 4)}x')
        offset += pad(offset, 4)
        names = b''.join(U32.pack(len(_string(n))) + _string(n)
                         + b'\x00' * pad(len(_string(n)), 4) for n in self.names)
        # name count, then the names (each 4-aligned, as offset is)
        parts.append(f'I{len(names)}s')
        fixed += [len(self.names), names]
        offset += 4 + len(names)
        counts = [len(self.names)] + [0 if self.position_only else len(self.names)] * 2
        for count in counts:  # position, velocity, effort: count, then the doubles
            gap = pad(offset, 4)
            parts.append(f'{gap}xI')
            offset += gap + 4
            if count:
                gap = pad(offset, 8)
                parts.append(f'{gap}x{count}d')
                offset += gap + 8 * count
        compiled = struct.Struct(''.join(parts))
        return compiled, tuple(fixed)

    def pack(self, sec: int, nanosec: int, frame_id: str, position: Sequence[float],
             velocity: Sequence[float], effort: Sequence[float]) -> bytes:
        """The serialized message (each sequence has one value per name)."""
        entry = self._structs.get(frame_id)
        if entry is None:
            entry = self._compile(frame_id)  # type: ignore[assignment]
            if len(self._structs) < self.MAX_FRAMES:
                self._structs[frame_id] = entry  # type: ignore[assignment]
        compiled, (frame_length, frame, name_count, names) = entry  # type: ignore[misc]
        count = len(self.names)
        if self.position_only:
            return compiled.pack(CDR_LE_HEADER, sec, nanosec, frame_length, frame,
                                 name_count, names, count, *position, 0, 0)
        return compiled.pack(CDR_LE_HEADER, sec, nanosec, frame_length, frame, name_count,
                             names, count, *position, count, *velocity, count, *effort)


class JointStateFields:
    """What a node reads of a JointState: stamp, frame, names, position and effort
    (velocity is skipped; ``velocity_count`` tells its length)."""

    __slots__ = ('sec', 'nanosec', 'frame_id', 'names', 'position', 'velocity_count',
                 'effort')

    def __init__(self, sec: int, nanosec: int, frame_id: str, names: tuple[str, ...],
                 position: tuple[float, ...], velocity_count: int,
                 effort: tuple[float, ...]):
        self.sec, self.nanosec, self.frame_id = sec, nanosec, frame_id
        self.names, self.position = names, position
        self.velocity_count, self.effort = velocity_count, effort


def read_joint_state(raw: bytes, *, max_names: int = 64) -> JointStateFields | None:
    """The fields of a plain little-endian JointState (None: it does not parse).

    At most ``max_names`` names are read: a message with more gives ``names`` of
    length 0 and empty arrays (``max_names + 1`` in ``velocity_count`` marks it), read in
    O(1), so a huge message costs nothing.
    """
    try:
        sec, nanosec, at = frame_end(raw)
        frame_id = raw[HDR + 12:at - 1].decode()
        at += pad(at - HDR, 4)
        (count,) = U32.unpack_from(raw, at)
        at += 4
        if count > max_names:
            return JointStateFields(sec, nanosec, frame_id, (), (), max_names + 1, ())
        names = []
        for _ in range(count):
            at += pad(at - HDR, 4)
            (length,) = U32.unpack_from(raw, at)
            end = at + 4 + length
            if length < 1 or end > len(raw):
                return None
            names.append(raw[at + 4:end - 1].decode())
            at = end
        arrays = []
        for _ in range(3):
            at += pad(at - HDR, 4)
            (size,) = U32.unpack_from(raw, at)
            at += 4
            if size:
                at += pad(at - HDR, 8)
                if at + 8 * size > len(raw):
                    return None
            arrays.append((at, size))
            at += 8 * size
        (p_at, p_size), (_, v_size), (e_at, e_size) = arrays
        position = struct.unpack_from(f'<{p_size}d', raw, p_at)
        effort = struct.unpack_from(f'<{e_size}d', raw, e_at)
    except (struct.error, UnicodeDecodeError):
        return None
    return JointStateFields(sec, nanosec, frame_id, tuple(names), position, v_size, effort)
