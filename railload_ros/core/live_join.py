# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The live join of ingest_node: strokes samples waiting for their line pressures.

The rule is :mod:`.join`'s: each strokes sample takes, per line, the pressure reading
nearest to its stamp within ``ingest.max_pressure_age`` (a = that age), or NaN (the
line is stale).  Live, a sample waits, in order of arrival, until every line has a
reading stamped at or after it, or until a strokes sample stamped more than a later
than it arrives (no reading that could still join it is due then), or for a of wall
time, whichever comes first.  So while the pressures arrive within a of their strokes,
late or out of order, the live join equals the offline one (:func:`.join.join_nearest`).

With ``ingest.pressure_delay`` d the readings' stamps count d earlier (the rule of
:mod:`.join`), and a sample waits d longer: until a strokes sample stamped more than
a + d later arrives, or for a + d of wall time.

Stamps going back by more than a start a new epoch: of the strokes (the waiting
samples are released first, the readings ahead of the restarted clock dropped) or of
one line (its older readings dropped).  At most ``max_waiting`` samples wait; beyond
that the oldest is released with what there is.

Wall time is never read here: the caller passes ``now`` (monotonic seconds), so the
join runs in tests without DDS or a clock.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any, Callable

from railload_ros.core.join import PressureJoin
from railload_ros.core.names import PRESSURE_LINES

#: Most samples waiting for their pressures (a bound for a flood of strokes messages).
MAX_WAITING = 2000

#: Called with each released sample: (item, stamp, pressures, stale).  ``pressures``
#: is None for an item that needs none (stamp None then), else one value per line (NaN
#: if stale); ``stale`` says why lines lack a reading ('' if none do).
Release = Callable[[Any, "float | None", "tuple[float, ...] | None", str], None]


class LiveJoin:
    """Strokes samples waiting for their pressures, released in order (module docstring).

    Args:
        max_age: ``ingest.max_pressure_age`` [s] (settable: :attr:`max_age`).
        release: receives each sample when its wait ends (:data:`Release`).
        restarted: called with how far [s] the strokes stamps went back when they start
            a new epoch (after the samples of the old one are released).
        lines: the line names, for the stale reasons.
        delay: ``ingest.pressure_delay`` [s] (settable: :attr:`delay`).
    """

    def __init__(self, max_age: float, release: Release, *,
                 restarted: Callable[[float], None] | None = None,
                 lines: tuple[str, ...] = PRESSURE_LINES, max_waiting: int = MAX_WAITING,
                 delay: float = 0.0):
        self.readings = PressureJoin(len(lines), max_age)
        self.delay = delay
        self.release = release
        self.restarted = restarted
        self.lines = lines
        self.max_waiting = max_waiting
        # (stamp or None, arrival time, item) in order of arrival.
        self._waiting: deque[tuple[float | None, float, Any]] = deque()
        self._newest: float | None = None

    @property
    def max_age(self) -> float:
        """``ingest.max_pressure_age`` [s]: the join's age limit and the longest wait."""
        return self.readings.max_age

    @max_age.setter
    def max_age(self, value: float) -> None:
        self.readings.max_age = value

    @property
    def waiting(self) -> int:
        """How many samples wait for their pressures."""
        return len(self._waiting)

    def join(self, stamp: float) -> tuple[float, ...]:
        """The pressures joined now with a sample stamped ``stamp`` (NaN: none near)."""
        return self.readings.join(stamp)

    # ------------------------------------------------------------------ inputs
    def add_pressure(self, line: int, stamp: float, value: float) -> None:
        """One reading of ``line`` (its own stamp); releases the samples it completes."""
        stamp -= self.delay
        readings = self.readings
        if readings.starts_epoch(line, stamp):
            self._release_ready(force=True)   # the waiting get what there is first
            readings.restart(line)
        readings.add(line, stamp, value)
        self._release_ready()

    def add_strokes(self, item: Any, stamp: float | None, now: float, *,
                    needs_pressures: bool = True) -> None:
        """One strokes sample, which waits for its pressures (or, if not
        ``needs_pressures``, for the samples ahead of it only).

        Args:
            item: handed back to :attr:`release`.
            stamp: the sample's stamp [s] (None if unknown: it then needs none).
            now: the arrival time (monotonic) [s], from which the wait is measured.
        """
        if stamp is not None:
            newest = self._newest
            if newest is not None and stamp < newest - self.readings.max_age:
                self._new_epoch(stamp, newest)
            self._newest = stamp
        waiting = self._waiting
        waiting.append((stamp if needs_pressures else None, now, item))
        if len(waiting) > self.max_waiting:
            self._emit(waiting.popleft())
        self._release_ready(stream=stamp)

    def expire(self, now: float) -> None:
        """End the wait of the samples that arrived ``max_age`` or more before ``now``."""
        waiting = self._waiting
        if waiting:
            deadline = now - self.readings.max_age - self.delay
            while waiting and waiting[0][1] <= deadline:
                self._emit(waiting.popleft())
            self._release_ready()

    def _new_epoch(self, stamp: float, newest: float) -> None:
        """Strokes stamps went back: finish the old epoch, drop the readings ahead."""
        self._release_ready(force=True)
        self.readings.forget_after(stamp + self.readings.max_age)
        if self.restarted is not None:
            self.restarted(newest - stamp)

    # ------------------------------------------------------------------ releasing
    def _release_ready(self, *, force: bool = False, stream: float | None = None) -> None:
        """Release, in order, the samples whose pressures are complete (all if
        ``force``; also those stamped more than max_age before ``stream``)."""
        waiting = self._waiting
        readings = self.readings
        while waiting:
            stamp = waiting[0][0]
            if not (force or stamp is None or readings.ready(stamp)
                    or (stream is not None
                        and stream > stamp + readings.max_age + self.delay)):
                return
            self._emit(waiting.popleft())

    def _emit(self, entry: tuple[float | None, float, Any]) -> None:
        stamp, _, item = entry
        if stamp is None:
            self.release(item, None, None, "")
            return
        pressures = self.readings.join(stamp)
        self.release(item, stamp, pressures, self.stale_reason(stamp, pressures))

    def stale_reason(self, stamp: float, pressures) -> str:
        """Why a sample stamped ``stamp`` lacks pressures ('' if every line has a
        reading near it)."""
        readings = self.readings
        stale = []
        for index, value in enumerate(pressures):
            if value != value:
                gap = readings.gap(index, stamp)
                if gap > readings.max_age:
                    stale.append((self.lines[index], gap))
        if not stale:
            return ""
        lines = ", ".join(f"pressure/{line}" for line, _ in stale)
        gap = min(gap for _, gap in stale)
        where = ("no reading received" if math.isinf(gap)
                 else f"nearest reading {gap:.3f} s from the sample")
        return f"{lines} stale: {where} (ingest.max_pressure_age {readings.max_age:g} s)"
