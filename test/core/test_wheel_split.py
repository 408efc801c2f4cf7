# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The wheel split (eq. 9-14), the rigid three-point split, stability and Nadal."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.core.params import G, load_params, params_from_flat, track_gravity
from railload_ros.core.wheel_split import WHEEL_SIGNS, nadal_limit, wheel_loads, y_over_q
from railload_ros.core.math_namespace import NUMPY, SCALAR

PARAMS = load_params()
L, H = PARAMS.wheelbase, PARAMS.gauge
POSITIONS = np.array([[sx * L / 2, sy * H / 2, 0.0] for sx, sy in WHEEL_SIGNS])


def _random_loads(count, spread, seed=0):
    rng = np.random.default_rng(seed)
    weight = 1.7e5
    force = np.stack([rng.normal(0, 2e4, count), rng.normal(0, 2e4, count),
                      -weight * rng.uniform(0.8, 1.2, count)], 1)
    cop = rng.uniform(-spread, spread, (count, 2)) * [L / 2, H / 2]
    moment = np.stack([force[:, 2] * cop[:, 1], -force[:, 2] * cop[:, 0],
                       rng.normal(0, 3e4, count)], 1)
    return force, moment


def _wheel_vectors(wheels):
    return np.stack([np.stack([wheels.fx[k], wheels.fy[k], -np.asarray(wheels.q[k])], 1)
                     for k in range(4)], 1)


def _equilibrium(force, moment, vectors):
    total = vectors.sum(axis=1)
    torque = np.cross(POSITIONS[None], vectors).sum(axis=1)
    return np.abs(total - force).max(), np.abs(torque - moment).max()


@pytest.mark.parametrize("split", ["rigid", "paper"])
def test_with_all_wheels_down_the_wheel_forces_are_the_total_load(split):
    force, moment = _random_loads(2000, spread=0.45)    # |xi| + |eta| < 1: all down
    wheels = wheel_loads(PARAMS, tuple(force.T), tuple(moment.T), NUMPY, split=split)
    assert np.all(np.stack(wheels.q) > 0)
    df, dm = _equilibrium(force, moment, _wheel_vectors(wheels))
    assert df < 1e-6 and dm < 1e-6


def test_paper_split_is_equations_13_and_14():
    force, moment = _random_loads(50, spread=0.4, seed=1)
    wheels = wheel_loads(PARAMS, tuple(force.T), tuple(moment.T), NUMPY, split="paper")
    # The paper's axes: F_Iy = -F_z (up), M_Ix = M_y (about paper X = our y... along-track
    # lever L), M_Iz = -M_x mapped so that eq. 13-14 read Q/4 + x_k M_y/L^2 - y_k M_x/H^2.
    q = -force[:, 2]
    for k, (sx, sy) in enumerate(WHEEL_SIGNS):
        expected = (q / 4 + (sx * L / 2) * moment[:, 1] / L ** 2
                    - (sy * H / 2) * moment[:, 0] / H ** 2)
        assert np.allclose(wheels.q_paper[k], expected, rtol=1e-12)


def test_three_point_split_is_in_equilibrium_after_lift_off():
    force, moment = _random_loads(4000, spread=0.99, seed=2)
    wheels = wheel_loads(PARAMS, tuple(force.T), tuple(moment.T), NUMPY, split="rigid")
    lifted = np.stack(wheels.lifted, 1)
    three = lifted.any(axis=1) & ~np.asarray(wheels.tipping)
    assert three.sum() > 100
    assert np.all(lifted.sum(axis=1) <= 1)
    vectors = _wheel_vectors(wheels)
    assert np.all(vectors[three][lifted[three]][:, 2] == 0.0)     # the lifted wheel
    # Vertical equilibrium: sum Q and the two tilting moments, exactly, on three points.
    q = -vectors[three][:, :, 2]
    assert np.allclose(q.sum(axis=1), -force[three, 2], rtol=1e-12)
    assert np.allclose((q * POSITIONS[:, 1]).sum(axis=1), -moment[three, 0], rtol=1e-9)
    assert np.allclose((q * POSITIONS[:, 0]).sum(axis=1), moment[three, 1], rtol=1e-9)
    assert np.all(q >= 0.0)
    # The paper's clipped split is not in equilibrium there (that is why rigid exists).
    paper = np.stack(wheels.q_paper, 1)[three]
    assert np.abs(paper.sum(axis=1) + force[three, 2]).max() > 1.0


def test_tipping_is_flagged_when_the_centre_of_pressure_leaves_the_rectangle():
    weight = 1.7e5
    for x_p, y_p, tipping in ((0.0, 0.70, False), (0.0, 0.73, True), (2.3, 0.0, False),
                              (2.31, 0.0, True), (-2.0, -0.5, False), (-2.0, -0.75, True),
                              (1.0, -0.3, False)):
        force = (0.0, 0.0, -weight)
        moment = (-weight * y_p, weight * x_p, 0.0)
        wheels = wheel_loads(PARAMS, force, moment, SCALAR)
        assert wheels.tipping is tipping, (x_p, y_p)
        assert (wheels.margin < 0) is tipping
        assert wheels.cop == pytest.approx((x_p, y_p))
    inside = wheel_loads(PARAMS, (0, 0, -weight), (-weight * 0.2, weight * 1.0, 0), SCALAR)
    assert inside.margin == pytest.approx(min(L / 2 - 1.0, H / 2 - 0.2))


def test_lateral_loads_go_to_the_left_wheels_when_both_axles_push_left():
    force = (0.0, 2.0e4, -1.7e5)
    moment = (-1.7e5 * 0.2, 0.0, 5.0e3)
    wheels = wheel_loads(PARAMS, force, moment, SCALAR)
    y_a, y_b, y_c, y_d = wheels.fy
    assert y_b == 0.0 and y_d == 0.0 and y_a > 0 and y_c > 0
    assert y_a + y_c == pytest.approx(2.0e4)
    assert (y_c - y_a) * L / 2 == pytest.approx(5.0e3)


def test_nadal_limit_and_y_over_q():
    tangent = math.tan(PARAMS.flange_angle)
    mu = PARAMS.flange_friction
    assert nadal_limit(PARAMS) == pytest.approx((tangent - mu) / (1 + mu * tangent))
    assert 1.0 < nadal_limit(PARAMS) < 1.6
    assert y_over_q(1.0e4, 4.0e4, SCALAR) == pytest.approx(0.25)
    assert y_over_q(1.0e4, 0.0, SCALAR) == math.inf
    assert y_over_q(0.0, 0.0, SCALAR) == 0.0


def _support(stiffness=(1.0e7,) * 4, compliance=0.0, axle="none"):
    """The nominal machine on another support (support.* parameters)."""
    flat = dict(PARAMS.flat)
    flat.update({"support.wheel_stiffness": list(stiffness),
                 "support.chassis_compliance": compliance, "support.oscillating_axle": axle})
    return params_from_flat(flat)


UNEQUAL = (1.15e7, 0.85e7, 0.92e7, 1.08e7)


@pytest.mark.parametrize("compliance", [0.0, 5e-8, 1e-3])
def test_a_symmetric_support_gives_the_least_norm_split(compliance):
    """Equal springs: the warp of least energy is zero whatever the chassis' twist, so
    while all four wheels press the split is the paper's eq. 13-14 (least norm)."""
    params = _support(compliance=compliance)
    force, moment = _random_loads(500, spread=0.45, seed=3)
    wheels = wheel_loads(params, tuple(force.T), tuple(moment.T), NUMPY, split="rigid")
    scale = 1.7e5
    assert np.abs(np.stack(wheels.q_rigid) - np.stack(wheels.q_paper)).max() < 1e-9 * scale


def test_a_stiffer_diagonal_carries_more_of_a_central_load_in_proportion():
    """Springs k on A, D and r k on B, C (stiffness centre at O) under a rigid chassis
    and a load through O: every wheel deflects alike, Q_k = Q k_k / sum k."""
    k, ratio = 1.0e7, 0.6
    stiffness = (k, ratio * k, ratio * k, k)
    params = _support(stiffness)
    load = 1.6e5
    wheels = wheel_loads(params, (0.0, 0.0, -load), (0.0, 0.0, 0.0), SCALAR)
    for q, spring in zip(wheels.q_rigid, stiffness):
        assert q == pytest.approx(load * spring / sum(stiffness), rel=1e-12)


def test_a_chassis_without_torsion_shares_the_roll_moment_equally_between_the_axles():
    """A chassis that carries no twist cannot move roll moment from one axle to the
    other: Q_A - Q_B = Q_C - Q_D, whatever the springs (here a compliance 1e6 times the
    wheels' own roll compliance)."""
    params = _support(UNEQUAL, compliance=1.0)
    force, moment = _random_loads(300, spread=0.4, seed=4)
    wheels = wheel_loads(params, tuple(force.T), tuple(moment.T), NUMPY)
    q_a, q_b, q_c, q_d = (np.asarray(q) for q in wheels.q_rigid)
    assert np.abs((q_a - q_b) - (q_c - q_d)).max() < 1e-5 * 1.7e5


@pytest.mark.parametrize("axle, pair", [("front", (2, 3)), ("rear", (0, 1))])
def test_an_oscillating_axle_shares_its_load_equally_and_stays_in_equilibrium(axle, pair):
    params = _support(UNEQUAL, compliance=5e-8, axle=axle)
    force, moment = _random_loads(500, spread=0.3, seed=5)
    wheels = wheel_loads(params, tuple(force.T), tuple(moment.T), NUMPY)
    down = ~np.asarray(wheels.tipping)
    q = np.stack(wheels.q_rigid, 1)
    assert down.sum() > 400
    assert np.abs(q[down, pair[0]] - q[down, pair[1]]).max() < 1e-9 * 1.7e5
    df, dm = _equilibrium(force[down], moment[down], _wheel_vectors(wheels)[down])
    assert df < 1e-6 and dm < 1e-6


@pytest.mark.parametrize("stiffness, compliance", [(UNEQUAL, 0.0), (UNEQUAL, 5e-8),
                                                   ((2e7, 0.5e7, 1e7, 1e7), 2e-7)])
def test_any_locked_support_lifts_one_wheel_in_equilibrium_and_continuously(stiffness,
                                                                             compliance):
    """After lift-off the three wheels left carry the load by statics alone; the split
    is continuous in the load (no jump where a wheel lifts)."""
    params = _support(stiffness, compliance)
    force, moment = _random_loads(3000, spread=0.95, seed=6)
    wheels = wheel_loads(params, tuple(force.T), tuple(moment.T), NUMPY)
    q = np.stack(wheels.q_rigid, 1)
    down = ~np.asarray(wheels.tipping)
    assert np.all(q[down] >= 0.0)
    assert (q[down] == 0.0).any(axis=1).sum() > 100          # some did lift
    assert np.all((q[down] == 0.0).sum(axis=1) <= 1)
    df, dm = _equilibrium(force[down], moment[down], _wheel_vectors(wheels)[down])
    assert df < 1e-6 and dm < 1e-6
    # Continuity: a load moved by 1e-7 of the rectangle moves the wheels by ~1e-7 Q.
    step = moment + np.array([0.0, 1e-7 * L / 2, 0.0]) * 1.7e5
    moved = np.stack(wheel_loads(params, tuple(force.T), tuple(step.T), NUMPY).q_rigid, 1)
    both = down & ~np.asarray(wheel_loads(params, tuple(force.T), tuple(step.T),
                                          NUMPY).tipping)
    assert np.abs(moved[both] - q[both]).max() < 1e-5 * 1.7e5


def test_the_live_and_the_batch_split_of_a_support_agree():
    params = _support(UNEQUAL, 5e-8)
    force, moment = _random_loads(50, spread=0.9, seed=7)
    batch = np.stack(wheel_loads(params, tuple(force.T), tuple(moment.T), NUMPY).q, 1)
    for i in range(len(force)):
        live = wheel_loads(params, tuple(force[i]), tuple(moment[i]), SCALAR).q
        assert np.allclose(live, batch[i], rtol=0.0, atol=1e-9 * 1.7e5)


@pytest.mark.parametrize("cant", [0.02, 0.0524, 0.105])
def test_a_known_cant_moves_load_to_the_low_rail_by_m_g_h_sin_cant_over_the_gauge(cant):
    """A machine of mass m with its centre of mass h above O at rest on a cant: the
    right (low) rail carries m G cos(cant) / 2 + m G h sin(cant) / H."""
    mass, height = 17000.0, 1.4
    g_x, g_y, g_z = track_gravity(cant, 0.0)
    force = (mass * g_x, mass * g_y, mass * g_z)
    moment = (-height * force[1], height * force[0], 0.0)     # (0, 0, h) x F
    wheels = wheel_loads(PARAMS, force, moment, SCALAR)
    right = wheels.q[1] + wheels.q[3]
    left = wheels.q[0] + wheels.q[2]
    expected = mass * G * math.cos(cant) / 2 + mass * G * height * math.sin(cant) / H
    assert right == pytest.approx(expected, rel=1e-12)
    assert left + right == pytest.approx(mass * G * math.cos(cant), rel=1e-12)


@pytest.mark.parametrize("gradient", [0.01, 0.03, -0.03])
def test_a_known_gradient_moves_load_to_the_lower_axle(gradient):
    """The same along the track: the lower axle (the rear one when the front is higher)
    gains m G h sin(beta) / L, beta = atan(gradient)."""
    mass, height = 17000.0, 1.4
    g_x, g_y, g_z = track_gravity(0.0, gradient)
    force = (mass * g_x, mass * g_y, mass * g_z)
    moment = (-height * force[1], height * force[0], 0.0)
    wheels = wheel_loads(PARAMS, force, moment, SCALAR)
    rear = wheels.q[0] + wheels.q[1]
    beta = math.atan(gradient)
    expected = mass * G * math.cos(beta) / 2 + mass * G * height * math.sin(beta) / L
    assert rear == pytest.approx(expected, rel=1e-12)
    # The braked wheels hold the downhill force: sum of the longitudinal forces is F_x.
    assert sum(wheels.fx) == pytest.approx(force[0], rel=1e-12)
