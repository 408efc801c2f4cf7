# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The state behind the lift-off alarm: utilisation and the forecast time to lift-off.

Utilisation.  A rail rated-capacity indicator shows how much of its limit a machine
uses (its "duty %").  Here the limit is the unloading a wheel can take: from the
nominal wheel load Q_n (a quarter of the machine's weight, the load of every wheel of
the machine at rest with the manipulator centred) down to the alarm limit Q_lim
(``alarm.min_wheel_load``).  The utilisation of wheel k is

    u_k = (Q_n - Q_k) / (Q_n - Q_lim),  clipped below at 0,

so 0 = loaded at least as much as at rest, 1 = at the alarm limit, above 1 = past it.
The machine's utilisation is that of its most unloaded wheel, max_k u_k.

Time to lift-off.  The lift-off margin of wheel k is m_k = Q_k - Q_lim [N] (the alarm
fires at m_k <= 0).  Its trend is the slope of a least-squares straight line through
the samples of the last ``alarm.trend_window`` seconds (a straight line, not the
quadratic of core.rates: the end-point slope of a quadratic fit has several times the
noise, and on the safe bundled cycle it predicted lift-offs that never came).  A wheel
whose margin falls (slope s_k < 0) reaches the limit, if the trend holds, after
m_k / -s_k seconds; the time to lift-off is the smallest of the four, 0 while a wheel is
at or below the limit.  It is reported only within ``alarm.forecast_horizon``; beyond
it, or while no margin falls, it is +inf, and NaN while the load is unknown or the
window not yet full.  A forecast within the horizon is the forecast WARN.

Per wheel, not the smallest margin: on the bundled paper cycle the wheel that lifts is
not the least loaded one until 0.5 s before it lifts (the smallest margin still rises
then), while its own margin has been falling at 80 kN/s for 0.7 s.

The window restarts (and the forecast is NaN until it is full again) on unknown load,
on a stamp that does not increase, and on a gap longer than ``rates.max_gap``; its
length in samples is fixed after each restart as core.rates fixes the rate filter's.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

from railload_ros.core.params import MachineParams
from railload_ros.core.rates import PERIOD_SAMPLES, window_samples


def utilisation(params: MachineParams, q) -> tuple[float, ...]:
    """Utilisation of each wheel (module docstring) for the wheel loads ``q`` [N]."""
    nominal = params.nominal_wheel_load
    span = nominal - params.min_wheel_load
    return tuple(max(0.0, (nominal - value) / span) if value == value else math.nan
                 for value in q)


def wheel_at_risk(q) -> int:
    """Index (0..3 = A..D) of the least loaded wheel; -1 while a load is unknown."""
    if not all(value == value for value in q):
        return -1
    return min(range(len(q)), key=lambda k: q[k])


@dataclass(frozen=True)
class Forecast:
    """The forecast of one sample."""

    slopes: tuple[float, ...]  #: trend of each wheel's margin [N/s] (NaN: not primed)
    time_to_lift_off: float    #: [s]; +inf beyond the horizon, NaN while unknown
    warn: bool                 #: a lift-off forecast within the horizon


UNKNOWN = Forecast((math.nan,) * 4, math.nan, False)


class LiftOffForecast:
    """Live time to lift-off from the trend of the four wheels' margins."""

    def __init__(self, params: MachineParams):
        self.configure(params)

    def configure(self, params: MachineParams) -> None:
        """Take (new) parameters; the window restarts."""
        self.limit = params.min_wheel_load
        self.window = params.trend_window
        self.horizon = params.forecast_horizon
        self.max_gap = params.max_gap
        self.reset()

    def reset(self) -> None:
        """Forget the window (not primed until it is full again)."""
        self._first: list[tuple[float, list[float]]] = []
        self._size = 0                     # window length in samples, once known
        self._window: deque[tuple[float, list[float]]] = deque()
        self._sums = _Sums()
        self._since_rebase = 0
        self._last = -math.inf

    @property
    def primed(self) -> bool:
        """Whether the window is full."""
        return self._size > 0 and len(self._window) == self._size

    def update(self, stamp: float, q) -> Forecast:
        """Add one sample (its four wheel loads [N], NaN while unknown)."""
        if not all(value == value for value in q):
            self.reset()
            return UNKNOWN
        if not stamp > self._last or stamp - self._last > self.max_gap:
            self.reset()
        self._last = stamp
        margins = [value - self.limit for value in q]
        if not self._size:
            self._first.append((stamp, margins))
            if len(self._first) < PERIOD_SAMPLES:
                return UNKNOWN
            self._size = window_samples([t for t, _ in self._first], self.window)
            for sample in self._first:
                self._window.append(sample)
            self._rebase()
        else:
            self._window.append((stamp, margins))
            self._sums.add(stamp - self._origin, margins, 1.0)
            if len(self._window) > self._size:
                old_stamp, old_margins = self._window.popleft()
                self._sums.add(old_stamp - self._origin, old_margins, -1.0)
            self._since_rebase += 1
            if self._since_rebase >= self._size:
                self._rebase()
        if not self.primed:
            return UNKNOWN
        slopes = self._sums.slopes()
        soonest = self.time_to_lift_off(margins, slopes)
        return Forecast(slopes, soonest, soonest <= self.horizon)

    def _rebase(self) -> None:
        """Recompute the sums about the oldest stamp, so that rounding cannot pile up."""
        self._origin = self._window[0][0]
        self._sums = _Sums()
        for stamp, margins in self._window:
            self._sums.add(stamp - self._origin, margins, 1.0)
        self._since_rebase = 0

    def time_to_lift_off(self, margins, slopes) -> float:
        """The smallest m_k / -s_k over the falling margins, within the horizon [s]."""
        if any(not margin > 0.0 for margin in margins):
            return 0.0
        soonest = min((margin / -slope for margin, slope in zip(margins, slopes)
                       if slope < 0.0), default=math.inf)
        return soonest if soonest <= self.horizon else math.inf


class _Sums:
    """Running sums of a least-squares line through (u, y_j): n, sum u, sum u^2, and
    sum y_j, sum u y_j for each of the four margins."""

    def __init__(self):
        self.n = self.u = self.uu = 0.0
        self.y = [0.0] * 4
        self.uy = [0.0] * 4

    def add(self, u: float, values, sign: float) -> None:
        """Add (sign 1) or remove (sign -1) one sample."""
        self.n += sign
        self.u += sign * u
        self.uu += sign * u * u
        for j, value in enumerate(values):
            self.y[j] += sign * value
            self.uy[j] += sign * u * value

    def slopes(self) -> tuple[float, ...]:
        """The four slopes (n sum u y - sum u sum y) / (n sum u^2 - (sum u)^2)."""
        spread = self.n * self.uu - self.u * self.u
        return tuple((self.n * uy - self.u * y) / spread for y, uy in zip(self.y, self.uy))
