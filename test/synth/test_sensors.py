# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The sensor model: reproducible noise, the stated noise and steps, the clock."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.synth import SENSORS, synthesize

from support.synthesis import relative_time


def test_same_seed_same_numbers_other_seed_other_numbers(params, paper_noisy):
    again = synthesize(params, scenario='paper', seed=0)
    for name in ('stamps', 'strokes', 'pressures', 'stroke_recv_ns', 'pressure_recv_ns'):
        assert np.array_equal(getattr(again, name), getattr(paper_noisy, name)), name
    other = synthesize(params, scenario='paper', seed=1)
    assert not np.array_equal(other.strokes, paper_noisy.strokes)
    assert not np.array_equal(other.pressures, paper_noisy.pressures)
    assert not np.array_equal(other.stamps, paper_noisy.stamps)


def test_noise_and_quantisation_as_stated(paper_noisy):
    truth = paper_noisy.truth
    error = paper_noisy.strokes - truth.strokes
    # Gaussian noise plus a uniform quantisation error: sigma^2 + step^2 / 12.
    expected = np.sqrt(SENSORS.stroke_noise ** 2 + SENSORS.stroke_step ** 2 / 12)
    assert np.std(error[:, 1:]) == pytest.approx(expected, rel=0.1)
    assert np.std(error[:, 0]) == pytest.approx(expected, rel=0.1)
    steps = paper_noisy.strokes / SENSORS.stroke_step
    assert np.allclose(steps, np.round(steps), atol=1e-6)
    pressure_error = paper_noisy.pressures - truth.pressures
    expected = np.sqrt(SENSORS.pressure_noise ** 2 + SENSORS.pressure_step ** 2 / 12)
    assert np.std(pressure_error) == pytest.approx(expected, rel=0.1)
    assert abs(np.mean(pressure_error)) < 0.1 * SENSORS.pressure_noise
    steps = paper_noisy.pressures / SENSORS.pressure_step
    assert np.allclose(steps, np.round(steps), atol=1e-9)
    assert paper_noisy.pressures.min() >= 0.0


def test_clock_jitter_and_receive_times(paper_noisy):
    """Stamps jitter by up to 3 % of the period and still increase; the truth is taken
    at the jittered stamps; every message arrives after its stamp, each topic in stamp
    order, within 15 % of a period."""
    period = 1.0 / paper_noisy.rate
    t = relative_time(paper_noisy)
    nominal = np.arange(paper_noisy.count) * period
    offset = t - nominal
    assert np.abs(offset).max() <= SENSORS.jitter * period + 1e-9
    assert np.std(offset) > 0.3 * SENSORS.jitter * period
    assert np.all(np.diff(t) > 0.9 * period)
    assert np.allclose(paper_noisy.truth.t, t, rtol=0, atol=1e-12)
    header = paper_noisy.stamp_ns
    for recv in (paper_noisy.stroke_recv_ns, *paper_noisy.pressure_recv_ns.T):
        delay = (recv - header) * 1e-9
        assert delay.min() > 0.0 and delay.max() < 0.15 * period + 1e-9
        assert np.all(np.diff(recv) > 0)


def test_ideal_sensors(paper_ideal):
    assert np.array_equal(paper_ideal.strokes, paper_ideal.truth.strokes)
    assert np.array_equal(paper_ideal.pressures, paper_ideal.truth.pressures)
    t = relative_time(paper_ideal)
    assert np.allclose(t, np.arange(paper_ideal.count) / paper_ideal.rate, atol=1e-6)
    assert np.array_equal(paper_ideal.stroke_recv_ns, paper_ideal.stamp_ns)


def test_rate_sets_the_sample_count(params):
    fast = synthesize(params, scenario='safe', rate=1000.0, noise=False)
    assert fast.count == 25001
    assert relative_time(fast)[-1] == pytest.approx(25.0)
