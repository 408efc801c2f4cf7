# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Sensor messages serialized many at a time: one template message, its rows tiled.

The template is serialized by rosbags; its layout (:func:`railload_ros.cdr.layout.layout_of`)
tells where the stamp and the float64 fields go, which are written into all K rows at
once.  The payloads are byte for byte what ``typestore.serialize_cdr`` gives.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from railload_ros.cdr.typestore import (
    fluid_pressure_msg,
    joint_state_msg,
    split_stamps,
    typestore,
    wrench_stamped_msg,
)
from railload_ros.cdr.layout import FLUID_PRESSURE, HDR, JOINT_STATE, layout_of, WRENCH_STAMPED

if TYPE_CHECKING:
    from collections.abc import Sequence

    from numpy.typing import ArrayLike, NDArray

    from railload_ros.cdr.layout import Field


def _stamped_rows(template_msg: object, msgtype: str,
                  stamps: NDArray[np.float64]) -> tuple[NDArray[np.uint8], dict[str, Field]]:
    """The serialized template tiled into one row per stamp, the stamps written in; and
    the template's float64 fields."""
    template = bytes(typestore().serialize_cdr(template_msg, msgtype, little_endian=True))
    layout = layout_of(msgtype, template)
    assert layout is not None
    rows = np.tile(np.frombuffer(template, dtype=np.uint8), (stamps.size, 1))
    sec, nsec = split_stamps(stamps)
    rows[:, HDR:HDR + 4] = sec.astype('<i4').view(np.uint8).reshape(-1, 4)
    rows[:, HDR + 4:HDR + 8] = nsec.astype('<u4').view(np.uint8).reshape(-1, 4)
    return rows, layout.fields


def _put_f64(rows: NDArray[np.uint8], field: Field, values: ArrayLike) -> None:
    data = np.ascontiguousarray(
        np.broadcast_to(np.asarray(values, dtype='<f8').reshape(rows.shape[0], -1),
                        (rows.shape[0], field.count)))
    rows[:, field.offset:field.offset + 8 * field.count] = data.view(np.uint8)


def _split_rows(rows: NDArray[np.uint8]) -> list[bytes]:
    length = rows.shape[1]
    buf = rows.tobytes()
    return [buf[i:i + length] for i in range(0, len(buf), length)]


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
    rows, fields = _stamped_rows(fluid_pressure_msg(0.0, 0.0, frame_id=frame_id),
                                 FLUID_PRESSURE, stamps)
    _put_f64(rows, fields['fluid_pressure'],
             np.broadcast_to(np.asarray(pressures_pa, dtype=np.float64), stamps.shape))
    _put_f64(rows, fields['variance'],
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
    rows, fields = _stamped_rows(wrench_stamped_msg(0.0, frame_id, (0, 0, 0)),
                                 WRENCH_STAMPED, stamps)
    shape = (stamps.size, 3)
    _put_f64(rows, fields['force'], np.broadcast_to(np.asarray(force, float), shape))
    torques = np.zeros(shape) if torque is None else np.asarray(torque, float)
    _put_f64(rows, fields['torque'], np.broadcast_to(torques, shape))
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
    rows, fields = _stamped_rows(template_msg, JOINT_STATE, stamps)
    for name, values in arrays.items():
        if width:
            _put_f64(rows, fields[name], values)
    return _split_rows(rows)
