# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Quintic Hermite profiles: they pass their knots, are C2, and their derivatives are
the exact derivatives of their values."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.synth.trajectory import Knot, Profile, ramp_knots

KNOTS = [Knot(0.0, 0.0), Knot(1.0, 0.4), Knot(1.5, 0.3, v=-0.5), Knot(3.0, 1.2),
         Knot(3.4, 1.0, v=0.0, a=2.0), Knot(5.0, -0.2)]


@pytest.mark.parametrize('method', ['spline', 'monotone'])
def test_passes_every_knot_with_the_given_rates(method):
    profile = Profile.from_knots(KNOTS, method=method)
    value, rate, accel = profile(np.array([k.t for k in KNOTS]))
    assert np.allclose(value, [k.q for k in KNOTS], atol=1e-12)
    for index, knot in enumerate(KNOTS):
        if knot.v is not None:
            assert rate[index] == pytest.approx(knot.v, abs=1e-12)
        if knot.a is not None:
            assert accel[index] == pytest.approx(knot.a, abs=1e-9)
    # The ends are at rest, so holding them outside keeps the profile C2.
    assert rate[0] == 0.0 and rate[-1] == 0.0


@pytest.mark.parametrize('method', ['spline', 'monotone'])
def test_is_c2_at_every_knot(method):
    profile = Profile.from_knots(KNOTS, method=method)
    eps = 1e-7
    for knot in KNOTS:
        left = profile(np.array([knot.t - eps]))
        right = profile(np.array([knot.t + eps]))
        for before, after in zip(left, right):
            assert after[0] == pytest.approx(before[0], abs=1e-4)


def test_rate_and_acceleration_are_the_exact_derivatives():
    profile = Profile.from_knots(KNOTS)
    t = np.linspace(-0.5, 5.5, 6001)
    value, rate, accel = profile(t)
    step = t[1] - t[0]
    # Central differences are exact to O(step^2) except across a knot, where the third
    # derivative jumps (C2, not C3).
    away = np.min(np.abs(t[:, None] - np.array([k.t for k in KNOTS])), axis=1) > 2 * step
    assert np.allclose(np.gradient(value, step)[away], rate[away], atol=2e-5)
    assert np.allclose(np.gradient(rate, step)[away], accel[away], atol=5e-4)


def test_spline_segments_have_no_fourth_derivative():
    """With free inner knots the quintic segments are the clamped cubic spline itself:
    the smoothest motion through the key poses (a third derivative piecewise constant)."""
    knots = [Knot(0.0, 0.0), Knot(1.0, 1.0), Knot(2.5, 0.5), Knot(4.0, 2.0)]
    profile = Profile.from_knots(knots)
    assert np.allclose(profile._coefficients[1:-1, 4:], 0.0, atol=1e-12)


def test_monotone_never_overshoots_a_key_value():
    knots = [Knot(0.0, 0.0), Knot(1.0, 5.0), Knot(1.2, 5.0), Knot(3.0, 9.0), Knot(3.5, 0.0)]
    value, _, _ = Profile.from_knots(knots, method='monotone')(np.linspace(0, 3.5, 3501))
    assert value.min() >= -1e-12 and value.max() <= 9.0 + 1e-12
    assert np.all(np.diff(value[1001:1200]) >= -1e-12)  # flat between the equal keys


def test_abrupt_ramp_peak_acceleration_and_distance():
    """A quintic ramp from rest to the rate v in T s (a smoothstep of the rate) peaks at
    1.5 v / T, covers v T / 2, and the trapezoid arrives where it should, at rest."""
    knots = ramp_knots(1.0, 0.2, 9.0, 0.8, accel_time=0.4, decel_time=0.6)
    profile = Profile.from_knots(knots)
    t = np.linspace(0.0, 10.0, 100001)
    value, rate, accel = profile(t)
    cruise = knots[1].v
    assert knots[1].q == pytest.approx(0.2 + 0.5 * cruise * 0.4)
    assert accel.max() == pytest.approx(1.5 * cruise / 0.4, rel=1e-4)
    assert accel.min() == pytest.approx(-1.5 * cruise / 0.6, rel=1e-4)
    assert value[-1] == pytest.approx(0.8) and rate[-1] == 0.0
    assert np.all(rate >= -1e-12)


def test_ramp_with_given_rates_and_bad_ramps():
    knots = ramp_knots(0.0, 0.0, 8.0, 0.6, accel_time=0.3, decel_time=0.3,
                       start_rate=0.1, stop_rate=0.08)
    assert knots[1].v == 0.1 and knots[2].v == 0.08
    assert knots[2].q == pytest.approx(0.6 - 0.5 * 0.08 * 0.3)
    with pytest.raises(ValueError, match='do not fit'):
        ramp_knots(0.0, 0.0, 1.0, 1.0, accel_time=0.6, decel_time=0.6)
    with pytest.raises(ValueError, match='both'):
        ramp_knots(0.0, 0.0, 5.0, 1.0, accel_time=0.5, decel_time=0.5, start_rate=0.1)


def test_knot_times_must_increase():
    with pytest.raises(ValueError, match='increase'):
        Profile.from_knots([Knot(0.0, 0.0), Knot(0.0, 1.0)])
    with pytest.raises(ValueError, match='method'):
        Profile.from_knots([Knot(0.0, 0.0)], method='linear')
