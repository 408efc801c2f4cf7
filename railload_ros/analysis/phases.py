# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Phases of the manipulation task from the joint states (for shading the figures).

The paper's task (section 3): digging (capture) in the digging plane, the lift out of
the channel, the swing out to the unloading plane, unloading, the swing back to a new
digging position.  Each sample gets one of :data:`PHASES` by these rules, applied to
the swing angle theta2 and the cutting edge smoothed over ``smoothing`` seconds:

* the digging plane theta_d is theta2 where the cutting edge is lowest; the unloading
  side is where theta2 goes farthest from it;
* swinging: |dtheta2/dt| above ``swing_fraction`` of its 99th percentile (and above
  ``min_swing_rate``); towards the unloading side = ``swing_out``, towards the digging
  plane = ``swing_back``; a swing that starts with the edge still below
  ``ground_height`` stays ``digging`` until the edge is out;
* not swinging, more than half-way to the unloading side (if theta2 goes at least
  ``min_swing_span`` from the digging plane at all): ``unload``;
* not swinging, near the digging plane: ``digging`` while the edge is below
  ``ground_height`` (default 0: the top-of-rail plane), ``lift`` while it rises
  (faster than ``lift_speed``) after digging; otherwise the phase goes on as before;
* stretches shorter than ``min_duration`` join the phase before them.

Faster recordings are thinned to about ``PHASE_RATE`` first (the phases last seconds);
every sample then gets the label of the thinned sample at or before it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from railload_ros.core.rates import offline_derivatives

#: Phase names, in the order of the task; a label is an index into this tuple.
PHASES: tuple[str, ...] = ("digging", "lift", "swing_out", "unload", "swing_back")
DIGGING, LIFT, SWING_OUT, UNLOAD, SWING_BACK = range(len(PHASES))
#: Label of samples without joint states (no valid sample at all).
NO_PHASE = -1
#: Rate [Hz] the rules are applied at.
PHASE_RATE = 100.0


class PhaseInterval(NamedTuple):
    """One stretch of a phase."""

    phase: str
    start: float
    """[s] from the first sample."""
    end: float
    """[s], the start of the next stretch (or the last sample)."""


@dataclass
class Phases:
    """The task's phases, per sample and as intervals."""

    labels: np.ndarray
    """(N,) index into :data:`PHASES` (``NO_PHASE`` if unknown)."""
    intervals: list[PhaseInterval]
    dig_angle: float
    """theta2 of the digging plane [rad]."""
    unload_angle: float
    """theta2 farthest from it [rad]."""

    def mask(self, *names: str) -> np.ndarray:
        """Samples in any of the named phases."""
        wanted = [PHASES.index(name) for name in names]
        return np.isin(self.labels, wanted)


def detect_phases(t: np.ndarray, theta: np.ndarray, edge: np.ndarray, *,
                  ground_height: float = 0.0, smoothing: float = 0.3,
                  swing_fraction: float = 0.1, min_swing_rate: float = 0.02,
                  lift_speed: float = 0.15, min_duration: float = 0.3,
                  min_swing_span: float = 0.087) -> Phases:
    """Label every sample with a phase of the task (module docstring).

    Args:
        t: (N,) time [s], increasing.
        theta: (N, 4) theta2..theta5 [rad], NaN where unknown.
        edge: (N, 3) cutting edge in track_center [m], NaN where unknown.
        ground_height: the edge below this height [m] is digging.
        smoothing: window of the rate filter used here [s].
        swing_fraction, min_swing_rate: what counts as swinging [-, rad/s].
        lift_speed: the edge rising faster than this [m/s] after digging is the lift.
        min_duration: shorter stretches are merged into the one before [s].
        min_swing_span: a smaller range of theta2 has no unloading plane [rad].

    Returns:
        :class:`Phases`.
    """
    t_all = np.asarray(t, dtype=float)
    known_all = np.isfinite(theta[:, 0]) & np.isfinite(edge[:, 2])
    if len(t_all) == 0 or known_all.sum() < 3:
        return Phases(np.full(len(t_all), NO_PHASE), [], float("nan"), float("nan"))
    period_all = float(np.median(np.diff(t_all))) if len(t_all) > 1 else 1.0
    stride = max(1, int(1.0 / (PHASE_RATE * period_all))) if period_all > 0 else 1
    if known_all[::stride].sum() < 3:
        stride = 1
    t, theta, edge, known = t_all[::stride], theta[::stride], edge[::stride], known_all[::stride]
    count = len(t)
    swing = _filled(t, theta[:, 0], known)
    height = _filled(t, edge[:, 2], known)
    gap = max(float(np.max(np.diff(t))) if count > 1 else 1.0, 1e-9) * 1.01
    period = float(np.median(np.diff(t))) if count > 1 else 1.0
    window = max(smoothing, 5.5 * period)
    rates, _ = offline_derivatives(t, np.column_stack([swing, height]), window=window,
                                   max_gap=gap)
    swing_rate, height_rate = rates[:, 0], rates[:, 1]

    dig_angle = float(swing[np.argmin(np.where(known, height, np.inf))])
    away = swing - dig_angle
    unload_angle = float(swing[np.argmax(np.abs(away))])
    span = unload_angle - dig_angle
    side = np.sign(span) if span != 0.0 else 1.0
    threshold = max(min_swing_rate,
                    swing_fraction * float(np.percentile(np.abs(swing_rate), 99)))
    swinging = np.abs(swing_rate) > threshold
    outward = swinging & (np.sign(swing_rate) == side)
    backward = swinging & ~outward
    if abs(span) >= min_swing_span:
        far = np.abs(away) > 0.5 * abs(span)
    else:
        far = np.zeros(count, dtype=bool)
    below = height < ground_height
    rising = height_rate > lift_speed

    labels = []
    state = DIGGING
    for out, back, unload, dig, up in zip(outward.tolist(), backward.tolist(), far.tolist(),
                                          below.tolist(), rising.tolist()):
        if out:
            state = DIGGING if (dig and state == DIGGING) else SWING_OUT
        elif back:
            state = SWING_BACK
        elif unload:
            state = UNLOAD
        elif dig:
            state = DIGGING
        elif state == DIGGING and up:
            state = LIFT
        labels.append(state)
    labels = _merge_short(t, np.array(labels, dtype=np.int64), min_duration)
    if stride > 1:
        labels = labels[np.clip(np.searchsorted(t, t_all, side="right") - 1, 0, count - 1)]
    return Phases(labels, _intervals(t_all, labels), dig_angle, unload_angle)


def _filled(t: np.ndarray, values: np.ndarray, known: np.ndarray) -> np.ndarray:
    """Unknown samples linearly interpolated from the known ones."""
    return np.interp(t, t[known], values[known])


def _merge_short(t: np.ndarray, labels: np.ndarray, min_duration: float) -> np.ndarray:
    """Stretches shorter than ``min_duration`` take the label of the stretch before."""
    labels = labels.copy()
    starts = np.flatnonzero(np.diff(labels, prepend=labels[0] - 1))
    ends = np.append(starts[1:], len(labels))
    for begin, end in zip(starts[1:], ends[1:]):
        last = min(end, len(t) - 1)
        if t[last] - t[begin] < min_duration:
            labels[begin:end] = labels[begin - 1]
    return labels


def _intervals(t: np.ndarray, labels: np.ndarray) -> list[PhaseInterval]:
    starts = np.flatnonzero(np.diff(labels, prepend=labels[0] - 1))
    out = []
    for number, begin in enumerate(starts):
        end = starts[number + 1] if number + 1 < len(starts) else len(t) - 1
        if labels[begin] != NO_PHASE:
            out.append(PhaseInterval(PHASES[labels[begin]], float(t[begin]), float(t[end])))
    return out
