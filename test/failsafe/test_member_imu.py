# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Member IMUs in place of the strokes: frozen, saturated, off gravity, silent.

The in-process suite with ``member_imu.input: members`` (no strokes topic subscribed) and
a driver publishing, before each sample, the three member IMUs (sensor_msgs/Imu:
gravity turned into each member's axes at the motion's angles, the gyros' z the angles'
rates, with noise) and then the swing encoder (sensor_msgs/JointState ``swing``), which
is the sample.  Each fault must make the load unknown (the alarm raised) within the
input timeout, ingest_node's status must name the sensor and the fault, and good
readings again must clear the alarm.
"""

from __future__ import annotations

import cmath

import numpy as np
import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from support.failsafe_rig import (FAST_CLEAR_DELAY, flat_with,  # noqa: E402
                                  LOADED_INPUT_TIMEOUT, RATE, Suite)

pytestmark = pytest.mark.ros

#: Shortened so that a test settles in a few samples (the bundled 1 s, settling 3 s,
#: is in test/core/test_member_angles.py).
FILTER_TIME = 0.1
FROZEN = 0.1


class MemberDriver:
    """Publishes the member IMUs and then the swing encoder for each sample."""

    def __init__(self, suite: Suite):
        from sensor_msgs.msg import Imu, JointState

        from railload_ros.calibration.member_imu_mounting import member_angles_of_strokes
        from railload_ros.core.names import MEMBER_IMUS, SWING_TOPIC, member_imu_topic
        from railload_ros.nodes.qos import sensor_qos

        self.suite = suite
        harness = suite.harness
        self.imus = [harness.publisher(Imu, suite.topic(member_imu_topic(m)), sensor_qos())
                     for m in MEMBER_IMUS]
        self.swing = harness.publisher(JointState, suite.topic(SWING_TOPIC), sensor_qos())
        self.phi = member_angles_of_strokes(suite.params, suite.stroke_values)
        self.rate = np.gradient(self.phi, suite.stamps, axis=0)
        self.rng = np.random.default_rng(0)
        #: What was sent: per IMU (stamp, accel, rate) rows, and the swing samples.
        self.sent: list[list] = [[], [], []]
        self.swings: list[tuple[float, float]] = []
        assert harness.spin_until(lambda: all(p.get_subscription_count() >= 1
                                              for p in (*self.imus, self.swing)))

    def reading(self, index: int, row: int):
        """Gravity in member ``index``'s axes at the motion's sample ``row`` (level
        track: -g is +z, i G in the plane), the gyro's z its rate; noise on both."""
        f = 1j * 9.81 * cmath.exp(-1j * self.phi[row, index])
        accel = np.array([f.real, f.imag, 0.0]) + self.rng.normal(0.0, 0.02, 3)
        rate = np.array([0.0, 0.0, self.rate[row, index]]) + self.rng.normal(0.0, 0.002, 3)
        return accel, rate

    @staticmethod
    def message(kind, stamp: float, accel, rate):
        from railload_ros.nodes.messages import seconds_stamp

        msg = kind()
        msg.header.stamp = seconds_stamp(stamp)
        msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z = (
            float(v) for v in accel)
        msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = (
            float(v) for v in rate)
        return msg

    def send(self, fault=None, silent: int | None = None) -> float:
        """The next sample: each IMU's reading (``fault(index, accel, rate)`` may change
        it; none from IMU ``silent``), then the swing; its stamp."""
        from sensor_msgs.msg import Imu, JointState

        from railload_ros.core.names import SWING_NAME
        from railload_ros.nodes.messages import seconds_stamp

        row = self.suite.index
        stamp, strokes, pressures = self.suite.next_sample()
        for index, publisher in enumerate(self.imus):
            if index == silent:
                continue
            accel, rate = self.reading(index, row)
            if fault is not None:
                accel, rate = fault(index, accel, rate)
            self.sent[index].append((stamp, tuple(accel), tuple(rate)))
            publisher.publish(self.message(Imu, stamp, accel, rate))
        self.suite.harness.spin_for(0.001)
        msg = JointState()
        msg.header.stamp = seconds_stamp(stamp)
        msg.name = [SWING_NAME]
        msg.position = [float(strokes[0])]
        self.swings.append((stamp, float(strokes[0])))
        return self.suite.send(stamp, strokes, pressures, msg=msg, publisher=self.swing)

    def until_clear(self, limit: int = 400) -> None:
        for _ in range(limit):
            self.send()
            if not self.suite.samples[-1].lift_off:
                assert self.suite.wait_alarm(False)
                return
        raise AssertionError(f"no clear within {limit} samples: "
                             f"{self.suite.samples[-1].reason}")


class _NoStrokes:
    """The harness, but a strokes publisher needs no subscriber (none is made)."""

    def __init__(self, harness):
        self._harness = harness

    def __getattr__(self, name):
        return getattr(self._harness, name)

    def publisher(self, msg_type, topic: str, qos=None, *, subscribers: int = 1):
        if topic.endswith("/strokes"):
            subscribers = 0
        return self._harness.publisher(msg_type, topic, qos, subscribers=subscribers)


def _suite(harness) -> tuple[Suite, MemberDriver]:
    from railload_ros.core.params import default_params_path, read_yaml_parameters

    flat = flat_with(read_yaml_parameters(default_params_path()),
                     alarm__clear_delay=FAST_CLEAR_DELAY,
                     ingest__input_timeout=LOADED_INPUT_TIMEOUT, member_imu__input="members",
                     member_imu__filter_time=FILTER_TIME, imu__frozen_time=FROZEN)
    suite = Suite(_NoStrokes(harness), flat)
    return suite, MemberDriver(suite)


class Frozen:
    """The stick IMU repeating its first faulty reading."""

    def __init__(self):
        self.held = None

    def __call__(self, index, accel, rate):
        if index != 1:
            return accel, rate
        if self.held is None:
            self.held = (accel, rate)
        return self.held


def _saturated_accel(index, accel, rate):
    return (np.array([accel[0], 45.0, accel[2]]), rate) if index == 2 else (accel, rate)


def _saturated_gyro(index, accel, rate):
    return (accel, np.array([rate[0], rate[1], 6.0])) if index == 0 else (accel, rate)


def _off_gravity(index, accel, rate):
    return (1.3 * accel, rate) if index == 0 else (accel, rate)


@pytest.mark.parametrize("make_fault, words, within", [
    (Frozen, "stick IMU: frozen", FROZEN + 2.5 / RATE),
    (lambda: _saturated_accel, "bucket link IMU: saturated", 1.5 / RATE),
    (lambda: _saturated_gyro, "boom IMU: saturated", 1.5 / RATE),
    (lambda: _off_gravity, "boom IMU: disagrees with gravity", LOADED_INPUT_TIMEOUT),
], ids=["frozen", "saturated_accelerometer", "saturated_gyro", "disagrees_with_gravity"])
def test_member_imu_a_faulty_imu_makes_the_load_unknown_and_names_itself(
        harness, make_fault, words, within):
    suite, driver = _suite(harness)
    driver.until_clear()
    since = len(suite.diagnostics)
    fault = make_fault()
    first = None
    for _ in range(round(2 * LOADED_INPUT_TIMEOUT * RATE)):
        stamp = driver.send(fault)
        first = stamp if first is None else first
        if suite.samples[-1].lift_off and not suite.samples[-1].known:
            break
    else:
        raise AssertionError("the load stayed known")
    assert stamp - first <= within
    assert suite.wait_alarm(True)
    status = suite.wait_status("ingest_node", lambda s: words in s.message, since=since)
    assert status.level == DiagnosticStatus.ERROR
    driver.until_clear()
    suite.wait_status("ingest_node", lambda s: s.level == DiagnosticStatus.OK, since=since)


def test_member_imu_a_silent_imu_is_too_old_within_the_input_timeout(harness):
    suite, driver = _suite(harness)
    driver.until_clear()
    since = len(suite.diagnostics)
    last = suite.sent_stamps[-1]
    for _ in range(round(2 * LOADED_INPUT_TIMEOUT * RATE)):
        stamp = driver.send(silent=2)
        if not suite.samples[-1].known:
            break
    else:
        raise AssertionError("the load stayed known without the bucket link IMU")
    assert LOADED_INPUT_TIMEOUT - 0.5 / RATE < stamp - last <= LOADED_INPUT_TIMEOUT + 1.5 / RATE
    suite.wait_status("ingest_node", lambda s: "bucket link IMU: too old" in s.message,
                      since=since)
    driver.until_clear()


def test_member_imu_the_suite_takes_no_strokes_and_publishes_the_gyros_rates(harness):
    """With member IMUs the strokes topic is not read, and joint_states' velocity is the
    gyros' (the motion's own rates, within the gyro noise)."""
    suite, driver = _suite(harness)
    assert suite.strokes.get_subscription_count() == 0
    driver.until_clear()
    row = suite.index - 1
    message = suite.joint_states[-1]
    assert len(message.velocity) == 4
    wanted = (driver.rate[row, 0], driver.rate[row, 1] - driver.rate[row, 0])
    assert message.velocity[1:3] == pytest.approx(wanted, abs=0.02)


def test_member_imu_a_silent_swing_encoder_is_the_silent_input(harness):
    """The swing messages are the samples: without them the watchdog raises the alarm
    (as for silent strokes, test_silence.py) and ingest_node names the swing."""
    suite, driver = _suite(harness)
    driver.until_clear()
    since = len(suite.diagnostics)
    assert harness.spin_until(lambda: suite.alarm() is True,
                              3 * LOADED_INPUT_TIMEOUT + 5.0), "the alarm did not rise"
    status = suite.wait_status("ingest_node", lambda s: s.level == DiagnosticStatus.STALE,
                               since=since, timeout=LOADED_INPUT_TIMEOUT + 5.0)
    assert status.message.startswith("no swing for ")
    driver.until_clear()
    ok = suite.wait_status("ingest_node", lambda s: s.level == DiagnosticStatus.OK,
                           since=since)
    assert ok.message == "joining swing and pressures"


def test_member_imu_the_node_s_angles_are_the_offline_estimator_s(harness):
    """The live path (ingest_node: the member IMUs' angles as strokes, then the strokes'
    core) and the offline one (core.member_angles.member_angle_series over the same
    readings) give the same joint angles: to rounding where every IMU reading of a
    sample arrived before its swing message, within one filter step where one came
    after it (the topics are not ordered against each other)."""
    from railload_ros.core.member_angles import member_angle_series

    suite, driver = _suite(harness)
    driver.until_clear()
    for _ in range(50):
        driver.send()
    readings = [(np.array([r[0] for r in rows]), np.array([r[1] for r in rows]),
                 np.array([r[2] for r in rows])) for rows in driver.sent]
    stamps = np.array([t for t, _ in driver.swings])
    theta, _, reasons = member_angle_series(suite.params, readings, stamps,
                                            np.array([a for _, a in driver.swings]))
    by_stamp = {t: (angles, reason) for t, angles, reason in zip(stamps, theta, reasons)}
    compared = 0
    for message in suite.joint_states:
        t = message.header.stamp.sec + 1e-9 * message.header.stamp.nanosec
        key = min(by_stamp, key=lambda s: abs(s - t))
        angles, reason = by_stamp[key]
        if abs(key - t) > 1e-6 or reason or not message.effort:
            continue
        assert tuple(message.position[1:]) == pytest.approx(angles, abs=2e-4)
        compared += 1
    assert compared >= 50
