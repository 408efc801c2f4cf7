# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The swing drive's efficiency by the direction of the power flow: the energy it passes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.core.hydraulics import swing_power_flow_factor, swing_torque_per_pascal
from railload_ros.core.params import load_params, params_from_flat
from railload_ros.core.stages import LoadModel
from railload_ros.core.math_namespace import NUMPY, SCALAR

NOMINAL = load_params()
PHYSICAL = params_from_flat({**NOMINAL.flat, "swing.efficiency": 0.88,
                             "swing.braking_efficiency": 0.92})


def _powers(params, pressure_difference, rate):
    """(oil power into the motor, mechanical power into the platform) [W]."""
    motoring = swing_torque_per_pascal(params) * pressure_difference
    torque = motoring * swing_power_flow_factor(params, motoring, rate, NUMPY)
    flow_rate = params.motor_displacement * params.gear_ratio * rate / (2.0 * math.pi)
    return pressure_difference * flow_rate, torque * rate


def test_a_drive_with_efficiencies_below_one_never_gives_more_power_than_it_takes():
    rng = np.random.default_rng(1)
    difference = rng.uniform(-20e6, 20e6, 4000)
    rate = rng.uniform(-0.8, 0.8, 4000)
    oil, mechanical = _powers(PHYSICAL, difference, rate)
    # Beyond the blend over swing.friction_smoothing (where the drive turns from motoring
    # to braking, and the powers are small): motoring, the platform gets at most the
    # oil's power; braking, the oil at most the platform's.
    fast = np.abs(rate) > 20 * PHYSICAL.swing_friction_smoothing
    motoring = oil > 0.0
    assert np.all(mechanical[motoring & fast] <= oil[motoring & fast])
    assert np.all(-oil[~motoring & fast] <= -mechanical[~motoring & fast])
    assert np.allclose(mechanical[motoring & fast], 0.88 * oil[motoring & fast], rtol=1e-9)
    assert np.allclose(oil[~motoring & fast], 0.92 * mechanical[~motoring & fast], rtol=1e-9)
    # The paper's one factor both ways (the nominal file) gives back more while braking.
    oil, mechanical = _powers(NOMINAL, difference, rate)
    braking = (oil < 0.0) & fast
    assert np.all(-oil[braking] > -mechanical[braking])


def test_one_factor_both_ways_is_todays_torque_and_the_factor_is_continuous():
    rates = np.linspace(-0.5, 0.5, 2001)
    for torque in (-3e4, 3e4):
        one = swing_power_flow_factor(NOMINAL, np.full(rates.size, torque), rates, NUMPY)
        assert np.allclose(one, 1.0, rtol=0, atol=1e-12)
        factor = swing_power_flow_factor(PHYSICAL, np.full(rates.size, torque), rates, NUMPY)
        assert np.max(np.abs(np.diff(factor))) < 0.02      # no jump through rest
        assert factor[1000] == pytest.approx(1.0)         # at rest: motoring
    assert swing_power_flow_factor(PHYSICAL, 3e4, -0.5, SCALAR) == pytest.approx(
        1.0 / (0.88 * 0.92), rel=1e-9)


def test_the_load_model_takes_the_braking_torque_live_and_batch():
    theta = (0.3, 0.5, -1.5, -1.0)
    accel = (-0.6, 0.0, 0.0, 0.0)
    motoring = (2e4, 1.5e5, 6e4, 1.5e4)
    for rate2, factor in ((0.4, 1.0), (-0.4, 1.0 / (0.88 * 0.92))):
        rate = (rate2, 0.0, 0.0, 0.0)
        physical = LoadModel(PHYSICAL).evaluate(theta, rate, accel, motoring, SCALAR)
        scaled = (motoring[0] * factor, *motoring[1:])
        one = LoadModel(NOMINAL).evaluate(theta, rate, accel, scaled, SCALAR)
        assert np.allclose(physical.moment, one.moment, rtol=1e-9, atol=1e-6)
        batch = LoadModel(PHYSICAL).evaluate(*(tuple(np.array([v]) for v in vector)
                                               for vector in (theta, rate, accel, motoring)),
                                             NUMPY)
        assert np.allclose(np.stack(batch.moment)[:, 0], physical.moment, rtol=1e-9)
