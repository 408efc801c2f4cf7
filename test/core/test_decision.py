# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""core.decision: the one alarm decision (alarm, reason, pre-warning, forecast)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from railload_ros.core import alarm as alarm_rule
from railload_ros.core.alarm import AlarmState, Reason, conditions
from railload_ros.core.decision import AlarmDecision
from railload_ros.core.params import load_params

PARAMS = load_params()


def wheels(*q, tipping=False):
    """What the decision reads of a WheelResult."""
    return SimpleNamespace(q=tuple(q), min_q=min(q) if not np.isnan(q).any() else math.nan,
                           tipping=tipping)


def test_the_alarm_is_the_rule_of_core_alarm_and_says_why():
    decision = AlarmDecision(PARAMS)
    limits = decision.alarm.limits
    reference = AlarmState(limits)
    high = 4 * limits.min_wheel_load + limits.hysteresis
    steps = ([(wheels(high, high, high, high), "")] * 150
             + [(wheels(high, 0.5 * limits.min_wheel_load, high, limits.min_wheel_load), "")]
             + [(None, "strokes: missing swing")]
             + [(wheels(high, high, high, high, tipping=True), "")]
             + [(wheels(high, high, high, high), "")] * 150)
    codes, reasons = [], []
    for k, (sample, unknown) in enumerate(steps):
        t = 0.01 * k
        raised = decision.update(t, sample, unknown)
        known = sample is not None and not unknown
        bad, good = conditions(limits, sample.min_q if known else math.nan,
                               sample.tipping if known else True, known)
        assert raised == reference.update(t, bad, good) == decision.alarm.raised
        assert decision.known == known
        codes.append(decision.code)
        reasons.append(decision.reason)
    assert codes[0] is Reason.RECOVERING and reasons[0] == alarm_rule.REASON_RECOVERING
    assert Reason.CLEAR in codes[:150] and alarm_rule.REASON_OK in reasons[:150]
    assert codes[150] is Reason.LIFT_OFF
    assert reasons[150] == "lift-off: wheel B, D at or below the limit"
    assert reasons[151] == f"{alarm_rule.REASON_UNKNOWN}: strokes: missing swing"
    assert codes[152] is Reason.TIPPING and reasons[152] == alarm_rule.REASON_TIPPING
    assert codes[-1] is Reason.CLEAR


def test_a_nan_wheel_load_is_unknown():
    decision = AlarmDecision(PARAMS)
    assert decision.update(0.0, wheels(1e5, math.nan, 1e5, 1e5))
    assert not decision.known and decision.code is Reason.UNKNOWN
    assert decision.reason.startswith(alarm_rule.REASON_UNKNOWN)


def test_the_pre_warning_enters_below_its_load_and_leaves_above_the_band():
    decision = AlarmDecision(PARAMS)
    enter = PARAMS.warn_fraction * PARAMS.nominal_wheel_load
    band = decision.alarm.limits.hysteresis
    assert decision.warn_load == enter
    high = 2 * enter + band
    entered = []
    for k, q_a in enumerate([high, 0.9 * enter, 0.95 * enter, enter + 0.5 * band,
                             enter + 1.5 * band, 0.9 * enter]):
        decision.update(0.01 * k, wheels(q_a, high, high, high))
        entered.append(decision.entered)
        assert decision.low_wheels[1:] == (False,) * 3
    assert entered == [(), (0,), (), (), (), (0,)]
    decision.update(0.1, None, "invalid input")
    assert decision.low_wheels == (False,) * 4 and decision.entered == ()


def test_a_falling_wheel_begins_one_forecast_and_a_reset_forgets_it():
    decision = AlarmDecision(PARAMS)
    limit = PARAMS.min_wheel_load
    high = 3 * PARAMS.nominal_wheel_load
    stamps = np.arange(0.0, 5.0, 0.01)
    # Well loaded long enough to clear the alarm, then wheel C falls at 100 kN/s.
    fall = np.clip(high - 1e5 * np.clip(stamps - 4.0, 0.0, None), limit + 1.0, None)
    began = []
    for t, q_c in zip(stamps, fall):
        raised = decision.update(float(t), wheels(high, high, float(q_c), high))
        began.append(decision.forecast_began)
        assert decision.forecast_warning == (decision.forecast_now.warn and not raised)
    assert sum(began) == 1
    assert decision.forecast_warning
    decision.reset()
    assert decision.alarm.raised and not decision.forecast_warning
    assert not decision.forecast.primed
