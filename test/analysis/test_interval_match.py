# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Estimated lift-off intervals against the truth's (analysis.truth.match_intervals), on
constructed intervals: every truth interval matched or missed, every estimated interval
with no true one a false alarm, two true intervals in one estimated one stated."""

from __future__ import annotations

import math

import pytest

from railload_ros.analysis import Interval, match_intervals


def span(start: float, end: float) -> Interval:
    return Interval(start, end, ("wheel A low",), 0.0)


def test_one_to_one_gives_the_offsets_and_nothing_else():
    truth = [span(1.0, 2.0), span(5.0, 6.0)]
    match = match_intervals([span(1.02, 1.97), span(4.9, 6.05)], truth)
    assert match.offsets == [pytest.approx((0.02, -0.03)), pytest.approx((-0.1, 0.05))]
    assert match.exact and not match.missed and not match.false_alarms
    assert match.worst_offset == pytest.approx(0.1)


def test_an_estimated_interval_without_a_true_one_is_a_false_alarm():
    truth = [span(1.0, 2.0)]
    match = match_intervals([span(1.0, 2.0), span(3.0, 3.5)], truth)
    assert match.false_alarms == [span(3.0, 3.5)]
    assert match.offsets == [(0.0, 0.0)]
    assert not match.exact and match.worst_offset == math.inf


def test_an_estimate_where_the_truth_has_none_at_all_is_a_false_alarm():
    match = match_intervals([span(0.7, 1.6)], [])
    assert match.false_alarms == [span(0.7, 1.6)] and match.offsets == []
    assert match.worst_offset == math.inf


def test_a_true_interval_without_an_estimated_one_is_missed():
    truth = [span(1.0, 2.0), span(5.0, 6.0)]
    match = match_intervals([span(5.0, 6.0)], truth)
    assert match.missed == [truth[0]]
    start, end = match.offsets[0]
    assert math.isnan(start) and math.isnan(end)
    assert match.offsets[1] == (0.0, 0.0)
    assert match.worst_offset == math.inf


def test_an_estimate_beside_but_not_on_the_truth_is_a_miss_and_a_false_alarm():
    """The nearest estimate is not taken for the truth's: it must overlap it."""
    truth = [span(1.0, 2.0)]
    match = match_intervals([span(2.2, 3.0)], truth)
    assert match.missed == truth and match.false_alarms == [span(2.2, 3.0)]


def test_two_true_intervals_in_one_estimated_one_are_stated_as_merged():
    truth = [span(1.0, 2.0), span(2.5, 3.0)]
    merged = span(0.95, 3.1)
    match = match_intervals([merged], truth)
    assert match.merged == [(merged, truth)]
    assert not match.missed and not match.false_alarms and not match.exact
    # Each true interval's offsets are to the one estimate: the first's end is 1.1 s late.
    assert match.offsets == [pytest.approx((-0.05, 1.1)), pytest.approx((-1.55, 0.1))]


def test_one_true_interval_in_two_estimated_ones_is_stated_as_split():
    truth = [span(1.0, 3.0)]
    pieces = [span(1.0, 1.8), span(2.0, 3.05)]
    match = match_intervals(pieces, truth)
    assert match.split == [(truth[0], pieces)]
    assert match.offsets == [pytest.approx((0.0, 0.05))]
    assert not match.false_alarms and not match.missed


def test_touching_intervals_overlap():
    match = match_intervals([span(2.0, 2.5)], [span(1.0, 2.0)])
    assert match.exact and match.offsets == [(1.0, 0.5)]


def test_the_accuracy_tables_alarm_cell_states_all_of_it():
    """railload accuracy's cell: the offsets or missed per true interval, the false alarms
    and the merges, from the same match."""
    from types import SimpleNamespace
    pytest.importorskip('pinocchio', reason='the synthesizer needs Pinocchio (pin)')
    from railload_ros.calibration.accuracy_table import _alarm   # imports the synthesizer
    truth = [span(1.0, 2.0), span(2.5, 3.0), span(6.0, 7.0)]
    row = SimpleNamespace(truth_lift_off=truth,
                          lift_off=[span(0.98, 3.02), span(9.0, 9.5)])
    entries = _alarm(row).split('; ')
    assert entries == ['1.00-2.00 s: -0.02 / +1.02 s', '2.50-3.00 s: -1.52 / +0.02 s',
                       '6.00-7.00 s: **missed**', 'false alarm 9.00-9.50 s',
                       '0.98-3.02 s merges 2 true intervals']
