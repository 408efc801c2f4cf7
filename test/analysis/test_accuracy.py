# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The analysis against the synthesizer's ground truth, and the alarm on the bundled bags.

Limits (project issue "Recorded excavator cycles"): the RMS error of W within 5 %, of
F_I within 2 %, of M_I within 3 % of their peak magnitudes; lift-off intervals within
50 ms of the truth's (the truth's: the core's wheel split and alarm rule run on
``truth/load/total``).  On the bundled ``bags/paper_cycle`` (with the synthesizer's
sensor noise) and on the demo bag (the same task synthesized with another seed).
"""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.analysis import analyze, compare

W_LIMIT, F_LIMIT, M_LIMIT = 0.05, 0.02, 0.03
INTERVAL_LIMIT = 0.050


@pytest.fixture(params=['demo', 'paper_cycle'])
def checked(request):
    """The analysis of the demo bag, and of bags/paper_cycle."""
    name = 'demo_analysis' if request.param == 'demo' else 'paper_analysis'
    return request.getfixturevalue(name)


def test_digging_force_within_5_percent(checked):
    error = compare(checked).digging_force
    assert error.samples > 0.9 * len(checked.t)
    assert error.relative <= W_LIMIT, f'W: RMS {error.rms:.0f} N of peak {error.peak:.0f} N'


def test_total_force_within_2_percent(checked):
    error = compare(checked).force
    assert error.relative <= F_LIMIT, f'F_I: RMS {error.rms:.0f} N of peak {error.peak:.0f} N'


def test_total_moment_within_3_percent(checked):
    error = compare(checked).moment
    assert error.relative <= M_LIMIT, (f'M_I: RMS {error.rms:.0f} N*m of peak '
                                       f'{error.peak:.0f} N*m')


def test_joint_angles_match(checked):
    assert (compare(checked).theta_rms < 2e-3).all()


def test_lift_off_intervals_within_50_ms(checked):
    truth = compare(checked).truth_lift_off
    found = checked.summary.lift_off
    assert truth, 'the truth has no lift-off to compare with'
    assert len(found) == len(truth), ([(i.start, i.end) for i in found],
                                      [(i.start, i.end) for i in truth])
    for estimate, exact in zip(found, truth):
        assert abs(estimate.start - exact.start) <= INTERVAL_LIMIT, (estimate, exact)
        assert abs(estimate.end - exact.end) <= INTERVAL_LIMIT, (estimate, exact)


def test_alarm_fires_in_paper_cycle(paper_analysis):
    """After priming, the hard cycle raises the alarm for a wheel at or below the limit."""
    intervals = paper_analysis.summary.lift_off
    assert intervals
    assert any(cause.startswith('wheel') for item in intervals for cause in item.causes)


def test_alarm_never_fires_in_safe_cycle(safe_analysis):
    summary = safe_analysis.summary
    assert summary.priming is not None and not summary.priming.open_end
    assert summary.lift_off == [], [(i.start, i.end, i.causes) for i in summary.lift_off]
    after = safe_analysis.t > summary.priming.end
    assert not safe_analysis.result.lift_off[after].any()


def test_demo_alarm_fires_only_in_the_hard_cycle(demo_analysis, demo_safe_bag, params):
    assert demo_analysis.summary.lift_off
    assert analyze(demo_safe_bag, params).summary.lift_off == []


def test_causal_lift_off_also_matches_the_truth(paper_analysis, params):
    """What the nodes would publish finds the same intervals, later by at most the
    causal filter's lag (about (window - 1)/2 samples) plus the 50 ms.

    (``rates.causal_window`` is a time: the same window at 100 Hz and at 1 kHz.)"""
    causal = analyze(paper_analysis.path, params, causal=True)
    truth = compare(paper_analysis).truth_lift_off
    steps = np.diff(paper_analysis.result.stamps)
    lag = 0.5 * params.causal_window + float(np.median(steps))
    assert len(causal.summary.lift_off) == len(truth), (
        [(i.start, i.end) for i in causal.summary.lift_off], [(i.start, i.end) for i in truth])
    for estimate, exact in zip(causal.summary.lift_off, truth):
        assert abs(estimate.start - exact.start) <= INTERVAL_LIMIT + lag
        assert abs(estimate.end - exact.end) <= INTERVAL_LIMIT + lag
