# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""nodes/composed_suite.py: the suite's nodes in one process, fed by a bag's sensors."""

from __future__ import annotations

import threading

import pytest

pytest.importorskip("rclpy")

from railload_ros.bagio.reader import read_sensor_recording  # noqa: E402
from railload_ros.core.names import PRESSURE_LINES, pressure_topic  # noqa: E402
from railload_ros.nodes.composed_suite import (  # noqa: E402
    ComposedSuite,
    prefix_remaps,
    running_suite_node,
)

pytestmark = pytest.mark.ros


def test_every_strokes_sample_of_the_bag_goes_through_the_chain(harness, synthetic_bag):
    expected = read_sensor_recording(synthetic_bag).n_strokes
    suite = ComposedSuite(harness.context, bag=synthetic_bag, rate=2.0)
    try:
        # The replay publishes the sensors alone (bag_replay's sensors_only).
        sensors = sorted(["/strokes", *(f"/{pressure_topic(line)}" for line in PRESSURE_LINES)])
        assert sorted(suite.replay.publishers_by_topic) == sensors
        assert suite.start_replay(0.0) == ""
        assert suite.spin_until(lambda: suite.replay.finished()
                                and suite.wheel_load.sample_count >= expected, timeout=60.0)
        assert suite.wheel_load.sample_count == expected, suite.stage_counts()
        assert suite.duplicate_node() == ""
        # A probe sees the suite's nodes in their namespace (the root here).
        assert running_suite_node(harness.context, "", 2.0, threading.Event()) \
            == "dynamics_node"
    finally:
        suite.close()
    assert suite.nodes == []


def test_a_bag_recorded_under_a_namespace_is_remapped_into_the_suite():
    topics = ["/excavator_7/strokes", "/excavator_7/pressure/boom_head", "/rosout"]
    assert prefix_remaps("excavator_7/", topics) == [
        "--ros-args", "-r", "excavator_7/strokes:=strokes",
        "-r", "excavator_7/pressure/boom_head:=pressure/boom_head"]
    assert prefix_remaps("", topics) == []
    assert prefix_remaps("machine_2/", topics) == []
