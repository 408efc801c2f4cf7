# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""core.risk: utilisation, the time-to-lift-off forecast, and both on the bundled bags.

Analytic cases: a margin falling at a known constant rate reaches the limit at a known
time; the forecast restarts on unknown load and on gaps.  On the bags (the live causal
chain through ``analyze(..., causal=True)``, the forecast fed sample by sample as
wheel_load_node feeds it): on the paper cycle the forecast WARN comes at least 0.5 s
before the alarm, on the safe cycle never once primed; and the alarm is raised at every
sample whose true wheel load (the bag's truth/load/total split by core.wheel_split) is at or
below the limit, so a permit that follows it is never true then.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from railload_ros.analysis import analyze
from railload_ros.core.alarm import AlarmLimits, Reason, reason_code
from railload_ros.core.params import load_params
from railload_ros.core.risk import LiftOffForecast, utilisation, wheel_at_risk
from railload_ros.core.wheel_split import wheel_loads
from railload_ros.core.math_namespace import NUMPY

BAGS = Path(os.environ.get("RAILLOAD_TEST_BAGS") or Path(__file__).resolve().parents[2]
            / "bags")
#: The forecast must come this long before the alarm on the paper cycle [s].
LEAD = 0.5


@pytest.fixture(scope="module")
def params():
    return load_params()


def test_utilisation_is_the_share_of_the_unloading_limit_in_use(params):
    nominal, limit = params.nominal_wheel_load, params.min_wheel_load
    halfway = 0.5 * (nominal + limit)
    shares = utilisation(params, (nominal, halfway, limit, 1.5 * nominal))
    assert shares == pytest.approx((0.0, 0.5, 1.0, 0.0), abs=1e-12)
    past = utilisation(params, (0.0,) * 4)[0]
    assert past == pytest.approx(nominal / (nominal - limit))
    assert math.isnan(utilisation(params, (math.nan,) * 4)[0])
    assert wheel_at_risk((5.0, 1.0, 3.0, 2.0)) == 1
    assert wheel_at_risk((5.0, math.nan, 3.0, 2.0)) == -1


def test_reason_codes_follow_the_alarm_rule():
    limits = AlarmLimits(min_wheel_load=2000.0, hysteresis=1000.0, clear_delay=0.5)
    fine = (9e3,) * 4
    assert reason_code(limits, False, fine, False, True) is Reason.UNKNOWN
    assert reason_code(limits, True, fine, True, True) is Reason.TIPPING
    assert reason_code(limits, True, (9e3, 2000.0, 9e3, 9e3), False, True) is Reason.LIFT_OFF
    assert reason_code(limits, True, fine, False, True) is Reason.RECOVERING
    assert reason_code(limits, True, fine, False, False) is Reason.CLEAR


def _ramp(params, rate: float, start: float, slope: float, count: int, t0: float = 0.0):
    """Wheel B's load falls from ``start`` at ``slope`` [N/s]; the others stay high."""
    forecast = LiftOffForecast(params)
    out = []
    for i in range(count):
        t = t0 + i / rate
        out.append((t, forecast.update(t, (3e4, start + slope * (t - t0), 4e4, 4e4))))
    return forecast, out


def test_a_steady_fall_is_forecast_at_the_time_it_reaches_the_limit(params):
    rate, start, slope = 100.0, 20_000.0, -10_000.0       # the limit (2 kN) at 1.8 s
    forecast, out = _ramp(params, rate, start, slope, 170, t0=1000.0)
    window = round(params.trend_window * rate)
    assert all(math.isnan(f.time_to_lift_off) for _, f in out[:window - 1])
    for t, f in out[window:]:
        expected = (start + slope * (t - 1000.0) - params.min_wheel_load) / -slope
        assert f.slopes[1] == pytest.approx(slope, rel=1e-9)
        if expected <= params.forecast_horizon:
            assert f.time_to_lift_off == pytest.approx(expected, rel=1e-9)
            assert f.warn
        else:
            assert f.time_to_lift_off == math.inf and not f.warn
    assert any(f.warn for _, f in out) and not all(f.warn for _, f in out[window:])


def test_no_forecast_for_a_rising_or_unknown_load_and_a_restart_after_a_gap(params):
    _, out = _ramp(params, 100.0, 5_000.0, 10_000.0, 80)
    assert all(f.time_to_lift_off == math.inf for _, f in out[60:])
    forecast, _ = _ramp(params, 100.0, 20_000.0, -20_000.0, 80)
    assert forecast.primed
    assert math.isnan(forecast.update(0.81, (math.nan,) * 4).time_to_lift_off)
    assert not forecast.primed
    forecast, _ = _ramp(params, 100.0, 20_000.0, -20_000.0, 80)
    after_gap = forecast.update(0.79 + 2 * params.max_gap, (3e4, 4e3, 4e4, 4e4))
    assert math.isnan(after_gap.time_to_lift_off) and not forecast.primed
    backwards = forecast.update(0.5, (3e4, 4e3, 4e4, 4e4))
    assert math.isnan(backwards.time_to_lift_off) and not forecast.primed


def _bag_run(params, name: str):
    """(analysis, per-sample forecasts) of a bundled bag through the live causal chain."""
    path = BAGS / name
    assert (path / "metadata.yaml").is_file(), f"{path} is missing (railload synth makes it)"
    analysis = analyze(path, params, causal=True)
    result = analysis.result
    known = result.valid & result.primed & np.isfinite(result.q).all(axis=1)
    forecast = LiftOffForecast(params)
    forecasts = [forecast.update(float(t), tuple(q) if ok else (math.nan,) * 4)
                 for t, q, ok in zip(result.stamps, result.q.tolist(), known)]
    return analysis, forecasts


def test_the_forecast_warns_before_the_alarm_on_the_paper_cycle(params):
    analysis, forecasts = _bag_run(params, "paper_cycle")
    result, t = analysis.result, analysis.t
    alarm = result.lift_off
    warn = np.array([f.warn for f in forecasts]) & ~alarm
    cleared = int(np.flatnonzero(~alarm)[0])
    raised = [i for i in range(cleared + 1, len(t)) if alarm[i] and not alarm[i - 1]]
    assert raised, "the paper cycle must raise the alarm"
    for i in raised:
        start = i
        while start > 0 and warn[start - 1]:
            start -= 1
        lead = t[i] - t[start]
        print(f"paper_cycle: alarm at t = {t[i]:.2f} s, forecast WARN since "
              f"t = {t[start]:.2f} s: {lead:.2f} s before")
        assert lead >= LEAD


def test_the_forecast_never_warns_on_the_safe_cycle_once_primed(params):
    analysis, forecasts = _bag_run(params, "safe_cycle")
    primed = int(np.flatnonzero(~analysis.result.lift_off)[0])   # the alarm cleared
    warned = [analysis.t[i] for i, f in enumerate(forecasts) if f.warn and i >= primed]
    soonest = min(f.time_to_lift_off for f in forecasts[primed:])
    print(f"safe_cycle: {len(warned)} forecast WARN samples once primed "
          f"(t >= {analysis.t[primed]:.2f} s); the soonest forecast {soonest:.2f} s, "
          f"horizon {params.forecast_horizon:g} s")
    assert warned == []


@pytest.mark.parametrize("name", ["paper_cycle", "safe_cycle"])
def test_the_alarm_is_raised_wherever_the_truth_has_a_wheel_at_the_limit(params, name):
    analysis, _ = _bag_run(params, name)
    result, truth = analysis.result, analysis.recording.truth_load_total
    assert truth is not None and np.array_equal(truth.stamp, result.stamps)
    q = np.stack(wheel_loads(params, tuple(truth.force.T), tuple(truth.torque.T), NUMPY).q,
                 axis=1)
    low = ~(q > params.min_wheel_load).all(axis=1)
    permit = ~result.lift_off           # with fresh input the permit is the cleared alarm
    print(f"{name}: {int(low.sum())} samples with a true wheel load at or below the "
          f"limit; the permit at them: {sorted(set(permit[low].tolist()))}")
    assert not (permit & low).any()
    assert low.any() == (name == "paper_cycle")
