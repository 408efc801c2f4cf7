# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""bag_replay: the recorded bytes, timing and QoS; namespaces; errors in one line."""

from __future__ import annotations

import subprocess
import time

import numpy as np
import pytest

pytest.importorskip("rclpy")

from rclpy.parameter import Parameter  # noqa: E402
from rclpy.qos import DurabilityPolicy, ReliabilityPolicy  # noqa: E402
from sensor_msgs.msg import FluidPressure, JointState  # noqa: E402

from railload_ros.bagio.reader import iter_raw  # noqa: E402
from railload_ros.core.names import PRESSURE_LINES, pressure_topic  # noqa: E402
from railload_ros.nodes.replay import BagReplayNode  # noqa: E402
from support.synthetic import write_sensor_bag  # noqa: E402

pytestmark = pytest.mark.ros

QOS_DEPTH = 1000


@pytest.fixture(scope="module")
def short_bag(tmp_path_factory):
    """1 s at 100 Hz with the synthesizer-style truth topics."""
    return write_sensor_bag(tmp_path_factory.mktemp("replay") / "short", duration=1.0,
                            truth=True)


def replay_node(harness, bag, **parameters):
    values = {"bag_path": str(bag), **parameters}
    return BagReplayNode(context=harness.context, autostart=False,
                         namespace=values.pop("namespace", None),
                         parameter_overrides=[Parameter(k, value=v) for k, v in values.items()])


def raw_collector(harness, msg_type, topic):
    from rclpy.qos import QoSProfile
    received = []
    harness.driver.create_subscription(
        msg_type, topic, lambda raw: received.append((time.monotonic(), raw)),
        QoSProfile(depth=QOS_DEPTH, reliability=ReliabilityPolicy.BEST_EFFORT), raw=True)
    return received


def publish_times(node, topic: str = "/strokes") -> list[float]:
    """The monotonic times of the replay's publish calls on ``topic``, as it makes them."""
    publisher = node.publishers_by_topic[topic]
    publish, times = publisher.publish, []

    def timed(message) -> None:
        times.append(time.monotonic())
        publish(message)

    publisher.publish = timed
    return times


def assert_never_ahead(published: list[float], schedule: np.ndarray, started: float):
    """The replay keeps to its schedule or is late, never early.

    Its clock starts when it reads the first message, after ``started`` (the start
    call): so each publish comes no sooner than ``started`` plus the message's place in
    the schedule.  How late it is depends on the machine's load: that is a benchmark
    figure (make bench), printed here, not asserted.
    """
    offset = np.asarray(published) - schedule
    assert len(published) == len(schedule)
    assert offset.min() >= started, f"{started - offset.min():.4f} s ahead of schedule"
    print(f"\nreplay: publish calls {offset.max() - offset.min():.4f} s apart from "
          "their schedule at most")


def test_the_recorded_bytes_are_published_with_the_recorded_timing(harness, short_bag):
    strokes = raw_collector(harness, JointState, "strokes")
    boom = raw_collector(harness, FluidPressure, "pressure/boom_head")
    truth = raw_collector(harness, JointState, "truth/joint_states")
    node = harness.add(replay_node(harness, short_bag, min_subscribers=1))
    published = publish_times(node)
    started = time.monotonic()
    node.start()
    assert harness.spin_until(node.finished, timeout=10.0)
    assert node.exit_code == 0
    recorded = [m for m in iter_raw(short_bag, ["strokes"])]
    harness.spin_until(lambda: len(strokes) >= len(recorded))   # what is still on its way
    harness.spin_for(0.2)   # (the truth topics must stay silent)
    assert [raw for _, raw in strokes] == [m.raw for m in recorded]  # byte for byte
    assert [raw for _, raw in boom] == [m.raw for m in iter_raw(short_bag,
                                                                ["pressure/boom_head"])]
    assert truth == []  # the synthesizer's truth is not played by default
    # Recorded timing: each publish call no sooner than the bag's times say.
    bag_times = np.array([m.timestamp_ns for m in recorded]) * 1e-9
    assert_never_ahead(published, bag_times - bag_times[0], started)


def test_rate_start_offset_and_truth(harness, short_bag):
    strokes = raw_collector(harness, JointState, "strokes")
    truth = raw_collector(harness, JointState, "truth/joint_states")
    node = harness.add(replay_node(harness, short_bag, rate=2.0, start_offset=0.5,
                                   play_truth=True))
    published = publish_times(node)
    started = time.monotonic()
    node.start()
    assert harness.spin_until(node.finished, timeout=10.0)
    recorded = [m for m in iter_raw(short_bag, ["strokes"])]
    start = recorded[0].timestamp_ns + 500_000_000
    expected = [m.raw for m in recorded if m.timestamp_ns >= start]
    harness.spin_until(lambda: len(strokes) >= len(expected) and len(truth) >= len(expected))
    assert [raw for _, raw in strokes] == expected
    assert len(truth) == len(expected)
    # Twice the recorded pace, never faster.
    played = np.array([m.timestamp_ns for m in recorded if m.timestamp_ns >= start])
    assert_never_ahead(published, (played - played[0]) * 1e-9 / 2.0, started)


def test_recorded_qos_and_a_namespace(harness, short_bag):
    node = harness.add(replay_node(harness, short_bag, namespace="/excavator_7"))
    strokes = node.publishers_by_topic["/strokes"]
    assert strokes.topic_name == "/excavator_7/strokes"
    assert strokes.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
    truth = [name for name in node.publishers_by_topic if "truth" in name]
    assert truth == []
    truth_node = harness.add(replay_node(harness, short_bag, play_truth=True))
    truth_pub = truth_node.publishers_by_topic["/truth/joint_states"]
    assert truth_pub.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    assert truth_pub.qos_profile.durability == DurabilityPolicy.VOLATILE


def test_sensors_only_plays_strokes_and_pressures_alone(harness, short_bag):
    node = harness.add(replay_node(harness, short_bag, play_truth=True, sensors_only=True))
    sensors = sorted(["/strokes", *(f"/{pressure_topic(line)}" for line in PRESSURE_LINES)])
    assert sorted(node.publishers_by_topic) == sensors
    assert sorted(publisher.topic_name for publisher in node.sensor_publishers) == sensors


def run(processes, *args, timeout=30.0):
    process = processes.start("bag_replay", "--ros-args", *args)
    try:
        process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        pytest.fail(f"bag_replay did not end:\n{processes.summary()}")
    return process.returncode, processes.log("bag_replay")


def test_the_executable_plays_the_bag_and_exits_0(processes, short_bag):
    code, output = run(processes, "-p", f"bag_path:={short_bag}", "-p",
                       "wait_for_subscribers:=0.0")
    assert code == 0, output
    assert "end of the bag: 900 messages published" in output


@pytest.mark.parametrize("problem", ["missing", "not a bag", "corrupt", "unset"])
def test_a_bad_bag_is_one_line_and_a_non_zero_exit(processes, tmp_path, short_bag, problem):
    if problem == "missing":
        bag = tmp_path / "nowhere"
    elif problem == "not a bag":
        bag = tmp_path / "empty"
        bag.mkdir()
    elif problem == "corrupt":
        bag = tmp_path / "corrupt"
        bag.mkdir()
        (bag / "metadata.yaml").write_bytes((short_bag / "metadata.yaml").read_bytes())
        source = next(short_bag.glob("*.mcap"))
        (bag / source.name).write_bytes(source.read_bytes()[:3000])
    args = [] if problem == "unset" else ["-p", f"bag_path:={bag}"]
    code, output = run(processes, *args)
    assert code == 2
    lines = [line for line in output.splitlines() if line.strip()]
    assert len(lines) == 1, output
    assert "bag" in lines[0]


def test_loop_plays_the_bag_again_until_stopped(harness, short_bag):
    strokes = raw_collector(harness, JointState, "strokes")
    node = harness.add(replay_node(harness, short_bag, loop=True, rate=4.0))
    node.start()
    recorded = [m.raw for m in iter_raw(short_bag, ["strokes"])]
    assert harness.spin_until(lambda: len(strokes) > 2 * len(recorded), timeout=10.0)
    assert not node.finished()
    node.close()
    assert node.finished() and node.exit_code == 0
    got = [raw for _, raw in strokes]
    assert got[:2 * len(recorded)] == recorded + recorded


def test_a_late_replay_catches_up_at_most_twice_as_fast_as_recorded():
    """Behind its schedule, strokes messages follow each other no sooner than half their
    recorded spacing: 0.5 s behind at 1 kHz, the replay is back on schedule after 1 s of
    the recording (0.5 s of it sent at twice the pace) instead of sending the backlog at
    once (a burst the subscribers' transport may not hold)."""
    from railload_ros.nodes.replay import CATCH_UP, catch_up_pause
    assert CATCH_UP == 2.0
    period = 0.001
    dues = 100.0 + period * np.arange(2000)     # the recorded schedule
    now = dues[0] + 0.5                          # the replay starts 0.5 s late
    last_due = last_wall = None
    published = []
    for due in dues:
        if due < now and last_due is not None:
            now += catch_up_pause(now, due, last_due, last_wall)
        now = max(now, due)
        published.append(now)
        last_due, last_wall = due, now
        now += 1e-5                              # the publish itself
    gaps = np.diff(published)
    assert gaps.min() >= period / CATCH_UP - 1e-12
    behind = np.array(published) - dues
    caught_up = int(np.argmax(behind <= 1e-4))
    assert 0.95 < dues[caught_up] - dues[0] < 1.05
    assert behind[caught_up:].max() < 1e-4


def test_the_clock_is_the_bags_time_at_the_rate_asked(harness, short_bag):
    from rosgraph_msgs.msg import Clock

    from rclpy.qos import QoSProfile

    received = []   # best effort, as rclpy's time source takes /clock
    harness.driver.create_subscription(
        Clock, "/clock", lambda m: received.append(m.clock.sec * 1_000_000_000
                                                   + m.clock.nanosec),
        QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT))
    node = harness.add(replay_node(harness, short_bag, wait_for_subscribers=0.0,
                                   publish_clock=20.0))
    harness.spin_until(lambda: node.clock_publisher.get_subscription_count() > 0)
    sent = []
    publish = node.clock_publisher.publish
    node.clock_publisher.publish = lambda m: sent.append(
        m.clock.sec * 1_000_000_000 + m.clock.nanosec) or publish(m)
    node.start()
    assert harness.spin_until(node.finished, timeout=10.0) and node.exit_code == 0
    bag_ns = sorted(m.timestamp_ns for m in iter_raw(short_bag, list(node.publishers_by_topic)))
    # The bag's receive times, the first one first, then one at least every 1/20 s of
    # bag time (as many as the bag's spacing allows), none ahead of the messages.
    assert sent[0] == bag_ns[0] and set(sent) <= set(bag_ns)
    steps = np.diff(sent)
    assert (steps >= 50_000_000).all() and (steps < 50_000_000 + np.diff(bag_ns).max()).all()
    assert len(sent) >= (bag_ns[-1] - bag_ns[0]) // 60_000_000
    harness.spin_until(lambda: len(received) > 0, timeout=5.0)
    assert received and set(received) <= set(sent)
    # Without the parameter, no clock.
    assert harness.add(replay_node(harness, short_bag)).clock_publisher is None
