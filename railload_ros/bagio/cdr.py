"""CDR layouts of the sensor messages, decoded and encoded many at a time with numpy.

Decoding the fixed-layout sensor messages one by one with ``typestore.deserialize_cdr`` is
most of the cost of reading a bag.  Messages of one topic almost always share one byte
layout (same ``frame_id`` length, same joint names, same array lengths), so they are
decoded here as a 2-D byte array: the payloads of one layout are concatenated, viewed as
``(K, length)`` ``uint8`` and each field is sliced out at its CDR offset for all K
messages at once.

CDR rules used (XCDR1 plain CDR, as written by ROS 2 and rosbags): a payload starts with a
4-byte encapsulation header (``00 01 00 00`` for little endian) that does not count for
alignment; every primitive is aligned to its own size relative to the byte after the
header; a string is a ``uint32`` length (including the terminating NUL) and the bytes; a
sequence is a ``uint32`` count, then the elements, aligned to the element size only when
the count is not zero.  Up to three trailing padding bytes are accepted, as rosbags does.

A layout is derived from one template message and checked once against
``typestore.deserialize_cdr`` of that template; every message whose layout-defining bytes
equal the template's is decoded with it.  Anything else (big-endian payloads, odd
layouts, more distinct layouts than ``MAX_LAYOUTS``) goes through ``deserialize_cdr``.
"""

from __future__ import annotations

from operator import itemgetter
import struct
from typing import NamedTuple, TYPE_CHECKING

import numpy as np
from rosbags.serde import SerdeError

from .messages import (
    FLUID_PRESSURE,
    fluid_pressure_msg,
    JOINT_STATE,
    joint_state_msg,
    split_stamps,
    stamp_seconds,
    typestore,
    WRENCH_STAMPED,
    wrench_stamped_msg,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    from numpy.typing import ArrayLike, NDArray

#: Encapsulation header of a little-endian plain-CDR payload.
CDR_LE_HEADER = b'\x00\x01\x00\x00'

#: Most distinct layouts decoded in bulk per payload length; the rest are decoded singly.
MAX_LAYOUTS = 64

_HDR = 4  # encapsulation header bytes, not counted for alignment
_U32 = struct.Struct('<I')


class MessageDecodeError(ValueError):
    """A payload could not be decoded; ``index`` is its position in the batch."""

    def __init__(self, index: int, reason: str) -> None:
        """Initialize with the payload index and the reason."""
        super().__init__(f'message {index}: {reason}')
        self.index = index


# --------------------------------------------------------------------------- layouts


class Field(NamedTuple):
    """A run of float64 values inside a payload."""

    offset: int
    """Byte offset in the payload, counting the 4-byte encapsulation header."""
    count: int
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
    return rel + (-rel % size)


def _merged(spans: list[tuple[int, int]]) -> tuple[tuple[int, int], ...]:
    merged: list[tuple[int, int]] = []
    for start, end in spans:
        if merged and merged[-1][1] == start:
            merged[-1] = (merged[-1][0], end)
        else:
            merged.append((start, end))
    return tuple(merged)


def _header_end(raw: bytes) -> int | None:
    """CDR-relative offset just after ``header.frame_id``, or None if it does not fit."""
    if len(raw) < _HDR + 12:
        return None
    flen = _U32.unpack_from(raw, _HDR + 8)[0]
    if flen < 1 or _HDR + 12 + flen > len(raw) or raw[_HDR + 11 + flen] != 0:
        return None
    return 12 + flen


def layout_of(msgtype: str, raw: bytes) -> Layout | None:
    """Walk one little-endian payload and return its layout.

    Args:
        msgtype: One of ``JOINT_STATE``, ``FLUID_PRESSURE``, ``WRENCH_STAMPED``.
        raw: The payload.

    Returns:
        The layout, or None if the payload does not parse or has more than three bytes
        after its last field.

    """
    if raw[:2] != CDR_LE_HEADER[:2]:
        return None
    rel = _header_end(raw)
    if rel is None:
        return None
    key_spans = [(_HDR + 8, _HDR + 12)]
    names: tuple[str, ...] = ()
    fields: dict[str, Field] = {}
    if msgtype == FLUID_PRESSURE:
        rel = _align(rel, 8)
        fields['fluid_pressure'] = Field(_HDR + rel, 1)
        fields['variance'] = Field(_HDR + rel + 8, 1)
        rel += 16
    elif msgtype == WRENCH_STAMPED:
        rel = _align(rel, 8)
        fields['force'] = Field(_HDR + rel, 3)
        fields['torque'] = Field(_HDR + rel + 24, 3)
        rel += 48
    elif msgtype == JOINT_STATE:
        parsed = _walk_joint_state(raw, rel, key_spans, fields)
        if parsed is None:
            return None
        rel, names = parsed
    else:
        return None
    size = _HDR + rel
    if not size <= len(raw) <= size + 3:
        return None
    return Layout(size, _merged(key_spans), fields, names)


def _walk_joint_state(
    raw: bytes,
    rel: int,
    key_spans: list[tuple[int, int]],
    fields: dict[str, Field],
) -> tuple[int, tuple[str, ...]] | None:
    end = len(raw) - _HDR
    rel = _align(rel, 4)
    if rel + 4 > end:
        return None
    count = _U32.unpack_from(raw, _HDR + rel)[0]
    key_spans.append((_HDR + rel, _HDR + rel + 4))
    rel += 4
    if count > end // 4:
        return None
    names = []
    for _ in range(count):
        rel = _align(rel, 4)
        if rel + 4 > end:
            return None
        slen = _U32.unpack_from(raw, _HDR + rel)[0]
        if slen < 1 or rel + 4 + slen > end or raw[_HDR + rel + 3 + slen] != 0:
            return None
        key_spans.append((_HDR + rel, _HDR + rel + 4 + slen))
        try:
            names.append(raw[_HDR + rel + 4:_HDR + rel + 3 + slen].decode())
        except UnicodeDecodeError:
            return None
        rel += 4 + slen
    for name in ('position', 'velocity', 'effort'):
        rel = _align(rel, 4)
        if rel + 4 > end:
            return None
        count = _U32.unpack_from(raw, _HDR + rel)[0]
        key_spans.append((_HDR + rel, _HDR + rel + 4))
        rel += 4
        if count:
            rel = _align(rel, 8)
        if rel + 8 * count > end:
            return None
        fields[name] = Field(_HDR + rel, count)
        rel += 8 * count
    return rel, tuple(names)


def _f64_bytes(values: object) -> bytes:
    return np.asarray(values, dtype='<f8').tobytes()


def _agrees(msgtype: str, raw: bytes, layout: Layout) -> bool:
    """Whether the layout reads the template exactly as ``deserialize_cdr`` does."""
    try:
        msg = typestore().deserialize_cdr(raw, msgtype)
    except (SerdeError, ValueError, IndexError, struct.error):
        return False
    stamp = msg.header.stamp  # type: ignore[attr-defined]
    if struct.unpack_from('<iI', raw, _HDR) != (stamp.sec, stamp.nanosec):
        return False

    def same(name: str, values: object) -> bool:
        field = layout.fields[name]
        return raw[field.offset:field.offset + 8 * field.count] == _f64_bytes(values)

    if msgtype == FLUID_PRESSURE:
        return (same('fluid_pressure', msg.fluid_pressure)  # type: ignore[attr-defined]
                and same('variance', msg.variance))  # type: ignore[attr-defined]
    if msgtype == WRENCH_STAMPED:
        wrench = msg.wrench  # type: ignore[attr-defined]
        return (same('force', [wrench.force.x, wrench.force.y, wrench.force.z])
                and same('torque', [wrench.torque.x, wrench.torque.y, wrench.torque.z]))
    return (tuple(msg.name) == layout.names  # type: ignore[attr-defined]
            and all(same(k, getattr(msg, k)) for k in ('position', 'velocity', 'effort')))


class _Group(NamedTuple):
    index: NDArray[np.intp]
    rows: NDArray[np.uint8]
    layout: Layout


def _subset(payloads: Sequence[bytes], index: NDArray[np.intp]) -> list[bytes]:
    if index.size == 1:
        return [payloads[int(index[0])]]
    return list(itemgetter(*index.tolist())(payloads))


def _same_key(
    rows: NDArray[np.uint8],
    pending: NDArray[np.intp],
    first: int,
    spans: tuple[tuple[int, int], ...],
) -> NDArray[np.bool_]:
    """Which pending rows have the template row's bytes in every key span."""
    candidates = rows if pending.size == rows.shape[0] else rows[pending]
    match = np.ones(pending.size, dtype=bool)
    for start, end in spans:
        match &= (candidates[:, start:end] == rows[first, start:end]).all(axis=1)
    return match


def plan(
    payloads: Sequence[bytes],
    msgtype: str,
    *,
    max_layouts: int = MAX_LAYOUTS,
) -> tuple[list[_Group], list[int]]:
    """Sort payloads into groups of one layout each and the rest.

    Args:
        payloads: Raw CDR payloads of one message type.
        msgtype: Their type.
        max_layouts: Most layouts per payload length decoded in bulk.

    Returns:
        The groups (payload indices, ``(K, length)`` byte rows, layout) and the indices of
        the payloads to decode one by one.

    """
    count = len(payloads)
    groups: list[_Group] = []
    single: list[int] = []
    if not count:
        return groups, single
    lengths = np.fromiter(map(len, payloads), dtype=np.int64, count=count)
    distinct = np.unique(lengths)
    for length in distinct.tolist():
        if distinct.size == 1:
            index = np.arange(count, dtype=np.intp)
            buf = b''.join(payloads)
        else:
            index = np.flatnonzero(lengths == length)
            buf = b''.join(_subset(payloads, index))
        if length < _HDR + 12:
            single.extend(index.tolist())
            continue
        rows = np.frombuffer(buf, dtype=np.uint8).reshape(index.size, length)
        little = (rows[:, 0] == 0) & (rows[:, 1] == 1)
        single.extend(index[~little].tolist())
        pending = np.flatnonzero(little)
        layouts = 0
        while pending.size:
            first = int(pending[0])
            template = rows[first].tobytes()
            layout = layout_of(msgtype, template)
            if layout is None:
                single.append(int(index[first]))
                pending = pending[1:]
                continue
            if layouts >= max_layouts:
                single.extend(index[pending].tolist())
                break
            layouts += 1
            match = _same_key(rows, pending, first, layout.key)
            members = pending[match]
            pending = pending[~match]
            if not _agrees(msgtype, template, layout):
                single.extend(index[members].tolist())
            elif members.size == rows.shape[0]:
                groups.append(_Group(index, rows, layout))
            else:
                groups.append(_Group(index[members], rows[members], layout))
    single.sort()
    return groups, single


def _column_f64(rows: NDArray[np.uint8], field: Field) -> NDArray[np.float64]:
    block = np.ascontiguousarray(rows[:, field.offset:field.offset + 8 * field.count])
    return block.view('<f8').astype(np.float64, copy=False).reshape(rows.shape[0], field.count)


def _column_stamp(rows: NDArray[np.uint8]) -> NDArray[np.float64]:
    block = np.ascontiguousarray(rows[:, _HDR:_HDR + 8])
    sec = block[:, :4].copy().view('<i4').ravel()
    nsec = block[:, 4:].copy().view('<u4').ravel()
    return stamp_seconds(sec, nsec)


def _deserialize(raw: bytes, msgtype: str, index: int) -> object:
    try:
        return typestore().deserialize_cdr(raw, msgtype)
    except (SerdeError, ValueError, IndexError, struct.error, UnicodeDecodeError) as exc:
        raise MessageDecodeError(index, str(exc) or f'cannot deserialize {msgtype}') from None


def _msg_stamp(msg: object) -> tuple[int, int]:
    stamp = msg.header.stamp  # type: ignore[attr-defined]
    return stamp.sec, stamp.nanosec


# --------------------------------------------------------------------------- decoders


class FluidPressures(NamedTuple):
    """Decoded FluidPressure messages."""

    stamp: NDArray[np.float64]
    fluid_pressure: NDArray[np.float64]
    variance: NDArray[np.float64]


class Wrenches(NamedTuple):
    """Decoded WrenchStamped messages."""

    stamp: NDArray[np.float64]
    force: NDArray[np.float64]
    torque: NDArray[np.float64]


class JointStates(NamedTuple):
    """Decoded JointState messages, columns mapped by name."""

    stamp: NDArray[np.float64]
    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    effort: NDArray[np.float64]
    valid: NDArray[np.bool_]


def decode_fluid_pressures(payloads: Sequence[bytes]) -> FluidPressures:
    """Decode ``sensor_msgs/msg/FluidPressure`` payloads in bulk.

    Args:
        payloads: Raw CDR payloads.

    Returns:
        Header stamps (s), pressures (Pa) and variances, shape (K,).

    Raises:
        MessageDecodeError: A payload cannot be deserialized.

    """
    count = len(payloads)
    out = FluidPressures(np.empty(count), np.empty(count), np.empty(count))
    groups, single = plan(payloads, FLUID_PRESSURE)
    for group in groups:
        out.stamp[group.index] = _column_stamp(group.rows)
        out.fluid_pressure[group.index] = _column_f64(
            group.rows, group.layout.fields['fluid_pressure'])[:, 0]
        out.variance[group.index] = _column_f64(group.rows, group.layout.fields['variance'])[:, 0]
    if single:
        secs, nsecs = [], []
        for i in single:
            msg = _deserialize(payloads[i], FLUID_PRESSURE, i)
            sec, nsec = _msg_stamp(msg)
            secs.append(sec)
            nsecs.append(nsec)
            out.fluid_pressure[i] = msg.fluid_pressure  # type: ignore[attr-defined]
            out.variance[i] = msg.variance  # type: ignore[attr-defined]
        out.stamp[single] = stamp_seconds(secs, nsecs)
    return out


def decode_wrenches(payloads: Sequence[bytes]) -> Wrenches:
    """Decode ``geometry_msgs/msg/WrenchStamped`` payloads in bulk.

    Args:
        payloads: Raw CDR payloads.

    Returns:
        Header stamps (s), shape (K,); forces and torques, shape (K, 3).

    Raises:
        MessageDecodeError: A payload cannot be deserialized.

    """
    count = len(payloads)
    out = Wrenches(np.empty(count), np.empty((count, 3)), np.empty((count, 3)))
    groups, single = plan(payloads, WRENCH_STAMPED)
    for group in groups:
        out.stamp[group.index] = _column_stamp(group.rows)
        out.force[group.index] = _column_f64(group.rows, group.layout.fields['force'])
        out.torque[group.index] = _column_f64(group.rows, group.layout.fields['torque'])
    if single:
        secs, nsecs = [], []
        for i in single:
            msg = _deserialize(payloads[i], WRENCH_STAMPED, i)
            sec, nsec = _msg_stamp(msg)
            secs.append(sec)
            nsecs.append(nsec)
            wrench = msg.wrench  # type: ignore[attr-defined]
            out.force[i] = (wrench.force.x, wrench.force.y, wrench.force.z)
            out.torque[i] = (wrench.torque.x, wrench.torque.y, wrench.torque.z)
        out.stamp[single] = stamp_seconds(secs, nsecs)
    return out


def joint_columns(
    names: Sequence[str],
    counts: tuple[int, int, int],
    wanted: Sequence[str],
) -> tuple[int, ...] | None:
    """Columns of a JointState's entries in the ``wanted`` order, or None if it is invalid.

    A message is valid when its names are exactly the wanted names in any order (none
    missing, duplicated or unknown), ``position`` has one value per name, and ``velocity``
    and ``effort`` each have one value per name or none.

    Args:
        names: The message's ``name``.
        counts: Lengths of its ``position``, ``velocity`` and ``effort``.
        wanted: The names in output column order.

    Returns:
        For each entry of the message, its output column.

    """
    size = len(wanted)
    if len(names) != size or set(names) != set(wanted) or len(set(names)) != size:
        return None
    if counts[0] != size or counts[1] not in (0, size) or counts[2] not in (0, size):
        return None
    column = {name: i for i, name in enumerate(wanted)}
    return tuple(column[name] for name in names)


def decode_joint_states(payloads: Sequence[bytes], wanted: Sequence[str]) -> JointStates:
    """Decode ``sensor_msgs/msg/JointState`` payloads in bulk, mapping entries by name.

    Args:
        payloads: Raw CDR payloads.
        wanted: Joint names in output column order (e.g. ``STROKE_NAMES``).

    Returns:
        Header stamps (s), shape (K,); position, velocity and effort, shape
        (K, len(wanted)), NaN where a message is invalid (see ``joint_columns``) or has no
        velocity/effort; ``valid`` (K,).

    Raises:
        MessageDecodeError: A payload cannot be deserialized.

    """
    count, width = len(payloads), len(wanted)
    out = JointStates(
        np.empty(count),
        np.full((count, width), np.nan),
        np.full((count, width), np.nan),
        np.full((count, width), np.nan),
        np.zeros(count, dtype=bool),
    )
    groups, single = plan(payloads, JOINT_STATE)
    for group in groups:
        fields = group.layout.fields
        out.stamp[group.index] = _column_stamp(group.rows)
        counts = (fields['position'].count, fields['velocity'].count, fields['effort'].count)
        columns = joint_columns(group.layout.names, counts, wanted)
        if columns is None:
            continue
        out.valid[group.index] = True
        for name, target in zip(('position', 'velocity', 'effort'), out[1:4]):
            if fields[name].count:
                target[np.ix_(group.index, columns)] = _column_f64(group.rows, fields[name])
    if single:
        secs, nsecs = [], []
        for i in single:
            msg = _deserialize(payloads[i], JOINT_STATE, i)
            sec, nsec = _msg_stamp(msg)
            secs.append(sec)
            nsecs.append(nsec)
            arrays = (msg.position, msg.velocity, msg.effort)  # type: ignore[attr-defined]
            columns = joint_columns(
                msg.name, tuple(len(a) for a in arrays), wanted)  # type: ignore[attr-defined]
            if columns is None:
                continue
            out.valid[i] = True
            for values, target in zip(arrays, out[1:4]):
                if len(values):
                    target[i, list(columns)] = values
        out.stamp[single] = stamp_seconds(secs, nsecs)
    return out


def decode_one_by_one(payloads: Sequence[bytes], msgtype: str) -> list[object]:
    """Deserialize payloads with rosbags, one by one (the reference for the bulk decoders)."""
    return [_deserialize(raw, msgtype, i) for i, raw in enumerate(payloads)]


# --------------------------------------------------------------------------- encoders


def _tile(template: bytes, count: int) -> NDArray[np.uint8]:
    return np.tile(np.frombuffer(template, dtype=np.uint8), (count, 1))


def _put_stamps(rows: NDArray[np.uint8], stamps_s: ArrayLike) -> None:
    sec, nsec = split_stamps(stamps_s)
    rows[:, _HDR:_HDR + 4] = sec.astype('<i4').view(np.uint8).reshape(-1, 4)
    rows[:, _HDR + 4:_HDR + 8] = nsec.astype('<u4').view(np.uint8).reshape(-1, 4)


def _put_f64(rows: NDArray[np.uint8], field: Field, values: ArrayLike) -> None:
    data = np.ascontiguousarray(
        np.broadcast_to(np.asarray(values, dtype='<f8').reshape(rows.shape[0], -1),
                        (rows.shape[0], field.count)))
    rows[:, field.offset:field.offset + 8 * field.count] = data.view(np.uint8)


def _split_rows(rows: NDArray[np.uint8]) -> list[bytes]:
    length = rows.shape[1]
    buf = rows.tobytes()
    return [buf[i:i + length] for i in range(0, len(buf), length)]


def _serialize(msg: object, msgtype: str) -> bytes:
    return bytes(typestore().serialize_cdr(msg, msgtype, little_endian=True))


def _stamps_1d(stamps_s: ArrayLike) -> NDArray[np.float64]:
    stamps = np.asarray(stamps_s, dtype=np.float64)
    if stamps.ndim != 1:
        msg = 'stamps must be one-dimensional'
        raise ValueError(msg)
    return stamps


def encode_fluid_pressures(
    stamps_s: ArrayLike,
    pressures_pa: ArrayLike,
    *,
    variance: ArrayLike = 0.0,
    frame_id: str = '',
) -> list[bytes]:
    """Serialize many ``sensor_msgs/msg/FluidPressure`` messages of one frame at once.

    Args:
        stamps_s: Header stamps (s), shape (K,).
        pressures_pa: Pressures (Pa), shape (K,) or scalar.
        variance: Variances, shape (K,) or scalar.
        frame_id: Header frame.

    Returns:
        K payloads, byte for byte what ``typestore.serialize_cdr`` gives.

    """
    stamps = _stamps_1d(stamps_s)
    if not stamps.size:
        return []
    template = _serialize(fluid_pressure_msg(0.0, 0.0, frame_id=frame_id), FLUID_PRESSURE)
    layout = layout_of(FLUID_PRESSURE, template)
    assert layout is not None
    rows = _tile(template, stamps.size)
    _put_stamps(rows, stamps)
    _put_f64(rows, layout.fields['fluid_pressure'],
             np.broadcast_to(np.asarray(pressures_pa, dtype=np.float64), stamps.shape))
    _put_f64(rows, layout.fields['variance'],
             np.broadcast_to(np.asarray(variance, dtype=np.float64), stamps.shape))
    return _split_rows(rows)


def encode_wrenches(
    stamps_s: ArrayLike,
    frame_id: str,
    force: ArrayLike,
    torque: ArrayLike | None = None,
) -> list[bytes]:
    """Serialize many ``geometry_msgs/msg/WrenchStamped`` messages of one frame at once.

    Args:
        stamps_s: Header stamps (s), shape (K,).
        frame_id: Header frame.
        force: Forces (N), shape (K, 3) or (3,).
        torque: Torques (N m), shape (K, 3) or (3,); zero if None.

    Returns:
        K payloads, byte for byte what ``typestore.serialize_cdr`` gives.

    """
    stamps = _stamps_1d(stamps_s)
    if not stamps.size:
        return []
    template = _serialize(wrench_stamped_msg(0.0, frame_id, (0, 0, 0)), WRENCH_STAMPED)
    layout = layout_of(WRENCH_STAMPED, template)
    assert layout is not None
    rows = _tile(template, stamps.size)
    _put_stamps(rows, stamps)
    shape = (stamps.size, 3)
    _put_f64(rows, layout.fields['force'], np.broadcast_to(np.asarray(force, float), shape))
    torques = np.zeros(shape) if torque is None else np.asarray(torque, float)
    _put_f64(rows, layout.fields['torque'], np.broadcast_to(torques, shape))
    return _split_rows(rows)


def encode_joint_states(
    stamps_s: ArrayLike,
    names: Sequence[str],
    position: ArrayLike,
    *,
    velocity: ArrayLike | None = None,
    effort: ArrayLike | None = None,
    frame_id: str = '',
) -> list[bytes]:
    """Serialize many ``sensor_msgs/msg/JointState`` messages with the same names at once.

    Args:
        stamps_s: Header stamps (s), shape (K,).
        names: Joint names, the same in every message.
        position: Positions, shape (K, len(names)).
        velocity: Velocities, shape (K, len(names)); empty in every message if None.
        effort: Efforts, shape (K, len(names)); empty in every message if None.
        frame_id: Header frame.

    Returns:
        K payloads, byte for byte what ``typestore.serialize_cdr`` gives.

    """
    stamps = _stamps_1d(stamps_s)
    if not stamps.size:
        return []
    width = len(names)
    shape = (stamps.size, width)
    arrays = {'position': np.broadcast_to(np.asarray(position, dtype=np.float64), shape)}
    if velocity is not None:
        arrays['velocity'] = np.broadcast_to(np.asarray(velocity, dtype=np.float64), shape)
    if effort is not None:
        arrays['effort'] = np.broadcast_to(np.asarray(effort, dtype=np.float64), shape)
    zeros = [0.0] * width
    template_msg = joint_state_msg(
        0.0, names, zeros,
        velocity=zeros if velocity is not None else (),
        effort=zeros if effort is not None else (),
        frame_id=frame_id,
    )
    template = _serialize(template_msg, JOINT_STATE)
    layout = layout_of(JOINT_STATE, template)
    assert layout is not None
    rows = _tile(template, stamps.size)
    _put_stamps(rows, stamps)
    for name, values in arrays.items():
        if width:
            _put_f64(rows, layout.fields[name], values)
    return _split_rows(rows)
