# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Joining each strokes sample with the line pressures (one topic per transducer).

Rule (live and offline alike): for every line, the pressure reading whose header stamp
less ``ingest.pressure_delay`` is nearest to the strokes stamp, if it is no further than
``ingest.max_pressure_age`` from it (a tie goes to the earlier reading); otherwise the
line is stale (NaN), and the sample's load is unknown.  The delay is how much the
readings lag the strokes (the transducers' lag and skew, the bus; identified by
``railload calibrate``, :mod:`railload_ros.calibration.pressure_delay`): a reading
stamped t describes the machine at t less the delay.  Live, a strokes sample waits until
every line has a reading stamped at or after it (or until the caller gives up waiting),
so that the nearest reading is known and the live join equals the offline one.
"""

from __future__ import annotations

import bisect
import math

import numpy as np


def join_nearest(stroke_stamps: np.ndarray, line_stamps: np.ndarray,
                 line_values: np.ndarray, max_age: float) -> np.ndarray:
    """For each strokes stamp, the nearest reading of one line within ``max_age``.

    Args:
        stroke_stamps: (N,) [s].
        line_stamps, line_values: (M,) readings of one line, in any order.
        max_age: largest allowed |stamp difference| [s].

    Returns:
        (N,) values, NaN where no reading is near enough.
    """
    stroke_stamps = np.asarray(stroke_stamps, dtype=float)
    out = np.full(len(stroke_stamps), np.nan)
    if len(line_stamps) == 0:
        return out
    order = np.argsort(line_stamps, kind="stable")
    stamps = np.asarray(line_stamps, dtype=float)[order]
    values = np.asarray(line_values, dtype=float)[order]
    after = np.searchsorted(stamps, stroke_stamps, side="left")
    before = np.clip(after - 1, 0, len(stamps) - 1)
    after_c = np.clip(after, 0, len(stamps) - 1)
    gap_before = np.where(after > 0, stroke_stamps - stamps[before], np.inf)
    gap_after = np.where(after < len(stamps), stamps[after_c] - stroke_stamps, np.inf)
    take_after = gap_after < gap_before
    gap = np.where(take_after, gap_after, gap_before)
    chosen = np.where(take_after, after_c, before)
    near = gap <= max_age
    out[near] = values[chosen[near]]
    return out


def joined_later(stamps: np.ndarray, pressures: np.ndarray, delay: float,
                 max_age: float) -> np.ndarray:
    """Pressures read with the strokes (one row per strokes stamp, as a synthesized run
    holds them) joined by the rule above with ``delay``: per stamp, the row whose stamp
    less ``delay`` is nearest it within ``max_age`` (NaN if none).

    Returns:
        (N, k) a new array.
    """
    pressures = np.asarray(pressures, dtype=float)
    if delay == 0.0:
        return pressures.copy()
    stamps = np.asarray(stamps, dtype=float)
    return np.column_stack([join_nearest(stamps, stamps - delay, pressures[:, column],
                                         max_age) for column in range(pressures.shape[1])])


class PressureJoin:
    """Live counterpart of :func:`join_nearest` for several lines: the readings so far.

    :class:`~railload_ros.core.live_join.LiveJoin` holds the strokes samples waiting
    for them and restarts a line whose clock goes back (:meth:`starts_epoch`).
    """

    def __init__(self, lines: int, max_age: float, *, keep: int = 256):
        self.max_age = max_age
        self.keep = keep
        self._stamps: list[list[float]] = [[] for _ in range(lines)]
        self._values: list[list[float]] = [[] for _ in range(lines)]

    def add(self, line: int, stamp: float, value: float) -> None:
        """Store one reading (kept sorted by stamp; the oldest beyond ``keep`` dropped)."""
        stamps, values = self._stamps[line], self._values[line]
        if not stamps or stamp >= stamps[-1]:
            stamps.append(stamp)
            values.append(value)
        else:
            at = bisect.bisect_right(stamps, stamp)
            stamps.insert(at, stamp)
            values.insert(at, value)
        if len(stamps) > self.keep:
            del stamps[0]
            del values[0]

    def ready(self, stamp: float) -> bool:
        """Whether every line has a reading stamped at or after ``stamp``."""
        return all(stamps and stamps[-1] >= stamp for stamps in self._stamps)

    def join(self, stamp: float) -> tuple[float, ...]:
        """The nearest reading of every line within ``max_age`` (NaN if none)."""
        out = []
        for stamps, values in zip(self._stamps, self._values):
            after = bisect.bisect_left(stamps, stamp)
            gap_before = stamp - stamps[after - 1] if after > 0 else math.inf
            gap_after = stamps[after] - stamp if after < len(stamps) else math.inf
            if gap_after < gap_before:
                gap, value = gap_after, values[after] if after < len(stamps) else math.nan
            else:
                gap, value = gap_before, values[after - 1] if after > 0 else math.nan
            out.append(value if gap <= self.max_age else math.nan)
        return tuple(out)

    def gap(self, line: int, stamp: float) -> float:
        """Distance from ``stamp`` to the nearest reading of ``line`` [s] (inf: none)."""
        stamps = self._stamps[line]
        at = bisect.bisect_left(stamps, stamp)
        before = stamp - stamps[at - 1] if at > 0 else math.inf
        after = stamps[at] - stamp if at < len(stamps) else math.inf
        return min(before, after)

    def starts_epoch(self, line: int, stamp: float) -> bool:
        """Whether a reading stamped ``stamp`` is more than ``max_age`` before the newest
        of ``line`` (its clock went back: a looping bag, a restarted clock)."""
        stamps = self._stamps[line]
        return bool(stamps) and stamp < stamps[-1] - self.max_age

    def restart(self, line: int) -> None:
        """Drop every reading of ``line`` (kept after its clock went back, the old
        readings would stay the newest and push every new one out of the buffer)."""
        self._stamps[line].clear()
        self._values[line].clear()

    def forget_after(self, stamp: float) -> None:
        """Drop every reading stamped after ``stamp``."""
        for stamps, values in zip(self._stamps, self._values):
            if stamps and stamps[-1] > stamp:
                at = bisect.bisect_right(stamps, stamp)
                del stamps[at:]
                del values[at:]

    def newest_age(self, stamp: float) -> list[float]:
        """Per line, how far the newest reading is behind ``stamp`` [s] (inf if none)."""
        return [stamp - stamps[-1] if stamps else math.inf for stamps in self._stamps]
