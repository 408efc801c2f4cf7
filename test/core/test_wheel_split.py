# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The wheel split (eq. 9-14), the rigid three-point split, stability and Nadal."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.core.params import load_params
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
