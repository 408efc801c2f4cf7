# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""theta3..theta5 and their rates from member IMUs (boom, stick, bucket link), checked.

Frames.  A member's plane frame has u along its pin line, w at +90 deg from u in the
manipulator's plane and n = d x z (the joint axis; core.kinematics' convention: a
positive angle turns u towards z).  An IMU on member k has its z along n and its x at
``member_imu.mounting[k]`` = m_k from u.  Planar vectors are complex numbers in the
swing plane's (d, z) axes, as in core.kinematics; a vector V of the plane has, in the
IMU's axes, x + i y = V e^{-i (phi_k + m_k)}, phi_k the member's absolute angle
(phi3 = theta3, phi4 = theta3 + theta4; for the bucket link, the linkage's rocker E-K).

Gravity.  The accelerometer reads f = a - g.  In the plane f_x + i f_y =
(A + F) e^{-i (phi + m)}, with F the in-plane part of -g (F = -(g.d) - i g_z; g the
carrier's gravity in track_center: the parameters' cant and gradient, or a measured one)
and A the acceleration of the IMU's mounting point, so the gravity angle is

    phi_g = arg(A + F) - arg(f_x + i f_y) - m.

The member's own acceleration.  With P = O3 + sum_j c_j E_j the mounting point (E_j =
e^{i phi_j}; c_j: s3, s4 or the rocker pivot E, and the IMU's [u, w] on its member),

    A = sum_j c_j (i alpha_j - w_j^2) E_j - psi'^2 Re(P):

tangential and centripetal terms of the chain, and the swing's centripetal part (its
tangential and Coriolis parts lie along e, out of the plane, and do not enter).  The
rates w_j are the z gyros less ``member_imu.gyro_bias`` (the swing turns about z, which
is perpendicular to n: it does not reach a z gyro); alpha_j their differences low-passed
over :data:`ALPHA_TIME`; psi' from the member gyro's x and y: omega_u + i omega_w =
(omega_x + i omega_y) e^{i m}, psi' = omega_u sin phi + omega_w cos phi.  A is taken at
each member's latest estimate; the IMU's out-of-plane tilt (a pad not square to n) is
a cosine error in both components of f and in the z gyro, left uncompensated.

Fusion (complementary filter, ``member_imu.filter_time`` = T): phi <- phi + w dt, then
phi <- phi + k wrap(phi_g - phi), k = 1 - exp(-dt / T); the gyro carries what is faster
than T, gravity what is slower (a gyro bias b leaves b T; what the compensation misses
of A is low-passed by T).

Joints.  theta3 = phi_boom, theta4 = phi_stick - phi_boom, the rocker's angle on the
stick beta = phi_link - phi_stick, and theta5 through the four-bar (K = E + |EK| e^{i
beta}, F where the circles about O5 and K meet, on core.kinematics' branch).  Rates:
theta3' = w3, theta4' = w4 - w3, theta5' = (w_link - w4) / (d beta / d theta5).  At a
sample's stamp each angle is its IMU's latest, carried forward by its rate.

Checks (each makes the joints unknown; the reason names the sensor):

* not finite, or a stamp that does not increase (the reading is ignored);
* saturated: a component at or beyond ``imu.saturation`` / ``imu.rate_saturation``
  (the filter restarts);
* frozen: the same reading for ``imu.frozen_time`` (a live sensor's noise never repeats);
* disagrees with gravity: |f| less |A + F|, low-passed over :data:`MISMATCH_TIME`,
  beyond ``member_imu.gravity_tolerance``;
* settling: less than :data:`SETTLE_FILTER_TIMES` x T of good readings since a restart;
* too old: no reading for ``ingest.input_timeout`` before the sample.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

from railload_ros.core.kinematics import Geometry, KinematicsError
from railload_ros.core.math_namespace import SCALAR
from railload_ros.core.names import MEMBER_IMUS
from railload_ros.core.params import MachineParams

#: The sensors' names in the diagnostics, in MEMBER_IMUS order.
SENSORS: tuple[str, ...] = tuple(f"{member.replace('_', ' ')} IMU" for member in MEMBER_IMUS)
#: Low-pass of the gyro's difference that gives a member's angular acceleration [s]:
#: at 100 Hz a 0.003 rad/s gyro noise differenced is 0.4 rad/s^2, a third of it after
#: this filter; its rest is low-passed again by the complementary filter.
ALPHA_TIME = 0.05
#: Low-pass of the gravity check's |f| - |A + F| [s]: a fault shows within a few of it
#: (well inside ingest.input_timeout), the accelerometer's noise and what the
#: compensation misses stay a few tenths of a m/s^2 below the tolerance.
MISMATCH_TIME = 0.1
#: Good readings for this many filter times before a member's angle is used (5 % of a
#: start's error left).
SETTLE_FILTER_TIMES = 3.0
_TWO_PI = 2.0 * math.pi


def _wrap(angle: float) -> float:
    """``angle`` in (-pi, pi]."""
    return angle - _TWO_PI * math.floor((angle + math.pi) / _TWO_PI)


@dataclass(frozen=True)
class MemberSettings:
    """The parameters the member-IMU estimator uses."""

    mounting: tuple[float, float, float]
    gyro_bias: tuple[float, float, float]
    positions: tuple[complex, complex, complex]
    filter_time: float
    saturation: float
    rate_saturation: float
    frozen_time: float
    gravity_tolerance: float
    timeout: float
    gravity: tuple[float, float, float]
    zero_yaw: float

    @classmethod
    def from_params(cls, params: MachineParams,
                    gravity: tuple[float, float, float] | None = None) -> MemberSettings:
        """The settings of a parameter file (``gravity``: the carrier's in track_center,
        default the parameters' cant and gradient)."""
        return cls(params.member_imu_mounting, params.member_imu_gyro_bias,
                   (params.member_imu_boom_position, params.member_imu_stick_position,
                    params.member_imu_link_position),
                   params.member_imu_filter_time, params.imu_saturation,
                   params.imu_rate_saturation, params.imu_frozen_time,
                   params.member_imu_gravity_tolerance, params.input_timeout,
                   gravity if gravity is not None else params.gravity,
                   params.zero_yaw)


class _Member:
    """One member IMU's filter state."""

    def __init__(self) -> None:
        self.phi = math.nan        # absolute angle [rad]
        self.rate = 0.0            # bias-corrected z gyro [rad/s]
        self.alpha = 0.0           # angular acceleration [rad/s^2]
        self.swing_rate = 0.0      # psi' from the gyro's x and y [rad/s]
        self.stamp = -math.inf
        self.good_since = math.inf
        self.mismatch = 0.0        # low-passed |f| - |A + F| [m/s^2]
        self.fault = "no reading yet"
        self.last_reading: tuple[float, ...] | None = None
        self.same_since = math.inf
        self.samples = 0
        self.faults = 0

    def restart(self, stamp: float) -> None:
        self.phi = math.nan
        self.alpha = 0.0
        self.mismatch = 0.0
        self.good_since = stamp


class MemberAngles:
    """The live estimator (module docstring): :meth:`update` with every member IMU
    reading, :meth:`set_swing` with every swing encoder reading, :meth:`joints_at` with
    every sample."""

    def __init__(self, params: MachineParams, geometry: Geometry | None = None,
                 settings: MemberSettings | None = None):
        self.geometry = geometry or Geometry(params)
        self.settings = settings or MemberSettings.from_params(params)
        self.members = [_Member() for _ in MEMBER_IMUS]
        self.theta2 = 0.0
        #: The carrier's gravity in track_center (set_gravity: a measured one).
        self.gravity = self.settings.gravity
        link = params.linkage
        self._mid5 = 0.5 * (params.bucket.angle_min + params.bucket.angle_max)
        self._pivot = link.rocker_pivot

    def configure(self, settings: MemberSettings) -> None:
        """New parameters (the filters keep their state)."""
        self.settings = settings
        self.gravity = settings.gravity

    def set_gravity(self, gravity: tuple[float, float, float]) -> None:
        """The carrier's gravity in track_center from now on (an undercarriage IMU's,
        core.track_tilt)."""
        self.gravity = gravity

    def set_swing(self, theta2: float) -> None:
        """The swing encoder's latest theta2 [rad] (the plane's direction for gravity)."""
        self.theta2 = theta2

    # ------------------------------------------------------------------ kinematics
    def _point_terms(self, index: int) -> list[tuple[complex, int]]:
        """(c_j, j) of the mounting point P = O3 + sum c_j E_j of member ``index``."""
        geo, mount = self.geometry, self.settings.positions[index]
        if index == 0:
            return [(mount, 0)]
        if index == 1:
            return [(complex(geo.s3, 0.0), 0), (mount, 1)]
        return [(complex(geo.s3, 0.0), 0), (self._pivot, 1), (mount, 2)]

    def _acceleration(self, index: int, phi_own: float, swing_rate: float) -> complex:
        """A of member ``index``'s mounting point from the members' latest state."""
        point = self.geometry.O3
        accel = 0.0j
        for coefficient, j in self._point_terms(index):
            member = self.members[j]
            phi = phi_own if j == index else member.phi
            if not math.isfinite(phi):
                return 0.0j  # an upstream member not known yet: no compensation
            term = coefficient * cmath.exp(1j * phi)
            point += term
            accel += term * complex(-member.rate * member.rate, member.alpha)
        return accel - swing_rate * swing_rate * point.real

    def _gravity_plane(self) -> complex:
        """F: the in-plane part of -g in the swing plane's (d, z) axes."""
        g_x, g_y, g_z = self.gravity
        psi = self.settings.zero_yaw + self.theta2
        return complex(-(g_x * math.cos(psi) + g_y * math.sin(psi)), -g_z)

    # ------------------------------------------------------------------ readings
    def update(self, index: int, stamp: float, accel: tuple[float, ...],
               rate: tuple[float, ...]) -> str:
        """Take one reading of member IMU ``index`` (MEMBER_IMUS order): specific force
        [m/s^2] and angular rate [rad/s] in its axes, its stamp [s]; returns the
        reading's fault ('' if none)."""
        s, member, sensor = self.settings, self.members[index], SENSORS[index]
        reading = (*accel, *rate)
        if not all(math.isfinite(v) for v in reading) or not math.isfinite(stamp):
            return self._faulty(member, stamp, f"{sensor}: reading not finite", restart=False)
        if stamp <= member.stamp:
            return f"{sensor}: stamp {stamp:.3f} s not after the last one"
        if (max(abs(v) for v in accel) >= s.saturation
                or max(abs(v) for v in rate) >= s.rate_saturation):
            member.stamp = stamp
            return self._faulty(member, stamp, f"{sensor}: saturated", restart=True)
        if reading == member.last_reading:
            if stamp - member.same_since >= s.frozen_time:
                member.stamp = stamp
                return self._faulty(member, stamp, f"{sensor}: frozen (the same reading "
                                    f"for {stamp - member.same_since:.2f} s)", restart=True)
        else:
            member.last_reading = reading
            member.same_since = stamp
        dt = stamp - member.stamp
        fresh = not math.isfinite(member.phi) or dt > s.timeout
        mount = s.mounting[index]
        w = rate[2] - s.gyro_bias[index]
        alpha = 0.0 if fresh else (w - member.rate) / dt
        gyro_plane = complex(rate[0], rate[1]) * cmath.exp(1j * mount)
        f_imu = complex(accel[0], accel[1])
        gravity = self._gravity_plane()
        if fresh:
            member.restart(stamp)
            member.rate, member.alpha = w, 0.0
            phi_guess = cmath.phase(gravity) - cmath.phase(f_imu) - mount
        else:
            member.alpha += (1.0 - math.exp(-dt / ALPHA_TIME)) * (alpha - member.alpha)
            member.rate = w
            phi_guess = member.phi + w * dt
        swing_rate = gyro_plane.real * math.sin(phi_guess) + gyro_plane.imag * math.cos(
            phi_guess)
        member.swing_rate = swing_rate
        expected = self._acceleration(index, phi_guess, swing_rate) + gravity
        phi_g = cmath.phase(expected) - cmath.phase(f_imu) - mount
        if fresh:
            member.phi = _wrap(phi_g)
        else:
            share = 1.0 - math.exp(-dt / s.filter_time)
            member.phi = _wrap(phi_guess + share * _wrap(phi_g - phi_guess))
            member.mismatch += (1.0 - math.exp(-dt / MISMATCH_TIME)) * (
                abs(f_imu) - abs(expected) - member.mismatch)
        member.stamp = stamp
        member.samples += 1
        if abs(member.mismatch) > s.gravity_tolerance:
            return self._faulty(member, stamp, f"{sensor}: disagrees with gravity (|f| "
                                f"{member.mismatch:+.2f} m/s^2 off the expected)",
                                restart=False)
        if stamp - member.good_since < SETTLE_FILTER_TIMES * s.filter_time:
            member.fault = f"{sensor}: settling"
            return member.fault
        member.fault = ""
        return ""

    @staticmethod
    def _faulty(member: _Member, stamp: float, reason: str, *, restart: bool) -> str:
        member.faults += 1
        member.fault = reason
        if restart:
            member.restart(stamp)
        return reason

    # ------------------------------------------------------------------ samples
    def state_at(self, stamp: float) -> str:
        """Why the member IMUs do not give the joints at ``stamp`` ('' if they do): the
        first member's fault, or its reading too old."""
        for member, sensor in zip(self.members, SENSORS):
            if member.fault:
                return member.fault
            if stamp - member.stamp > self.settings.timeout:
                return (f"{sensor}: too old (last reading {stamp - member.stamp:.2f} s "
                        "before the sample)")
        return ""

    def swing_rate(self) -> float:
        """theta2' [rad/s] from the boom IMU's x and y gyros (module docstring)."""
        return self.members[0].swing_rate

    def joints_at(self, stamp: float) -> tuple[tuple[float, ...], tuple[float, ...], str]:
        """(theta3..theta5 [rad], their rates [rad/s], reason) at ``stamp``: NaN and the
        reason when not known."""
        nan3 = (math.nan,) * 3
        reason = self.state_at(stamp)
        if reason:
            return nan3, nan3, reason
        phi = [m.phi + m.rate * max(0.0, stamp - m.stamp) for m in self.members]
        w = [m.rate for m in self.members]
        try:
            theta5, dbeta = self.bucket_from_rocker(phi[2] - phi[1])
        except KinematicsError as error:
            return nan3, nan3, f"{SENSORS[2]}: {error}"
        theta = (_wrap(phi[0]), _wrap(phi[1] - phi[0]), theta5)
        rates = (w[0], w[1] - w[0], (w[2] - w[1]) / dbeta)
        return theta, rates, ""

    def bucket_from_rocker(self, beta: float) -> tuple[float, float]:
        """(theta5 [rad], d beta / d theta5) for the rocker's angle ``beta`` on the stick.

        Raises:
            KinematicsError: the four-bar cannot close at ``beta``.
        """
        geo = self.geometry
        k_point = geo.E + geo.r_ek * cmath.exp(1j * beta)
        ko = k_point - geo.O5_local
        d_ko = abs(ko)
        cosine = (d_ko * d_ko + geo.r_f * geo.r_f - geo.r_kf * geo.r_kf) / (
            2.0 * d_ko * geo.r_f)
        if not -1.0 <= cosine <= 1.0:
            raise KinematicsError(f"rocker angle {math.degrees(beta):.1f} deg: the bucket "
                                  "linkage cannot close")
        angle_f = cmath.phase(ko) + geo.branch_f * math.acos(cosine)
        theta5 = angle_f - geo.arg_f
        theta5 -= _TWO_PI * math.floor((theta5 - self._mid5 + math.pi) / _TWO_PI)
        k_check, d_k = geo.linkage_velocity(theta5, SCALAR)
        return theta5, (d_k / (1j * (k_check - geo.E))).real

    def strokes_at(self, theta2: float, theta: tuple[float, ...]) -> tuple[float, ...]:
        """The strokes (STROKE_NAMES order) of theta2 and theta3..theta5: what the
        stroke path's core (core.stages.Ingest) takes."""
        c3, c4, c5 = self.geometry.strokes_from_angles(theta[0], theta[1], theta[2], SCALAR)
        return (theta2, c3, c4, c5)


def member_angle_series(params: MachineParams, readings, swing_stamps, swing_angles,
                        settings: MemberSettings | None = None):
    """theta3..theta5 (N, 3), their rates (N, 3) and the reasons at each swing encoder
    sample: the live estimator over a recording, each sample seeing the readings up to
    its stamp.

    Args:
        readings: per member (MEMBER_IMUS order) a tuple (stamps (K,), accel (K, 3),
            rate (K, 3)).
        swing_stamps, swing_angles: the swing encoder's samples (the sample clock).
    """
    estimator = MemberAngles(params, settings=settings)
    events = sorted((float(t), index, row) for index, (stamps, _, _) in enumerate(readings)
                    for row, t in enumerate(stamps))
    theta_out, rate_out, reasons = [], [], []
    position = 0
    for stamp, theta2 in zip(swing_stamps, swing_angles):
        stamp = float(stamp)
        estimator.set_swing(float(theta2))
        while position < len(events) and events[position][0] <= stamp:
            t, index, row = events[position]
            _, accel, rate = readings[index]
            estimator.update(index, t, tuple(float(v) for v in accel[row]),
                             tuple(float(v) for v in rate[row]))
            position += 1
        theta, rates, reason = estimator.joints_at(stamp)
        theta_out.append(theta)
        rate_out.append(rates)
        reasons.append(reason)
    return theta_out, rate_out, reasons
