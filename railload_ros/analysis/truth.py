# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The analysis held against a synthesized bag's ground truth.

Bags made by the cycle synthesizer carry ``truth/digging_force`` (W),
``truth/load/total`` (F_I, M_I) and ``truth/joint_states``.  :func:`compare` matches
each truth message to the strokes sample with the same stamp (nearest within half a
sample period) and gives, for W, F_I and M_I, the RMS of the vector error over the
samples where both are known, and that as a fraction of the truth's peak magnitude.
The truth's lift-off intervals come from the core's wheel split and alarm rule run on
``truth/load/total`` (the same rule as the analysis, with the truth always known), so
the two sets of intervals can be compared start to start and end to end.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from railload_ros.core import alarm as alarm_rule
from railload_ros.core.join import join_nearest
from railload_ros.core.params import MachineParams
from railload_ros.core.wheel_split import wheel_loads
from railload_ros.core.math_namespace import NUMPY

from .bag_analysis import Analysis
from .summary import alarm_intervals, Interval


@dataclass
class VectorError:
    """Error of one estimated vector series against the truth."""

    rms: float
    """RMS over samples of |estimate - truth| [N or N*m]."""
    peak: float
    """Largest |truth| [N or N*m]."""
    samples: int

    @property
    def relative(self) -> float:
        """rms / peak."""
        return self.rms / self.peak if self.peak > 0 else math.nan


@dataclass
class TruthComparison:
    """:func:`compare`'s result."""

    digging_force: VectorError
    force: VectorError
    moment: VectorError
    theta_rms: np.ndarray
    """(4,) RMS error of theta2..theta5 [rad]."""
    truth_priming: Interval | None
    truth_lift_off: list[Interval]
    """Lift-off intervals of the truth (after its priming)."""
    truth_q: np.ndarray
    """(N, 4) the truth's wheel loads at the strokes samples [N] (NaN unmatched)."""


def _nearest_rows(t_samples: np.ndarray, stamps: np.ndarray, tolerance: float) -> np.ndarray:
    """Per sample, the index of the truth message with the nearest stamp within
    ``tolerance`` (-1 if none), by the join rule of the analysis."""
    index = join_nearest(t_samples, stamps, np.arange(len(stamps), dtype=float), tolerance)
    return np.where(np.isfinite(index), index, -1).astype(np.int64)


def _matched(rows: np.ndarray, values: np.ndarray) -> np.ndarray:
    """(N, k) truth values at the samples (NaN where ``rows`` is -1)."""
    values = np.asarray(values, dtype=float).reshape(len(values), -1)
    out = np.full((len(rows), values.shape[1]), np.nan)
    found = rows >= 0
    out[found] = values[rows[found]]
    return out


def _error(estimate: np.ndarray, truth: np.ndarray, known: np.ndarray) -> VectorError:
    both = known & np.isfinite(estimate).all(axis=1) & np.isfinite(truth).all(axis=1)
    if not both.any():
        return VectorError(math.nan, math.nan, 0)
    error = np.linalg.norm(estimate[both] - truth[both], axis=1)
    return VectorError(float(np.sqrt(np.mean(error ** 2))),
                       float(np.max(np.linalg.norm(truth[both], axis=1))), int(both.sum()))


def has_truth(analysis: Analysis) -> bool:
    """Whether the analysed bag carried ``truth/digging_force`` and ``truth/load/total``."""
    recording = analysis.recording
    return (recording is not None and recording.truth_digging_force is not None
            and recording.truth_load_total is not None)


def compare(analysis: Analysis) -> TruthComparison:
    """The analysis against the bag's ground truth (module docstring).

    Raises:
        ValueError: the bag has no ground truth.
    """
    if not has_truth(analysis):
        raise ValueError(f"bag '{analysis.path}' has no truth/digging_force and "
                         "truth/load/total")
    recording = analysis.recording
    result = analysis.result
    params = analysis.params
    stamps = result.stamps
    steps = np.diff(stamps)
    steps = steps[steps > 0]
    tolerance = 0.5 * float(np.median(steps)) if steps.size else 1e-3
    known = result.valid & result.primed

    digging = recording.truth_digging_force
    load = recording.truth_load_total
    truth_w = _matched(_nearest_rows(stamps, digging.stamp, tolerance), digging.force)
    load_rows = _nearest_rows(stamps, load.stamp, tolerance)
    truth_f = _matched(load_rows, load.force)
    truth_m = _matched(load_rows, load.torque)
    theta_rms = np.full(4, np.nan)
    joints = recording.truth_joint_states
    if joints is not None:
        truth_theta = _matched(_nearest_rows(stamps, joints.stamp, tolerance), joints.position)
        both = known & np.isfinite(truth_theta).all(axis=1)
        if both.any():
            theta_rms = np.sqrt(np.mean((result.theta[both] - truth_theta[both]) ** 2, axis=0))

    q_own, priming, intervals = truth_alarm(params, load.stamp, load.force, load.torque,
                                            start=stamps[0])
    return TruthComparison(
        digging_force=_error(result.digging_force, truth_w, known),
        force=_error(result.force, truth_f, known),
        moment=_error(result.moment, truth_m, known),
        theta_rms=theta_rms, truth_priming=priming, truth_lift_off=intervals,
        truth_q=_matched(load_rows, q_own))


def truth_alarm(params: MachineParams, stamps: np.ndarray, force: np.ndarray,
                moment: np.ndarray, *, start: float
                ) -> tuple[np.ndarray, Interval | None, list[Interval]]:
    """The truth's own wheel loads and lift-off, by the core's wheel split and alarm rule
    run on the true load (F_I, M_I about O, (N, 3) each) with the truth always known.

    The split of a given load onto the wheels is statics of the support, not the
    dynamics under test; the same rule on both sides makes the alarms comparable.

    Returns:
        (q (N, 4) [N], priming, lift-off intervals with times from ``start`` [s]).
    """
    own = wheel_loads(params, tuple(np.asarray(force).T), tuple(np.asarray(moment).T), NUMPY)
    q_own = np.stack(own.q, axis=1)
    tipping = np.asarray(own.tipping, dtype=bool)
    limits = alarm_rule.AlarmLimits.from_params(params)
    known = np.ones(len(stamps), dtype=bool)
    bad, good = alarm_rule.conditions(limits, q_own.min(axis=1), tipping, known)
    lift_off = alarm_rule.alarm_series(limits, stamps, bad, good)
    with np.errstate(invalid="ignore"):
        low = ~(q_own > params.min_wheel_load)
    priming, intervals = alarm_intervals(stamps - start, lift_off, known=known, low=low,
                                         tipping=tipping, q=q_own)
    return q_own, priming, intervals


def interval_offsets(estimated: list[Interval], truth: list[Interval]
                     ) -> list[tuple[float, float]]:
    """(start, end) differences [s] of each truth interval to the nearest estimated one.

    Returns:
        One pair per truth interval (NaN, NaN when nothing was estimated).
    """
    out = []
    for item in truth:
        if not estimated:
            out.append((math.nan, math.nan))
            continue
        nearest = min(estimated, key=lambda e: abs(e.start - item.start) + abs(e.end - item.end))
        out.append((nearest.start - item.start, nearest.end - item.end))
    return out
