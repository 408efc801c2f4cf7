# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""nodes/messages.py, nodes/qos.py, nodes/diagnostics.py: stamps, QoS, the throttle."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("rclpy")

from rclpy.qos import DurabilityPolicy, ReliabilityPolicy  # noqa: E402

from railload_ros.cdr.typestore import split_stamps, stamp_seconds as bag_stamp_seconds  # noqa
from railload_ros.nodes.diagnostics import Throttle  # noqa: E402
from railload_ros.nodes.messages import seconds_stamp, stamp_key, stamp_seconds  # noqa: E402
from railload_ros.nodes.qos import latched_qos, output_qos, sensor_qos  # noqa: E402

pytestmark = pytest.mark.ros


def test_stamps_are_converted_as_bagio_converts_them():
    rng = np.random.default_rng(3)
    seconds = 1.7e9 + rng.uniform(0.0, 1e5, 200)
    sec, nanosec = split_stamps(seconds)
    expected = bag_stamp_seconds(sec, nanosec)
    for s, n, value in zip(sec.tolist(), nanosec.tolist(), expected.tolist()):
        stamp = seconds_stamp(value)
        assert (stamp.sec, stamp.nanosec) == (s, n)
        assert stamp_seconds(stamp) == value  # bit for bit, the same formula
        assert stamp_key(stamp) == (s, n)
    assert stamp_seconds(seconds_stamp(0.999999999999)) == 1.0
    assert math.isclose(stamp_seconds(seconds_stamp(12.25)), 12.25)


def test_qos_profiles():
    assert sensor_qos().reliability == ReliabilityPolicy.BEST_EFFORT
    assert sensor_qos().durability == DurabilityPolicy.VOLATILE
    assert sensor_qos().depth == 500          # 0.5 s of samples at 1 kHz
    out = output_qos()
    assert (out.reliability, out.durability, out.depth) == (
        ReliabilityPolicy.RELIABLE, DurabilityPolicy.VOLATILE, 1000)   # 1 s at 1 kHz
    latched = latched_qos()
    assert (latched.reliability, latched.durability, latched.depth) == (
        ReliabilityPolicy.RELIABLE, DurabilityPolicy.TRANSIENT_LOCAL, 1)


def test_throttle_lets_one_action_through_per_period():
    throttle = Throttle(2.0)
    passed = [t for t in np.arange(0.0, 10.0, 0.001) if throttle.ready(float(t))]
    assert passed == pytest.approx([0.0, 2.0, 4.0, 6.0, 8.0], abs=2e-3)
