# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""theta3..theta5 from member IMUs: poses at rest, rotations, the four-bar, the checks.

The readings are built here from first principles (a point's acceleration on a rigid
planar chain, gravity turned into the IMU's axes), not with the estimator's code.
"""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from railload_ros.core.kinematics import Geometry
from railload_ros.core.math_namespace import SCALAR
from railload_ros.core.member_angles import MemberAngles, MISMATCH_TIME, SENSORS
from railload_ros.core.params import load_params, params_from_flat, track_gravity

RATE = 100.0


def _params(**values):
    """The bundled machine with member IMUs, their filter at 0.5 s (settled in 1.5 s)."""
    flat = dict(load_params().flat)
    flat.update({"member_imu.input": "members", "member_imu.filter_time": 0.5, **values})
    return params_from_flat(flat)


class Motion:
    """A planar chain moving with absolute angles phi(t) (boom, stick, rocker) and the
    swing theta2(t): what each member IMU reads (f = a - g, omega) by finite differences
    of the mounting points' positions, from the parameters' geometry alone."""

    def __init__(self, params, phi, theta2=lambda t: 0.0, gravity=None, mounting=(0, 0, 0)):
        self.p, self.phi, self.theta2 = params, phi, theta2
        self.gravity = np.array(gravity if gravity is not None else params.gravity)
        self.mounting = mounting
        p = params
        self.coefficients = [
            [(p.member_imu_boom_position, 0)],
            [(complex(p.boom.length, 0), 0), (p.member_imu_stick_position, 1)],
            [(complex(p.boom.length, 0), 0), (p.linkage.rocker_pivot, 1),
             (p.member_imu_link_position, 2)]]

    def position(self, index, t):
        """The mounting point in track_center (3,)."""
        planar = self.p.boom_pivot + sum(c * cmath.exp(1j * self.phi(t)[j])
                                         for c, j in self.coefficients[index])
        psi = self.p.zero_yaw + self.theta2(t)
        d = np.array([math.cos(psi), math.sin(psi), 0.0])
        return np.array(self.p.swing_axis) + planar.real * d + np.array([0, 0, planar.imag])

    def axes(self, index, t):
        """Rows: the IMU's x, y, z in track_center."""
        psi = self.p.zero_yaw + self.theta2(t)
        d = np.array([math.cos(psi), math.sin(psi), 0.0])
        z = np.array([0.0, 0.0, 1.0])
        angle = self.phi(t)[index] + self.mounting[index]
        x = math.cos(angle) * d + math.sin(angle) * z
        y = -math.sin(angle) * d + math.cos(angle) * z
        return np.stack([x, y, np.cross(d, z)])

    def reading(self, index, t, h=1e-4):
        accel = (self.position(index, t + h) - 2 * self.position(index, t)
                 + self.position(index, t - h)) / (h * h)
        axes = self.axes(index, t)
        turn = (self.axes(index, t + h) - self.axes(index, t - h)) @ axes.T / (2 * h)
        # omega in the IMU's axes from d(axes)/dt: d x_i/dt = omega x x_i.
        omega = np.array([turn[1, 2], turn[2, 0], turn[0, 1]])
        return tuple(axes @ (accel - self.gravity)), tuple(omega)


def _run(estimator, motion, seconds, start=0.0, jitter=1e-7, bias=(0.0, 0.0, 0.0)):
    """Feed all three IMUs (at RATE, the stick's and link's readings offset in time) and
    the swing; returns the estimator's joints and the truth's at the end."""
    stamps = start + np.arange(1, int(seconds * RATE) + 1) / RATE
    reasons = []
    for k, stamp in enumerate(stamps):
        estimator.set_swing(motion.theta2(stamp))
        for index in range(3):
            t = float(stamp - 0.003 * index)
            accel, omega = motion.reading(index, t)
            # The smallest noise, so that a reading never repeats (the frozen check).
            accel = tuple(v + jitter * (-1) ** (k + index) for v in accel)
            omega = (omega[0], omega[1], omega[2] + bias[index])
            reasons.append(estimator.update(index, t, accel, omega))
    return float(stamps[-1]), reasons


POSE = (0.35, 0.35 - 1.9, None)   # boom up 20 deg, stick folded 109 deg down from it


def _pose_phi(params, theta5):
    geometry = Geometry(params)
    k_point, _ = geometry.linkage_from_angle(theta5, SCALAR)
    beta = cmath.phase(k_point - geometry.E)
    return (POSE[0], POSE[1], POSE[1] + beta)


@pytest.mark.parametrize("cant, gradient", [(0.0, 0.0), (math.radians(6), 0.03)])
@pytest.mark.parametrize("theta2", [0.0, 1.1])
def test_a_pose_at_rest_gives_its_joint_angles_back(cant, gradient, theta2):
    params = _params(**{"support.cant": cant, "support.gradient": gradient,
                        "member_imu.mounting": [0.05, -0.1, 0.2]})
    theta5 = -0.4
    phi = _pose_phi(params, theta5)
    motion = Motion(params, lambda t: phi, lambda t: theta2, mounting=(0.05, -0.1, 0.2))
    estimator = MemberAngles(params)
    end, _ = _run(estimator, motion, 2.0)
    theta, rates, reason = estimator.joints_at(end)
    assert reason == ""
    assert theta == pytest.approx((phi[0], phi[1] - phi[0], theta5), abs=1e-6)
    assert rates == pytest.approx((0.0, 0.0, 0.0), abs=1e-5)
    strokes = estimator.strokes_at(theta2, theta)
    back = Geometry(params).angles_from_strokes(*strokes[1:], SCALAR)
    assert back == pytest.approx(theta, abs=1e-9)


def test_the_bucket_through_the_four_bar_inverts_the_linkage():
    params = _params()
    estimator = MemberAngles(params)
    geometry = Geometry(params)
    for theta5 in np.linspace(params.bucket.angle_min + 0.01, params.bucket.angle_max - 0.01,
                              9):
        k_point, _ = geometry.linkage_from_angle(float(theta5), SCALAR)
        beta = cmath.phase(k_point - geometry.E)
        back, dbeta = estimator.bucket_from_rocker(beta)
        assert back == pytest.approx(theta5, abs=1e-9)
        h = 1e-6
        ahead, _ = geometry.linkage_from_angle(float(theta5) + h, SCALAR)
        slope = _wrap(cmath.phase(ahead - geometry.E) - beta) / h
        assert dbeta == pytest.approx(slope, rel=1e-4)


def _wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


@pytest.mark.parametrize("member", [0, 1])
def test_a_rotation_gives_the_angle_and_the_rate_with_its_own_acceleration_compensated(
        member):
    """Boom (or stick) turning at 0.8 rad/s, its IMU 2.5 m (0.8 m) out: the centripetal
    acceleration alone would tilt the gravity angle by w^2 r / g (0.16 rad at the boom's
    IMU); the estimate stays within a few mrad, the rate within the gyro's 0."""
    params = _params()
    theta5 = -0.4
    rest = _pose_phi(params, theta5)
    omega = 0.8

    def phi(t):
        turn = omega * t
        if member == 0:
            return (rest[0] + turn, rest[1] + turn, rest[2] + turn)
        return (rest[0], rest[1] + turn, rest[2] + turn)

    motion = Motion(params, phi)
    estimator = MemberAngles(params)
    end, _ = _run(estimator, motion, 2.0)
    theta, rates, reason = estimator.joints_at(end)
    truth = phi(end)
    assert reason == ""
    expected = (truth[0], truth[1] - truth[0], theta5)
    assert theta == pytest.approx(expected, abs=3e-3)
    wanted = (omega, 0.0, 0.0) if member == 0 else (0.0, omega, 0.0)
    assert rates == pytest.approx(wanted, abs=1e-4)
    # What the compensation is worth: the centripetal tilt of the gravity angle.
    radius = abs(params.member_imu_boom_position if member == 0
                 else params.member_imu_stick_position)
    assert omega * omega * radius / 9.81 > 10 * 3e-3


def test_the_swing_s_centripetal_acceleration_is_taken_out():
    """Swinging at 0.6 rad/s, the stick IMU ~7 m from the axis: 2.5 m/s^2 outward,
    0.25 rad of gravity angle uncompensated; the estimate stays within 3 mrad."""
    params = _params()
    phi = _pose_phi(params, -0.4)
    motion = Motion(params, lambda t: phi, lambda t: 0.6 * t)
    estimator = MemberAngles(params)
    end, _ = _run(estimator, motion, 2.0)
    theta, _, reason = estimator.joints_at(end)
    assert reason == ""
    assert theta == pytest.approx((phi[0], phi[1] - phi[0], -0.4), abs=3e-3)


def test_a_gyro_bias_is_taken_off_and_an_uncalibrated_one_leaves_bias_times_t():
    bias = (0.01, -0.01, 0.02)
    phi = _pose_phi(_params(), -0.4)
    for calibrated in (True, False):
        params = _params(**({"member_imu.gyro_bias": list(bias)} if calibrated else {}))
        motion = Motion(params, lambda t: phi)
        estimator = MemberAngles(params)
        end, _ = _run(estimator, motion, 4.0, bias=bias)
        _, rates, _ = estimator.joints_at(end)
        if calibrated:
            assert rates == pytest.approx((0.0, 0.0, 0.0), abs=1e-5)
        else:
            assert rates[0] == pytest.approx(bias[0], abs=1e-5)
            tau = params.member_imu_filter_time
            assert estimator.members[0].phi - phi[0] == pytest.approx(bias[0] * tau, rel=0.05)


def _settled(params=None):
    params = params or _params()
    phi = _pose_phi(params, -0.4)
    motion = Motion(params, lambda t: phi)
    estimator = MemberAngles(params)
    end, _ = _run(estimator, motion, 2.0)
    assert estimator.joints_at(end)[2] == ""
    return estimator, motion, end


def test_a_frozen_imu_makes_the_joints_unknown_within_the_frozen_time_and_names_it():
    estimator, motion, end = _settled()
    accel, omega = motion.reading(1, end)
    frozen = estimator.settings.frozen_time
    t = end
    while t < end + 2 * frozen:
        t += 1.0 / RATE
        for index in (0, 2):
            a, w = motion.reading(index, t)
            estimator.update(index, t, tuple(v + 1e-7 * math.sin(1e3 * t) for v in a), w)
        estimator.update(1, t, accel, omega)
        theta, _, reason = estimator.joints_at(t)
        if reason:
            break
    assert reason.startswith(f"{SENSORS[1]}: frozen")
    assert t - end <= frozen + 2.5 / RATE   # the first repeat, then frozen_time
    assert all(math.isnan(v) for v in theta)


def test_a_saturated_imu_makes_the_joints_unknown_at_once_and_names_it():
    estimator, motion, end = _settled()
    accel, omega = motion.reading(2, end + 0.01)
    reason = estimator.update(2, end + 0.01, (accel[0], 40.0, accel[2]), omega)
    assert reason == f"{SENSORS[2]}: saturated"
    assert estimator.joints_at(end + 0.01)[2] == f"{SENSORS[2]}: saturated"


def test_an_imu_that_disagrees_with_gravity_is_found_within_a_tenth_of_a_second():
    """The boom IMU's accelerometer reading 30 % high (a broken scale): |f| 2.9 m/s^2
    over the expected; the mismatch, low-passed over MISMATCH_TIME, passes the 1 m/s^2
    tolerance after -MISMATCH_TIME ln(1 - 1/2.9) = 0.04 s."""
    estimator, motion, end = _settled()
    t, reason = end, ""
    while not reason and t < end + 1.0:
        t += 1.0 / RATE
        for index in range(3):
            a, w = motion.reading(index, t)
            scale = 1.3 if index == 0 else 1.0
            estimator.update(index, t, tuple(scale * v + 1e-7 * math.sin(1e3 * t + index)
                                             for v in a), w)
        reason = estimator.joints_at(t)[2]
    assert reason.startswith(f"{SENSORS[0]}: disagrees with gravity")
    expected = -MISMATCH_TIME * math.log(1 - 1 / (0.3 * 9.81))
    assert t - end == pytest.approx(expected, abs=1.5 / RATE)


def test_a_silent_imu_is_too_old_after_the_input_timeout():
    estimator, _, end = _settled()
    timeout = estimator.settings.timeout
    assert estimator.joints_at(end + 0.9 * timeout)[2] == ""
    reason = estimator.joints_at(end + 1.1 * timeout)[2]
    assert reason.startswith(f"{SENSORS[0]}: too old")


def test_a_bad_reading_is_refused_with_the_sensor_s_name():
    estimator, motion, end = _settled()
    accel, omega = motion.reading(1, end + 0.01)
    assert estimator.update(1, end + 0.01, (math.nan, *accel[1:]), omega) == \
        f"{SENSORS[1]}: reading not finite"
    assert estimator.update(1, end - 1.0, accel, omega).startswith(f"{SENSORS[1]}: stamp")


def test_the_gravity_of_the_carrier_is_the_parameters_or_a_measured_one():
    """The track's cant known to the estimator (the parameters') gives the angles; the
    same readings taken as level track are off by the cant's in-plane part."""
    cant = math.radians(5)
    tilted = _params(**{"support.cant": cant})
    phi = _pose_phi(tilted, -0.4)
    motion = Motion(tilted, lambda t: phi, lambda t: 0.0,
                    gravity=track_gravity(cant, 0.0))
    right = MemberAngles(tilted)
    end, _ = _run(right, motion, 2.0)
    assert right.joints_at(end)[0][0] == pytest.approx(phi[0], abs=1e-6)
    wrong = MemberAngles(_params())
    end, _ = _run(wrong, motion, 2.0)
    # theta2 = 0 points the plane at zero_yaw (pi/2: to the left, along y): the cant
    # rolls gravity about x, in the plane.
    assert abs(wrong.joints_at(end)[0][0] - phi[0]) == pytest.approx(cant, abs=1e-3)


def test_a_measured_gravity_of_the_carrier_takes_the_parameters_place():
    """ingest_node hands the undercarriage IMU's gravity over (set_gravity): on level
    parameters it gives the canted track's angles."""
    cant = math.radians(5)
    phi = _pose_phi(_params(), -0.4)
    motion = Motion(_params(), lambda t: phi, lambda t: 0.0,
                    gravity=track_gravity(cant, 0.0))
    estimator = MemberAngles(_params())
    estimator.set_gravity(track_gravity(cant, 0.0))
    end, _ = _run(estimator, motion, 2.0)
    assert estimator.joints_at(end)[0] == pytest.approx((phi[0], phi[1] - phi[0], -0.4),
                                                        abs=1e-6)
