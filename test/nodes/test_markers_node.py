# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""markers_node in-process: load/total in, visualization_msgs/MarkerArray out."""

from __future__ import annotations

import pytest

pytest.importorskip("rclpy")

from geometry_msgs.msg import WrenchStamped  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from visualization_msgs.msg import Marker, MarkerArray  # noqa: E402

from railload_ros.core.markers import GREY  # noqa: E402
from railload_ros.nodes.markers import MarkersNode  # noqa: E402
from railload_ros.nodes.messages import seconds_stamp, wrench_msg  # noqa: E402

pytestmark = pytest.mark.ros


@pytest.fixture
def rig(harness):
    node = harness.add(MarkersNode(context=harness.context, parameter_overrides=[
        Parameter("frame_prefix", value="excavator_7/"),
        Parameter("publish_rate", value=50.0)]))
    markers = harness.collect(MarkerArray, "markers")
    totals = harness.publisher(WrenchStamped, "load/total")
    assert harness.spin_until(lambda: node.publisher.get_subscription_count() > 0)
    return harness, node, markers, totals


def test_the_markers_of_a_known_load(rig, params):
    harness, _, markers, totals = rig
    weight = params.total_mass * 9.81
    x, y = 0.5, 0.2   # centre of pressure: M = r x F with F = (0, 0, -W)
    stamp = seconds_stamp(12.25)
    totals.publish(wrench_msg(stamp, "track_center", (0.0, 0.0, -weight),
                              (-y * weight, x * weight, 0.0)))
    assert harness.spin_until(lambda: markers, timeout=5.0)
    array = markers[-1]
    by_ns = {}
    for marker in array.markers:
        assert marker.header.frame_id == "excavator_7/track_center"
        assert (marker.header.stamp.sec, marker.header.stamp.nanosec) == (12, 250_000_000)
        by_ns.setdefault(marker.ns, []).append(marker)
    assert {ns: len(items) for ns, items in by_ns.items()} == {
        "support": 1, "centre_of_pressure": 1, "wheel_load": 4, "wheel_label": 4}
    (cop,) = by_ns["centre_of_pressure"]
    assert cop.type == Marker.SPHERE and cop.action == Marker.ADD
    assert (cop.pose.position.x, cop.pose.position.y) == pytest.approx((x, y), abs=1e-9)
    (support,) = by_ns["support"]
    assert support.type == Marker.LINE_STRIP and len(support.points) == 5
    arrows = by_ns["wheel_load"]
    assert all(a.type == Marker.ARROW and len(a.points) == 2 for a in arrows)
    lengths = [a.points[0].z - a.points[1].z for a in arrows]
    assert sum(lengths) * params.nominal_wheel_load == pytest.approx(weight, rel=1e-9)
    assert [m.text.split()[0] for m in by_ns["wheel_label"]] == ["A", "B", "C", "D"]


def test_an_unknown_load_is_shown_grey(rig):
    harness, _, markers, totals = rig
    nan = float("nan")
    totals.publish(wrench_msg(seconds_stamp(3.0), "track_center", (nan,) * 3, (nan,) * 3))
    assert harness.spin_until(lambda: markers, timeout=5.0)
    shown = [m for m in markers[-1].markers if m.action == Marker.ADD]
    assert shown and all((m.color.r, m.color.g, m.color.b) == pytest.approx(GREY[:3])
                         for m in shown)
    deleted = {m.ns for m in markers[-1].markers if m.action == Marker.DELETE}
    assert deleted == {"centre_of_pressure", "wheel_load"}


def test_without_input_the_markers_turn_grey(rig, params):
    harness, node, markers, _ = rig
    # No load/total at all: after ingest.input_timeout the display says "unknown".
    assert harness.spin_until(lambda: markers, timeout=params.input_timeout + 5.0)
    assert all(m.action == Marker.DELETE or m.text.endswith("?") or m.ns == "support"
               for m in markers[0].markers)
    assert node.shown_unknown
