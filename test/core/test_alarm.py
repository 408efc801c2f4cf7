# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The fail-safe alarm rule: start raised, raise at once, clear with hysteresis + delay."""

from __future__ import annotations

import math

import numpy as np

from railload_ros.core.alarm import AlarmLimits, AlarmState, alarm_series, conditions

LIMITS = AlarmLimits(min_wheel_load=2000.0, hysteresis=1000.0, clear_delay=0.5)


def _run_live(stamps, min_q, tipping, known):
    state = AlarmState(LIMITS)
    out = []
    for t, q, tip, ok in zip(stamps, min_q, tipping, known):
        bad, good = conditions(LIMITS, float(q), bool(tip), bool(ok))
        out.append(state.update(float(t), bad, good))
    return np.array(out)


def test_starts_raised_and_clears_only_after_the_delay_above_the_hysteresis():
    stamps = np.arange(0, 2.0, 0.01)
    min_q = np.full(len(stamps), 10_000.0)
    raised = _run_live(stamps, min_q, np.zeros(len(stamps)), np.ones(len(stamps)))
    assert raised[0]
    first_clear = np.flatnonzero(~raised)[0]
    assert stamps[first_clear] == np.float64(0.5) or abs(stamps[first_clear] - 0.5) < 1e-9


def test_raises_at_once_and_the_band_holds_the_state():
    stamps = np.arange(0, 4.0, 0.01)
    min_q = np.full(len(stamps), 10_000.0)
    min_q[150:160] = 2000.0             # at the limit: lift-off (at or below)
    min_q[160:260] = 2500.0             # in the hysteresis band: stays raised
    min_q[330:350] = 2500.0             # band after clearing: stays clear
    raised = _run_live(stamps, min_q, np.zeros(len(stamps)), np.ones(len(stamps)))
    assert raised[150] and not raised[149]
    assert raised[150:260].all()
    clear_again = 260 + np.flatnonzero(~raised[260:])[0]
    assert abs(stamps[clear_again] - stamps[260] - 0.5) < 1e-9
    assert not raised[330:350].any()


def test_unknown_and_tipping_raise_the_alarm():
    for q, tip, ok in ((math.nan, False, True), (1e4, True, True), (1e4, False, False)):
        bad, good = conditions(LIMITS, q, tip, ok)
        assert bad and not good


def test_batch_series_equals_the_state_machine():
    rng = np.random.default_rng(4)
    for _ in range(20):
        count = 3000
        stamps = np.cumsum(rng.uniform(0.005, 0.015, count))
        min_q = 3000.0 + np.cumsum(rng.normal(0, 300, count))
        tipping = rng.random(count) < 0.002
        known = rng.random(count) > 0.003
        min_q[rng.random(count) < 0.002] = np.nan
        bad, good = conditions(LIMITS, min_q, tipping, known)
        batch = alarm_series(LIMITS, stamps, bad, good)
        live = _run_live(stamps, min_q, tipping, known)
        assert np.array_equal(batch, live)
