# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""cdr.single and nodes.wire: the bytes packed are the messages rclpy would send, and the
fields read from serialized messages are those rclpy deserializes (round trips, no ROS
graph)."""

from __future__ import annotations

import math
import struct

import pytest

pytest.importorskip("rclpy")

from geometry_msgs.msg import WrenchStamped  # noqa: E402
from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402
from sensor_msgs.msg import FluidPressure, JointState  # noqa: E402

from railload_ros.core.names import JOINT_NAMES  # noqa: E402
from railload_ros.cdr.single import JointStatePacker, WrenchPacker  # noqa: E402
from railload_ros.nodes.messages import seconds_stamp, wrench_msg  # noqa: E402
from railload_ros.nodes.wire import (  # noqa: E402
    fluid_pressure_from_cdr,
    joint_state_from_cdr,
    wrench_from_cdr,
)

pytestmark = pytest.mark.ros

STAMP = seconds_stamp(1_717_200_012.345678901)
#: Frame names of every length modulo 8 (the padding before the doubles differs).
FRAMES = ["", "a", "ab", "abc", "wheel_a", "track_center", "frame_xyz", "\u00e9t\u00e9"]


def same_message_bytes(packed: bytes, reference: bytes) -> bool:
    """Equal up to the padding bytes (rclpy leaves them uninitialised) and up to 7
    trailing padding bytes of rclpy's."""
    if not 0 <= len(reference) - len(packed) < 8:
        return False
    return all(a == b or a == 0 for a, b in zip(packed, reference))


@pytest.mark.parametrize("frame", FRAMES)
def test_a_packed_wrench_is_the_message(frame):
    force, torque = (1.5, -2.25, math.inf), (4.0, -0.0, 6e300)
    raw = WrenchPacker(frame).pack(STAMP.sec, STAMP.nanosec, force, torque)
    msg = deserialize_message(raw, WrenchStamped)
    assert msg.header.stamp == STAMP and msg.header.frame_id == frame
    w = msg.wrench
    assert (w.force.x, w.force.y, w.force.z) == force
    assert (w.torque.x, w.torque.y, w.torque.z) == torque
    assert same_message_bytes(raw, serialize_message(wrench_msg(STAMP, frame, force, torque)))


@pytest.mark.parametrize("frame", FRAMES)
def test_a_wrench_is_read_as_rclpy_deserializes_it(frame):
    force, torque = (1.0, 2.0, math.nan), (-4.0, 5.0, 6.0)
    sec, nanosec, got_force, got_torque = wrench_from_cdr(
        serialize_message(wrench_msg(STAMP, frame, force, torque)))
    assert (sec, nanosec) == (STAMP.sec, STAMP.nanosec)
    assert got_force[:2] == force[:2] and math.isnan(got_force[2])
    assert got_torque == torque


@pytest.mark.parametrize("frame", FRAMES)
def test_a_fluid_pressure_is_read_as_rclpy_deserializes_it(frame):
    msg = FluidPressure()
    msg.header.stamp, msg.header.frame_id = STAMP, frame
    msg.fluid_pressure, msg.variance = 1.25e7, 4.0e10
    assert fluid_pressure_from_cdr(serialize_message(msg)) == (STAMP.sec, STAMP.nanosec,
                                                               1.25e7)


@pytest.mark.parametrize("frame", FRAMES)
def test_a_packed_joint_state_is_the_message(frame):
    position, velocity, effort = (0.1, -0.2, 0.3, -0.4), (math.nan,) * 4, (1e4, 2e4, 3e4, 4e4)
    raw = JointStatePacker(JOINT_NAMES).pack(STAMP.sec, STAMP.nanosec, frame, position,
                                             velocity, effort)
    msg = deserialize_message(raw, JointState)
    assert msg.header.stamp == STAMP and msg.header.frame_id == frame
    assert tuple(msg.name) == JOINT_NAMES
    assert tuple(msg.position) == position and tuple(msg.effort) == effort
    assert all(math.isnan(v) for v in msg.velocity) and len(msg.velocity) == 4
    assert same_message_bytes(raw, serialize_message(msg))


@pytest.mark.parametrize("names, position, velocity, effort", [
    (JOINT_NAMES, (1.0, 2.0, 3.0, 4.0), (5.0, 6.0, 7.0, 8.0), (9.0, 10.0, 11.0, 12.0)),
    (("a",), (1.0,), (), ()),
    ((), (), (), ()),
    (("abcd", "e", "fg"), (1.0, 2.0), (3.0,), (1.0, 2.0, 3.0, 4.0)),
    (("x",) * 5, (), (1.0,) * 7, ()),
], ids=["suite", "one", "empty", "ragged", "no-positions"])
@pytest.mark.parametrize("frame", ["", "abc", "track_center"])
def test_a_joint_state_is_read_as_rclpy_deserializes_it(names, position, velocity, effort,
                                                        frame):
    msg = JointState()
    msg.header.stamp, msg.header.frame_id = STAMP, frame
    msg.name, msg.position = list(names), list(position)
    msg.velocity, msg.effort = list(velocity), list(effort)
    fields = joint_state_from_cdr(serialize_message(msg))
    assert (fields.sec, fields.nanosec, fields.frame_id) == (STAMP.sec, STAMP.nanosec, frame)
    assert fields.names == tuple(names) and fields.position == tuple(position)
    assert fields.velocity_count == len(velocity) and fields.effort == tuple(effort)


def test_a_joint_state_with_too_many_names_is_read_in_constant_time():
    msg = JointState()
    msg.name = ["n"] * 70
    fields = joint_state_from_cdr(serialize_message(msg), max_names=64)
    assert fields.names == () and fields.velocity_count == 65


def test_big_endian_payloads_are_decoded_by_rclpy():
    # FluidPressure, big endian: header 00 00 00 00, stamp, frame "" (+ pad), two doubles.
    raw = (b"\x00\x00\x00\x00" + struct.pack(">iII", 7, 8, 1) + b"\x00" + b"\x00" * 3
           + struct.pack(">2d", 3.5e6, 1.0))
    assert deserialize_message(raw, FluidPressure).fluid_pressure == 3.5e6
    assert fluid_pressure_from_cdr(raw) == (7, 8, 3.5e6)


@pytest.mark.parametrize("raw", [b"", b"\x00\x01\x00\x00", b"\x00\x01\x00\x00" + b"\xff" * 12,
                                 b"\x00\x01\x00\x00\x01\x00\x00\x00\x00\x00\x00\x00\x40"])
def test_undecodable_bytes_give_none(raw):
    assert wrench_from_cdr(raw) is None
    assert fluid_pressure_from_cdr(raw) is None
    assert joint_state_from_cdr(raw) is None
