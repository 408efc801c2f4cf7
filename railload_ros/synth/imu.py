# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The undercarriage IMU of a synthesized task, and the track's tilt where it stands.

Cant and gradient are properties of the site (:func:`at_site`: the truth machine with
``support.cant`` and ``support.gradient`` of where it stands; the truth's gravity is
then tilted in track_center, and every load follows from the truth's own model).

The IMU (:func:`undercarriage_imu`) is fixed to the undercarriage at ``position`` and
moves with it on its wheel springs: the truth's contact deflections delta_k (the
support of :mod:`.truth.contacts`) give, by least squares over the four wheels, the
chassis' heave u (down), pitch a and roll b in delta_k = u + x_k a + y_k b; the chassis
pitches by a (front down) and rolls by -b (left down).  A point p = (x, y, z) of it
accelerates by (a'' z, b'' z, -(u'' + x a'' + y b'')) (second differences in time), and
the IMU reads, in its own axes (its true mounting: the file's ``imu.mounting_rpy``
turned by ``mounting_error``, and the chassis' small tilt),

    f = R^T (a_p - g) + bias + white noise,   omega = R^T (b', ... ) + bias + noise.

Its own model (scipy's rotations); no estimator code.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from railload_ros.core.params import MachineParams, params_from_flat
from railload_ros.synth.truth.contacts import WHEEL_SIGNS


@dataclass(frozen=True)
class ImuSpec:
    """An undercarriage IMU.  Assumed magnitudes of a MEMS IMU after its turn-on
    self-calibration, mounted on a machined pad:

    Attributes:
        position: on the undercarriage in track_center [m] (beside the slewing ring).
        mounting_error: roll, pitch, yaw of the true mounting against the file's [rad]
            (0.2 deg, 0.15 deg, 0.5 deg: a pad's flatness and the bolt holes' play).
        bias: accelerometer bias per axis [m/s^2] (20 mg-class over temperature: 0.02).
        noise: accelerometer white noise per sample [m/s^2] (at 100 Hz).
        gyro_bias: [rad/s] per axis; gyro_noise: [rad/s] per sample.
    """

    position: tuple[float, float, float] = (0.6, 0.2, 0.9)
    mounting_error: tuple[float, float, float] = (0.0035, -0.0026, 0.0087)
    bias: tuple[float, float, float] = (0.02, -0.015, 0.02)
    noise: float = 0.03
    gyro_bias: tuple[float, float, float] = (0.002, -0.001, 0.0015)
    gyro_noise: float = 0.003


@dataclass
class ImuRecording:
    """What the IMU recorded: stamps [s], specific force and rates in its axes."""

    stamps: np.ndarray     # (N,)
    accel: np.ndarray      # (N, 3) [m/s^2]
    rate: np.ndarray       # (N, 3) [rad/s]
    chassis_tilt: np.ndarray   # (N, 2) the chassis' own roll, pitch on its springs [rad]


def at_site(params: MachineParams, cant: float, gradient: float) -> MachineParams:
    """The machine standing on track of ``cant`` [rad] and ``gradient`` [-]."""
    flat = dict(params.flat)
    flat.update({"support.cant": float(cant), "support.gradient": float(gradient)})
    return params_from_flat(flat)


def undercarriage_imu(t: np.ndarray, start: float, truth_params: MachineParams,
                      deflection: np.ndarray, spec: ImuSpec = ImuSpec(),
                      seed: int = 0) -> ImuRecording:
    """The IMU's readings at the task's times ``t`` [s from the start] (module docstring).

    Args:
        t: (N,) times of the truth's samples; start: the header stamp of t = 0.
        truth_params: the machine where it stands (its gravity, wheelbase, gauge and the
            file's ``imu.mounting_rpy``).
        deflection: (N, 4) the truth's contact deflections delta_k [m].
    """
    half_l, half_h = 0.5 * truth_params.wheelbase, 0.5 * truth_params.gauge
    rows = np.array([[1.0, sx * half_l, sy * half_h] for sx, sy in WHEEL_SIGNS])
    # A lifted wheel's gap is not the chassis' motion: fit the wheels in contact.
    heave, pitch, roll = np.empty(len(t)), np.empty(len(t)), np.empty(len(t))
    for i, delta in enumerate(np.nan_to_num(deflection)):
        down = delta > 0.0
        use = rows[down] if down.sum() >= 3 else rows
        heave[i], pitch[i], roll[i] = np.linalg.lstsq(use, delta[down] if down.sum() >= 3
                                                      else delta, rcond=None)[0]
    d2 = [np.gradient(np.gradient(v, t), t) for v in (heave, pitch, roll)]
    x, y, z = spec.position
    accel_track = np.stack([d2[1] * z, d2[2] * z, -(d2[0] + x * d2[1] + y * d2[2])], axis=1)
    specific = accel_track - np.asarray(truth_params.gravity)[None, :]
    chassis = Rotation.from_euler("xyz", np.stack([-roll, pitch, np.zeros_like(t)], axis=1))
    mounting = (Rotation.from_euler("xyz", truth_params.imu_mounting_rpy)
                * Rotation.from_euler("xyz", spec.mounting_error))
    to_track = chassis * mounting
    rng = np.random.default_rng(seed)
    accel = (to_track.inv().apply(specific) + np.asarray(spec.bias)
             + rng.normal(0.0, spec.noise, specific.shape))
    omega = np.stack([-np.gradient(roll, t), np.gradient(pitch, t), np.zeros_like(t)], axis=1)
    rate = (to_track.inv().apply(omega) + np.asarray(spec.gyro_bias)
            + rng.normal(0.0, spec.gyro_noise, omega.shape))
    return ImuRecording(start + t, accel, rate, np.stack([-roll, pitch], axis=1))
