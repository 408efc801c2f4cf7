# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The pressure transducers' timing and noise (railload_ros/synth/sensors.py) against
their definitions: a first-order lag's analytic response, a skew that samples earlier,
a CAN bus's sample-and-hold (the last frame received, held exactly), stationary
Gauss-Markov noise; all of it off for the nominal machine."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.core.params import ParameterError
from railload_ros.synth import synthesize
from railload_ros.synth.sensors import (
    first_order_lag,
    gauss_markov,
    SensorTiming,
    transducer_pressures,
)
from railload_ros.synth.truth import effects_from_flat, TruthEffects


def test_the_lag_is_a_first_order_lag():
    lag = 0.02
    t = np.arange(0.0, 2.0, 0.001)
    ramp = first_order_lag(t, np.stack([3.0 * t], axis=1), lag)[:, 0]
    settled = t > 25 * lag                        # the start's transient below 1e-10
    # Exact for a signal linear between samples: 3 (t - T) once settled.
    np.testing.assert_allclose(ramp[settled], 3.0 * (t[settled] - lag), rtol=0, atol=1e-9)
    omega = 2.0 * math.pi * 5.0
    sine = first_order_lag(t, np.stack([np.sin(omega * t)], axis=1), lag)[:, 0]
    gain = 1.0 / math.hypot(1.0, omega * lag)
    expected = gain * np.sin(omega * t - math.atan(omega * lag))
    np.testing.assert_allclose(sine[settled], expected[settled], rtol=0, atol=1e-4)


def test_skew_and_bus_hold_deliver_the_last_frame_sampled_earlier():
    rate, period, offset, skew = 100.0, 0.03, 0.004, 0.012
    t = np.arange(0.0, 3.0, 1.0 / rate) + 0.0003 * np.sin(np.arange(300))  # jittered
    truth = np.stack([1e6 + 2e5 * t + 1e3 * k for k in range(8)], axis=1)   # linear
    timing = SensorTiming(pressure_skew=(skew,) * 8, bus_period=period, bus_offset=offset)
    held, frames = transducer_pressures(t, truth, timing, None)
    frame_time = offset + frames * period
    age = t - frame_time
    assert (age >= -1e-9).all() and (age < period + 1e-9).all()   # the last frame received
    inside = frame_time - skew >= t[0]
    expected = 1e6 + 2e5 * (frame_time - skew)
    np.testing.assert_allclose(held[inside, 0], expected[inside], rtol=0, atol=1e-6)
    same = frames[1:] == frames[:-1]
    assert same.any()
    assert (held[1:][same] == held[:-1][same]).all()               # held, not re-read


def test_the_coloured_noise_is_a_stationary_gauss_markov_process():
    rng = np.random.default_rng(7)
    step, tau, sigma = 0.01, 0.2, 4e4
    t = np.arange(200_000) * step
    noise = gauss_markov(rng, t, 2, sigma, tau)
    assert noise.std(axis=0) == pytest.approx([sigma, sigma], rel=0.05)
    lag = int(round(tau / step))
    for line in range(2):
        x = noise[:, line]
        correlation = np.mean(x[:-lag] * x[lag:]) / np.var(x)
        assert correlation == pytest.approx(math.exp(-1.0), abs=0.05)


def test_the_timing_is_off_for_the_nominal_machine_and_changes_only_the_pressures():
    assert not TruthEffects().sensor_timing.any
    flat = {'truth.sensors.pressure_lag': 0.02, 'truth.sensors.pressure_skew': 0.01,
            'truth.sensors.noise': 3e4, 'truth.sensors.noise_time': 0.2,
            'truth.sensors.bus_period': 0.02, 'truth.sensors.bus_offset': 0.003}
    effects = effects_from_flat(flat)
    assert effects.sensor_timing.any
    plain = synthesize(rate=50.0, seed=4)
    timed = synthesize(rate=50.0, seed=4, effects=effects)
    np.testing.assert_array_equal(timed.strokes, plain.strokes)   # the same draws
    np.testing.assert_array_equal(timed.stamps, plain.stamps)
    assert np.abs(timed.pressures - plain.pressures).max() > 1e5


@pytest.mark.parametrize('key, value', [('pressure_lag', -0.01), ('bus_period', 'fast'),
                                        ('pressure_skew', [0.01] * 7), ('noise', math.nan),
                                        ('pressure_skew', 2.0)])
def test_a_bad_sensor_parameter_is_a_one_line_error(key, value):
    with pytest.raises(ParameterError) as error:
        effects_from_flat({f'truth.sensors.{key}': value})
    assert '\n' not in str(error.value) and f'truth.sensors.{key}' in str(error.value)
