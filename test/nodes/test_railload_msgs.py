# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""railload_msgs: the generated message classes, the nodes' packed bytes of them, and a
running suite's ``alarm/state`` and ``wheel/loads`` read as those types.

Packed and serialized bytes are held against each other by length and by what they
deserialize to, not byte for byte: rclpy's serializer leaves alignment gaps as it finds
the buffer."""

from __future__ import annotations

import math

import pytest

pytest.importorskip("rclpy")

from railload_msgs.msg import AlarmState, WheelLoads  # noqa: E402
from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402

from railload_ros.cdr.own_messages import (  # noqa: E402
    ALARM_DOUBLES, AlarmStatePacker, WHEEL_DOUBLES, WheelLoadsPacker)
from railload_ros.core.names import TRACK_FRAME  # noqa: E402

#: Frame ids of every length modulo 8: each puts the doubles at another alignment gap.
FRAMES = ["", *(("m" * n) + "/" + TRACK_FRAME for n in range(8))]


@pytest.mark.parametrize("frame_id", FRAMES)
def test_a_packed_alarm_state_is_what_rclpy_serializes(frame_id):
    values = [1500.5, -0.25, 0.75, 0.1, 0.2, 0.3, 0.4, math.inf]
    packed = AlarmStatePacker(frame_id).pack(12, 345, AlarmState.REASON_TIPPING, True,
                                             AlarmState.WHEEL_C, values, True)
    msg = AlarmState()
    msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 345
    msg.header.frame_id = frame_id
    msg.reason, msg.lift_off, msg.wheel_at_risk = AlarmState.REASON_TIPPING, True, 2
    (msg.min_q, msg.stability_margin, msg.utilisation, *shares,
     msg.time_to_lift_off) = values
    msg.wheel_utilisation = shares
    msg.lift_off_forecast = True
    assert len(values) == ALARM_DOUBLES
    assert len(packed) == len(serialize_message(msg))
    assert deserialize_message(packed, AlarmState) == msg
    assert deserialize_message(serialize_message(msg), AlarmState) == msg


@pytest.mark.parametrize("frame_id", FRAMES)
def test_packed_wheel_loads_are_what_rclpy_serializes(frame_id):
    values = [float(k) - 10.5 for k in range(WHEEL_DOUBLES)]
    values[-2] = math.inf                       # an unloaded wheel's Y/Q
    packed = WheelLoadsPacker(frame_id).pack(-3, 999_999_999, True, values)
    msg = WheelLoads()
    msg.header.stamp.sec, msg.header.stamp.nanosec = -3, 999_999_999
    msg.header.frame_id = frame_id
    msg.known = True
    for k in range(4):
        for vectors, offset in ((msg.force, 0), (msg.static_force, 12)):
            vectors[k].x, vectors[k].y, vectors[k].z = values[offset + 3 * k:offset + 3 * k + 3]
    msg.q, msg.y_over_q, msg.unloading = values[24:28], values[28:32], values[32:36]
    msg.stability_margin = values[36]
    assert len(packed) == len(serialize_message(msg))
    assert deserialize_message(packed, WheelLoads) == msg


def test_unknown_wheel_loads_are_nan_and_not_known():
    from railload_ros.nodes.alarm_state import UNKNOWN_WHEEL_VALUES

    back = deserialize_message(WheelLoadsPacker(TRACK_FRAME).pack(
        1, 2, False, UNKNOWN_WHEEL_VALUES), WheelLoads)
    assert not back.known
    assert all(math.isnan(v) for v in (*back.q, *back.y_over_q, back.stability_margin,
                                       *(f.z for f in back.force)))


def test_the_bags_typestore_reads_the_packed_bytes():
    from railload_ros.cdr.typestore import typestore
    from railload_ros.cdr.own_messages import ALARM_STATE

    packed = AlarmStatePacker("ex/" + TRACK_FRAME).pack(
        5, 6, AlarmState.REASON_NO_INPUT, True, AlarmState.WHEEL_UNKNOWN,
        [math.nan] * ALARM_DOUBLES, False)
    msg = typestore().deserialize_cdr(packed, ALARM_STATE)
    assert msg.header.frame_id == "ex/" + TRACK_FRAME and msg.reason == 5 and msg.lift_off
    assert msg.wheel_at_risk == -1 and math.isnan(msg.min_q)


@pytest.mark.ros    # a live suite: never beside a timing test (test/conftest.py)
@pytest.mark.slow
def test_a_running_suite_publishes_alarm_state_and_wheel_loads(processes, harness,
                                                               synthetic_bag):
    from support.failsafe_rig import unique_namespace

    namespace, prefix = unique_namespace(), "excavator_9/"
    ros = ["--ros-args", "-r", f"__ns:={namespace}", "-p", f"frame_prefix:={prefix}"]
    for name in ("ingest_node", "dynamics_node", "wheel_load_node"):
        processes.start(name, *ros)
    states = harness.collect(AlarmState, f"{namespace}/alarm/state")
    loads = harness.collect(WheelLoads, f"{namespace}/wheel/loads")
    # Both subscriptions matched before any sample flows (discovery takes seconds on a
    # busy machine; the replay waits only for ingest_node).
    assert harness.spin_until(lambda: all(s.get_publisher_count() > 0
                                          for s in harness.driver.subscriptions),
                              timeout=60.0), processes.summary()
    player = processes.start("bag_replay", *ros, "-p", f"bag_path:={synthetic_bag}",
                             "-p", "wait_for_subscribers:=30.0")
    assert harness.spin_until(lambda: player.poll() is not None, timeout=120.0), \
        processes.summary()
    assert player.returncode == 0, processes.summary()
    # The watchdog's "no input" state comes after the last sample.
    assert harness.spin_until(
        lambda: states and states[-1].reason == AlarmState.REASON_NO_INPUT, timeout=20.0), \
        processes.summary()
    known = [m for m in loads if m.known]
    assert known and len(loads) >= 100, processes.summary()
    frame = prefix + TRACK_FRAME
    assert {m.header.frame_id for m in (*states, *loads)} == {frame}
    by_stamp: dict[tuple[int, int], AlarmState] = {}
    for m in states:   # the first of a stamp: the watchdog's repeats the last sample's
        by_stamp.setdefault((m.header.stamp.sec, m.header.stamp.nanosec), m)
    for load in known:
        state = by_stamp[(load.header.stamp.sec, load.header.stamp.nanosec)]
        # One sample in both messages: the wheel at risk is the least loaded wheel.
        assert state.wheel_at_risk == min(range(4), key=lambda k: load.q[k])
        assert state.min_q == pytest.approx(min(load.q), rel=1e-12)
        for k in range(4):
            assert load.q[k] == pytest.approx(-load.force[k].z, rel=1e-12)
        # Fail-safe: a reason that raises the alarm comes with lift_off raised.
        assert state.lift_off or state.reason <= AlarmState.REASON_RECOVERING
    raised = [m for m in states if m.reason >= AlarmState.REASON_LIFT_OFF]
    assert raised and all(m.lift_off for m in raised)
