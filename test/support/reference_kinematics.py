# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Independent reference computations for the core tests.

The forward kinematics here is written again with rotation matrices, from the
parameter file's definitions, without the core's complex-number chain, so that the
momentum and equilibrium tests check the core against something it did not compute.
"""

from __future__ import annotations

import numpy as np

from railload_ros.core.chain import Chain
from railload_ros.core.hydraulics import pressures_for_force, swing_pressures_for_torque
from railload_ros.core.params import MachineParams
from railload_ros.core.math_namespace import NUMPY, SCALAR


def rot2(angle: float) -> np.ndarray:
    """2-D rotation matrix."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def bodies_at(params: MachineParams, theta: np.ndarray):
    """World positions and rotation matrices of every rigid body for one sample.

    Returns:
        list of (name, mass, position (3,), rotation (3, 3) body->world, inertia (3,)),
        for the platform, swing motor and the three members; and the list of cylinder
        (mass, position) points.
    """
    psi = params.zero_yaw + theta[0]
    d = np.array([np.cos(psi), np.sin(psi), 0.0])
    e = np.array([-np.sin(psi), np.cos(psi), 0.0])
    z = np.array([0.0, 0.0, 1.0])
    axis = np.array(params.swing_axis)

    def plane_to_world(point2):
        return axis + point2[0] * d + point2[1] * z

    angles = np.cumsum(theta[1:])
    o3 = np.array([params.boom_pivot.real, params.boom_pivot.imag])
    joints = [o3]
    for angle, length in zip(angles[:2], (params.boom.length, params.stick.length)):
        joints.append(joints[-1] + rot2(angle) @ np.array([length, 0.0]))
    out = []
    platform_rot = np.stack([d, e, z], axis=1)
    rho, lateral, height = params.platform_com
    out.append(("platform", params.platform_mass, axis + rho * d + lateral * e + height * z,
                platform_rot, np.array(params.platform_inertia)))
    rho, lateral, height = params.motor_position
    out.append(("motor", params.motor_mass, axis + rho * d + lateral * e + height * z,
                platform_rot, np.zeros(3)))
    for name, member, joint, angle in (("boom", params.boom, joints[0], angles[0]),
                                       ("stick", params.stick, joints[1], angles[1]),
                                       ("bucket", params.bucket, joints[2], angles[2])):
        com = joint + rot2(angle) @ np.array([member.com.real, member.com.imag])
        u = np.cos(angle) * d + np.sin(angle) * z
        w = -np.sin(angle) * d + np.cos(angle) * z
        n = np.cross(d, z)
        out.append((name, member.mass, plane_to_world(com), np.stack([u, w, n], axis=1),
                    np.array(member.inertia)))
    return out, joints, plane_to_world


def total_center_of_mass(params: MachineParams, theta: np.ndarray) -> np.ndarray:
    """Centre of mass of the whole machine (cylinders included) in track_center."""
    chain = Chain(params)
    geo = chain.geometry
    bodies, joints, plane_to_world = bodies_at(params, theta)
    masses = [params.undercarriage_mass] + [b[1] for b in bodies]
    points = [np.array(params.undercarriage_com)] + [b[2] for b in bodies]
    angles = np.cumsum(theta[1:])
    k_local = geo.linkage_from_angle(float(theta[3]), SCALAR)[0]

    def on(joint, angle, local):
        return joint + rot2(angle) @ np.array([local.real, local.imag])

    c3, c4, c5 = params.boom_cylinder, params.stick_cylinder, params.bucket_cylinder
    ends = [
        (c3, np.array([c3.base_pin.real, c3.base_pin.imag]), on(joints[0], angles[0],
                                                                  c3.rod_pin)),
        (c4, on(joints[0], angles[0], c4.base_pin), on(joints[1], angles[1], c4.rod_pin)),
        (c5, on(joints[1], angles[1], c5.base_pin), on(joints[1], angles[1], k_local)),
    ]
    for cylinder, base, rod in ends:
        masses.append(cylinder.total_mass)
        points.append(plane_to_world(base + cylinder.com_fraction * (rod - base)))
    masses = np.array(masses)
    return (masses[:, None] * np.array(points)).sum(axis=0) / masses.sum()


def smooth_trajectory(count: int, period: float, seed: int = 0):
    """A smooth random joint trajectory inside the joint ranges, with exact derivatives.

    Returns:
        stamps (N,), theta, rate, accel (each (N, 4)).
    """
    rng = np.random.default_rng(seed)
    stamps = np.arange(count) * period
    centre = np.array([0.2, 0.05, -1.6, -0.9])
    amplitude = np.array([0.5, 0.25, 0.35, 0.6])
    theta = np.tile(centre, (count, 1))
    rate = np.zeros((count, 4))
    accel = np.zeros((count, 4))
    for _ in range(3):
        omega = rng.uniform(0.3, 1.5, 4)
        phase = rng.uniform(0, 2 * np.pi, 4)
        weight = amplitude / 3.0
        arg = omega * stamps[:, None] + phase
        theta += weight * np.sin(arg)
        rate += weight * omega * np.cos(arg)
        accel -= weight * omega ** 2 * np.sin(arg)
    return stamps, theta, rate, accel


def synthesize_inputs(params: MachineParams, theta, rate, accel, digging_force,
                      back_pressure: float = 2.0e6):
    """Noiseless strokes (N, 4) and pressures (N, 8) for a motion and a known W."""
    chain = Chain(params)
    geo = chain.geometry
    torques, _ = chain.load_model.dynamics.actuator_torques(
        tuple(theta.T), tuple(rate.T), tuple(accel.T), digging_force, NUMPY)
    c3, c4, c5 = geo.strokes_from_angles(theta[:, 1], theta[:, 2], theta[:, 3], NUMPY)
    lever3, lever4, lever5, _, _ = geo.levers(theta[:, 1], theta[:, 2], theta[:, 3],
                                              c3, c4, c5, NUMPY)
    swing_a, swing_b = swing_pressures_for_torque(params, torques[0], back_pressure, NUMPY)
    lines = [swing_a, swing_b]
    for cylinder, torque, lever in ((params.boom_cylinder, torques[1], lever3),
                                    (params.stick_cylinder, torques[2], lever4),
                                    (params.bucket_cylinder, torques[3], lever5)):
        lines.extend(pressures_for_force(cylinder, torque / lever, back_pressure, NUMPY))
    strokes = np.stack([theta[:, 0], c3, c4, c5], axis=1)
    return strokes, np.stack(lines, axis=1), np.stack(torques, axis=1)
