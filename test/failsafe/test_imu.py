# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The undercarriage IMU's failures: frozen, saturated, disagreeing with gravity, silent.

The in-process suite with ``imu.input: undercarriage`` and an IMU driver publishing
``imu`` (sensor_msgs/Imu) with every sample: the level track's specific force (+g up)
with noise.  Each fault must make the load unknown (the alarm raised) within the input
timeout, dynamics_node's status must name the sensor and the fault, and good readings
again must clear the alarm.  With ``imu.fallback: parameter`` a silent IMU leaves the
load known (the parameters' cant and gradient) and the status says so.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from support.failsafe_rig import (FAST_CLEAR_DELAY, flat_with,  # noqa: E402
                                  LOADED_INPUT_TIMEOUT, RATE, Suite)

pytestmark = pytest.mark.ros

WARN = DiagnosticStatus.WARN
#: Shortened so that a test settles in a few samples (the bundled 3 s is tested in
#: test/core/test_track_tilt.py).
SETTLE = 0.1
FROZEN = 0.1


class ImuDriver:
    """Publishes one Imu message before each sample of the suite."""

    def __init__(self, suite: Suite):
        from sensor_msgs.msg import Imu

        from railload_ros.nodes.qos import sensor_qos

        self.suite = suite
        self.publisher = suite.harness.publisher(Imu, suite.topic("imu"), sensor_qos())
        self.rng = np.random.default_rng(0)

    def message(self, stamp: float, accel, rate=(0.0, 0.0, 0.0)):
        from sensor_msgs.msg import Imu

        from railload_ros.nodes.messages import seconds_stamp

        msg = Imu()
        msg.header.stamp = seconds_stamp(stamp)
        msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z = (
            float(v) for v in accel)
        msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = (
            float(v) for v in rate)
        return msg

    def good(self) -> np.ndarray:
        return np.array([0.0, 0.0, 9.81]) + self.rng.normal(0.0, 0.02, 3)

    def send(self, accel=None, rate=(0.0, 0.0, 0.0), *, imu: bool = True) -> float:
        """The next sample of the suite, an IMU reading of its stamp first (``accel``,
        default a good one; none with ``imu`` False); its stamp."""
        stamp, strokes, pressures = self.suite.next_sample()
        if imu:
            self.publisher.publish(self.message(stamp, self.good() if accel is None
                                                else accel, rate))
            self.suite.harness.spin_for(0.001)
        return self.suite.send(stamp, strokes, pressures)

    def until_clear(self, limit: int = 400) -> None:
        for _ in range(limit):
            self.send()
            if not self.suite.samples[-1].lift_off:
                assert self.suite.wait_alarm(False)
                return
        raise AssertionError(f"no clear within {limit} samples: "
                             f"{self.suite.samples[-1].reason}")


def _suite(harness, **changes) -> tuple[Suite, ImuDriver]:
    from railload_ros.core.params import default_params_path, read_yaml_parameters

    flat = flat_with(read_yaml_parameters(default_params_path()),
                     alarm__clear_delay=FAST_CLEAR_DELAY,
                     ingest__input_timeout=LOADED_INPUT_TIMEOUT, imu__input="undercarriage",
                     imu__settle_time=SETTLE, imu__frozen_time=FROZEN, imu__filter_time=0.2,
                     **changes)
    suite = Suite(harness, flat)
    return suite, ImuDriver(suite)


def _raised_after(suite: Suite, driver: ImuDriver, fault, count: int) -> float:
    """Send ``count`` samples with the reading ``fault(i)``; the seconds of stamps from
    the first faulty one to the first unknown sample."""
    first = None
    for i in range(count):
        stamp = driver.send(*fault(i))
        first = stamp if first is None else first
        if suite.samples[-1].lift_off and not suite.samples[-1].known:
            return stamp - first
    raise AssertionError("the load stayed known")


def _recovers(suite: Suite, driver: ImuDriver, since: int) -> None:
    driver.until_clear()
    suite.wait_status("dynamics_node", lambda s: s.level == DiagnosticStatus.OK, since=since)


@pytest.mark.parametrize("fault, words, within", [
    (lambda i: ((0.01, -0.02, 9.79),), "undercarriage IMU: frozen", FROZEN + 1.5 / RATE),
    (lambda i: ((0.0, 45.0, 9.81),), "undercarriage IMU: saturated", 1.5 / RATE),
    (lambda i: ((0.0, 0.0, 9.81), (0.0, 6.0, 0.0)), "undercarriage IMU: saturated",
     1.5 / RATE),
    (lambda i: ((0.0, 0.0, 10.9),), "undercarriage IMU: disagrees with gravity",
     LOADED_INPUT_TIMEOUT),
], ids=["frozen", "saturated_accelerometer", "saturated_gyro", "disagrees_with_gravity"])
def test_imu_a_faulty_imu_makes_the_load_unknown_and_names_itself(harness, fault, words,
                                                                  within):
    suite, driver = _suite(harness)
    driver.until_clear()
    since = len(suite.diagnostics)
    delay = _raised_after(suite, driver, fault, round(2 * LOADED_INPUT_TIMEOUT * RATE))
    assert delay <= within
    assert suite.wait_alarm(True)
    status = suite.wait_status("dynamics_node", lambda s: words in s.message, since=since)
    assert status.level == WARN and status.message.startswith("load unknown: ")
    _recovers(suite, driver, since)


def test_imu_a_silent_imu_is_too_old_within_the_input_timeout(harness):
    suite, driver = _suite(harness)
    driver.until_clear()
    since = len(suite.diagnostics)
    last = suite.sent_stamps[-1]
    for _ in range(round(2 * LOADED_INPUT_TIMEOUT * RATE)):
        stamp = driver.send(imu=False)
        if not suite.samples[-1].known:
            break
    else:
        raise AssertionError("the load stayed known without the IMU")
    assert LOADED_INPUT_TIMEOUT - 0.5 / RATE < stamp - last <= LOADED_INPUT_TIMEOUT + 1.5 / RATE
    suite.wait_status("dynamics_node", lambda s: "undercarriage IMU: too old" in s.message,
                      since=since)
    _recovers(suite, driver, since)


def test_imu_the_parameter_fallback_keeps_the_load_and_says_so(harness):
    suite, driver = _suite(harness, imu__fallback="parameter")
    driver.until_clear()
    since = len(suite.diagnostics)
    for _ in range(round(1.5 * LOADED_INPUT_TIMEOUT * RATE)):
        driver.send(imu=False)
        assert suite.samples[-1].known and not suite.samples[-1].lift_off
    status = suite.wait_status("dynamics_node", lambda s: "too old" in s.message, since=since)
    assert status.level == WARN
    assert "cant and gradient of the parameters used" in status.message
