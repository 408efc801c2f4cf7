# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Member IMUs' mounting angles and gyro biases from the calibration routine's rest poses.

A recording with both the strokes and the member IMUs (``railload synth --member-imu
--with-strokes``; on a machine, the IMUs fitted while its stroke sensors are still on,
or a routine whose poses are known) has rest poses: a window of :data:`REST_TIME` in
which every gyro reads below :data:`REST_RATE` (less its ends).  At rest an IMU on
member k reads, in its plane (core.member_angles' frames),

    f_x + i f_y = b + c * F e^{-i phi_k},   c = s e^{-i m_k},

F the in-plane part of -g (the parameters' gravity and the strokes' theta2), phi_k the
member's absolute angle from the strokes (core.kinematics; the rocker's through the
four-bar), b the accelerometer's in-plane bias and s its scale.  That is linear in the
complex b and c.  The estimator does not take b off, so the mounting it needs is the
one with b folded in: least squares of c alone gives m_k = -arg(c) (what the estimator
reads at the rest poses, best on average); the fit of b and c together gives b, and s,
for the report.  The z gyro's bias is its mean at rest.

What the rest poses show, and what not: the in-plane mounting angle (against the
strokes' angles: a stroke sensor's offset becomes the IMU's), the in-plane accelerometer
bias and scale (only with two or more distinct poses; with one, b and m are one
unknown; poses close in angle tell them apart poorly), and the z gyro's bias at the
routine's temperature.  Not: the IMU's tilt out of
the plane (second order in f_x, f_y; the estimator does not use f_z), the x and y gyros'
biases (the estimator uses them only for the swing's centripetal term), a bias's drift
after the routine.  A bias of 0.02 m/s^2 is 2 mrad of gravity angle, which the folded-in
mounting takes off on average over the poses.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import numpy as np

from railload_ros.bagio.info import topic_names
from railload_ros.bagio.reader import iter_raw, read_sensor_recording
from railload_ros.cdr.typestore import IMU, typestore
from railload_ros.core.kinematics import Geometry
from railload_ros.core.math_namespace import NUMPY
from railload_ros.core.names import MEMBER_IMUS, member_imu_topic
from railload_ros.core.params import MachineParams, params_from_flat

#: A rest pose: every gyro below REST_RATE [rad/s] for REST_TIME [s] (the noise of a
#: MEMS gyro is a fifth of it; a member that moves at all passes it at once), less
#: REST_EDGE [s] at each end (the arm creeping into and out of the hold).
REST_RATE = 0.015
REST_TIME = 0.8
REST_EDGE = 0.25


class MountingError(ValueError):
    """The recording cannot give the mounting angles (too few rest poses)."""


@dataclass(frozen=True)
class MountingFit:
    """The fit per member (MEMBER_IMUS order)."""

    mounting: tuple[float, ...]      # m_k [rad], the accelerometer bias folded in
    gyro_bias: tuple[float, ...]     # [rad/s]
    accel_bias: tuple[complex, ...]  # b [m/s^2] (in-plane, the IMU's x + i y)
    scale: tuple[float, ...]         # s [-]
    residual: tuple[float, ...]      # RMS of the folded fit [m/s^2]
    rest_samples: int
    poses: int                       # distinct rest windows

    def params(self, params: MachineParams) -> MachineParams:
        """``params`` with the fitted mounting angles and gyro biases."""
        flat = dict(params.flat)
        flat["member_imu.mounting"] = list(self.mounting)
        flat["member_imu.gyro_bias"] = list(self.gyro_bias)
        return params_from_flat(flat)


def rest_mask(stamps: np.ndarray, rates: list[np.ndarray]) -> np.ndarray:
    """Samples inside a rest window (module docstring): every gyro component of every
    IMU below REST_RATE for REST_TIME around them."""
    quiet = np.ones(len(stamps), dtype=bool)
    for rate in rates:
        quiet &= (np.abs(rate) < REST_RATE).all(axis=1)
    mask = np.zeros_like(quiet)
    begin = None
    for index, value in enumerate(np.append(quiet, False)):
        if value and begin is None:
            begin = index
        elif not value and begin is not None:
            if stamps[index - 1] - stamps[begin] >= REST_TIME:
                inside = ((stamps[begin:index] >= stamps[begin] + REST_EDGE)
                          & (stamps[begin:index] <= stamps[index - 1] - REST_EDGE))
                mask[begin:index] = inside
            begin = None
    return mask


def member_angles_of_strokes(params: MachineParams, strokes: np.ndarray) -> np.ndarray:
    """(N, 3) absolute angles of the boom, the stick and the rocker from (N, 4) strokes."""
    geometry = Geometry(params)
    theta3, theta4, theta5 = geometry.angles_from_strokes(strokes[:, 1], strokes[:, 2],
                                                          strokes[:, 3], NUMPY)
    k_point, _ = geometry.linkage_from_angle(theta5, NUMPY)
    beta = np.angle(k_point - geometry.E)
    return np.stack([theta3, theta3 + theta4, theta3 + theta4 + beta], axis=1)


def fit_mounting(params: MachineParams, stamps, strokes, readings) -> MountingFit:
    """The fit (module docstring) of one recording.

    Args:
        stamps, strokes: (N,) stamps [s] and (N, 4) strokes (STROKE_NAMES order).
        readings: per member (MEMBER_IMUS order) (stamps (K,), accel (K, 3),
            rate (K, 3)); each is taken at the strokes' stamps (nearest reading).

    Raises:
        MountingError: fewer than two rest windows.
    """
    stamps = np.asarray(stamps, dtype=float)
    strokes = np.asarray(strokes, dtype=float)
    taken = []
    for imu_stamps, accel, rate in readings:
        imu_stamps = np.asarray(imu_stamps, dtype=float)
        nearest = np.clip(np.searchsorted(imu_stamps, stamps), 1, len(imu_stamps) - 1)
        earlier = np.abs(imu_stamps[nearest - 1] - stamps) < np.abs(imu_stamps[nearest]
                                                                   - stamps)
        nearest = nearest - earlier
        taken.append((np.asarray(accel)[nearest], np.asarray(rate)[nearest]))
    mask = rest_mask(stamps, [rate for _, rate in taken])
    poses = int(np.count_nonzero(np.diff(np.concatenate([[0], mask.astype(int)])) == 1))
    if poses < 2:
        raise MountingError(f"{poses} rest pose(s) of {REST_TIME:g} s with every gyro below "
                            f"{REST_RATE:g} rad/s: the mounting needs two or more")
    phi = member_angles_of_strokes(params, strokes[mask])
    g_x, g_y, g_z = params.gravity
    psi = params.zero_yaw + strokes[mask, 0]
    gravity = -(g_x * np.cos(psi) + g_y * np.sin(psi)) - 1j * g_z
    mounting, gyro_bias, accel_bias, scale, residual = [], [], [], [], []
    for column, (accel, rate) in enumerate(taken):
        f = accel[mask, 0] + 1j * accel[mask, 1]
        turned = gravity * np.exp(-1j * phi[:, column])
        folded = np.vdot(turned, f) / np.vdot(turned, turned)   # c alone, b folded in
        design = np.stack([np.ones_like(f), turned], axis=1)
        (bias, gain), *_ = np.linalg.lstsq(design, f, rcond=None)
        mounting.append(float(-cmath.phase(folded)))
        scale.append(float(abs(gain)))
        accel_bias.append(complex(bias))
        residual.append(float(np.sqrt(np.mean(np.abs(folded * turned - f) ** 2))))
        gyro_bias.append(float(np.mean(rate[mask, 2])))
    return MountingFit(tuple(mounting), tuple(gyro_bias), tuple(accel_bias), tuple(scale),
                       tuple(residual), int(mask.sum()), poses)


def fit_mounting_from_bag(params: MachineParams, path, namespace: str | None = None
                          ) -> MountingFit | None:
    """The fit of a calibration bag with strokes and member IMUs (``imu/<member>``);
    None when the bag has no member IMU.

    Raises:
        MountingError: too few rest poses.
        BagError: the bag cannot be read.
    """
    topics = topic_names(path)
    if not any(name.endswith("/" + member_imu_topic(MEMBER_IMUS[0])) for name in topics):
        return None     # no member IMU at all: the recording is not read again
    recording = read_sensor_recording(path, namespace=namespace)
    prefix = "/" + recording.namespace
    names = [prefix + member_imu_topic(member) for member in MEMBER_IMUS]
    if not all(name in topics for name in names):
        return None
    store = typestore()
    readings = []
    for name in names:
        messages = [store.deserialize_cdr(m.raw, IMU) for m in iter_raw(path, [name])]
        stamps = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
                           for m in messages])
        order = np.argsort(stamps, kind="stable")
        accel = np.array([(m.linear_acceleration.x, m.linear_acceleration.y,
                           m.linear_acceleration.z) for m in messages])
        rate = np.array([(m.angular_velocity.x, m.angular_velocity.y,
                          m.angular_velocity.z) for m in messages])
        readings.append((stamps[order], accel[order], rate[order]))
    valid = recording.stroke_valid & np.isfinite(recording.strokes).all(axis=1)
    order = np.argsort(recording.stroke_stamp[valid], kind="stable")
    return fit_mounting(params, recording.stroke_stamp[valid][order],
                        recording.strokes[valid][order], readings)


def describe(fit: MountingFit) -> str:
    """The fit as lines of text (the report)."""
    lines = [f"member IMUs: {fit.poses} rest poses, {fit.rest_samples} samples"]
    for name, m, w, b, s, r in zip(MEMBER_IMUS, fit.mounting, fit.gyro_bias,
                                   fit.accel_bias, fit.scale, fit.residual):
        lines.append(f"  {name}: mounting {math.degrees(m):+.3f} deg, gyro bias "
                     f"{w:+.5f} rad/s, accel bias ({b.real:+.3f}, {b.imag:+.3f}) m/s^2, "
                     f"scale {s:.4f}, residual {r:.3f} m/s^2")
    return "\n".join(lines)
