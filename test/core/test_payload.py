# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The live payload rule: the edge's acceleration, the window, the hold, live == batch."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.core.kinematics import Geometry
from railload_ros.core.params import load_params
from railload_ros.core.payload import edge_acceleration, PayloadFilter, payload_series
from railload_ros.core.math_namespace import NUMPY, SCALAR


def test_the_edge_acceleration_is_the_second_derivative_of_its_position():
    params = load_params()
    geometry = Geometry(params)
    rng = np.random.default_rng(2)
    theta = np.array([[0.3, 0.4, -1.6, -1.0]] * 20) + rng.normal(0, 0.2, (20, 4))
    rate, accel = rng.normal(0, 0.5, (20, 4)), rng.normal(0, 1.5, (20, 4))
    accel_edge = np.stack(edge_acceleration(geometry, tuple(theta.T), tuple(rate.T),
                                            tuple(accel.T), NUMPY), axis=1)
    # The edge's acceleration by finite differences of its position along the motion.
    step = 1e-4
    def edge(offset):
        th = theta + rate * offset + 0.5 * accel * offset ** 2
        point = geometry.edge_position(th[:, 1], th[:, 2], th[:, 3], NUMPY)
        psi = params.zero_yaw + th[:, 0]
        return np.stack([point.real * np.cos(psi), point.real * np.sin(psi), point.imag], 1)
    numeric = (edge(step) - 2 * edge(0.0) + edge(-step)) / step ** 2
    assert np.allclose(accel_edge, numeric, atol=1e-4 * np.abs(numeric).max())
    one = edge_acceleration(geometry, tuple(theta[0]), tuple(rate[0]), tuple(accel[0]), SCALAR)
    assert np.allclose(one, accel_edge[0], rtol=1e-12)


def test_the_filter_means_a_window_out_of_the_soil_and_holds_in_it():
    stamps = np.arange(0.0, 6.0, 0.01)
    height = np.where((stamps > 1.0) & (stamps < 4.0), 2.0, -0.5)
    mass = np.where(stamps < 2.5, 300.0, 700.0)
    mass[150] = math.nan
    live = PayloadFilter(window=1.0, clearance=0.5)
    values = np.array([live.update(t, m, h) for t, m, h in zip(stamps, mass, height)])
    batch = payload_series(stamps, mass, height, 1.0, 0.5)
    assert np.allclose(values, batch, equal_nan=True, atol=1e-9)
    assert np.isnan(values[:100]).all()                     # nothing weighed yet
    assert np.allclose(values[(stamps > 3.6) & (stamps < 4.0)], 700.0)
    assert np.allclose(values[stamps > 4.0], values[np.flatnonzero(stamps < 4.0)[-1]])
    around = (stamps > 2.5) & (stamps < 3.45)
    assert np.all((values[around] > 300.0) & (values[around] < 700.0))   # the window


def test_weighted_samples_mean_as_a_ratio_of_sums_live_and_batch():
    """Samples m = N / D weighted by D: the mean over the window is sum N / sum D (the
    payload's mean without the bias of a mean of ratios, core.dynamics)."""
    rng = np.random.default_rng(8)
    stamps = np.arange(0.0, 3.0, 0.01)
    height = np.full(stamps.size, 2.0)
    numerator = rng.normal(450.0 * 70.0, 3000.0, stamps.size)
    denominator = 70.0 + rng.normal(0.0, 12.0, stamps.size)
    mass = numerator / denominator
    live = PayloadFilter(window=1.0, clearance=0.5)
    values = np.array([live.update(t, m, h, w)
                       for t, m, h, w in zip(stamps, mass, height, denominator)])
    batch = payload_series(stamps, mass, height, 1.0, 0.5, denominator)
    assert np.allclose(values, batch, rtol=1e-9)
    window = stamps > stamps[-1] - 1.0
    assert values[-1] == pytest.approx(numerator[window].sum() / denominator[window].sum(),
                                       rel=1e-9)
