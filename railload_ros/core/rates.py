"""Joint rates and accelerations from sampled angles.

Offline (non-causal): scipy's Savitzky-Golay filter (quadratic, centred window of
``rates.offline_window`` seconds) on each stretch of uniformly sampled data.

Live (causal): a least-squares quadratic through the samples of the last
``rates.causal_window`` seconds at their real stamps, evaluated at the newest sample.
The window is a fixed number of samples n = max(5, round(window / period)), the period
being the median spacing of the first five samples after each (re)start, so a 100 Hz
and a 1 kHz machine get the same filter in time (9 samples at 100 Hz for 0.09 s).  The rate of a signal
that is locally quadratic comes out without lag; the acceleration is the fit's
constant second derivative, i.e. the mean acceleration over the window, so it lags
by about (n - 1)/2 samples (40 ms for 0.09 s at 100 Hz; measured in
test/core/test_rates.py).  The fit restarts when a stamp does not increase or jumps
by more than ``rates.max_gap``; until n samples are in, the filter is not primed and
reports zeros (the alarm treats that as unknown).

The batch form :func:`causal_derivatives` and the live :class:`CausalDerivatives` are
the same arithmetic, so ``railload analyze --causal`` reproduces the nodes.
"""

from __future__ import annotations

import statistics

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from scipy.signal import savgol_filter


def segment_starts(stamps: np.ndarray, max_gap: float) -> np.ndarray:
    """Indices where a new stretch begins: the first sample, and every sample whose
    stamp does not increase or jumps by more than ``max_gap``."""
    steps = np.diff(stamps)
    breaks = np.flatnonzero((steps <= 0.0) | (steps > max_gap) | ~np.isfinite(steps)) + 1
    return np.concatenate(([0], breaks)).astype(np.int64)


def offline_derivatives(stamps: np.ndarray, values: np.ndarray, *, window: float,
                        max_gap: float) -> tuple[np.ndarray, np.ndarray]:
    """Rates and accelerations of ``values`` (N, k) by Savitzky-Golay, per stretch.

    Args:
        stamps: (N,) sample times [s].
        values: (N, k) sampled signals.
        window: filter window [s]; rounded to an odd number of samples >= 5.
        max_gap: a larger step between stamps starts a new stretch.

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
        period = float(np.median(np.diff(stamps[begin:end])))
        length = int(round(window / period)) | 1
        length = max(5, min(length, count if count % 2 else count - 1))
        if length > count:
            rates[begin:end] = np.gradient(values[begin:end], stamps[begin:end], axis=0)
            continue
        chunk = values[begin:end]
        rates[begin:end] = savgol_filter(chunk, length, 2, deriv=1, delta=period, axis=0)
        accels[begin:end] = savgol_filter(chunk, length, 2, deriv=2, delta=period, axis=0)
    return rates, accels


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


def window_samples(first_stamps, window: float) -> int:
    """Samples per window: ``window`` [s] over the median spacing of ``first_stamps``
    (the first :data:`PERIOD_SAMPLES` stamps of a stretch; plain floats, so that the
    batch and the live path get the same number)."""
    stamps = [float(t) for t in first_stamps]
    period = statistics.median(b - a for a, b in zip(stamps[:-1], stamps[1:]))
    return max(MIN_WINDOW, int(round(window / period)))


def causal_derivatives(stamps: np.ndarray, values: np.ndarray, *, window: float,
                       max_gap: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Batch form of :class:`CausalDerivatives` (same results, vectorized).

    Args:
        window: length of the fit window [s].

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
        window = window_samples(stamps[begin:begin + PERIOD_SAMPLES], window_s)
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
    """Live quadratic-fit rates and accelerations of k signals (module docstring)."""

    def __init__(self, size: int, *, window: float, max_gap: float):
        self.size = size
        self.window = window          # [s]
        self.max_gap = max_gap
        self.reset()

    def reset(self) -> None:
        """Forget the history (a restart: not primed until the window is full again)."""
        self._stamps: list[float] = []
        self._values: list[tuple[float, ...]] = []
        self.samples: int | None = None     # window length in samples, once known

    @property
    def primed(self) -> bool:
        """Whether the window is full."""
        return self.samples is not None and len(self._stamps) == self.samples

    def update(self, stamp: float, values) -> tuple[tuple[float, ...], tuple[float, ...], bool]:
        """Add one sample; return (rates, accelerations, primed).

        A stamp that does not increase, or a gap above ``max_gap``, restarts the fit
        with this sample (no rate is differenced across a jump).
        """
        if self._stamps:
            step = stamp - self._stamps[-1]
            if not step > 0.0 or step > self.max_gap:
                self.reset()
        self._stamps.append(stamp)
        self._values.append(tuple(values))
        if self.samples is None and len(self._stamps) == PERIOD_SAMPLES:
            self.samples = window_samples(self._stamps, self.window)
        count = self.samples
        if count is not None and len(self._stamps) > count:
            del self._stamps[0]
            del self._values[0]
        if count is None or len(self._stamps) < count:
            zeros = (0.0,) * self.size
            return zeros, zeros, False
        offsets = [t - stamp for t in self._stamps]
        s1 = s2 = s3 = s4 = 0.0
        for tau in offsets:
            s1 += tau
            tau2 = tau * tau
            s2 += tau2
            s3 += tau2 * tau
            s4 += tau2 * tau2
        a10, a11, a12, a20, a21, a22, det = _adjugate(float(count), s1, s2, s3, s4)
        inv = 1.0 / det
        weights = [((a10 + a11 * tau + a12 * tau * tau) * inv,
                    2.0 * (a20 + a21 * tau + a22 * tau * tau) * inv) for tau in offsets]
        newest = self._values[-1]
        rates = []
        accels = []
        for j in range(self.size):
            latest = newest[j]
            rate = accel = 0.0
            for (w1, w2), sample in zip(weights, self._values):
                delta = sample[j] - latest
                rate += w1 * delta
                accel += w2 * delta
            rates.append(rate)
            accels.append(accel)
        return tuple(rates), tuple(accels), True
