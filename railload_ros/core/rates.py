# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Joint rates and accelerations from sampled angles.

Offline (non-causal): a Savitzky-Golay filter (quadratic, centred window of
``rates.offline_window`` seconds) on each stretch of uniformly sampled data, as scipy's
``savgol_filter`` with its default edge mode "interp" (:func:`quadratic_savgol`; numpy
only: importing scipy.signal takes 1-2 s, more than the whole of ``railload analyze``).

Live (causal): a least-squares quadratic through the samples of the last
``rates.causal_window`` seconds at their real stamps, evaluated at the newest sample.
The window is a fixed number of samples n = max(5, round(window / period)), the period
being the median spacing of the first five samples after each (re)start, so a 100 Hz
and a 1 kHz machine get the same filter in time (12 samples at 100 Hz for 0.12 s).  The
rate of a signal that is locally quadratic comes out without lag; the acceleration is
the fit's constant second derivative, i.e. the mean acceleration over the window, so it
lags by (n - 1)/2 samples (55 ms for 0.12 s at 100 Hz; measured in
test/core/test_rates.py).  Its noise gain, the standard deviation of the acceleration
per unit of white noise on the angle, is that of least squares,
sqrt(4 [(V^T V)^-1]_22) / T^2 for the window's Vandermonde matrix V (545 /s^2 for 12
samples at 100 Hz, 1140 /s^2 for 9): the trade of lag against noise by which the window
was chosen (docs/model.md, "Rates").  The fit restarts when a stamp does not increase
or jumps by more than ``rates.max_gap``; until n samples are in, the filter is not
primed and reports zeros (the alarm treats that as unknown).

The batch form :func:`causal_derivatives` and the live :class:`CausalDerivatives` are
the same fit (the live one through running sums) and agree to rounding (1e-11), so
``railload analyze --causal`` reproduces the nodes.
"""

from __future__ import annotations

import statistics
from collections import deque

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view


def segment_starts(stamps: np.ndarray, max_gap: float) -> np.ndarray:
    """Indices where a new stretch begins: the first sample, and every sample whose
    stamp does not increase or jumps by more than ``max_gap``."""
    steps = np.diff(stamps)
    breaks = np.flatnonzero((steps <= 0.0) | (steps > max_gap) | ~np.isfinite(steps)) + 1
    return np.concatenate(([0], breaks)).astype(np.int64)


def offline_period(stamps: np.ndarray) -> float:
    """The sampling period of one stretch for the centred filter: its median step [s]."""
    return float(np.median(np.diff(stamps)))


def offline_derivatives(stamps: np.ndarray, values: np.ndarray, *, window: float,
                        max_gap: float, periods: np.ndarray | None = None
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Rates and accelerations of ``values`` (N, k) by Savitzky-Golay, per stretch.

    Args:
        stamps: (N,) sample times [s].
        values: (N, k) sampled signals.
        window: filter window [s]; rounded to an odd number of samples >= 5.
        max_gap: a larger step between stamps starts a new stretch.
        periods: (N,) the period of each sample's stretch (:func:`offline_period` of
            the whole stretch), for a recording filtered in pieces; None: measured here.

    Returns:
        (rates, accelerations), each (N, k).
    """
    values = np.asarray(values, dtype=float)
    rates = np.zeros_like(values)
    accels = np.zeros_like(values)
    starts = list(segment_starts(stamps, max_gap)) + [len(stamps)]
    for begin, end in zip(starts[:-1], starts[1:]):
        count = end - begin
        if count < 3:
            continue
        period = (offline_period(stamps[begin:end]) if periods is None
                  else float(periods[begin]))
        length = int(round(window / period)) | 1
        length = max(5, min(length, count if count % 2 else count - 1))
        if length > count:
            rates[begin:end] = np.gradient(values[begin:end], stamps[begin:end], axis=0)
            continue
        rates[begin:end], accels[begin:end] = quadratic_savgol(values[begin:end], length,
                                                               period)
    return rates, accels


def quadratic_savgol(values: np.ndarray, length: int, delta: float
                     ) -> tuple[np.ndarray, np.ndarray]:
    """First and second derivative of ``values`` (N, k) by a quadratic Savitzky-Golay
    filter of odd ``length`` <= N samples spaced ``delta`` [s].

    Each sample's derivatives are those of the least-squares quadratic through the
    ``length`` samples centred on it; within ``length // 2`` of either end, of the one
    quadratic through the first (last) ``length`` samples, evaluated at the sample
    (scipy.signal.savgol_filter's mode "interp").

    Returns:
        (rates, accelerations), each (N, k).
    """
    half = length // 2
    offsets = np.arange(-half, half + 1, dtype=float)
    # Row m of the pseudo-inverse maps a window to its quadratic's coefficient of t^m
    # (t in samples from the window's centre).
    coefficients = np.linalg.pinv(np.vander(offsets, 3, increasing=True))
    windows = sliding_window_view(values, length, axis=0)          # (N - 2 half, k, L)
    fits = windows @ coefficients.T                                 # (..., 3): a0, a1, a2
    rates = np.empty_like(values)
    accels = np.empty_like(values)
    rates[half:len(values) - half] = fits[..., 1]
    accels[half:len(values) - half] = 2.0 * fits[..., 2]
    # The edges: the first and last window's quadratic at the offsets of their samples.
    for rows, fit, at in ((slice(0, half), fits[0], offsets[:half]),
                          (slice(len(values) - half, None), fits[-1], offsets[half + 1:])):
        rates[rows] = fit[:, 1] + 2.0 * fit[:, 2] * at[:, None]
        accels[rows] = 2.0 * fit[:, 2]
    return rates / delta, accels / delta**2


def _adjugate(s0, s1, s2, s3, s4):
    """Rows 2 and 3 of the adjugate of the normal matrix [[s0 s1 s2] [s1 s2 s3] [s2 s3 s4]]
    of a quadratic least-squares fit (moments s_m = sum offsets^m), and its determinant."""
    a10 = -(s1 * s4 - s2 * s3)
    a11 = s0 * s4 - s2 * s2
    a12 = -(s0 * s3 - s1 * s2)
    a20 = s1 * s3 - s2 * s2
    a21 = -(s0 * s3 - s2 * s1)
    a22 = s0 * s2 - s1 * s1
    det = s0 * (s2 * s4 - s3 * s3) + s1 * a10 + s2 * a20
    return a10, a11, a12, a20, a21, a22, det


#: Samples after a (re)start whose spacing fixes the window's length in samples.
PERIOD_SAMPLES = 5
#: Fewest samples in a window.
MIN_WINDOW = 5


def causal_period(first_stamps) -> float:
    """The sampling period of one stretch for the causal filter: the median spacing of
    ``first_stamps`` (its first :data:`PERIOD_SAMPLES` stamps; plain floats, so that
    the batch and the live path get the same number) [s]."""
    stamps = [float(t) for t in first_stamps]
    return statistics.median(b - a for a, b in zip(stamps[:-1], stamps[1:]))


def window_samples(first_stamps, window: float, period: float | None = None) -> int:
    """Samples per window: ``window`` [s] over :func:`causal_period` of ``first_stamps``
    (or over ``period`` if given)."""
    period = causal_period(first_stamps) if period is None else period
    return max(MIN_WINDOW, int(round(window / period)))


def causal_derivatives(stamps: np.ndarray, values: np.ndarray, *, window: float,
                       max_gap: float, periods: np.ndarray | None = None
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Batch form of :class:`CausalDerivatives` (same results, vectorized).

    Args:
        window: length of the fit window [s].
        periods: (N,) the period of each sample's stretch (:func:`causal_period` of
            its first stamps), for a recording filtered in pieces; None: measured here.

    Returns:
        (rates (N, k), accelerations (N, k), primed (N,) bool).
    """
    window_s = window
    values = np.asarray(values, dtype=float)
    count = len(stamps)
    rates = np.zeros_like(values)
    accels = np.zeros_like(values)
    primed = np.zeros(count, dtype=bool)
    starts = list(segment_starts(stamps, max_gap)) + [count]
    for begin, end in zip(starts[:-1], starts[1:]):
        if end - begin < PERIOD_SAMPLES:
            continue
        window = window_samples(stamps[begin:begin + PERIOD_SAMPLES], window_s,
                                None if periods is None else float(periods[begin]))
        if end - begin < window:
            continue
        times = sliding_window_view(stamps[begin:end], window)
        offsets = times - times[:, -1:]
        powers = [np.ones_like(offsets), offsets]
        for _ in range(3):
            powers.append(powers[-1] * offsets)
        # Same summation order as the live loop (left to right).
        sums = [np.cumsum(power, axis=1)[:, -1] for power in powers]
        sums[0] = np.full(len(offsets), float(window))
        a10, a11, a12, a20, a21, a22, det = _adjugate(*(s[:, None] for s in sums))
        inv = 1.0 / det
        w1 = (a10 + a11 * offsets + a12 * offsets * offsets) * inv
        w2 = 2.0 * (a20 + a21 * offsets + a22 * offsets * offsets) * inv
        windows = sliding_window_view(values[begin:end], window, axis=0)  # (M, k, n)
        deltas = windows - windows[:, :, -1:]
        rows = slice(begin + window - 1, end)
        rates[rows] = np.einsum("mkn,mn->mk", deltas, w1)
        accels[rows] = np.einsum("mkn,mn->mk", deltas, w2)
        primed[rows] = True
    return rates, accels, primed


class CausalDerivatives:
    """Live quadratic-fit rates and accelerations of k signals (module docstring).

    The same least-squares fit as :func:`causal_derivatives`, kept as running sums so
    that a sample costs the same at 1 kHz (a 90-sample window) as at 100 Hz: the sums
    of u^m (m = 0..4) and of u^m z_j (m = 0..2) over the window, with u = t - t_ref and
    z = value - value_ref measured from a reference sample, are updated by the sample
    that enters and the one that leaves; the moments about the newest stamp follow by
    the binomial theorem (tau = u - c: sum tau^m = sum_i C(m, i) (-c)^(m-i) sum u^i).
    Every ``samples`` updates the reference moves to the oldest sample in the window
    and the sums are recomputed, so rounding cannot accumulate and u stays below two
    windows (the binomial shift then loses less than two digits).  The fit does not
    depend on the references: subtracting a constant from a signal changes only the
    fit's constant term.
    """

    def __init__(self, size: int, *, window: float, max_gap: float):
        self.size = size
        self.window = window          # [s]
        self.max_gap = max_gap
        self.reset()

    def reset(self) -> None:
        """Forget the history (a restart: not primed until the window is full again)."""
        self._stamps: deque[float] = deque()
        self._values: deque[tuple[float, ...]] = deque()
        self.samples: int | None = None     # window length in samples, once known
        self._sums: list[float] | None = None   # sum u^0..u^4, then u^0..u^2 z_j per j
        self._since_rebase = 0

    @property
    def primed(self) -> bool:
        """Whether the window is full."""
        return self.samples is not None and len(self._stamps) == self.samples

    def _rebase(self) -> None:
        """Move the reference to the oldest sample and recompute the sums."""
        self._t_ref = t_ref = self._stamps[0]
        self._y_ref = y_ref = self._values[0]
        sums = [0.0] * (5 + 3 * self.size)
        for stamp, values in zip(self._stamps, self._values):
            self._add(sums, stamp - t_ref, values, y_ref, 1.0)
        self._sums = sums
        self._since_rebase = 0

    def _add(self, sums: list[float], u: float, values, y_ref, sign: float) -> None:
        """Add (sign 1) or remove (sign -1) one sample's terms."""
        u2 = u * u
        sums[0] += sign
        sums[1] += sign * u
        sums[2] += sign * u2
        sums[3] += sign * u2 * u
        sums[4] += sign * u2 * u2
        k = 5
        for value, ref in zip(values, y_ref):
            z = sign * (value - ref)
            sums[k] += z
            sums[k + 1] += z * u
            sums[k + 2] += z * u2
            k += 3

    def update(self, stamp: float, values) -> tuple[tuple[float, ...], tuple[float, ...], bool]:
        """Add one sample; return (rates, accelerations, primed).

        A stamp that does not increase, or a gap above ``max_gap``, restarts the fit
        with this sample (no rate is differenced across a jump).
        """
        stamps = self._stamps
        if stamps:
            step = stamp - stamps[-1]
            if not step > 0.0 or step > self.max_gap:
                self.reset()
                stamps = self._stamps
        values = tuple(values)
        stamps.append(stamp)
        self._values.append(values)
        count = self.samples
        if count is None and len(stamps) == PERIOD_SAMPLES:
            count = self.samples = window_samples(stamps, self.window)
        if count is None or len(stamps) < count:
            zeros = (0.0,) * self.size
            return zeros, zeros, False
        sums = self._sums
        if len(stamps) > count:
            old_stamp = stamps.popleft()
            old_values = self._values.popleft()
        else:
            old_stamp = None
        self._since_rebase += 1
        if sums is None or self._since_rebase >= count:
            self._rebase()
            sums = self._sums
        else:
            if old_stamp is not None:
                self._add(sums, old_stamp - self._t_ref, old_values, self._y_ref, -1.0)
            self._add(sums, stamp - self._t_ref, values, self._y_ref, 1.0)
        # Moments about the newest stamp (tau = u - c).
        c = stamp - self._t_ref
        p0, p1, p2, p3, p4 = sums[0:5]  # type: ignore[index]
        c2 = c * c
        s1 = p1 - c * p0
        s2 = p2 - 2.0 * c * p1 + c2 * p0
        s3 = p3 - 3.0 * c * p2 + 3.0 * c2 * p1 - c2 * c * p0
        s4 = p4 - 4.0 * c * p3 + 6.0 * c2 * p2 - 4.0 * c2 * c * p1 + c2 * c2 * p0
        a10, a11, a12, a20, a21, a22, det = _adjugate(float(count), s1, s2, s3, s4)
        inv = 1.0 / det
        rates = []
        accels = []
        for k in range(5, 5 + 3 * self.size, 3):
            q0, q1, q2 = sums[k], sums[k + 1], sums[k + 2]  # type: ignore[index]
            n1 = q1 - c * q0
            n2 = q2 - 2.0 * c * q1 + c2 * q0
            rates.append((a10 * q0 + a11 * n1 + a12 * n2) * inv)
            accels.append(2.0 * (a20 * q0 + a21 * n1 + a22 * n2) * inv)
        return tuple(rates), tuple(accels), True
