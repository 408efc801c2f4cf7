# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Rates and accelerations: the causal fit (live) and Savitzky-Golay (offline)."""

from __future__ import annotations

import numpy as np

import pytest

from railload_ros.core.rates import (CausalDerivatives, causal_derivatives,
                                     offline_derivatives, quadratic_savgol, window_samples)

WINDOW = 0.09     # [s]: 9 samples at 100 Hz


def _live(stamps, values):
    live = CausalDerivatives(values.shape[1], window=WINDOW, max_gap=0.05)
    out = [live.update(float(t), v.tolist()) for t, v in zip(stamps, values)]
    return (np.array([o[0] for o in out]), np.array([o[1] for o in out]),
            np.array([o[2] for o in out]))


def test_causal_fit_is_exact_for_a_quadratic_even_with_jittered_stamps():
    rng = np.random.default_rng(0)
    stamps = np.cumsum(rng.uniform(0.008, 0.012, 200))
    values = np.stack([1.0 + 0.5 * stamps - 0.8 * stamps ** 2, -2.0 + 3.0 * stamps ** 2], 1)
    rates, accels, primed = causal_derivatives(stamps, values, window=WINDOW, max_gap=0.05)
    count = window_samples(stamps[:5], WINDOW)
    assert 7 <= count <= 11
    assert not primed[:count - 1].any() and primed[count - 1:].all()
    ok = primed
    assert np.allclose(rates[ok, 0], 0.5 - 1.6 * stamps[ok], atol=1e-8)
    assert np.allclose(rates[ok, 1], 6.0 * stamps[ok], atol=1e-8)
    assert np.allclose(accels[ok], [-1.6, 6.0], atol=1e-6)


def test_live_and_batch_causal_filters_agree():
    rng = np.random.default_rng(1)
    stamps = np.cumsum(rng.uniform(0.008, 0.012, 500))
    stamps[200:] += 0.3                 # a jump: restart
    stamps[350] = stamps[349]           # a duplicate stamp: restart
    values = np.sin(np.outer(stamps, [1.0, 2.0, 3.0, 0.5])) + rng.normal(0, 1e-4, (500, 4))
    batch = causal_derivatives(stamps, values, window=WINDOW, max_gap=0.05)
    live = _live(stamps, values)
    assert np.array_equal(batch[2], live[2])
    for start in (200, 350):
        count = window_samples(stamps[start:start + 5], WINDOW)
        assert not batch[2][start:start + count - 1].any()
        assert batch[2][start + count - 1]
    assert np.allclose(batch[0], live[0], rtol=1e-9, atol=1e-9)
    assert np.allclose(batch[1], live[1], rtol=1e-9, atol=1e-7)


def test_causal_acceleration_lags_by_half_the_window():
    """Measured lag of the acceleration on a ramp of acceleration a(t) = t: the quadratic
    fit returns the window's mean acceleration, (n - 1)/2 samples behind."""
    period = 0.01
    stamps = np.arange(300) * period
    values = (stamps ** 3 / 6.0)[:, None]
    rates, accels, primed = causal_derivatives(stamps, values, window=WINDOW, max_gap=0.05)
    lag = stamps[primed] - accels[primed, 0]
    assert np.allclose(lag, (9 - 1) / 2 * period, atol=1e-9)
    # The rate of a cubic is not exact, but its error stays small (< 1 % here).
    assert np.abs(rates[primed, 0] - stamps[primed] ** 2 / 2)[50:].max() < 1e-2 * 0.5


def test_offline_filter_is_accurate_and_centred():
    period = 0.01
    stamps = np.arange(2000) * period
    values = np.stack([np.sin(1.3 * stamps), np.cos(0.7 * stamps)], 1)
    rates, accels = offline_derivatives(stamps, values, window=0.21, max_gap=0.05)
    inner = slice(20, -20)
    assert np.abs(rates[inner, 0] - 1.3 * np.cos(1.3 * stamps[inner])).max() < 5e-3
    assert np.abs(accels[inner, 0] + 1.69 * np.sin(1.3 * stamps[inner])).max() < 1e-2


def test_the_window_is_the_same_in_time_at_any_sample_rate():
    for period, samples in ((0.01, 9), (0.001, 90), (0.002, 45)):
        stamps = np.arange(400) * period
        assert window_samples(stamps[:5], WINDOW) == samples
        values = (stamps ** 2)[:, None]
        rates, accels, primed = causal_derivatives(stamps, values, window=WINDOW,
                                                   max_gap=0.05)
        assert np.flatnonzero(primed)[0] == samples - 1
        assert np.allclose(accels[primed], 2.0, atol=1e-6)


def test_live_filter_keeps_agreeing_with_the_batch_over_a_long_1khz_run():
    """The live filter keeps running sums (rebased every window): over 20 s at 1 kHz
    (90-sample windows) at epoch stamps, no rounding piles up."""
    rng = np.random.default_rng(5)
    stamps = 1.7e9 + np.cumsum(rng.uniform(0.0008, 0.0012, 20_000))
    values = (np.sin(np.outer(stamps - stamps[0], [1.0, 2.0, 3.0, 0.5])) + 0.3
              + rng.normal(0, 1e-4, (20_000, 4)))
    batch = causal_derivatives(stamps, values, window=WINDOW, max_gap=0.05)
    live = _live(stamps, values)
    assert 75 <= window_samples(stamps[:5], WINDOW) <= 110   # ~90 samples (jittered)
    assert np.array_equal(batch[2], live[2]) and batch[2][-1]
    assert np.allclose(batch[0], live[0], rtol=1e-9, atol=1e-9)
    assert np.allclose(batch[1], live[1], rtol=1e-9, atol=1e-7)


def test_the_offline_filter_is_exact_for_a_quadratic_at_the_edges_too():
    stamps = np.arange(60) * 0.01
    values = np.stack([2.0 - 0.7 * stamps + 4.0 * stamps ** 2, -3.0 * stamps ** 2], 1)
    rates, accels = quadratic_savgol(values, 11, 0.01)
    assert np.allclose(rates, np.stack([-0.7 + 8.0 * stamps, -6.0 * stamps], 1), atol=1e-9)
    assert np.allclose(accels, [8.0, -6.0], atol=1e-6)


@pytest.mark.parametrize("count, length", [(7, 5), (21, 21), (300, 41)])
def test_the_offline_filter_is_scipys_savitzky_golay_with_interp_edges(count, length):
    from scipy import signal  # the reference implementation
    values = np.random.default_rng(count).normal(size=(count, 3)).cumsum(axis=0)
    rates, accels = quadratic_savgol(values, length, 0.002)
    for deriv, ours in ((1, rates), (2, accels)):
        theirs = signal.savgol_filter(values, length, 2, deriv=deriv, delta=0.002, axis=0)
        assert np.allclose(ours, theirs, rtol=1e-9, atol=1e-9 * np.abs(theirs).max())


@pytest.mark.parametrize("window,count", [(0.09, 9), (0.12, 12), (0.14, 14), (0.2, 20)])
def test_the_causal_fits_noise_gain_is_that_of_least_squares(window, count):
    """White noise on the angle: the rate's and the acceleration's standard deviation
    per unit of it is the least-squares variance of the newest sample's slope and of
    twice the curvature, sqrt([(V^T V)^-1]_11) / T and sqrt(4 [(V^T V)^-1]_22) / T^2 for
    the window's Vandermonde matrix V in samples (offsets 1 - n .. 0)."""
    period = 0.01
    stamps = np.arange(40_000) * period
    noise = np.random.default_rng(7).standard_normal((len(stamps), 1))
    rates, accels, primed = causal_derivatives(stamps, noise, window=window, max_gap=0.05)
    assert window_samples(stamps[:5], window) == count
    offsets = np.arange(1 - count, 1, dtype=float)
    inverse = np.linalg.inv(np.vander(offsets, 3, increasing=True).T
                            @ np.vander(offsets, 3, increasing=True))
    assert rates[primed, 0].std() == pytest.approx(np.sqrt(inverse[1, 1]) / period, rel=0.05)
    assert accels[primed, 0].std() == pytest.approx(2.0 * np.sqrt(inverse[2, 2]) / period**2,
                                                    rel=0.05)


def test_causal_acceleration_lags_by_half_the_chosen_window():
    """The lag of the file's window (0.12 s at 100 Hz: 12 samples, 55 ms), measured on a
    ramp of acceleration as above."""
    from railload_ros.core.params import load_params
    window = load_params().causal_window
    period = 0.01
    stamps = np.arange(300) * period
    _, accels, primed = causal_derivatives(stamps, (stamps ** 3 / 6.0)[:, None],
                                           window=window, max_gap=0.05)
    count = window_samples(stamps[:5], window)
    assert np.allclose(stamps[primed] - accels[primed, 0], (count - 1) / 2 * period, atol=1e-9)
