# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""CDR primitives and the byte layout of one sensor message.

A layout lists where the float64 fields of a payload lie and which bytes determine that
(the ``frame_id`` length, the joint names, the array counts): messages of one topic almost
always share one layout, which :mod:`railload_ros.cdr.columns` uses to decode them in bulk.
"""

from __future__ import annotations

import struct
from typing import NamedTuple

#: Encapsulation header of a little-endian plain-CDR payload.
CDR_LE_HEADER = b'\x00\x01\x00\x00'
#: Encapsulation header bytes, not counted for alignment.
HDR = 4

JOINT_STATE = 'sensor_msgs/msg/JointState'
FLUID_PRESSURE = 'sensor_msgs/msg/FluidPressure'
WRENCH_STAMPED = 'geometry_msgs/msg/WrenchStamped'

U32 = struct.Struct('<I')
#: ``header.stamp.sec``, ``header.stamp.nanosec`` and the ``frame_id`` length (with NUL).
HEADER = struct.Struct('<iII')
#: ``header.stamp`` (sec, nanosec), little endian.
STAMP = struct.Struct('<iI')
_STAMP = {'<': STAMP, '>': struct.Struct('>iI')}


def pad(offset: int, size: int) -> int:
    """Bytes to add after ``offset`` (counted after the encapsulation header) so that the
    next field of ``size`` bytes is aligned."""
    return -offset % size


def is_plain_le(raw: bytes) -> bool:
    """Whether a payload is plain CDR, little endian (what this package reads)."""
    return raw[:2] == CDR_LE_HEADER[:2]


def peek_stamp(raw: bytes) -> tuple[int, int] | None:
    """(sec, nanosec) of the header stamp of a serialized message, either byte order,
    read without decoding the rest (None: too short, or nanosec out of range)."""
    try:
        sec, nanosec = _STAMP['<' if raw[1] & 1 else '>'].unpack_from(raw, HDR)
    except (struct.error, IndexError):
        return None
    if not 0 <= nanosec < 1_000_000_000:
        return None
    return sec, nanosec


def peek_stamp_ns(raw: bytes) -> int | None:
    """The header stamp of a serialized message [ns] (see :func:`peek_stamp`)."""
    stamp = peek_stamp(raw)
    return None if stamp is None else stamp[0] * 1_000_000_000 + stamp[1]


def peek_name_count(raw: bytes) -> int | None:
    """The length of a serialized JointState's ``name`` sequence, read in O(1)."""
    try:
        endian = '<' if raw[1] & 1 else '>'
        (frame_length,) = struct.unpack_from(endian + 'I', raw, HDR + 8)
        at = HDR + 12 + frame_length
        at += pad(at - HDR, 4)
        (count,) = struct.unpack_from(endian + 'I', raw, at)
    except (struct.error, IndexError):
        return None
    return count


def frame_end(raw: bytes) -> tuple[int, int, int]:
    """(sec, nanosec, payload offset after ``frame_id``) of a plain little-endian payload.

    Raises:
        struct.error: The header or ``frame_id`` does not fit into the payload.

    """
    sec, nanosec, length = HEADER.unpack_from(raw, HDR)
    end = HDR + 12 + length
    if end > len(raw):
        raise struct.error('frame_id beyond the payload')
    return sec, nanosec, end


# --------------------------------------------------------------------------- layouts


class Field(NamedTuple):
    """A run of float64 values inside a payload."""

    offset: int
    """Byte offset in the payload, counting the 4-byte encapsulation header."""
    count: int  # type: ignore[assignment]
    """Number of float64 values."""


class Layout(NamedTuple):
    """Byte layout of one message shape."""

    size: int
    """Payload bytes up to the end of the last field (trailing padding excluded)."""
    key: tuple[tuple[int, int], ...]
    """Byte spans [start, end) that determine the layout; equal bytes mean equal layout."""
    fields: dict[str, Field]
    """float64 fields by name (``fluid_pressure``, ``force``, ``position``, ...)."""
    names: tuple[str, ...]
    """JointState ``name`` entries; empty for other types."""


def _align(rel: int, size: int) -> int:
    return rel + pad(rel, size)


def _merged(spans: list[tuple[int, int]]) -> tuple[tuple[int, int], ...]:
    merged: list[tuple[int, int]] = []
    for start, end in spans:
        if merged and merged[-1][1] == start:
            merged[-1] = (merged[-1][0], end)
        else:
            merged.append((start, end))
    return tuple(merged)


def _header_end(raw: bytes) -> int | None:
    """CDR-relative offset just after a NUL-terminated ``header.frame_id`` (None: it does
    not fit)."""
    if len(raw) < HDR + 12:
        return None
    flen = U32.unpack_from(raw, HDR + 8)[0]
    if flen < 1 or HDR + 12 + flen > len(raw) or raw[HDR + 11 + flen] != 0:
        return None
    return 12 + flen


def layout_of(msgtype: str, raw: bytes) -> Layout | None:
    """Walk one little-endian payload and return its layout.

    Args:
        msgtype: One of ``JOINT_STATE``, ``FLUID_PRESSURE``, ``WRENCH_STAMPED``.
        raw: The payload.

    Returns:
        The layout, or None if the payload does not parse or has more than three bytes
        after its last field (rosbags accepts up to three bytes of trailing padding).

    """
    if not is_plain_le(raw):
        return None
    rel = _header_end(raw)
    if rel is None:
        return None
    key_spans = [(HDR + 8, HDR + 12)]
    names: tuple[str, ...] = ()
    fields: dict[str, Field] = {}
    if msgtype == FLUID_PRESSURE:
        rel = _align(rel, 8)
        fields['fluid_pressure'] = Field(HDR + rel, 1)
        fields['variance'] = Field(HDR + rel + 8, 1)
        rel += 16
    elif msgtype == WRENCH_STAMPED:
        rel = _align(rel, 8)
        fields['force'] = Field(HDR + rel, 3)
        fields['torque'] = Field(HDR + rel + 24, 3)
        rel += 48
    elif msgtype == JOINT_STATE:
        parsed = _walk_joint_state(raw, rel, key_spans, fields)
        if parsed is None:
            return None
        rel, names = parsed
    else:
        return None
    size = HDR + rel
    if not size <= len(raw) <= size + 3:
        return None
    return Layout(size, _merged(key_spans), fields, names)


def _count_at(raw: bytes, rel: int, key_spans: list[tuple[int, int]]) -> tuple[int, int] | None:
    """(sequence count, offset after it) of the ``uint32`` count at ``rel`` (aligned
    first), its bytes added to ``key_spans``; None if it does not fit."""
    rel = _align(rel, 4)
    if rel + 4 > len(raw) - HDR:
        return None
    key_spans.append((HDR + rel, HDR + rel + 4))
    return U32.unpack_from(raw, HDR + rel)[0], rel + 4


def _walk_joint_state(
    raw: bytes,
    rel: int,
    key_spans: list[tuple[int, int]],
    fields: dict[str, Field],
) -> tuple[int, tuple[str, ...]] | None:
    end = len(raw) - HDR
    counted = _count_at(raw, rel, key_spans)
    if counted is None:
        return None
    count, rel = counted
    if count > end // 4:
        return None
    names = []
    for _ in range(count):
        rel = _align(rel, 4)
        if rel + 4 > end:
            return None
        slen = U32.unpack_from(raw, HDR + rel)[0]
        if slen < 1 or rel + 4 + slen > end or raw[HDR + rel + 3 + slen] != 0:
            return None
        key_spans.append((HDR + rel, HDR + rel + 4 + slen))
        try:
            names.append(raw[HDR + rel + 4:HDR + rel + 3 + slen].decode())
        except UnicodeDecodeError:
            return None
        rel += 4 + slen
    for name in ('position', 'velocity', 'effort'):
        counted = _count_at(raw, rel, key_spans)
        if counted is None:
            return None
        count, rel = counted
        if count:
            rel = _align(rel, 8)
        if rel + 8 * count > end:
            return None
        fields[name] = Field(HDR + rel, count)
        rel += 8 * count
    return rel, tuple(names)
