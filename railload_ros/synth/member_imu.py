# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The member IMUs of a synthesized task (boom, stick, bucket link) and the swing encoder.

Each IMU is a frame of the truth's own Pinocchio tree (:mod:`.truth.body_imus`): on the
boom, the stick and the bucket linkage's rocker, at the file's ``member_imu.*_position``
(the member's [u, w] from its proximal pin), turned about the joint axis by the file's
``member_imu.mounting`` plus ``mounting_error``, and out of the plane by ``tilt_error``
(a pad not square to the pin).  The tree closed at the truth's theta, rate and accel
(:meth:`.truth.simulate.TruthModel.kinematics`) gives, with Pinocchio's
forwardKinematics (q, v, a), each frame's rotation R, classical acceleration a and
angular velocity omega (:func:`.truth.body_imus.body_imu_readings`); the IMU reads, in
its own axes,

    f = R^T (a - g) + bias + white noise,   w = R^T omega + gyro bias + white noise,

g the truth's gravity (tilted where the machine stands).  No estimator code.  The swing
encoder is the strokes' swing column (its own noise and quantisation).  The chassis'
rocking on its springs (:mod:`.imu`) is not in the tree and so not in these readings.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railload_ros.synth.truth.body_imus import body_imu_readings, BodyImu, rotation_about

#: The tree's joint that carries each member IMU (MEMBER_IMUS order).
_JOINTS = ("boom", "stick", "rocker")


@dataclass(frozen=True)
class MemberImuSpec:
    """Member IMUs.  Assumed magnitudes of a MEMS IMU of a retrofit kit, welded pad:

    Attributes:
        mounting_error: in-plane angle of each IMU against the file's [rad] (a welded
            pad, eyeballed square: 1 deg, -0.6 deg, 1.5 deg).
        tilt_error: roll and pitch of each IMU's z away from the pin axis [rad] (0.3 deg).
        bias: accelerometer bias per axis [m/s^2] (0.02, as the undercarriage IMU's).
        noise: accelerometer white noise per sample [m/s^2] (at 100 Hz).
        gyro_bias: z gyro bias of each IMU [rad/s] (after the turn-on calibration).
        gyro_noise: [rad/s] per sample.
    """

    mounting_error: tuple[float, float, float] = (0.0175, -0.0105, 0.026)
    tilt_error: tuple[float, float] = (0.005, -0.005)
    bias: tuple[float, float, float] = (0.02, -0.015, 0.02)
    noise: float = 0.03
    gyro_bias: tuple[float, float, float] = (0.002, -0.0015, 0.001)
    gyro_noise: float = 0.003


@dataclass
class MemberImuRecording:
    """What the member IMUs recorded, MEMBER_IMUS order."""

    stamps: np.ndarray          # (N,) [s]
    accel: tuple[np.ndarray, ...]   # three (N, 3) [m/s^2]
    rate: tuple[np.ndarray, ...]    # three (N, 3) [rad/s]


def member_imus(synthesis, spec: MemberImuSpec = MemberImuSpec(),
                seed: int = 0) -> MemberImuRecording:
    """The member IMUs' readings at the synthesis' sample stamps (module docstring)."""
    truth, model = synthesis.truth, synthesis.task.model
    params = model.params
    positions = (params.member_imu_boom_position, params.member_imu_stick_position,
                 params.member_imu_link_position)
    imus = [BodyImu(joint, point, rotation_about(nominal + error, *spec.tilt_error))
            for joint, point, nominal, error in zip(_JOINTS, positions,
                                                    params.member_imu_mounting,
                                                    spec.mounting_error)]
    ideal = body_imu_readings(model, truth.theta, truth.rate, truth.accel, imus)
    rng = np.random.default_rng(seed)
    count = len(truth.t)
    noisy_accel, noisy_rate = [], []
    for column, (force, omega) in enumerate(ideal):
        noisy_accel.append(force + np.asarray(spec.bias)
                           + rng.normal(0.0, spec.noise, (count, 3)))
        gyro_bias = np.array([0.0, 0.0, spec.gyro_bias[column]])
        noisy_rate.append(omega + gyro_bias + rng.normal(0.0, spec.gyro_noise, (count, 3)))
    return MemberImuRecording(synthesis.start + truth.t, tuple(noisy_accel),
                              tuple(noisy_rate))
