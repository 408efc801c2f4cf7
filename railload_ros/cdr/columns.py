# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Sensor messages decoded many at a time into numpy columns.

Decoding the fixed-layout sensor messages one by one with ``typestore.deserialize_cdr`` is
most of the cost of reading a bag.  Here the payloads of each layout group
(:func:`railload_ros.cdr.groups.plan`) are decoded as one 2-D byte array, each field
sliced out at its CDR offset for all messages at once; the rest go through
``deserialize_cdr``.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import Any, TYPE_CHECKING

import numpy as np
from rosbags.serde import SerdeError

from railload_ros.cdr.typestore import stamp_seconds, typestore
from railload_ros.cdr.groups import plan
from railload_ros.cdr.layout import Field, FLUID_PRESSURE, HDR, JOINT_STATE, WRENCH_STAMPED

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from numpy.typing import NDArray


class MessageDecodeError(ValueError):
    """A payload could not be decoded; ``index`` is its position in the batch."""

    def __init__(self, index: int, reason: str) -> None:
        """Initialize with the payload index and the reason."""
        super().__init__(f'message {index}: {reason}')
        self.index = index


def _column_f64(rows: NDArray[np.uint8], field: Field) -> NDArray[np.float64]:
    block = np.ascontiguousarray(rows[:, field.offset:field.offset + 8 * field.count])
    return block.view('<f8').astype(np.float64, copy=False).reshape(rows.shape[0], field.count)


def _column_stamp(rows: NDArray[np.uint8]) -> NDArray[np.float64]:
    block = np.ascontiguousarray(rows[:, HDR:HDR + 8])
    sec = block[:, :4].copy().view('<i4').ravel()
    nsec = block[:, 4:].copy().view('<u4').ravel()
    return stamp_seconds(sec, nsec)


def _deserialize(raw: bytes, msgtype: str, index: int) -> object:
    try:
        return typestore().deserialize_cdr(raw, msgtype)
    except (SerdeError, ValueError, IndexError, struct.error, UnicodeDecodeError) as exc:
        raise MessageDecodeError(index, str(exc) or f'cannot deserialize {msgtype}') from None


def _decode_singly(
    payloads: Sequence[bytes],
    single: list[int],
    msgtype: str,
    stamps: NDArray[np.float64],
    fill: Callable[[int, Any], None],
) -> None:
    """Deserialize the payloads at ``single`` one by one: each stamp into ``stamps``, the
    rest of each message handed to ``fill(index, msg)``."""
    if not single:
        return
    secs, nsecs = [], []
    for i in single:
        msg = _deserialize(payloads[i], msgtype, i)
        secs.append(msg.header.stamp.sec)  # type: ignore[attr-defined]
        nsecs.append(msg.header.stamp.nanosec)  # type: ignore[attr-defined]
        fill(i, msg)
    stamps[single] = stamp_seconds(secs, nsecs)


@dataclass(frozen=True)
class FluidPressures:
    """Decoded FluidPressure messages, a row each."""

    stamp: NDArray[np.float64]
    """Header stamps (s), shape (K,)."""
    fluid_pressure: NDArray[np.float64]
    """Pressure (Pa), shape (K,)."""
    variance: NDArray[np.float64]
    """As sent (Pa²; 0 = unknown), shape (K,)."""


@dataclass(frozen=True)
class Wrenches:
    """Decoded WrenchStamped messages, a row each."""

    stamp: NDArray[np.float64]
    """Header stamps (s), shape (K,)."""
    force: NDArray[np.float64]
    """Shape (K, 3), N."""
    torque: NDArray[np.float64]
    """Shape (K, 3), N m."""


@dataclass(frozen=True)
class JointStates:
    """Decoded JointState messages, a row each, the entries in a fixed column order
    (mapped by name, see :func:`joint_columns`)."""

    stamp: NDArray[np.float64]
    """Header stamps (s), shape (K,); filled in for invalid rows too."""
    position: NDArray[np.float64]
    """Shape (K, columns), NaN in invalid rows."""
    velocity: NDArray[np.float64]
    """Shape (K, columns), NaN in invalid rows or where the message had no velocities."""
    effort: NDArray[np.float64]
    """Shape (K, columns), NaN in invalid rows or where the message had no efforts."""
    valid: NDArray[np.bool_]
    """Shape (K,): names exactly the wanted ones and array lengths consistent."""

    @property
    def entries(self) -> tuple[NDArray[np.float64], ...]:
        """position, velocity and effort, in the order of a JointState's arrays."""
        return self.position, self.velocity, self.effort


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

    def fill(i: int, msg: Any) -> None:
        out.fluid_pressure[i] = msg.fluid_pressure
        out.variance[i] = msg.variance

    _decode_singly(payloads, single, FLUID_PRESSURE, out.stamp, fill)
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

    def fill(i: int, msg: Any) -> None:
        wrench = msg.wrench
        out.force[i] = (wrench.force.x, wrench.force.y, wrench.force.z)
        out.torque[i] = (wrench.torque.x, wrench.torque.y, wrench.torque.z)

    _decode_singly(payloads, single, WRENCH_STAMPED, out.stamp, fill)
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
        for name, target in zip(('position', 'velocity', 'effort'), out.entries):
            if fields[name].count:
                target[np.ix_(group.index, columns)] = _column_f64(group.rows, fields[name])  # type: ignore[arg-type]

    def fill(i: int, msg: Any) -> None:
        arrays = (msg.position, msg.velocity, msg.effort)
        columns = joint_columns(msg.name, tuple(len(a) for a in arrays), wanted)  # type: ignore[arg-type]
        if columns is None:
            return
        out.valid[i] = True
        for values, target in zip(arrays, out.entries):
            if len(values):
                target[i, list(columns)] = values

    _decode_singly(payloads, single, JOINT_STATE, out.stamp, fill)
    return out


def decode_one_by_one(payloads: Sequence[bytes], msgtype: str) -> list[object]:
    """Deserialize payloads with rosbags, one by one (the reference for the bulk decoders)."""
    return [_deserialize(raw, msgtype, i) for i, raw in enumerate(payloads)]
