# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The truth's wheel contacts (railload_ros/synth/truth/contacts.py) against statics.

Checked against equilibrium and the definitions, not against the core's wheel split:
the contact forces and the load on the track balance (all six components), the
least-norm split of equal springs under a rigid chassis is computed here from its
definition, a three-point support is solved here from the three equilibrium equations,
an oscillating axle carries no roll moment, and a lifted wheel carries nothing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.core.params import ParameterError
from railload_ros.core.params import G, load_params
from railload_ros.synth.truth import effects_from_flat
from railload_ros.synth.truth.contacts import contact_forces, RIGID, Support

PARAMS = load_params()
L, H = PARAMS.wheelbase, PARAMS.gauge
WEIGHT = PARAMS.total_mass * G
X = np.array([-L / 2, -L / 2, L / 2, L / 2])
Y = np.array([H / 2, -H / 2, H / 2, -H / 2])
SUPPORTS = {
    'rigid': RIGID,
    'unequal': Support((0.6e7, 1.4e7, 1.1e7, 0.9e7)),
    'soft_chassis': Support(chassis_torsion=1.5e6),
    'front_oscillating': Support(oscillating_axle='front'),
    'rear_oscillating_soft': Support((1.2e7, 0.8e7, 1.0e7, 1.0e7), 4.0e6, 'rear'),
}


def loads(count: int, seed: int, spread: float = 0.35) -> tuple[np.ndarray, np.ndarray]:
    """Loads on the track of a machine of this weight: the centre of pressure within
    ``spread`` of the half rectangle's sides, some with wheels lifted, some tipping."""
    rng = np.random.default_rng(seed)
    vertical = WEIGHT * rng.uniform(0.8, 1.3, count)
    x_p = rng.uniform(-1.0, 1.0, count) * spread * L
    y_p = rng.uniform(-1.0, 1.0, count) * spread * H
    force = np.stack([rng.normal(0.0, 0.05 * WEIGHT, count),
                      rng.normal(0.0, 0.05 * WEIGHT, count), -vertical], axis=1)
    moment = np.stack([-y_p * vertical, x_p * vertical,
                       rng.normal(0.0, 0.05 * WEIGHT * L, count)], axis=1)
    return force, moment


@pytest.mark.parametrize('name', sorted(SUPPORTS))
def test_the_contact_forces_balance_the_load_on_the_track(name):
    force, moment = loads(2000, seed=1)
    contacts = contact_forces(L, H, force, moment, SUPPORTS[name])
    standing = ~contacts.tipping
    assert standing.sum() > 500
    q, fx, fy = contacts.q[standing], contacts.x[standing], contacts.y[standing]
    f, m = force[standing], moment[standing]
    assert np.all(q >= 0.0)                                       # no wheel pulls
    tolerance = 1e-9 * WEIGHT
    np.testing.assert_allclose(fx.sum(axis=1), f[:, 0], rtol=0, atol=tolerance)
    np.testing.assert_allclose(fy.sum(axis=1), f[:, 1], rtol=0, atol=tolerance)
    np.testing.assert_allclose(-q.sum(axis=1), f[:, 2], rtol=0, atol=tolerance)
    # Moments about O of the forces (X_k, Y_k, -Q_k) at (x_k, y_k, 0).
    np.testing.assert_allclose((-Y * q).sum(axis=1), m[:, 0], rtol=0, atol=tolerance * L)
    np.testing.assert_allclose((X * q).sum(axis=1), m[:, 1], rtol=0, atol=tolerance * L)
    np.testing.assert_allclose((X * fy - Y * fx).sum(axis=1), m[:, 2], rtol=0,
                               atol=tolerance * L)


def test_equal_springs_rigid_chassis_locked_axles_give_the_least_norm_split():
    force, moment = loads(2000, seed=2, spread=0.2)
    contacts = contact_forces(L, H, force, moment, RIGID)
    # The least-norm solution of the three equilibrium equations A Q = b (its definition).
    matrix = np.stack([np.ones(4), -Y, X])
    rhs = np.stack([-force[:, 2], moment[:, 0], moment[:, 1]])
    least_norm = (matrix.T @ np.linalg.solve(matrix @ matrix.T, rhs)).T
    down = (least_norm >= 0.0).all(axis=1)
    assert down.sum() > 1000 and not contacts.tipping[down].any()
    np.testing.assert_allclose(contacts.q[down], least_norm[down], rtol=0, atol=1e-6 * WEIGHT)
    assert not contacts.lifted[down].any()


def test_a_lifted_wheel_carries_nothing_and_three_wheels_take_the_load_by_statics():
    force, moment = loads(3000, seed=3, spread=0.45)
    contacts = contact_forces(L, H, force, moment, RIGID)
    one_lifted = (contacts.lifted.sum(axis=1) == 1) & ~contacts.tipping
    assert one_lifted.sum() > 100
    for row in np.flatnonzero(one_lifted)[:200]:
        lifted = int(np.flatnonzero(contacts.lifted[row])[0])
        assert contacts.q[row, lifted] == 0.0
        assert contacts.deflection[row, lifted] <= 0.0             # clear of its rail
        others = [k for k in range(4) if k != lifted]
        # Three unknowns, three equations: statically determinate.
        matrix = np.stack([np.ones(3), -Y[others], X[others]])
        rhs = np.array([-force[row, 2], moment[row, 0], moment[row, 1]])
        np.testing.assert_allclose(contacts.q[row, others], np.linalg.solve(matrix, rhs),
                                   rtol=0, atol=1e-6 * WEIGHT)


@pytest.mark.parametrize('axle, wheels', [('front', [2, 3]), ('rear', [0, 1])])
def test_an_oscillating_axle_carries_no_roll_moment(axle, wheels):
    force, moment = loads(2000, seed=4)
    support = Support((0.7e7, 1.3e7, 1.0e7, 1.2e7), 3.0e6, axle)
    contacts = contact_forces(L, H, force, moment, support)
    standing = ~contacts.tipping
    assert standing.sum() > 500
    roll = (Y[wheels] * contacts.q[standing][:, wheels]).sum(axis=1)
    np.testing.assert_allclose(roll, 0.0, rtol=0, atol=1e-9 * WEIGHT * H)
    # The locked axle carries the whole roll moment.
    other = [k for k in range(4) if k not in wheels]
    np.testing.assert_allclose((-Y[other] * contacts.q[standing][:, other]).sum(axis=1),
                               moment[standing, 0], rtol=0, atol=1e-9 * WEIGHT * H)


def test_a_soft_chassis_shifts_load_between_diagonals_and_keeps_it_balanced():
    """Twisting the chassis is what lets a roll moment go more to one axle than the
    other: with the load's roll moment over the rear axle's stiffer springs, the split
    depends on the torsion, and a rigid chassis is the limit of a stiff one."""
    force, moment = loads(500, seed=5, spread=0.15)
    stiffness = (2.0e7, 2.0e7, 0.5e7, 0.5e7)
    rigid = contact_forces(L, H, force, moment, Support(stiffness))
    stiff = contact_forces(L, H, force, moment, Support(stiffness, 1e14))
    soft = contact_forces(L, H, force, moment, Support(stiffness, 1.0e5))
    np.testing.assert_allclose(stiff.q, rigid.q, rtol=0, atol=1e-6 * WEIGHT)
    assert np.abs(soft.q - rigid.q).max() > 0.01 * WEIGHT


def test_equal_springs_do_not_twist_the_chassis():
    """With equal springs on the rectangle, every load's split lies in the span of
    (1, x_k, y_k), orthogonal to the twist (+1, -1, -1, +1): the chassis' torsion
    carries nothing and does not change the split, while all wheels are down."""
    force, moment = loads(500, seed=6, spread=0.15)
    rigid = contact_forces(L, H, force, moment, RIGID)
    soft = contact_forces(L, H, force, moment, Support(chassis_torsion=1.0e5))
    down = ~rigid.lifted.any(axis=1)
    assert down.sum() > 400
    np.testing.assert_allclose(soft.q[down], rigid.q[down], rtol=0, atol=1e-6 * WEIGHT)
    twist = soft.deflection[down] @ np.array([1.0, -1.0, -1.0, 1.0])
    np.testing.assert_allclose(twist, 0.0, rtol=0, atol=1e-12)


def test_a_centre_of_pressure_outside_the_wheels_is_tipping():
    force = np.array([[0.0, 0.0, -WEIGHT]] * 3)
    moment = np.array([[-0.6 * H * WEIGHT, 0.0, 0.0], [0.0, 0.6 * L * WEIGHT, 0.0],
                       [0.0, 0.0, 0.0]])
    contacts = contact_forces(L, H, force, moment, RIGID)
    assert contacts.tipping.tolist() == [True, True, False]
    assert np.isnan(contacts.q[:2]).all()
    np.testing.assert_allclose(contacts.q[2], WEIGHT / 4, rtol=1e-12)


def test_the_support_parameters_of_the_truth_block():
    flat = {'truth.support.wheel_stiffness': [1e7, 2e7, 1e7, 2e7],
            'truth.support.chassis_torsion': 3e6, 'truth.support.oscillating_axle': 'front'}
    assert effects_from_flat(flat).support == Support((1e7, 2e7, 1e7, 2e7), 3e6, 'front')
    assert effects_from_flat({}).support == RIGID
    assert effects_from_flat({'truth.support.chassis_torsion': math.inf}).support == RIGID
    for key, value in (('wheel_stiffness', [1e7, 0.0, 1e7, 1e7]), ('chassis_torsion', -1.0),
                       ('oscillating_axle', 'both'), ('wheel_stiffness', 5.0)):
        with pytest.raises(ParameterError) as error:
            effects_from_flat({f'truth.support.{key}': value})
        assert '\n' not in str(error.value) and 'truth.support' in str(error.value)


def test_the_truths_alarm_is_the_contract_rule_on_the_contact_forces():
    """analysis.truth.truth_alarm: raised from the first sample whose smallest contact
    force is at or below alarm.min_wheel_load, cleared once every force has stayed above
    the limit plus the hysteresis for alarm.clear_delay (and raised at the start)."""
    from railload_ros.analysis.truth import truth_alarm

    t = np.arange(0.0, 6.0, 0.01)
    # A roll moment that unloads the left wheels A and C to W/4 (1 - depth): to zero at
    # t = 3 s and back.
    depth = np.clip(1.0 - np.abs(t - 3.0), 0.0, None)
    force = np.tile([0.0, 0.0, -WEIGHT], (len(t), 1))
    moment = np.zeros((len(t), 3))
    moment[:, 0] = depth * WEIGHT * H / 2
    q, priming, intervals = truth_alarm(PARAMS, t, force, moment, start=0.0)
    left = q[:, 0]
    limit, band = PARAMS.min_wheel_load, PARAMS.hysteresis
    assert priming is not None and abs(priming.end - PARAMS.clear_delay) < 0.011
    (interval,) = intervals
    first_bad = t[np.flatnonzero(left <= limit)[0]]
    first_good = t[(t > 3.0) & (left > limit + band)][0]
    assert interval.start == pytest.approx(first_bad, abs=1e-9)
    assert interval.end == pytest.approx(first_good + PARAMS.clear_delay, abs=0.011)
