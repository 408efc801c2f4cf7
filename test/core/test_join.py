# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The strokes/pressures join: nearest reading within the age limit, batch = live."""

from __future__ import annotations

import math

import numpy as np

from railload_ros.core.join import joined_later, PressureJoin, join_nearest


def test_nearest_within_age_and_stale_is_nan():
    line_stamps = np.array([0.00, 0.01, 0.02, 0.10])
    values = np.array([1.0, 2.0, 3.0, 4.0])
    out = join_nearest(np.array([0.004, 0.006, 0.05, 0.12, 0.2]), line_stamps, values, 0.03)
    assert out[0] == 1.0 and out[1] == 2.0 and math.isnan(out[2]) and out[3] == 4.0
    assert math.isnan(out[4])


def test_live_join_equals_batch_join_with_out_of_order_arrivals():
    rng = np.random.default_rng(3)
    stroke_stamps = np.sort(rng.uniform(0, 2, 300))
    line_stamps = rng.uniform(-0.1, 2.1, 400)
    values = rng.normal(size=400)
    join = PressureJoin(1, 0.02, keep=1000)
    for stamp, value in zip(line_stamps, values):      # arrival order is random
        join.add(0, float(stamp), float(value))
    live = np.array([join.join(float(t))[0] for t in stroke_stamps])
    batch = join_nearest(stroke_stamps, line_stamps, values, 0.02)
    assert np.array_equal(np.isnan(live), np.isnan(batch))
    assert np.array_equal(live[~np.isnan(live)], batch[~np.isnan(batch)])


def test_ready_waits_for_every_line():
    join = PressureJoin(2, 0.05)
    join.add(0, 1.0, 5.0)
    assert not join.ready(1.0)
    join.add(1, 1.001, 6.0)
    assert join.ready(1.0) and not join.ready(1.002)


def test_joined_later_takes_the_row_a_delay_later():
    """Rows read with the strokes every 10 ms, joined 20 ms later: row i gets row i + 2;
    the last two get the last row (10 and 20 ms from it, within the age)."""
    stamps = 5.0 + 0.01 * np.arange(10)
    pressures = np.column_stack([np.arange(10.0), 100.0 + np.arange(10.0)])
    later = joined_later(stamps, pressures, 0.02, 0.05)
    assert np.array_equal(later[:, 0], np.minimum(np.arange(10) + 2, 9))
    assert np.array_equal(later[:, 1], 100.0 + np.minimum(np.arange(10) + 2, 9))
    assert np.array_equal(joined_later(stamps, pressures, 0.0, 0.05), pressures)
    # Beyond the age the line is stale.
    assert np.isnan(joined_later(stamps, pressures, 0.02, 0.005)[-2:]).all()
