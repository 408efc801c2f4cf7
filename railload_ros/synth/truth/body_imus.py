# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Ideal IMUs fixed to bodies of the tree: specific force and angular rate in their axes.

An IMU is a frame on a body's joint (:mod:`.machine`'s plane frames: x along the pin
line u, y along w, z along n), placed at a planar point [u, w] and turned by a rotation
of its own.  The tree closed at theta, rate and accel (:meth:`.simulate.TruthModel.
kinematics`) and Pinocchio's forwardKinematics (q, v, a) give each frame's rotation R,
classical acceleration a and angular velocity omega (both in the frame's axes):

    f = a - R^T g,   w = omega,

g the tree's gravity.  No sensor errors here (:mod:`railload_ros.synth.member_imu`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from railload_ros.synth.truth.machine import Machine
from railload_ros.synth.truth.simulate import TruthModel

_LOCAL = pin.ReferenceFrame.LOCAL


@dataclass(frozen=True)
class BodyImu:
    """Where an IMU sits: the tree's joint (``boom``, ``stick``, ``rocker``, ...), the
    point [u, w] on it [m] and its axes' rotation against the joint's frame (3x3)."""

    joint: str
    point: complex
    rotation: np.ndarray


def rotation_about(z_angle: float, roll: float = 0.0, pitch: float = 0.0) -> np.ndarray:
    """Rz(z_angle) Ry(pitch) Rx(roll): a turn about the joint axis n, then a tilt."""
    return pin.utils.rpyToMatrix(0.0, 0.0, z_angle) @ pin.utils.rpyToMatrix(roll, pitch, 0.0)


def body_imu_readings(model: TruthModel, theta: np.ndarray, rate: np.ndarray,
                      accel: np.ndarray, imus: list[BodyImu]
                      ) -> list[tuple[np.ndarray, np.ndarray]]:
    """(f (N, 3) [m/s^2], w (N, 3) [rad/s]) of each IMU at the states (N, 4)."""
    machine = Machine(model.params, model.effects)
    frames = []
    for index, imu in enumerate(imus):
        joint = machine.model.getJointId(imu.joint)
        placement = pin.SE3(np.asarray(imu.rotation, dtype=float),
                            np.array([imu.point.real, imu.point.imag, 0.0]))
        frames.append(machine.model.addFrame(pin.Frame(
            f"imu_{index}_{imu.joint}", joint, placement, pin.FrameType.OP_FRAME)))
    data = pin.Data(machine.model)
    kinematics = model.kinematics(theta, rate, accel)
    gravity = np.asarray(machine.params.gravity)
    count = len(kinematics.q)
    out = [(np.empty((count, 3)), np.empty((count, 3))) for _ in frames]
    for k in range(count):
        pin.forwardKinematics(machine.model, data, kinematics.q[k], kinematics.v[k],
                              kinematics.a[k])
        pin.updateFramePlacements(machine.model, data)
        for (force, omega), frame in zip(out, frames):
            rotation = data.oMf[frame].rotation
            force[k] = (pin.getFrameClassicalAcceleration(machine.model, data, frame,
                                                          _LOCAL).linear
                        - rotation.T @ gravity)
            omega[k] = pin.getFrameVelocity(machine.model, data, frame, _LOCAL).angular
    return out
