# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The Jazzy typestore, time conversion and builders of the messages railload_ros uses.

The typestore is rosbags' ROS 2 Jazzy store with railload_msgs' types added from their
.msg files (installed: ``share/railload_msgs/msg`` under an AMENT_PREFIX_PATH prefix; in
the source tree: ``railload_msgs/msg`` beside the package).

The builders take plain numbers and return rosbags message objects of the ROS 2 Jazzy
typestore, ready for ``BagWriter.write`` or ``typestore().serialize_cdr``.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from rosbags.typesys import get_types_from_msg, get_typestore, Stores

from railload_ros.cdr.layout import FLUID_PRESSURE, JOINT_STATE, WRENCH_STAMPED

if TYPE_CHECKING:
    from collections.abc import Sequence

    from numpy.typing import ArrayLike, NDArray
    from rosbags.typesys.store import Typestore

BOOL = 'std_msgs/msg/Bool'
IMU = 'sensor_msgs/msg/Imu'


#: The package whose message definitions are added to the typestore.
OWN_INTERFACES = 'railload_msgs'


def own_msg_files() -> list[Path]:
    """railload_msgs' .msg files: the first install on AMENT_PREFIX_PATH that has them,
    else the source tree's (empty if neither is there)."""
    prefixes = [Path(p) for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    folders = [p / 'share' / OWN_INTERFACES / 'msg' for p in prefixes]
    folders.append(Path(__file__).resolve().parents[2] / OWN_INTERFACES / 'msg')
    for folder in folders:
        files = sorted(folder.glob('*.msg'))
        if files:
            return files
    return []


@lru_cache(maxsize=1)
def typestore() -> Typestore:
    """The ROS 2 Jazzy typestore of rosbags with railload_msgs' types (created once)."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for path in own_msg_files():
        types.update(get_types_from_msg(path.read_text(encoding='utf-8'),
                                        f'{OWN_INTERFACES}/msg/{path.stem}'))
    store.register(types)
    return store


# --------------------------------------------------------------------------- stamps


def split_stamps(stamps_s: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Split float seconds into ``builtin_interfaces/Time`` (sec, nanosec), rounded to 1 ns.

    The fraction ``s - floor(s)`` is exact in floating point, so the nanoseconds are the
    nearest integer to the float's own value (ties to even).

    Args:
        stamps_s: Times in seconds, any shape.

    Returns:
        Arrays ``sec`` and ``nanosec`` (int64, same shape), ``0 <= nanosec < 1e9``.

    Raises:
        ValueError: A time is not finite or ``sec`` does not fit into int32.

    """
    stamps = np.asarray(stamps_s, dtype=np.float64)
    if not np.all(np.isfinite(stamps)):
        msg = 'stamps must be finite'
        raise ValueError(msg)
    sec = np.floor(stamps)
    nsec = np.rint((stamps - sec) * 1e9)
    carry = nsec >= 1e9
    sec = np.where(carry, sec + 1.0, sec)
    nsec = np.where(carry, nsec - 1e9, nsec)
    if np.any(sec < -(2**31)) or np.any(sec > 2**31 - 1):
        msg = 'stamps outside the int32 seconds of builtin_interfaces/Time'
        raise ValueError(msg)
    return sec.astype(np.int64), nsec.astype(np.int64)


def stamp_ns(stamps_s: ArrayLike) -> NDArray[np.int64]:
    """Integer nanoseconds of float-second times, consistent with ``split_stamps``."""
    sec, nsec = split_stamps(stamps_s)
    return sec * 1_000_000_000 + nsec


def stamp_seconds(sec: ArrayLike, nanosec: ArrayLike) -> NDArray[np.float64]:
    """Float seconds ``sec + nanosec * 1e-9`` of stamps (the one formula used everywhere)."""
    return (np.asarray(sec, dtype=np.float64)
            + np.asarray(nanosec, dtype=np.float64) * 1e-9)


def ns_seconds(timestamps_ns: ArrayLike) -> NDArray[np.float64]:
    """Float seconds of integer nanosecond times (bag receive times), as ``stamp_seconds``."""
    ns = np.asarray(timestamps_ns, dtype=np.int64)
    return stamp_seconds(ns // 1_000_000_000, ns % 1_000_000_000)


# --------------------------------------------------------------------------- builders


def time_msg(stamp_s: float) -> object:
    """``builtin_interfaces/msg/Time`` of float seconds, rounded to the nanosecond."""
    sec, nsec = split_stamps(stamp_s)
    time_cls = typestore().types['builtin_interfaces/msg/Time']
    return time_cls(sec=int(sec), nanosec=int(nsec))


def header_msg(stamp_s: float, frame_id: str = '') -> object:
    """``std_msgs/msg/Header`` with a stamp from float seconds."""
    header_cls = typestore().types['std_msgs/msg/Header']
    return header_cls(stamp=time_msg(stamp_s), frame_id=frame_id)  # type: ignore[arg-type]


def _float_array(values: ArrayLike) -> NDArray[np.float64]:
    return np.array(values, dtype=np.float64).reshape(-1)


def joint_state_msg(
    stamp_s: float,
    names: Sequence[str],
    position: ArrayLike,
    velocity: ArrayLike = (),
    effort: ArrayLike = (),
    frame_id: str = '',
) -> object:
    """``sensor_msgs/msg/JointState`` from plain numbers.

    Args:
        stamp_s: Header stamp (s).
        names: Joint names.
        position: Positions (rad or m), one per name (not checked, so that invalid
            messages can be built for tests).
        velocity: Velocities, one per name or none.
        effort: Efforts, one per name or none.
        frame_id: Header frame.

    Returns:
        The message object.

    """
    cls = typestore().types[JOINT_STATE]
    return cls(
        header=header_msg(stamp_s, frame_id),  # type: ignore[arg-type]
        name=list(names),
        position=_float_array(position),
        velocity=_float_array(velocity),
        effort=_float_array(effort),
    )


def fluid_pressure_msg(
    stamp_s: float,
    pa: float,
    variance: float = 0.0,
    frame_id: str = '',
) -> object:
    """``sensor_msgs/msg/FluidPressure`` of a pressure in Pa."""
    cls = typestore().types[FLUID_PRESSURE]
    return cls(header=header_msg(stamp_s, frame_id), fluid_pressure=float(pa),  # type: ignore[arg-type]
               variance=float(variance))


def wrench_stamped_msg(
    stamp_s: float,
    frame_id: str,
    force: ArrayLike,
    torque: ArrayLike = (0.0, 0.0, 0.0),
) -> object:
    """``geometry_msgs/msg/WrenchStamped`` of a force (N) and torque (N m), (x, y, z)."""
    types = typestore().types
    vector = types['geometry_msgs/msg/Vector3']
    fx, fy, fz = (float(v) for v in np.asarray(force, dtype=np.float64).reshape(3))
    tx, ty, tz = (float(v) for v in np.asarray(torque, dtype=np.float64).reshape(3))
    wrench = types['geometry_msgs/msg/Wrench'](
        force=vector(x=fx, y=fy, z=fz), torque=vector(x=tx, y=ty, z=tz))
    return types[WRENCH_STAMPED](header=header_msg(stamp_s, frame_id), wrench=wrench)  # type: ignore[arg-type]


def imu_msg(stamp_s: float, accel: ArrayLike, rate: ArrayLike, frame_id: str = '') -> object:
    """``sensor_msgs/msg/Imu`` of a specific force (m/s^2) and a rate (rad/s), (x, y, z);
    no orientation (its covariance's first element -1, REP-145)."""
    types = typestore().types
    vector = types['geometry_msgs/msg/Vector3']
    ax, ay, az = (float(v) for v in np.asarray(accel, dtype=np.float64).reshape(3))
    wx, wy, wz = (float(v) for v in np.asarray(rate, dtype=np.float64).reshape(3))
    unknown = np.zeros(9, dtype=np.float64)
    unknown[0] = -1.0
    return types[IMU](
        header=header_msg(stamp_s, frame_id),  # type: ignore[arg-type]
        orientation=types['geometry_msgs/msg/Quaternion'](x=0.0, y=0.0, z=0.0, w=1.0),
        orientation_covariance=unknown, angular_velocity=vector(x=wx, y=wy, z=wz),
        angular_velocity_covariance=np.zeros(9, dtype=np.float64),
        linear_acceleration=vector(x=ax, y=ay, z=az),
        linear_acceleration_covariance=np.zeros(9, dtype=np.float64))


def bool_msg(value: bool) -> object:
    """``std_msgs/msg/Bool``."""
    return typestore().types[BOOL](data=bool(value))
