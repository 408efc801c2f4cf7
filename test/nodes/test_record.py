# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload record``: raw messages into a bag that survives SIGTERM / SIGINT."""

from __future__ import annotations

import os
import signal
import subprocess
import time

import numpy as np
import pytest

pytest.importorskip("rclpy")

from railload_ros.bagio.info import bag_info  # noqa: E402
from railload_ros.bagio.reader import iter_raw, read_sensor_recording  # noqa: E402
from support.live_vs_batch import assert_sensor_subset  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def replay(processes, bag, *ros_args, label="bag_replay"):
    return processes.start("bag_replay", "--ros-args", "-p", f"bag_path:={bag}",
                           "-p", "wait_for_subscribers:=20.0", *ros_args, label=label)


def wait_started(processes, label="record"):
    assert processes.wait_for_line(label, "recording"), processes.summary()


@pytest.mark.parametrize("stop", [signal.SIGTERM, signal.SIGINT])
def test_a_stop_mid_recording_leaves_a_readable_bag_of_everything_received(
        processes, tmp_path, synthetic_bag, stop):
    out = tmp_path / "recorded"
    recorder = processes.start("railload", "record", str(out), label="record")
    wait_started(processes)
    player = replay(processes, synthetic_bag)
    # Let about three of the six seconds play, then stop the recorder.
    assert processes.wait_for_line("bag_replay", "starting playback"), processes.summary()
    time.sleep(3.0)
    if stop == signal.SIGINT:
        # Started in a session of its own, SIGINT is not ignored: as a Ctrl-C.
        os.killpg(recorder.pid, signal.SIGINT)
    else:
        os.killpg(recorder.pid, signal.SIGTERM)
    recorder.wait(timeout=20)
    assert recorder.returncode == 0, processes.summary()
    processes.stop(player)
    info = bag_info(out)
    recorded = [m.raw for m in iter_raw(out, ["strokes"])]
    source = [m.raw for m in iter_raw(synthetic_bag, ["strokes"])]
    assert 50 < len(recorded) < len(source)
    # Each message as sent, in order (strokes is best effort: a starved recorder may
    # miss one, never alter, repeat or reorder one).
    sent = iter(source)
    assert all(any(raw == other for other in sent) for raw in recorded)
    assert info.topics["/strokes"].count == len(recorded)
    assert "recorded" in processes.log("record")


def test_duration_storage_and_namespace(processes, tmp_path, synthetic_bag):
    out = tmp_path / "ns"
    recorder = processes.start("railload", "record", str(out), "--storage", "sqlite3",
                               "--namespace", "/excavator_7", "--duration", "12",
                               label="record")
    wait_started(processes)
    player = replay(processes, synthetic_bag, "-r", "__ns:=/excavator_7")
    player.wait(timeout=30)
    assert player.returncode == 0, processes.summary()
    try:
        recorder.wait(timeout=30)
    except subprocess.TimeoutExpired:
        pytest.fail("record did not stop after --duration:\n" + processes.summary())
    assert recorder.returncode == 0, processes.summary()
    info = bag_info(out)
    assert info.storage == "sqlite3"
    assert "/excavator_7/strokes" in info.topics
    recording = read_sensor_recording(out)
    source = read_sensor_recording(synthetic_bag)
    assert recording.namespace == "excavator_7/"
    # The bag's samples, each once and in order, with their values (best effort: a
    # starved recorder may miss some; --duration may end before the replay).
    assert_sensor_subset(recording.stroke_stamp, source.stroke_stamp, "strokes")
    rows = np.searchsorted(source.stroke_stamp, recording.stroke_stamp)
    np.testing.assert_array_equal(recording.strokes, source.strokes[rows])


def test_an_existing_output_is_refused_in_one_line(processes, tmp_path):
    out = tmp_path / "there"
    out.mkdir()
    process = processes.start("railload", "record", str(out), label="record")
    process.wait(timeout=20)
    assert process.returncode == 2
    lines = processes.log("record").strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("railload record: error:"), lines


def test_ready_waits_for_the_latched_state_not_only_for_a_publisher(harness, tmp_path):
    """A publisher seen is not a publisher that has matched the recorder: ready (the
    line the suite tests wait for) only once lift_off's latched state has arrived."""
    from geometry_msgs.msg import WrenchStamped
    from std_msgs.msg import Bool

    from railload_ros.cdr.typestore import typestore
    from railload_ros.nodes.qos import latched_qos
    from railload_ros.nodes.record import RecorderNode

    out = tmp_path / "ready"
    recorder = harness.add(RecorderNode(str(out), ["load/total", "lift_off"],
                                        context=harness.context))
    total = harness.publisher(WrenchStamped, "load/total")
    # lift_off has a publisher, but it has not published its state yet.
    lift_off = harness.driver.create_publisher(Bool, "lift_off", latched_qos())
    assert harness.spin_until(
        lambda: all(s.get_publisher_count() for s in recorder.subscriptions))
    harness.spin_for(1.2)  # two of the recorder's readiness checks
    assert not recorder.ready
    assert total.get_subscription_count() == 1
    lift_off.publish(Bool(data=True))
    assert harness.spin_until(lambda: recorder.ready, timeout=5.0)
    recorder.close()
    store = typestore()
    states = [store.deserialize_cdr(m.raw, "std_msgs/msg/Bool").data
              for m in iter_raw(out, ["lift_off"])]
    assert states == [True]


def test_a_latched_state_lost_in_discovery_is_fetched_by_subscribing_again(
        harness, tmp_path, monkeypatch):
    """Fast DDS sometimes matches a reader without handing it the writer's history (the
    reason of RecorderNode._await_latched_states).  Here a volatile first subscription
    plays that reader: matched, live samples would come, the history does not."""
    from rclpy.qos import DurabilityPolicy
    from std_msgs.msg import Bool

    from railload_ros.cdr.typestore import typestore
    from railload_ros.nodes import record
    from railload_ros.nodes.qos import latched_qos

    lift_off = harness.driver.create_publisher(Bool, "lift_off", latched_qos())
    lift_off.publish(Bool(data=True))  # before the recorder exists
    original = record._qos_of
    calls = []

    def first_loses_the_history(topic):
        qos, kind = original(topic)
        calls.append(topic)
        if len(calls) == 1:
            qos.durability = DurabilityPolicy.VOLATILE
        return qos, kind

    monkeypatch.setattr(record, "_qos_of", first_loses_the_history)
    out = tmp_path / "lost"
    recorder = harness.add(record.RecorderNode(str(out), ["lift_off"],
                                               context=harness.context))
    first = recorder._subscriptions_by_topic["lift_off"]
    assert harness.spin_until(lambda: first.get_publisher_count() == 1)
    harness.spin_for(1.0)
    assert not recorder.ready and recorder.counts["/lift_off"] == 0
    assert harness.spin_until(lambda: recorder.ready, timeout=record.LATCHED_WAIT + 3.0)
    assert recorder._subscriptions_by_topic["lift_off"] is not first
    recorder.close()
    store = typestore()
    states = [store.deserialize_cdr(m.raw, "std_msgs/msg/Bool").data
              for m in iter_raw(out, ["lift_off"])]
    assert states == [True]
