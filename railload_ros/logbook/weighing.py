# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Live weighing as a payload system shows it: tare, the bucket now, each cycle's
payload and the shift's total.

Input: the live payload of dynamics_node (``payload``, core.payload: the mean over
``payload.window`` of the material's mass while the bucket is out of the soil, held
while it digs).  Net = reading - tare.  A cycle is one load carried and emptied: it
starts when the net rises above ``loaded_above`` and ends when it falls below
``empty_below`` (two levels, so that noise about one does not count cycles).  The
cycle's payload is the median of the net readings in between: the reading ramps up as
the 1 s mean fills after the bucket leaves the soil and down while it empties, and is
steady while it is carried, which is most of the cycle (reasoned, not measured on a
real machine; on the bundled paper cycle see docs/logbook.md).  The shift's total is
the sum of its cycles, until ``reset_shift`` (the node's service) starts a new shift.
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass

from railload_ros.logbook.events import Event


@dataclass(frozen=True)
class Totals:
    """What the cab shows [kg]: the bucket now (net, NaN unknown), the tare, the last
    cycle's payload (NaN before the first), the shift's total and its cycle count."""

    bucket: float
    tare: float
    last_cycle: float
    shift_total: float
    shift_cycles: int


class Weighing:
    """Tare, cycles and the shift's total from the live payload (module docstring).

    Args:
        loaded_above: a cycle starts when the net payload rises above this [kg].
        empty_below: it ends when the net falls below this [kg] (< loaded_above).
    """

    def __init__(self, loaded_above: float, empty_below: float):
        if not empty_below < loaded_above:
            raise ValueError(f"weighing: empty_below ({empty_below:g} kg) must be below "
                             f"loaded_above ({loaded_above:g} kg)")
        self.loaded_above = loaded_above
        self.empty_below = empty_below
        self.tare = 0.0
        self.gross = math.nan
        self.last_cycle = math.nan
        self.shift_total = 0.0
        self.shift_cycles = 0
        self._readings: list[float] | None = None
        self._cycle_start = math.nan

    @property
    def net(self) -> float:
        """The bucket now [kg] (NaN while unknown)."""
        return self.gross - self.tare

    def totals(self) -> Totals:
        """The figures the cab shows."""
        return Totals(self.net, self.tare, self.last_cycle, self.shift_total,
                      self.shift_cycles)

    def update(self, stamp: float, gross: float) -> list[Event]:
        """One payload reading [kg] at ``stamp``; a ``cycle`` event when one ends."""
        self.gross = gross
        net = self.net
        if not math.isfinite(net):
            return []
        if self._readings is None:
            if net > self.loaded_above:
                self._readings = [net]
                self._cycle_start = stamp
            return []
        if net >= self.empty_below:
            self._readings.append(net)
            return []
        payload = statistics.median(self._readings)
        self._readings = None
        self.last_cycle = payload
        self.shift_total += payload
        self.shift_cycles += 1
        return [Event("cycle", stamp, {
            "payload": payload, "start": self._cycle_start, "end": stamp,
            "shift_total": self.shift_total, "shift_cycles": self.shift_cycles,
            "tare": self.tare})]

    def take_tare(self, stamp: float) -> Event:
        """Make the reading now the tare (the bucket empty, at rest).

        Raises:
            ValueError: no reading is known yet.
        """
        if not math.isfinite(self.gross):
            raise ValueError("no payload reading yet: cannot take the tare")
        before, self.tare = self.tare, self.gross
        return Event("tare", stamp, {"tare": self.tare, "tare_before": before})

    def reset_shift(self, stamp: float) -> Event:
        """Start a new shift: its total and count back to zero."""
        event = Event("shift_reset", stamp, {"shift_total": self.shift_total,
                                             "shift_cycles": self.shift_cycles})
        self.shift_total, self.shift_cycles = 0.0, 0
        return event

    def restore(self, shift_total: float, shift_cycles: int, tare: float) -> None:
        """Go on from what a logbook recorded last (a restart keeps the shift)."""
        self.shift_total, self.shift_cycles, self.tare = shift_total, shift_cycles, tare
