# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The fail-safe lift-off alarm of docs/interfaces.md.

``lift_off`` is false only while fresh, valid input shows every wheel's Q above
``alarm.min_wheel_load``.  It is raised at once by a wheel at or below the limit, by the
centre of pressure leaving the support rectangle (tipping), and by unknown load state
(invalid or stale input, a filter not yet primed).  It clears only after every wheel has
been above limit + ``alarm.hysteresis`` without a break for ``alarm.clear_delay``
seconds.  The state starts raised: a monitor that has not seen the machine does not
know it is safe.

:class:`AlarmState` is the live state machine; :func:`alarm_series` computes the same
states for a whole recording at once.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from railload_ros.core.params import MachineParams

REASON_OK = "all wheels loaded"
REASON_UNKNOWN = "load unknown"
REASON_TIPPING = "centre of pressure outside the support rectangle"
REASON_RECOVERING = "recovering: waiting for the clear delay"


class Reason(IntEnum):
    """Why the alarm is in its state, as a number (the ``reason`` of ``alarm/state``).

    Ordered by severity: every code above :attr:`RECOVERING` raises the alarm at once.
    """

    CLEAR = 0        #: every wheel above the limit, alarm clear
    RECOVERING = 1   #: above the limit again, waiting for ``alarm.clear_delay``
    LIFT_OFF = 2     #: a wheel at or below ``alarm.min_wheel_load``
    TIPPING = 3      #: centre of pressure outside the support rectangle
    UNKNOWN = 4      #: invalid input or a filter not primed
    NO_INPUT = 5     #: no input for ``ingest.input_timeout`` (the watchdog)


def reason_code(limits: AlarmLimits, known: bool, q, tipping: bool, raised: bool) -> Reason:
    """The :class:`Reason` of one live sample.

    Args:
        known: the sample's load is known (valid, primed, finite).
        q: its four wheel loads [N] (ignored while unknown).
        tipping: centre of pressure outside the rectangle.
        raised: the alarm after the sample.
    """
    if not known:
        return Reason.UNKNOWN
    if tipping:
        return Reason.TIPPING
    if any(not value > limits.min_wheel_load for value in q):
        return Reason.LIFT_OFF
    return Reason.RECOVERING if raised else Reason.CLEAR


def reason_text(limits: AlarmLimits, code: Reason, q, unknown: str) -> str:
    """Why the alarm is in its state, for /diagnostics and the terminal view.

    Args:
        code: the sample's :func:`reason_code`.
        q: its four wheel loads [N] (read for a lift-off, to name the wheels).
        unknown: why the load is unknown (the text of :attr:`Reason.UNKNOWN`).
    """
    if code is Reason.UNKNOWN:
        return f"{REASON_UNKNOWN}: {unknown or 'rate filter not primed'}"
    if code is Reason.TIPPING:
        return REASON_TIPPING
    if code is Reason.LIFT_OFF:
        low = [name for name, value in zip("ABCD", q) if not value > limits.min_wheel_load]
        return "lift-off: wheel " + ", ".join(low) + " at or below the limit"
    if code is Reason.RECOVERING:
        return REASON_RECOVERING
    return REASON_OK


@dataclass(frozen=True)
class AlarmLimits:
    """Thresholds of the alarm rule."""

    min_wheel_load: float
    hysteresis: float
    clear_delay: float

    @classmethod
    def from_params(cls, params: MachineParams) -> AlarmLimits:
        """The limits of ``alarm.*``."""
        return cls(params.min_wheel_load, params.hysteresis, params.clear_delay)


def conditions(limits: AlarmLimits, min_q, tipping, known):
    """Per sample: ``bad`` raises the alarm at once, ``good`` counts towards clearing.

    Args:
        min_q: the smallest wheel load of the sample [N] (NaN when unknown).
        tipping: centre of pressure outside the rectangle.
        known: the input was valid, fresh and the filters primed.
    """
    if isinstance(min_q, np.ndarray):
        with np.errstate(invalid="ignore"):
            low = ~(min_q > limits.min_wheel_load)
            high = min_q > limits.min_wheel_load + limits.hysteresis
        bad = low | tipping | ~known
        return bad, high & ~bad
    bad = (not min_q > limits.min_wheel_load) or bool(tipping) or not known
    good = (not bad) and min_q > limits.min_wheel_load + limits.hysteresis
    return bad, good


class AlarmState:
    """Live alarm: feed each sample's conditions; ``raised`` starts True."""

    def __init__(self, limits: AlarmLimits):
        self.limits = limits
        self.raised = True
        self._good_since: float | None = None

    def reset(self) -> None:
        """Back to unknown (raised), e.g. after a restart of the input."""
        self.raised = True
        self._good_since = None

    def update(self, stamp: float, bad: bool, good: bool) -> bool:
        """Advance to ``stamp``; return whether the alarm is raised."""
        if bad:
            self.raised = True
            self._good_since = None
        elif good:
            if self._good_since is None:
                self._good_since = stamp
            if self.raised and stamp - self._good_since >= self.limits.clear_delay:
                self.raised = False
        else:
            self._good_since = None
        return self.raised


def alarm_series(limits: AlarmLimits, stamps: np.ndarray, bad: np.ndarray,
                 good: np.ndarray) -> np.ndarray:
    """Alarm state of every sample, identical to running :class:`AlarmState`.

    A sample clears the alarm when it ends an unbroken run of ``good`` samples that
    began at least ``clear_delay`` earlier; the alarm is raised at a sample when the
    latest ``bad`` sample is no earlier than the latest clearing sample.
    """
    count = len(stamps)
    index = np.arange(count)
    # Start of the run of good samples each sample belongs to.
    run_start = np.maximum.accumulate(np.where(good, 0, index + 1))
    run_start = np.minimum(run_start, count - 1) if count else run_start
    cleared = good & (stamps - stamps[run_start] >= limits.clear_delay)
    last_clear = np.maximum.accumulate(np.where(cleared, index, -1))
    last_bad = np.maximum.accumulate(np.where(bad, index, -1))
    return last_clear <= last_bad
