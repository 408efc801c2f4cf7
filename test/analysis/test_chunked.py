# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A bag analysed in pieces (analysis/chunked.py) gives the whole-bag analysis.

The reference is :func:`railload_ros.analysis.analyze` (the whole bag at once, the
code behind ``railload analyze --csv``).  The bag has two work cycles, a lift-off, a
run of invalid samples and a gap that restarts the rate filters; the pieces are cut
inside a rate-filter window (16 samples, the centred window is 21), inside the first
lift-off interval, inside the second cycle and inside the invalid run.  Tolerance:
1e-9 relative to each column's largest value (the pieces' sums are formed in the same
order, so only rounding could differ); flags and phases exactly.
"""

from __future__ import annotations

from dataclasses import replace
import math

import numpy as np
import pytest

from railload_ros.analysis import analyze, arrays_from_recording, table
from railload_ros.analysis.chunked import AlarmCarry, analyze_in_chunks, joined_batches
from railload_ros.analysis.phases import NO_PHASE, Phases
from railload_ros.analysis.table import COLUMNS, INTEGER_COLUMNS
from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.core.alarm import AlarmLimits, AlarmState
from railload_ros.fleet.cycles import cycle_bounds, cycle_rows
from railload_ros.synth import synthesize, write_bag

#: Samples of the invalid run and of the gap (removed samples) in the test bag.
INVALID = slice(1500, 1540)
GAP = slice(3600, 3650)
RTOL = 1e-9


@pytest.fixture(scope='module')
def faulty_bag(tmp_path_factory, params):
    """Two cycles of the paper task at 100 Hz, a pressure out of range for 0.4 s and
    0.5 s without any sample (longer than rates.max_gap)."""
    synthesis = synthesize(params, scenario='paper', cycles=2, seed=7)
    pressures = synthesis.pressures.copy()
    pressures[INVALID, 2] = -1e5
    keep = np.ones(synthesis.count, dtype=bool)
    keep[GAP] = False
    cut = replace(synthesis, stamps=synthesis.stamps[keep], strokes=synthesis.strokes[keep],
                  pressures=pressures[keep], stroke_recv_ns=synthesis.stroke_recv_ns[keep],
                  pressure_recv_ns=synthesis.pressure_recv_ns[keep])
    path = tmp_path_factory.mktemp('chunked') / 'faulty'
    write_bag(cut, path, truth=False)
    return path


class _Piece:
    def __init__(self, result, t):
        self.result, self.t = result, t
        self.phases = Phases(np.full(len(t), NO_PHASE), [], math.nan, math.nan)


def _streamed(bag, params, causal, chunk):
    pieces = []
    streamed = analyze_in_chunks(str(bag), params,
                                 lambda t, result: pieces.append(table(_Piece(result, t))),
                                 causal=causal, chunk=chunk)
    values = np.concatenate(pieces)
    values[:, COLUMNS.index('phase')] = streamed.phases.labels
    return streamed, values, [len(piece) for piece in pieces]


def _assert_rows_equal(got, expected):
    assert got.shape == expected.shape
    for index, name in enumerate(COLUMNS):
        if name in INTEGER_COLUMNS:
            np.testing.assert_array_equal(got[:, index], expected[:, index], err_msg=name)
            continue
        finite = np.abs(expected[:, index])
        scale = np.max(finite[np.isfinite(finite)], initial=0.0)
        np.testing.assert_allclose(got[:, index], expected[:, index], rtol=RTOL,
                                   atol=RTOL * scale, equal_nan=True, err_msg=name)


def _assert_summary_rows_equal(got, expected):
    assert len(got) == len(expected) > 2
    for mine, theirs in zip(got, expected):
        assert mine.keys() == theirs.keys()
        for key, value in theirs.items():
            if isinstance(value, float):
                assert (math.isnan(value) and math.isnan(mine[key])) or \
                    mine[key] == pytest.approx(value, rel=RTOL), key
            else:
                assert mine[key] == value, key


@pytest.mark.parametrize('causal', [False, True], ids=['centred', 'causal'])
def test_pieces_give_the_whole_bag_rows_and_summary(faulty_bag, params, causal):
    whole = analyze(faulty_bag, params, causal=causal)
    expected = table(whole)
    lifts = whole.summary.lift_off
    cycles = cycle_bounds(whole)
    assert lifts and len(cycles) >= 2 and not whole.result.valid[1500:1540].any()
    inside_lift = int(np.searchsorted(whole.t, 0.5 * (lifts[0].start + lifts[0].end))) + 1
    inside_cycle = (cycles[1][0] + cycles[1][1]) // 2
    assert lifts[0].start < whole.t[inside_lift] < lifts[0].end
    for chunk in (16, inside_lift, inside_cycle, 1520, len(whole.t) + 5):
        streamed, got, sizes = _streamed(faulty_bag, params, causal, chunk)
        assert sizes[0] == min(chunk, len(whole.t))
        _assert_rows_equal(got, expected)
        _assert_summary_rows_equal(cycle_rows(streamed, 'bag'), cycle_rows(whole, 'bag'))


def test_the_alarm_carried_over_pieces_is_the_live_alarm_state():
    limits = AlarmLimits(min_wheel_load=10.0, hysteresis=2.0, clear_delay=0.05)
    draw = np.random.default_rng(3)
    stamps = np.cumsum(draw.uniform(0.005, 0.015, 3000))
    # Long runs of each condition, so that clearing, latching and a run across a cut occur.
    runs = draw.integers(0, 3, 150).repeat(20)
    bad, good = runs == 0, runs == 1
    state = AlarmState(limits)
    expected = np.array([state.update(t, b, g) for t, b, g in zip(stamps, bad, good)])
    assert expected.any() and not expected.all()
    cuts = np.sort(draw.choice(np.arange(1, len(stamps)), 40, replace=False))
    carry = AlarmCarry(limits)
    got = np.concatenate([carry.series(stamps[part], bad[part], good[part])
                          for part in map(slice, np.r_[0, cuts], np.r_[cuts, len(stamps)])])
    np.testing.assert_array_equal(got, expected)


def test_the_batched_join_is_the_whole_bag_join(faulty_bag, params):
    whole = arrays_from_recording(read_sensor_recording(faulty_bag), params)
    for batch in (1, 333, 1520, 100_000):
        pieces = list(joined_batches(str(faulty_bag), params, batch=batch))
        for got, expected in zip(zip(*pieces), whole):
            np.testing.assert_array_equal(np.concatenate(got), expected)
