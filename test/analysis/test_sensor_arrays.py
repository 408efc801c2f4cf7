# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Bag -> the chain's input arrays: the live join rule, invalid rows kept as unknown."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.analysis import analyze, AnalysisError, load_recording
from railload_ros.bagio.writer import BagWriter
from railload_ros.core.chain import Chain
from railload_ros.core.join import join_nearest
from railload_ros.core.names import PRESSURE_LINES, pressure_topic, STROKE_NAMES
from railload_ros.synth import synthesize, write_bag


def _write(path, stamps, strokes, pressure_stamps, pressures, *, bad_rows=()):
    """A sensor bag: strokes at ``stamps`` (rows in ``bad_rows`` with a wrong name),
    each line at its own stamps."""
    with BagWriter(path) as bag:
        good = np.setdiff1d(np.arange(len(stamps)), bad_rows)
        bag.write_joint_states_bulk('strokes', stamps[good], STROKE_NAMES, strokes[good])
        if len(bad_rows):
            wrong = ('swing', 'boom_cylinder', 'stick_cylinder', 'bucket')
            bag.write_joint_states_bulk('strokes', stamps[list(bad_rows)], wrong,
                                        strokes[list(bad_rows)])
        for column, line in enumerate(PRESSURE_LINES):
            bag.write_fluid_pressures_bulk(pressure_topic(line), pressure_stamps[column],
                                           pressures[column])


@pytest.fixture(scope='module')
def cycle(params):
    """One synthesized cycle at 100 Hz (sensor noise, clock jitter): stamps, strokes,
    pressures."""
    return synthesize(params, scenario='paper', rate=100.0, seed=1)


def test_pressures_join_by_the_live_rule(tmp_path, params, cycle):
    """Each line is joined with core.join.join_nearest and ingest.max_pressure_age: a
    line read late by less than the age is joined, a gap longer than it is stale."""
    count = 600
    stamps = cycle.stamps[:count]
    lines = [stamps + 0.004 * (column % 3) for column in range(8)]   # lagging readings
    values = [cycle.pressures[:count, column] for column in range(8)]
    # boom_head: a 0.4 s dropout; stick_rod: at a quarter of the rate.
    keep = (lines[2] < stamps[200]) | (lines[2] > stamps[240])
    lines[2], values[2] = lines[2][keep], values[2][keep]
    lines[5], values[5] = lines[5][::4], values[5][::4]
    path = tmp_path / 'joined'
    _write(path, stamps, cycle.strokes[:count], lines, values)

    inputs = load_recording(path, params)
    assert inputs.strokes.shape == (count, 4) and inputs.pressures.shape == (count, 8)
    np.testing.assert_array_equal(inputs.stamps, stamps)
    for column in range(8):
        expected = join_nearest(stamps, lines[column], values[column], params.max_pressure_age)
        np.testing.assert_array_equal(inputs.pressures[:, column], expected)
    stale = np.isnan(inputs.pressures[:, 2])
    # Stale exactly where the nearest reading is further than the age (0.05 s).
    gap_start, gap_end = lines[2][lines[2] < stamps[200]][-1], lines[2][lines[2] > stamps[240]][0]
    expected_stale = ((stamps - gap_start > params.max_pressure_age)
                      & (gap_end - stamps > params.max_pressure_age))
    np.testing.assert_array_equal(stale, expected_stale)
    assert 30 <= stale.sum() <= 32
    assert np.isfinite(inputs.pressures[:, 5]).all()   # 40 ms apart < 2 * 50 ms


def test_unusable_rows_are_kept_and_raise_the_alarm(tmp_path, params, cycle):
    """Bad strokes messages and stale pressures stay as rows of unknown load, and the
    alarm is raised on them (fail-safe)."""
    count = 800
    stamps = cycle.stamps[:count]
    lines = [stamps.copy() for _ in range(8)]
    values = [cycle.pressures[:count, column] for column in range(8)]
    keep = (stamps < stamps[500]) | (stamps > stamps[560])
    lines[7], values[7] = lines[7][keep], values[7][keep]
    bad_rows = [300, 301, 302]
    path = tmp_path / 'holes'
    _write(path, stamps, cycle.strokes[:count], lines, values, bad_rows=bad_rows)

    analysis = analyze(path, params)
    result = analysis.result
    assert len(result.stamps) == count
    assert np.isnan(analysis.inputs.strokes[bad_rows]).all()
    assert not result.valid[bad_rows].any() and result.lift_off[bad_rows].all()
    stale = np.isnan(analysis.inputs.pressures[:, 7])
    assert stale.sum() > 0
    assert not result.valid[stale].any() and result.lift_off[stale].all()
    assert np.isnan(result.q[~result.valid]).all()
    causes = [cause for item in analysis.summary.lift_off for cause in item.causes]
    assert 'invalid input' in causes
    # The intervals cover the unknown rows.
    t = analysis.t
    for row in (*bad_rows, int(np.flatnonzero(stale)[0])):
        assert any(item.start <= t[row] <= item.end for item in analysis.summary.lift_off)


def test_bag_without_a_valid_sample(tmp_path, params):
    path = tmp_path / 'zeros'
    stamps = 1.0 + 0.01 * np.arange(5)
    _write(path, stamps, np.zeros((5, 4)), [stamps] * 8, [np.full(5, 1e5)] * 8)
    with pytest.raises(AnalysisError, match='none of the 5 strokes samples is valid'):
        analyze(path, params)


def test_chain_input_is_what_the_chain_gets(demo_bag, demo_analysis, params):
    """analyze() runs Chain.batch on the joined arrays, nothing else."""
    inputs = load_recording(demo_bag, params)
    direct = Chain(params).batch(inputs.stamps, inputs.strokes, inputs.pressures)
    np.testing.assert_array_equal(demo_analysis.result.q, direct.q)
    np.testing.assert_array_equal(demo_analysis.result.lift_off, direct.lift_off)
    np.testing.assert_allclose(demo_analysis.t, inputs.stamps - inputs.stamps[0])


def test_namespaced_bag(tmp_path, params, cycle):
    """A machine's suite under a namespace: found by itself, or named."""
    path = tmp_path / 'ns'
    write_bag(cycle, path, namespace='excavator_7', truth=False)
    found = load_recording(path, params)
    named = load_recording(path, params, namespace='/excavator_7')
    np.testing.assert_array_equal(found.pressures, named.pressures)
    assert len(found.stamps) == cycle.count == 2501   # 25 s at 100 Hz, both ends
