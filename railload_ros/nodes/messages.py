# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Message helpers of the nodes: header stamps, WrenchStamped, finiteness.

Outputs carry the very ``builtin_interfaces/Time`` object of the input sample (so the
stamps are equal bit for bit); the core works on float seconds ``sec + nanosec * 1e-9``,
the formula bagio uses for recordings.
"""

from __future__ import annotations

import math
from typing import Iterable, Sequence

from builtin_interfaces.msg import Time
from geometry_msgs.msg import WrenchStamped

ZERO3 = (0.0, 0.0, 0.0)
NAN3 = (math.nan, math.nan, math.nan)
NAN4 = (math.nan,) * 4


def stamp_seconds(stamp: Time) -> float:
    """Float seconds of a header stamp: ``sec + nanosec * 1e-9`` (as bagio computes it)."""
    return stamp.sec + stamp.nanosec * 1e-9


def stamp_key(stamp: Time) -> tuple[int, int]:
    """An exact, hashable key of a stamp (for pairing messages by identical stamp)."""
    return (stamp.sec, stamp.nanosec)


def seconds_stamp(seconds: float) -> Time:
    """A ``builtin_interfaces/Time`` for float seconds, rounded to the nanosecond."""
    sec = math.floor(seconds)
    nanosec = int(round((seconds - sec) * 1e9))
    if nanosec >= 1_000_000_000:
        sec, nanosec = sec + 1, nanosec - 1_000_000_000
    return Time(sec=int(sec), nanosec=nanosec)


def wrench_msg(stamp: Time, frame_id: str, force: Sequence[float],
               torque: Sequence[float] = ZERO3) -> WrenchStamped:
    """A ``geometry_msgs/WrenchStamped`` with the given stamp object (not a copy)."""
    msg = WrenchStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    vector = msg.wrench.force
    vector.x, vector.y, vector.z = float(force[0]), float(force[1]), float(force[2])
    vector = msg.wrench.torque
    vector.x, vector.y, vector.z = float(torque[0]), float(torque[1]), float(torque[2])
    return msg


def wrench_vectors(msg: WrenchStamped) -> tuple[tuple[float, float, float],
                                                tuple[float, float, float]]:
    """(force, torque) of a WrenchStamped as tuples of floats."""
    force, torque = msg.wrench.force, msg.wrench.torque
    return (force.x, force.y, force.z), (torque.x, torque.y, torque.z)


def all_finite(*vectors: Iterable[float]) -> bool:
    """Whether every component of every vector is finite."""
    return all(math.isfinite(value) for vector in vectors for value in vector)
