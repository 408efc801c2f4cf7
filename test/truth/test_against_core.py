# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The independent truth model against the core's model where both assume the same
machine: the nominal parameter file, no friction, the cylinders reduced to the core's
point weights and the linkage massless.  At 1000 random states (angles over the joint
ranges, rates and accelerations well beyond a work cycle's, a random digging force)
the two must agree to rounding: the load on the track to 1e-6 of the machine's
weight m*g (moments to 1e-6 of m*g times one metre), the actuator forces to 1e-6 of
the largest of each drive, the strokes to 1e-9 m."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.core.dynamics import Dynamics
from railload_ros.core.kinematics import Geometry
from railload_ros.core.params import G, load_params
from railload_ros.core.math_namespace import NUMPY
from railload_ros.synth.truth import TruthModel

STATES = 1000


@pytest.fixture(scope='module')
def random_states():
    params = load_params()
    rng = np.random.default_rng(11)
    low = [-np.pi] + [m.angle_min for m in (params.boom, params.stick, params.bucket)]
    high = [np.pi] + [m.angle_max for m in (params.boom, params.stick, params.bucket)]
    theta = rng.uniform(np.add(low, 0.02), np.subtract(high, 0.02), (STATES, 4))
    rate = rng.normal(0.0, 0.6, (STATES, 4))
    accel = rng.normal(0.0, 3.0, (STATES, 4))
    digging = rng.normal(0.0, 3.0e4, (STATES, 3))
    return params, theta, rate, accel, digging


@pytest.mark.parametrize("cant, gradient", [(0.0, 0.0), (0.105, 0.0), (-0.06, 0.03),
                                             (0.0, -0.03)])
def test_truth_equals_the_core_on_the_cores_assumptions(random_states, cant, gradient):
    """Also on canted and graded track: gravity tilted in track_center (the truth's
    Pinocchio model takes it as its gravity, the core as g_x, g_y, g_z in eq. 4-8)."""
    params, theta, rate, accel, digging = random_states
    if cant or gradient:
        from railload_ros.core.params import params_from_flat
        flat = dict(params.flat)
        flat.update({"support.cant": cant, "support.gradient": gradient})
        params = params_from_flat(flat)
    model = TruthModel(params)
    assert model.total_mass == pytest.approx(params.total_mass, rel=1e-12)
    kinematics = model.kinematics(theta, rate, accel)
    forces = model.forces(kinematics, digging)

    geometry = Geometry(params)
    torques, loads = Dynamics(params, geometry).actuator_torques(
        tuple(theta.T), tuple(rate.T), tuple(accel.T), tuple(digging.T), NUMPY)
    torque = np.stack(torques, axis=1)
    lengths = geometry.strokes_from_angles(theta[:, 1], theta[:, 2], theta[:, 3], NUMPY)
    levers = geometry.levers(theta[:, 1], theta[:, 2], theta[:, 3], *lengths, NUMPY)[:3]
    core_actuators = np.column_stack([torque[:, 0]] + [torque[:, j + 1] / levers[j]
                                                       for j in range(3)])
    weight = params.total_mass * G
    assert np.abs(forces.dynamic[:, :3] - np.stack(loads.force, axis=1)).max() < 1e-6 * weight
    assert np.abs(forces.dynamic[:, 3:] - np.stack(loads.moment, axis=1)).max() < 1e-6 * weight
    assert np.abs(forces.static[:, :3] - np.stack(loads.static_force, axis=1)).max() \
        < 1e-6 * weight
    assert np.abs(forces.static[:, 3:] - np.stack(loads.static_moment, axis=1)).max() \
        < 1e-6 * weight
    largest = np.abs(core_actuators).max(axis=0)
    assert np.all(np.abs(forces.hydraulic - core_actuators).max(axis=0) < 1e-6 * largest)
    assert np.abs(forces.torque - torque).max(axis=0).max() < 1e-6 * np.abs(torque).max()
    assert np.abs(kinematics.strokes[:, 1:] - np.stack(lengths, axis=1)).max() < 1e-9
    assert np.abs(kinematics.edge - np.stack(loads.edge, axis=1)).max() < 1e-9
    # The states are not trivial: the inertial part of the load is large.
    inertial = np.linalg.norm(forces.dynamic[:, :3] - forces.static[:, :3], axis=1)
    assert np.median(inertial) > 1e3


def test_the_linkage_closes_and_moves_with_it(random_states):
    """At the solved coordinates every cut is closed, and the tree's rates and
    accelerations keep it closed: J_c q' = 0 and, by a central difference in time, the
    constraint velocity vanishes to second order."""
    params, theta, rate, accel, _ = random_states
    model = TruthModel(params)
    closure = model.closure
    positions = closure.close(theta[:50])
    residual, jacobian, _ = closure._constraints(positions.q)
    assert np.abs(residual).max() < 1e-11
    v = closure.velocities(positions, rate[:50])
    assert np.abs(np.einsum('nij,nj->ni', jacobian, v)).max() < 1e-10
    step = 1e-4
    kin = model.kinematics(theta[:50], rate[:50], accel[:50])
    ahead = closure.close(theta[:50] + step * rate[:50] + 0.5 * step ** 2 * accel[:50])
    behind = closure.close(theta[:50] - step * rate[:50] + 0.5 * step ** 2 * accel[:50])
    dependent = slice(4, 12)
    velocity = (ahead.q - behind.q)[:, dependent] / (2 * step)
    acceleration = (ahead.q - 2 * kin.q + behind.q)[:, dependent] / step ** 2
    assert np.abs(velocity - kin.v[:, dependent]).max() < 1e-6
    assert np.abs(acceleration - kin.a[:, dependent]).max() < 1e-3


@pytest.mark.parametrize("stiffness, torsion, axle", [
    ((1.0e7,) * 4, np.inf, "none"),
    ((1.15e7, 0.85e7, 0.92e7, 1.08e7), 2.0e7, "none"),
    ((1.3e7, 0.7e7, 0.9e7, 1.1e7), np.inf, "none"),
    ((1.3e7, 0.7e7, 0.9e7, 1.1e7), 5.0e6, "front"),
    ((1.3e7, 0.7e7, 0.9e7, 1.1e7), 5.0e6, "rear")])
def test_the_cores_split_of_a_support_is_the_truths_unilateral_contacts(stiffness, torsion,
                                                                        axle):
    """The core's warp of least complementary energy (core/wheel_split.py) and the truth's
    stiffness method with its active sets (synth/truth/contacts.py) are two derivations
    of one support: with the same springs, twist and axle they give the same wheel loads
    and tip at the same loads, a wheel lifted or not."""
    from railload_ros.core.params import params_from_flat
    from railload_ros.core.wheel_split import wheel_loads
    from railload_ros.synth.truth.contacts import contact_forces, Support
    params = load_params()
    flat = dict(params.flat)
    flat.update({"support.wheel_stiffness": list(stiffness),
                 "support.chassis_compliance": 0.0 if np.isinf(torsion) else 1.0 / torsion,
                 "support.oscillating_axle": axle})
    params = params_from_flat(flat)
    rng = np.random.default_rng(12)
    count, weight = 4000, params.total_mass * G
    xi, eta = rng.uniform(-1.2, 1.2, count), rng.uniform(-1.2, 1.2, count)
    force = np.stack([rng.normal(0, 1e4, count), rng.normal(0, 1e4, count),
                      -weight * rng.uniform(0.8, 1.2, count)], 1)
    moment = np.stack([force[:, 2] * eta * params.gauge / 2,
                       -force[:, 2] * xi * params.wheelbase / 2, rng.normal(0, 1e4, count)], 1)
    core = wheel_loads(params, tuple(force.T), tuple(moment.T), NUMPY)
    truth = contact_forces(params.wheelbase, params.gauge, force, moment,
                           Support(stiffness, float(torsion), axle))
    assert np.array_equal(np.asarray(core.tipping), truth.tipping)
    standing = ~truth.tipping
    if axle == "none":     # an oscillating axle's wheel cannot lift without tipping
        assert truth.lifted[standing].any(axis=1).sum() > 100
    error = np.abs(np.stack(core.q_rigid, 1)[standing] - truth.q[standing])
    assert error.max() < 1e-9 * weight
