# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""C2-smooth prescribed motions: piecewise quintic (minimum-jerk) Hermite profiles.

A :class:`Profile` passes through knots ``(t_i, q_i, v_i, a_i)``; between two knots it
is the unique quintic that matches position, velocity and acceleration at both ends,
so position, velocity and acceleration are continuous everywhere (C2) and the
derivatives are exact (no finite differences).  Before the first knot and after the
last the value is held (the end knots must be at rest for that to stay C2; see
:meth:`Profile.from_knots`).

Rates and accelerations not given at a knot come from its neighbours (a clamped
cubic spline, or monotone slopes; :meth:`Profile.from_knots`).  An "abrupt" motion is
a short quintic ramp between two knots, never a jump: from rest to the rate v in T
seconds (zero acceleration at both ends) the rate follows a smoothstep and the
acceleration peaks at 1.5 v / T.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.interpolate import CubicSpline


@dataclass(frozen=True)
class Knot:
    """A key point of one coordinate: time [s], value, and optionally its rate and
    acceleration (None: automatic, see :meth:`Profile.from_knots`)."""

    t: float
    q: float
    v: float | None = None
    a: float | None = None


class Profile:
    """A piecewise quintic Hermite profile of one coordinate (module docstring)."""

    def __init__(self, times: np.ndarray, values: np.ndarray, rates: np.ndarray,
                 accels: np.ndarray):
        """Build from complete knot arrays (every rate given); see :meth:`from_knots`.

        Raises:
            ValueError: knot times not strictly increasing, or fewer than one knot.
        """
        times = np.asarray(times, dtype=float)
        if times.size < 1:
            raise ValueError("a profile needs at least one knot")
        if np.any(np.diff(times) <= 0.0):
            raise ValueError(f"knot times must increase strictly: {times.tolist()}")
        self.times = times
        self.values = np.asarray(values, dtype=float)
        self.rates = np.asarray(rates, dtype=float)
        self.accels = np.asarray(accels, dtype=float)
        self._coefficients = self._solve()

    @classmethod
    def from_knots(cls, knots: Sequence[Knot], *, method: str = "spline") -> Profile:
        """A profile through ``knots``, filling the rates and accelerations not given.

        The first and last knot default to rest (rate 0), so holding the end values
        outside the knot range keeps the profile C2.  A knot with a given rate gets
        acceleration 0 unless it is given too.  The free knots between two knots of
        given rate get:

        * ``spline``: the rates and accelerations of the cubic spline through them,
          clamped to the given rates at both ends; the quintic segments then are that
          spline exactly (no fourth derivative inside a segment, the smoothest motion;
          it may overshoot a key pose slightly);
        * ``monotone``: rates by the weighted harmonic mean of the neighbouring slopes
          (Fritsch-Butland; zero at a local extremum, never overshooting a key value)
          and acceleration 0.

        Raises:
            ValueError: unknown method, or knot times not strictly increasing.
        """
        if method not in ("spline", "monotone"):
            raise ValueError(f"unknown profile method {method!r}")
        times = np.array([k.t for k in knots], dtype=float)
        values = np.array([k.q for k in knots], dtype=float)
        rates = np.array([np.nan if k.v is None else k.v for k in knots], dtype=float)
        accels = np.array([np.nan if k.a is None else k.a for k in knots], dtype=float)
        if len(knots) > 1 and np.any(np.diff(times) <= 0.0):
            raise ValueError(f"knot times must increase strictly: {times.tolist()}")
        for end in (0, -1):
            if np.isnan(rates[end]):
                rates[end] = 0.0
        fixed = ~np.isnan(rates)
        accels[fixed & np.isnan(accels)] = 0.0
        anchors = np.flatnonzero(fixed)
        for begin, end in zip(anchors[:-1], anchors[1:]):
            if end - begin < 2:
                continue
            run = slice(begin, end + 1)
            if method == "spline":
                spline = CubicSpline(times[run], values[run],
                                     bc_type=((1, rates[begin]), (1, rates[end])))
                inner = slice(begin + 1, end)
                rates[inner] = spline(times[inner], 1)
                free = np.isnan(accels[inner])
                accels[inner][free] = spline(times[inner], 2)[free]
            else:
                slopes = np.diff(values) / np.diff(times)
                for i in range(begin + 1, end):
                    left, right = slopes[i - 1], slopes[i]
                    if left * right <= 0.0:
                        rates[i] = 0.0
                    else:
                        h0, h1 = times[i] - times[i - 1], times[i + 1] - times[i]
                        w0, w1 = 2.0 * h1 + h0, h1 + 2.0 * h0
                        rates[i] = (w0 + w1) / (w0 / left + w1 / right)
        accels[np.isnan(accels)] = 0.0
        return cls(times, values, rates, accels)

    def _solve(self) -> np.ndarray:
        """Coefficients c0..c5 of each segment in the normalized time s in [0, 1]."""
        span = np.diff(self.times)
        q0, q1 = self.values[:-1], self.values[1:]
        v0, v1 = self.rates[:-1] * span, self.rates[1:] * span
        a0, a1 = self.accels[:-1] * span ** 2, self.accels[1:] * span ** 2
        dq = q1 - q0
        c3 = 10.0 * dq - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1
        c4 = -15.0 * dq + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1
        c5 = 6.0 * dq - 3.0 * v0 - 3.0 * v1 - 0.5 * a0 + 0.5 * a1
        return np.stack([q0, v0, 0.5 * a0, c3, c4, c5], axis=1)

    @property
    def start(self) -> float:
        """Time of the first knot [s]."""
        return float(self.times[0])

    @property
    def end(self) -> float:
        """Time of the last knot [s]."""
        return float(self.times[-1])

    def __call__(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Value, rate and acceleration at the times ``t`` (array) [unit, /s, /s^2]."""
        t = np.asarray(t, dtype=float)
        value = np.empty_like(t)
        rate = np.zeros_like(t)
        accel = np.zeros_like(t)
        before = t <= self.times[0]
        after = t >= self.times[-1]
        value[before] = self.values[0]
        rate[before] = self.rates[0]
        accel[before] = self.accels[0]
        value[after] = self.values[-1]
        rate[after] = self.rates[-1]
        accel[after] = self.accels[-1]
        inside = ~(before | after)
        if inside.any() and len(self.times) > 1:
            ti = t[inside]
            segment = np.clip(np.searchsorted(self.times, ti, side="right") - 1, 0,
                              len(self.times) - 2)
            span = self.times[segment + 1] - self.times[segment]
            s = (ti - self.times[segment]) / span
            c = self._coefficients[segment]
            value[inside] = c[:, 0] + s * (c[:, 1] + s * (c[:, 2] + s * (
                c[:, 3] + s * (c[:, 4] + s * c[:, 5]))))
            rate[inside] = (c[:, 1] + s * (2.0 * c[:, 2] + s * (3.0 * c[:, 3] + s * (
                4.0 * c[:, 4] + s * 5.0 * c[:, 5])))) / span
            accel[inside] = (2.0 * c[:, 2] + s * (6.0 * c[:, 3] + s * (
                12.0 * c[:, 4] + s * 20.0 * c[:, 5]))) / span ** 2
        return value, rate, accel


def ramp_knots(t0: float, q0: float, t1: float, q1: float, *, accel_time: float,
               decel_time: float, start_rate: float | None = None,
               stop_rate: float | None = None) -> list[Knot]:
    """Knots of a move from rest at (t0, q0) to rest at (t1, q1).

    The rate rises from zero to ``start_rate`` in ``accel_time`` (a quintic ramp) and
    falls from ``stop_rate`` to zero in the last ``decel_time``: "abrupt" when a ramp is
    short.  Between the ramps the rate changes smoothly from one to the other (a quintic
    segment covering the rest of the way).  Without rates: a trapezoid, the one cruise
    rate that covers q1 - q0.

    Raises:
        ValueError: the ramps do not fit into t1 - t0, or only one rate is given.
    """
    duration = t1 - t0
    if accel_time <= 0.0 or decel_time <= 0.0 or accel_time + decel_time > duration + 1e-12:
        raise ValueError(f"ramps of {accel_time} s and {decel_time} s do not fit into "
                         f"{duration} s")
    if (start_rate is None) != (stop_rate is None):
        raise ValueError("give both start_rate and stop_rate, or neither")
    if start_rate is None:
        start_rate = stop_rate = (q1 - q0) / (duration - 0.5 * (accel_time + decel_time))
    knots = [Knot(t0, q0, 0.0),
             Knot(t0 + accel_time, q0 + 0.5 * start_rate * accel_time, start_rate)]
    if accel_time + decel_time < duration - 1e-12:
        knots.append(Knot(t1 - decel_time, q1 - 0.5 * stop_rate * decel_time, stop_rate))
    knots.append(Knot(t1, q1, 0.0))
    return knots
