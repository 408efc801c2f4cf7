# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Facts of the Newton-Euler model (paper eq. 4-8 with the contract's corrections)."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.core.chain import Chain
from railload_ros.core.params import G, load_params
from railload_ros.core.wheel_split import wheel_loads
from railload_ros.core.math_namespace import NUMPY, SCALAR

from support.reference_kinematics import (
    bodies_at, smooth_trajectory, synthesize_inputs, total_center_of_mass)

PARAMS = load_params()
CHAIN = Chain(PARAMS)
DYNAMICS = CHAIN.load_model.dynamics
ZERO = (0.0, 0.0, 0.0, 0.0)
POSES = [(0.0, -0.17, -1.57, -0.7), (0.55, 0.6, -1.4, -2.4), (-0.3, 0.1, -0.8, 0.3)]


@pytest.mark.parametrize("pose", POSES)
def test_at_rest_the_wheels_carry_the_weight_and_the_centre_of_pressure_is_the_com(pose):
    loads = DYNAMICS.evaluate(pose, ZERO, ZERO, SCALAR, digging_force=(0.0, 0.0, 0.0))
    wheels = wheel_loads(PARAMS, loads.force, loads.moment, SCALAR)
    weight = PARAMS.total_mass * G
    assert sum(wheels.q) == pytest.approx(weight, rel=1e-9)
    com = total_center_of_mass(PARAMS, np.array(pose))
    assert wheels.cop[0] == pytest.approx(com[0], abs=1e-9)
    assert wheels.cop[1] == pytest.approx(com[1], abs=1e-9)
    # At rest the total and the static load are the same.
    assert np.allclose(loads.force, loads.static_force, rtol=0, atol=1e-9)
    assert np.allclose(loads.moment, loads.static_moment, rtol=0, atol=1e-6)


def _member_momenta(theta_rows, stamps):
    """Linear momentum sum m v and angular momentum about O of the moving bodies,
    from finite differences of the independently computed positions and rotations."""
    positions, rotations, masses, inertias = [], [], None, None
    for theta in theta_rows:
        bodies, _, _ = bodies_at(PARAMS, theta)
        positions.append([b[2] for b in bodies])
        rotations.append([b[3] for b in bodies])
        masses = np.array([b[1] for b in bodies])
        inertias = [np.diag(b[4]) for b in bodies]
    positions = np.array(positions)           # (T, B, 3)
    rotations = np.array(rotations)           # (T, B, 3, 3)
    velocity = np.gradient(positions, stamps, axis=0, edge_order=2)
    rot_rate = np.gradient(rotations, stamps, axis=0, edge_order=2)
    linear = (masses[None, :, None] * velocity).sum(axis=1)
    angular = np.zeros_like(linear)
    for k in range(len(masses)):
        omega_skew = rot_rate[:, k] @ np.transpose(rotations[:, k], (0, 2, 1))
        omega = np.stack([omega_skew[:, 2, 1], omega_skew[:, 0, 2], omega_skew[:, 1, 0]], 1)
        inertia_world = rotations[:, k] @ inertias[k] @ np.transpose(rotations[:, k], (0, 2, 1))
        angular += np.cross(positions[:, k], masses[k] * velocity[:, k])
        angular += np.einsum("tij,tj->ti", inertia_world, omega)
    return linear, angular


def test_inertial_force_and_moment_are_minus_the_momentum_derivatives():
    step = 1e-4
    stamps, theta, rate, accel = smooth_trajectory(4001, step, seed=3)
    loads = DYNAMICS.evaluate(tuple(theta.T), tuple(rate.T), tuple(accel.T), NUMPY,
                              digging_force=(0.0, 0.0, 0.0))
    inertial_force = np.stack(loads.force, 1) - np.stack(loads.static_force, 1)
    inertial_moment = np.stack(loads.moment, 1) - np.stack(loads.static_moment, 1)
    sample = slice(0, None, 200)
    linear, angular = _member_momenta(theta[sample], stamps[sample])
    d_linear = np.gradient(linear, stamps[sample], axis=0, edge_order=2)
    d_angular = np.gradient(angular, stamps[sample], axis=0, edge_order=2)
    inner = slice(2, -2)
    scale_f = np.abs(inertial_force[sample]).max()
    scale_m = np.abs(inertial_moment[sample]).max()
    assert scale_f > 500.0 and scale_m > 500.0          # the motion is not trivial
    assert np.abs(inertial_force[sample][inner] + d_linear[inner]).max() < 2e-3 * scale_f
    assert np.abs(inertial_moment[sample][inner] + d_angular[inner]).max() < 2e-3 * scale_m


def test_constant_rate_swing_gives_only_centripetal_terms():
    omega = 0.6
    pose = np.array([0.3, 0.2, -1.6, -1.2])
    rate = (omega, 0.0, 0.0, 0.0)
    loads = DYNAMICS.evaluate(tuple(pose), rate, ZERO, SCALAR, digging_force=(0.0, 0.0, 0.0))
    inertial = np.array(loads.force) - np.array(loads.static_force)
    bodies, _, _ = bodies_at(PARAMS, pose)
    axis = np.array(PARAMS.swing_axis)
    expected = np.zeros(3)
    for _, mass, position, _, _ in bodies:
        radial = position - axis
        radial[2] = 0.0
        expected += mass * omega ** 2 * radial       # -m*u, u = -omega^2 * r (centripetal)
    assert np.allclose(inertial, expected, rtol=1e-9, atol=1e-6)
    assert inertial[2] == pytest.approx(0.0, abs=1e-9)


def test_known_digging_force_comes_back_from_synthesized_pressures():
    stamps, theta, rate, accel = smooth_trajectory(3000, 0.01, seed=5)
    count = len(stamps)
    known = (3e3 * np.sin(0.4 * stamps), 2.0e4 + 8e3 * np.sin(0.9 * stamps),
             -1.5e4 * np.cos(0.6 * stamps))
    strokes, pressures, _ = synthesize_inputs(PARAMS, theta, rate, accel, known)
    assert np.all(pressures >= 0) and np.all(pressures < PARAMS.max_pressure)
    theta_m, torques, linkage = CHAIN.ingest.convert(tuple(strokes.T), tuple(pressures.T),
                                                     NUMPY)
    loads = CHAIN.load_model.evaluate(theta_m, tuple(rate.T), tuple(accel.T), torques, NUMPY,
                                      linkage)
    peak = np.abs(np.stack(known, 1)).max()
    error = np.abs(np.stack(loads.digging_force, 1) - np.stack(known, 1)).max()
    assert error < 1e-3 * peak
    assert np.nanmax(loads.w_residual) < 1e-6 * peak      # consistent: 4 rows agree
    # Through the whole offline chain (Savitzky-Golay rates from the sampled angles).
    result = CHAIN.batch(stamps, strokes, pressures)
    inner = slice(50, count - 50)
    error = np.abs(result.digging_force[inner] - np.stack(known, 1)[inner]).max()
    assert error < 1e-3 * peak


def test_batch_and_live_paths_agree():
    stamps, theta, rate, accel = smooth_trajectory(600, 0.01, seed=7)
    known = (np.zeros(600), 1.5e4 * np.ones(600), 5e3 * np.sin(stamps))
    strokes, pressures, _ = synthesize_inputs(PARAMS, theta, rate, accel, known)
    batch = CHAIN.batch(stamps, strokes, pressures, causal=True)
    live = CHAIN.live()
    for i in range(len(stamps)):
        sample = live.step(float(stamps[i]), tuple(strokes[i].tolist()),
                           tuple(pressures[i].tolist()))
        assert sample.lift_off == bool(batch.lift_off[i])
        if not sample.primed:
            assert np.isnan(batch.force[i]).all()
            continue
        for live_value, batch_value in ((sample.loads.force, batch.force[i]),
                                        (sample.loads.moment, batch.moment[i]),
                                        (sample.loads.digging_force, batch.digging_force[i]),
                                        (sample.wheels.q, batch.q[i]),
                                        (sample.rate, batch.rate[i]),
                                        (sample.torque, batch.torque[i])):
            scale = max(np.abs(batch_value).max(), 1.0)
            assert np.abs(np.array(live_value) - batch_value).max() <= 1e-9 * scale


def test_track_cant_tilts_gravity_in_track_center():
    flat = dict(PARAMS.flat)
    flat["support.cant"] = 0.05
    from railload_ros.core.params import params_from_flat
    from railload_ros.core.dynamics import Dynamics
    canted = Dynamics(params_from_flat(flat))
    loads = canted.evaluate(POSES[0], ZERO, ZERO, SCALAR, digging_force=(0.0, 0.0, 0.0))
    weight = PARAMS.total_mass * G
    assert loads.force[1] == pytest.approx(-weight * np.sin(0.05), rel=1e-9)
    assert loads.force[2] == pytest.approx(-weight * np.cos(0.05), rel=1e-9)
