# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Cant and gradient from an undercarriage IMU: the tilt, the filter and the checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.core.params import G, load_params, params_from_flat, track_gravity
from railload_ros.core.track_tilt import (mounting_matrix, TiltSettings, tilt_series,
                                          TrackTilt)

RATE = 100.0


def _params(**values):
    flat = dict(load_params().flat)
    flat.update({"imu.input": "undercarriage", **values})
    return params_from_flat(flat)


def _reading(cant, gradient, rotation=((1, 0, 0), (0, 1, 0), (0, 0, 1))):
    """What an IMU with the axes ``rotation`` (IMU -> track) reads at rest: f = -g."""
    force = -np.array(track_gravity(cant, gradient))
    return tuple(np.array(rotation).T @ force)


def _feed(tilt, seconds, reading, rate=(0.0, 0.0, 0.0), start=0.0, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    stamps = start + np.arange(1, int(seconds * RATE) + 1) / RATE
    reasons = []
    for stamp in stamps:
        value = np.array(reading) + rng.normal(0.0, noise, 3) if noise else reading
        reasons.append(tilt.update(float(stamp), tuple(value), rate))
    return float(stamps[-1]), reasons


@pytest.mark.parametrize("cant, gradient", [(0.0, 0.0), (math.radians(6), 0.0),
                                             (math.radians(-3), 0.03), (0.02, -0.02)])
def test_the_tilt_at_rest_is_the_cant_and_the_gradient(cant, gradient):
    tilt = TrackTilt(TiltSettings.from_params(_params()))
    end, _ = _feed(tilt, 4.0, _reading(cant, gradient), noise=1e-9)   # never repeats
    gravity, reason = tilt.gravity_at(end)
    assert reason == ""
    assert tilt.cant == pytest.approx(cant, abs=1e-9)
    assert tilt.gradient == pytest.approx(gradient, abs=1e-9)
    assert np.allclose(gravity, track_gravity(cant, gradient), rtol=0, atol=1e-8)
    assert np.linalg.norm(gravity) == pytest.approx(G, rel=1e-12)


def test_the_mounting_turns_the_imus_axes_into_the_track():
    rpy = (0.03, -0.02, math.pi / 2)         # turned a quarter about z, slightly tilted
    tilt = TrackTilt(TiltSettings.from_params(_params(**{"imu.mounting_rpy": list(rpy)})))
    cant, gradient = math.radians(4), 0.02
    end, _ = _feed(tilt, 4.0, _reading(cant, gradient, mounting_matrix(*rpy)), noise=1e-9)
    assert tilt.gravity_at(end)[1] == ""
    assert tilt.cant == pytest.approx(cant, abs=1e-9)
    assert tilt.gradient == pytest.approx(gradient, abs=1e-9)


def test_the_chassis_own_rocking_is_filtered_out():
    """0.5 m/s^2 of rocking at 1.5 Hz on every axis and noise: the filter over 1 s
    leaves a tilt error of at most the rocking's amplitude / g times the filter's gain
    1 / (2 pi f tau) plus what is left of the start, exp(-settle / tau)."""
    params = _params()
    tilt = TrackTilt(TiltSettings.from_params(params))
    cant, gradient = math.radians(5), 0.025
    base = np.array(_reading(cant, gradient))
    rng = np.random.default_rng(1)
    errors = []
    for i in range(1, 1001):
        t = i / RATE
        rock = 0.5 * np.sin(2 * math.pi * 1.5 * t + np.array([0.0, 1.0, 2.0]))
        tilt.update(t, tuple(base + rock + rng.normal(0, 0.02, 3)), (0.0, 0.0, 0.0))
        if t > params.imu_settle_time:
            errors.append(abs(tilt.cant - cant))
    tau = params.imu_filter_time
    bound = 0.5 / G * (1 / (2 * math.pi * 1.5 * tau) + math.exp(-params.imu_settle_time / tau))
    assert 0 < max(errors) < bound


def test_a_frozen_imu_is_invalid_within_the_frozen_time():
    params = _params()
    tilt = TrackTilt(TiltSettings.from_params(params))
    end, _ = _feed(tilt, 4.0, _reading(0.05, 0.0), noise=0.01)
    assert tilt.gravity_at(end)[1] == ""
    end, reasons = _feed(tilt, 0.5, _reading(0.05, 0.0), start=end)
    first = next(i for i, reason in enumerate(reasons) if reason)
    assert "undercarriage IMU: frozen" in reasons[first]
    assert (first + 1) / RATE == pytest.approx(params.imu_frozen_time + 1 / RATE, abs=1.5 / RATE)
    gravity, reason = tilt.gravity_at(end)
    assert gravity is None and "frozen" in reason


def test_a_saturated_imu_is_invalid_and_settles_again_before_it_counts():
    params = _params()
    tilt = TrackTilt(TiltSettings.from_params(params))
    end, _ = _feed(tilt, 4.0, _reading(0.05, 0.0), noise=0.01)
    assert tilt.update(end + 0.01, (0.0, 40.0, 9.8), (0.0, 0.0, 0.0)) \
        == "undercarriage IMU: saturated"
    assert tilt.gravity_at(end + 0.01) == (None, "undercarriage IMU: saturated")
    assert "saturated" in tilt.update(end + 0.02, (0.0, 0.0, 9.8), (0.0, 5.0, 0.0))
    end, reasons = _feed(tilt, 4.0, _reading(0.05, 0.0), start=end + 0.02, noise=0.01)
    settling = [r for r in reasons if r]
    assert settling and all("settling" in r for r in settling)
    assert len(settling) == pytest.approx(params.imu_settle_time * RATE, abs=2)
    assert tilt.gravity_at(end)[1] == ""


def test_an_imu_that_disagrees_with_gravity_is_invalid():
    """An axis gone dead (reads 0): |f| = g cos(cant) is 3 % off at 14 deg, well beyond
    the tolerance at 45 deg; a scale error of 5 % likewise."""
    tilt = TrackTilt(TiltSettings.from_params(_params()))
    reading = np.array(_reading(0.05, 0.0)) * 1.05
    end, reasons = _feed(tilt, 4.0, tuple(reading), noise=0.01)
    assert all("disagrees with gravity" in r for r in reasons)
    gravity, reason = tilt.gravity_at(end)
    assert gravity is None and "disagrees with gravity (|f| = 10.30" in reason


def test_a_silent_imu_is_too_old_after_the_input_timeout():
    params = _params()
    tilt = TrackTilt(TiltSettings.from_params(params))
    end, _ = _feed(tilt, 4.0, _reading(0.05, 0.0), noise=0.01)
    assert tilt.gravity_at(end + 0.99 * params.input_timeout)[1] == ""
    gravity, reason = tilt.gravity_at(end + params.input_timeout + 0.001)
    assert gravity is None and "undercarriage IMU: too old" in reason


def test_the_fallback_uses_the_parameters_and_says_so():
    params = _params(**{"imu.fallback": "parameter", "support.cant": 0.01})
    tilt = TrackTilt(TiltSettings.from_params(params))
    gravity, reason = tilt.gravity_at(0.0)
    assert gravity == params.gravity
    assert "no reading yet" in reason and "parameters used" in reason


def test_the_series_is_the_live_estimator_sample_by_sample():
    params = _params()
    imu_stamps = np.arange(1, 601) / RATE
    reading = np.tile(_reading(0.08, 0.01), (600, 1))
    reading += np.random.default_rng(2).normal(0, 0.02, reading.shape)
    stamps = np.arange(0, 6.0, 0.013)
    gravity, reasons = tilt_series(TiltSettings.from_params(params), imu_stamps, reading,
                                   np.zeros((600, 3)), stamps)
    live = TrackTilt(TiltSettings.from_params(params))
    j = 0
    for k, stamp in enumerate(stamps):
        while j < 600 and imu_stamps[j] <= stamp:
            live.update(float(imu_stamps[j]), tuple(reading[j]), (0.0, 0.0, 0.0))
            j += 1
        expected, reason = live.gravity_at(float(stamp))
        assert reason == reasons[k]
        if expected is None:
            assert np.isnan(gravity[k]).all()
        else:
            assert gravity[k] == expected
    assert reasons[0] and not reasons[-1]
