# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Serialized messages of the nodes' raw subscriptions: the CDR read by
:mod:`railload_ros.cdr.single`, rclpy only for what that does not read.

A payload of another encapsulation than plain little-endian CDR (big endian) is decoded
with ``rclpy.serialization.deserialize_message``; one that cannot be decoded gives None,
and the node drops it, as rclpy drops an undecodable message of a typed subscription.
"""

from __future__ import annotations

import importlib
from typing import Any

from builtin_interfaces.msg import Time
from rclpy.serialization import deserialize_message

from railload_ros.cdr.layout import is_plain_le, peek_stamp
from railload_ros.cdr.single import (
    JointStateFields,
    read_fluid_pressure,
    read_joint_state,
    read_wrench,
)


def stamp_from_cdr(raw: bytes) -> Time | None:
    """The header stamp of a serialized message, read without decoding the rest (None:
    it cannot be read; see :func:`railload_ros.cdr.layout.peek_stamp`)."""
    stamp = peek_stamp(raw)
    return None if stamp is None else Time(sec=stamp[0], nanosec=stamp[1])


def wrench_from_cdr(raw: bytes) -> tuple[int, int, tuple[float, float, float],
                                         tuple[float, float, float]] | None:
    """(sec, nanosec, force, torque) of a serialized WrenchStamped (None: undecodable)."""
    if is_plain_le(raw):
        return read_wrench(raw)
    msg = _deserialized(raw, "geometry_msgs.msg", "WrenchStamped")
    if msg is None:
        return None
    force, torque = msg.wrench.force, msg.wrench.torque
    return (msg.header.stamp.sec, msg.header.stamp.nanosec, (force.x, force.y, force.z),
            (torque.x, torque.y, torque.z))


def fluid_pressure_from_cdr(raw: bytes) -> tuple[int, int, float] | None:
    """(sec, nanosec, fluid_pressure) of a serialized FluidPressure (None: undecodable)."""
    if is_plain_le(raw):
        return read_fluid_pressure(raw)
    msg = _deserialized(raw, "sensor_msgs.msg", "FluidPressure")
    if msg is None:
        return None
    return msg.header.stamp.sec, msg.header.stamp.nanosec, msg.fluid_pressure


def joint_state_from_cdr(raw: bytes, *, max_names: int = 64) -> JointStateFields | None:
    """The fields of a serialized JointState (None: undecodable); see
    :func:`railload_ros.cdr.single.read_joint_state` for ``max_names``."""
    if is_plain_le(raw):
        return read_joint_state(raw, max_names=max_names)
    msg = _deserialized(raw, "sensor_msgs.msg", "JointState")
    if msg is None:
        return None
    return JointStateFields(msg.header.stamp.sec, msg.header.stamp.nanosec,
                            msg.header.frame_id, tuple(msg.name),
                            tuple(msg.position), len(msg.velocity), tuple(msg.effort))


class JointStateView:
    """A JointState's ``name``, ``position``, ``velocity`` and ``effort`` as
    :class:`~railload_ros.cdr.single.JointStateFields` has them, for code written
    against the message (only the length of ``velocity`` is known)."""

    __slots__ = ("name", "position", "velocity", "effort")

    def __init__(self, fields: JointStateFields):
        self.name = fields.names
        self.position = fields.position
        self.velocity = range(fields.velocity_count)
        self.effort = fields.effort


_CLASSES: dict[str, Any] = {}


def _deserialized(raw: bytes, module: str, name: str) -> Any:
    """``deserialize_message`` of a payload in an encapsulation not read by
    :mod:`railload_ros.cdr.single` (None if it cannot be decoded)."""
    kind = _CLASSES.get(name)
    if kind is None:
        kind = _CLASSES[name] = getattr(importlib.import_module(module), name)
    try:
        return deserialize_message(raw, kind)
    except Exception:  # noqa: BLE001 - whatever rmw makes of broken bytes
        return None
