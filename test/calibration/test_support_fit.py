# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The wheel support fitted to the weighbridge's warp: springs, twist and axle."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.calibration.recordings import CalibrationError
from railload_ros.calibration.weighbridge import (fit_support, RestPose, total_weight_pose,
                                                  WHEEL_ACCURACY)
from railload_ros.core.math_namespace import NUMPY
from railload_ros.core.params import load_params, params_from_flat
from railload_ros.core.wheel_split import warp_coefficients, wheel_loads
from railload_ros.synth.truth.contacts import contact_forces, Support

PARAMS = load_params()
SPRINGS = (1.15e7, 0.85e7, 0.92e7, 1.08e7)


def _loads(count, seed, spread=0.6):
    """Rest loads of the machine's weight with centres of pressure over the rectangle."""
    rng = np.random.default_rng(seed)
    weight = PARAMS.total_mass * 9.81 * rng.uniform(1.0, 1.05, count)
    xi, eta = rng.uniform(-spread, spread, count), rng.uniform(-spread, spread, count)
    force = np.stack([np.zeros(count), np.zeros(count), -weight], 1)
    moment = np.stack([-weight * eta * PARAMS.gauge / 2, weight * xi * PARAMS.wheelbase / 2,
                       np.zeros(count)], 1)
    return force, moment


def _readings(support, count=8, seed=0, scatter=True, spread=0.6):
    """Weighbridge poses: the truth's own contacts under rest loads, with the scale's
    scatter (WHEEL_ACCURACY of a quarter of the weight)."""
    force, moment = _loads(count, seed, spread)
    q = contact_forces(PARAMS.wheelbase, PARAMS.gauge, force, moment, support).q
    assert np.isfinite(q).all()                  # the machine stands at every pose
    if scatter:
        q = q + np.random.default_rng(seed + 100).normal(
            0.0, WHEEL_ACCURACY * PARAMS.nominal_wheel_load, q.shape)
    return [RestPose((0.0, 0.0, 0.0, 0.0), tuple(row)) for row in q]


def _with(values):
    flat = dict(PARAMS.flat)
    flat.update(values)
    return params_from_flat(flat)


def test_the_support_is_recovered_from_the_warp_within_its_standard_errors():
    truth = Support(SPRINGS, 2.0e7, "none")
    fitted = fit_support(PARAMS, _readings(truth, count=12, seed=1))
    assert fitted.axle == "none"
    expected = warp_coefficients(SPRINGS, 1.0 / 2.0e7, "none", PARAMS.gauge)[:3]
    (estimate, std) = fitted.warp
    assert all(fitted.warp_excited)
    for value, error, true in zip(estimate, std, expected):
        assert abs(value - true) < 4.0 * error
    # The identified file splits other loads as the truth's support does.
    params = _with(fitted.values())
    force, moment = _loads(200, seed=2, spread=0.45)
    core = np.stack(wheel_loads(params, tuple(force.T), tuple(moment.T), NUMPY).q, 1)
    real = contact_forces(PARAMS.wheelbase, PARAMS.gauge, force, moment, truth).q
    least_norm = np.stack(wheel_loads(PARAMS, tuple(force.T), tuple(moment.T), NUMPY).q, 1)
    error, before = np.abs(core - real).max(), np.abs(least_norm - real).max()
    assert error < 0.2 * before
    # What the data cannot separate is said: five parameters behind three numbers.
    assert not fitted.result.excited.all()
    assert any("not identified one by one" in w for w in fitted.result.warnings)


def test_equal_springs_keep_the_least_norm_split():
    fitted = fit_support(PARAMS, _readings(Support(), seed=3))
    estimate, std = fitted.warp
    assert fitted.axle == "none"
    assert all(abs(value) < 4.0 * error for value, error in zip(estimate, std))


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_an_oscillating_axle_is_recognised_and_its_springs_are_said_to_be_unseen(axle):
    fitted = fit_support(PARAMS, _readings(Support(SPRINGS, 2.0e7, axle), seed=4,
                                                spread=0.3))
    assert fitted.axle == axle
    assert fitted.axle_cost[axle] < min(cost for name, cost in fitted.axle_cost.items()
                                        if name != axle)
    assert any(f"the {axle} axle oscillates" in w for w in fitted.result.warnings)
    assert not any(fitted.warp_excited)


def test_poses_with_one_centre_of_pressure_leave_the_slopes_at_the_prior():
    """Every pose at the same centre of pressure: the warp's level shows, its slopes in
    xi and eta do not, and the warning names them."""
    force, moment = _loads(1, seed=5)
    q = contact_forces(PARAMS.wheelbase, PARAMS.gauge, force, moment,
                       Support(SPRINGS, 2.0e7)).q[0]
    rng = np.random.default_rng(6)
    poses = [RestPose((0.0,) * 4, tuple(q + rng.normal(0, 100.0, 4))) for _ in range(6)]
    fitted = fit_support(PARAMS, poses)
    assert fitted.warp_excited[0] and not fitted.warp_excited[1] and not fitted.warp_excited[2]
    assert any("w_xi, w_eta: not identified" in w for w in fitted.result.warnings)


def test_too_few_four_wheel_poses_are_refused():
    poses = _readings(Support(), count=2) + [total_weight_pose(17000.0)]
    with pytest.raises(CalibrationError, match="at least three rest poses"):
        fit_support(PARAMS, poses)
