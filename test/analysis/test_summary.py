# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The summary: alarm intervals (priming apart), payload, phases, peaks."""

from __future__ import annotations

import json
import math

import numpy as np

from railload_ros.analysis import alarm_intervals, detect_phases, PHASES
from railload_ros.core import alarm as alarm_rule
from railload_ros.synth import synthesize


def _series(params, min_q, *, known=None, rate=100.0):
    """Alarm of a made-up min-Q series, by the core's rule."""
    count = len(min_q)
    t = np.arange(count) / rate
    known = np.ones(count, dtype=bool) if known is None else known
    limits = alarm_rule.AlarmLimits.from_params(params)
    q = np.repeat(np.asarray(min_q, dtype=float)[:, None], 4, axis=1)
    bad, good = alarm_rule.conditions(limits, q.min(axis=1), np.zeros(count, bool), known)
    lift_off = alarm_rule.alarm_series(limits, t, bad, good)
    low = ~(q > params.min_wheel_load)
    return t, lift_off, known, low, q


def test_priming_is_reported_apart(params):
    """The leading raised stretch (clear delay only) is priming, not a lift-off; a dip
    below the limit later is one interval, ending when the alarm clears."""
    min_q = np.full(400, 30e3)
    min_q[200:230] = 500.0
    t, lift_off, known, low, q = _series(params, min_q)
    priming, intervals = alarm_intervals(t, lift_off, known=known, low=low,
                                         tipping=np.zeros(400, bool), q=q)
    assert priming is not None and priming.start == 0.0
    assert math.isclose(priming.end, params.clear_delay, abs_tol=0.011)
    assert priming.causes == ()
    assert len(intervals) == 1
    item = intervals[0]
    assert math.isclose(item.start, 2.0) and item.min_q == 500.0
    # Back above limit + hysteresis at 2.3 s, clear after the delay.
    assert math.isclose(item.end, 2.3 + params.clear_delay, abs_tol=0.011)
    assert item.causes == ('wheel A low', 'wheel B low', 'wheel C low', 'wheel D low')


def test_a_wheel_low_from_the_start_is_a_lift_off(params):
    min_q = np.full(300, 30e3)
    min_q[:20] = 0.0
    t, lift_off, known, low, q = _series(params, min_q)
    priming, intervals = alarm_intervals(t, lift_off, known=known, low=low,
                                         tipping=np.zeros(300, bool), q=q)
    assert priming is None
    assert intervals[0].start == 0.0 and not intervals[0].open_end


def test_unknown_input_mid_recording_and_open_end(params):
    min_q = np.full(300, 30e3)
    known = np.ones(300, dtype=bool)
    known[150:160] = False
    min_q[280:] = 0.0
    t, lift_off, known, low, q = _series(params, min_q, known=known)
    _, intervals = alarm_intervals(t, lift_off, known=known, low=low,
                                   tipping=np.zeros(300, bool), q=q)
    assert [round(item.start, 2) for item in intervals] == [1.5, 2.8]
    assert intervals[0].causes == ('rate filter not primed',)
    assert intervals[1].open_end and intervals[1].end == t[-1]


def test_payload_estimate_is_the_carried_mass(demo_analysis, params):
    """The paper task carries a full bucket (0.6 m^3 * 1500 kg/m^3) from digging to
    unloading; its W then is that mass times (g - a)."""
    summary = demo_analysis.summary
    assert summary.payload_samples > 100
    assert abs(summary.payload - params.payload_capacity) < 0.03 * params.payload_capacity


def test_phases_follow_the_task(demo_analysis, params):
    """digging -> lift -> swing out -> unload -> swing back, at the task's times (the
    synthesizer's ``paper`` timeline, synth/scenario.py and bags/README.md)."""
    phases = demo_analysis.phases
    order = [interval.phase for interval in phases.intervals]
    assert order[:5] == list(PHASES)
    start = {interval.phase: interval.start for interval in phases.intervals[:5]}
    assert 5.0 < start['lift'] < 6.3            # the curl ends at 5.8 s, abrupt lift to 6.3 s
    assert 6.7 < start['swing_out'] < 7.7       # swing starts at 6.7 s
    assert 13.8 < start['unload'] < 14.6        # stops at 14.5 s
    assert 17.9 < start['swing_back'] < 18.6    # returns from 18 s
    theta2 = demo_analysis.result.theta[:, 0]
    # Digs in the plane theta2 = 0, unloads at 33 deg.
    assert abs(phases.dig_angle) < 0.01 and abs(phases.unload_angle - math.radians(33)) < 0.01
    out = phases.mask('swing_out')
    assert (np.diff(theta2)[out[1:]] > -1e-3).mean() > 0.95


def test_phases_of_several_cycles_at_1khz(params):
    """Thinned to 100 Hz internally, every cycle gets its five phases."""
    synthesis = synthesize(params, scenario='paper', rate=1000.0, cycles=2, seed=1)
    t = synthesis.stamps - synthesis.stamps[0]
    truth = synthesis.truth   # theta and the cutting edge (track_center) at the stamps
    phases = detect_phases(t, truth.theta, truth.edge)
    assert len(phases.labels) == len(t)
    names = [interval.phase for interval in phases.intervals]
    assert names[:10] == list(PHASES) * 2


def test_summary_figures_and_json(demo_analysis, params):
    summary = demo_analysis.summary
    assert summary.samples == len(demo_analysis.t)
    assert summary.nadal_limit > 1.0
    assert summary.lift_off and summary.priming is not None
    for wheel in summary.wheels:
        assert wheel.q_min <= wheel.q_mean <= wheel.q_max
    # The smallest margin is negative while a wheel is off (centre of pressure outside).
    assert summary.margin_min < 0.0
    text = json.dumps(summary.to_dict())
    assert 'NaN' not in text and 'Infinity' not in text
    assert json.loads(text)['lift_off'][0]['duration'] > 0


def test_phases_without_a_swing(params):
    """Digging in place (theta2 still, noisy): no unloading plane, no swing phases."""
    t = np.arange(2000) / 100.0
    rng = np.random.default_rng(0)
    theta = np.column_stack([rng.normal(0.0, 2e-4, t.size), np.zeros((t.size, 3))])
    edge = np.column_stack([np.zeros(t.size), np.full(t.size, 5.0),
                            -0.5 + 0.4 * np.sin(0.5 * t)])
    phases = detect_phases(t, theta, edge)
    assert set(np.unique(phases.labels)) <= {PHASES.index('digging'), PHASES.index('lift')}
