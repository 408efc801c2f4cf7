# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The one alarm decision of a live sample: the lift-off alarm, why, and the warnings.

wheel_load_node and :class:`~railload_ros.core.live.LiveChain` decide through the same
:class:`AlarmDecision`, fed with a sample's wheel loads (or why they are unknown):

* the fail-safe alarm of :mod:`.alarm`, with its reason as a code (``alarm/state``) and
  as text (/diagnostics, the terminal view);
* the time-to-lift-off forecast of :mod:`.risk`, and whether a forecast within
  ``alarm.forecast_horizon`` begins while the alarm is clear;
* the pre-warning: a wheel below ``alarm.warn_fraction`` of the nominal wheel load
  enters it, and leaves it above that + ``alarm.hysteresis``.

What to do with the outcome (publish, log) is the caller's.
"""

from __future__ import annotations

import math

from railload_ros.core import alarm as alarm_rule
from railload_ros.core.alarm import AlarmLimits, AlarmState, Reason
from railload_ros.core.params import MachineParams
from railload_ros.core.risk import UNKNOWN as FORECAST_UNKNOWN
from railload_ros.core.risk import Forecast, LiftOffForecast

NAN4 = (math.nan,) * 4
NOT_LOW = (False,) * 4


class AlarmDecision:
    """Live alarm, reason, forecast and pre-warning (module docstring).

    After each :meth:`update`: :attr:`known`, :attr:`code`, :attr:`reason`,
    :attr:`forecast_now`, :attr:`entered` (wheels 0..3 that entered the pre-warning with
    this sample) and :attr:`forecast_began`; :attr:`alarm` holds the state.
    """

    def __init__(self, params: MachineParams):
        self.alarm = AlarmState(AlarmLimits.from_params(params))
        self.forecast = LiftOffForecast(params)
        self.configure(params)
        self.known = False
        self.code = Reason.UNKNOWN
        self.reason = f"{alarm_rule.REASON_UNKNOWN}: no input yet"
        self.forecast_now: Forecast = FORECAST_UNKNOWN
        #: Per wheel A..D: in pre-warning.
        self.low_wheels = NOT_LOW
        self.entered: tuple[int, ...] = ()
        #: A lift-off forecast within the horizon while the alarm is clear.
        self.forecast_warning = False
        self.forecast_began = False

    def configure(self, params: MachineParams) -> None:
        """Take (new) parameters: the alarm keeps its state, the forecast restarts."""
        self.alarm.limits = AlarmLimits.from_params(params)
        #: Pre-warning: a wheel below this [N] (enter), above it + hysteresis (leave).
        self.warn_load = params.warn_fraction * params.nominal_wheel_load
        self.forecast.configure(params)

    def reset(self) -> None:
        """The input is lost: the alarm is raised (unknown), the forecast restarts."""
        self.alarm.reset()
        self.forecast.reset()
        self.forecast_warning = False

    def update(self, stamp: float, wheels, unknown: str = "") -> bool:
        """Decide on one sample; return whether the alarm is raised.

        Args:
            stamp: the sample's stamp [s].
            wheels: its :class:`~railload_ros.core.stages.WheelResult`, or None.
            unknown: why its load is unknown ('' if it is known; a NaN wheel load
                makes it unknown too).
        """
        limits = self.alarm.limits
        known = not unknown and wheels is not None and wheels.min_q == wheels.min_q
        if known:
            q, tipping = wheels.q, wheels.tipping
            bad, good = alarm_rule.conditions(limits, wheels.min_q, tipping, True)
        else:
            q, tipping = NAN4, True
            bad, good = alarm_rule.conditions(limits, math.nan, True, False)
        raised = self.alarm.update(stamp, bad, good)
        code = alarm_rule.reason_code(limits, known, q, tipping, raised)
        self.known = known
        self.code = code
        self.reason = alarm_rule.reason_text(limits, code, q, unknown)
        self._pre_warn(q if known else None)
        self.forecast_now = forecast = self.forecast.update(stamp, q)
        warning = forecast.warn and not raised
        self.forecast_began = warning and not self.forecast_warning
        self.forecast_warning = warning
        return raised

    def _pre_warn(self, q) -> None:
        """Follow the wheels in pre-warning (none while the load is unknown)."""
        before = self.low_wheels
        if q is None:
            low = NOT_LOW
        else:
            enter = self.warn_load
            leave = enter + self.alarm.limits.hysteresis
            low = tuple((value < enter) if not was else not (value > leave)  # type: ignore[assignment]
                        for value, was in zip(q, before))
        if low == before:
            if self.entered:
                self.entered = ()
            return
        self.low_wheels = low
        self.entered = tuple(k for k in range(4) if low[k] and not before[k])
