# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The analysis held against a synthesized bag's ground truth.

Bags made by the cycle synthesizer carry ``truth/digging_force`` (W),
``truth/load/total`` (F_I, M_I) and ``truth/joint_states``.  :func:`compare` matches
each truth message to the strokes sample with the same stamp (nearest within half a
sample period) and gives, for W, F_I and M_I, the RMS of the vector error over the
samples where both are known, and that as a fraction of the truth's peak magnitude.
The truth's wheel loads are the contact forces of the synthesizer's own support
(:mod:`railload_ros.synth.truth.contacts`: unilateral wheel contacts under a compliant
undercarriage) under ``truth/load/total``; its lift-off intervals are the alarm rule of
docs/interfaces.md applied to those forces (raised while a contact force is at or below
``alarm.min_wheel_load`` or no set of wheels holds the load, cleared after every force
has been above the limit plus ``alarm.hysteresis`` for ``alarm.clear_delay``; raised at
the start, as a monitor that has not yet seen the machine), computed here and not by
the core's rule, so that the two sets of intervals compare start to start and end to
end with the estimator's split and rule the things under test.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from railload_ros.core.join import join_nearest
from railload_ros.core.params import MachineParams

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


def compare(analysis: Analysis, support=None) -> TruthComparison:
    """The analysis against the bag's ground truth (module docstring).

    Args:
        analysis: a synthesized bag's analysis.
        support: the truth machine's :class:`~railload_ros.synth.truth.contacts.Support`
            (the bag does not carry it; default equal stiffness, a rigid chassis and
            both axles locked).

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
                                            start=stamps[0], support=support)
    return TruthComparison(
        digging_force=_error(result.digging_force, truth_w, known),
        force=_error(result.force, truth_f, known),
        moment=_error(result.moment, truth_m, known),
        theta_rms=theta_rms, truth_priming=priming, truth_lift_off=intervals,
        truth_q=_matched(load_rows, q_own))


def truth_alarm(params: MachineParams, stamps: np.ndarray, force: np.ndarray,
                moment: np.ndarray, *, start: float, support=None
                ) -> tuple[np.ndarray, Interval | None, list[Interval]]:
    """The truth's own wheel loads and lift-off (module docstring): the contact forces of
    ``support`` under the true load (F_I, M_I about O, (N, 3) each), and the alarm rule
    on them with the truth always known.

    Args:
        params: the wheelbase and gauge of the track, and the alarm's limits.
        support: the truth's undercarriage (default: equal stiffness, rigid, locked).

    Returns:
        (q (N, 4) [N], NaN where the machine tips; priming; lift-off intervals with
        times from ``start`` [s]).
    """
    from railload_ros.synth.truth.contacts import contact_forces, RIGID

    contacts = contact_forces(params.wheelbase, params.gauge, force, moment,
                              support or RIGID)
    q_own = contacts.q
    tipping = contacts.tipping
    with np.errstate(invalid="ignore"):
        low = ~(q_own > params.min_wheel_load)
        high = (q_own > params.min_wheel_load + params.hysteresis).all(axis=1)
    bad = low.any(axis=1) | tipping
    lift_off = contract_alarm(np.asarray(stamps, dtype=float), bad, high & ~bad,
                              params.clear_delay)
    known = np.ones(len(stamps), dtype=bool)
    # A tipping machine has lifted wheels: its smallest wheel load is zero.
    priming, intervals = alarm_intervals(np.asarray(stamps) - start, lift_off, known=known,
                                         low=low, tipping=tipping,
                                         q=np.where(tipping[:, None], 0.0, q_own))
    return q_own, priming, intervals


def contract_alarm(stamps: np.ndarray, bad: np.ndarray, good: np.ndarray,
                   clear_delay: float) -> np.ndarray:
    """The alarm of docs/interfaces.md per sample: raised at the start and by every
    ``bad`` sample; cleared by a ``good`` sample that ends an unbroken run of good
    samples begun at least ``clear_delay`` earlier."""
    raised = np.empty(len(stamps), dtype=bool)
    state, since = True, None
    for index, (stamp, is_bad, is_good) in enumerate(zip(stamps, bad, good)):
        if is_bad:
            state, since = True, None
        elif is_good:
            since = stamp if since is None else since
            if stamp - since >= clear_delay:
                state = False
        else:
            since = None
        raised[index] = state
    return raised


@dataclass
class IntervalMatch:
    """The estimated lift-off intervals held against the truth's (:func:`match_intervals`).

    An estimated interval belongs to every truth interval it overlaps (touching counts).
    """

    offsets: list[tuple[float, float]]
    """Per truth interval: (start of the first estimated interval overlapping it - its
    start, end of the last one - its end) [s]; (NaN, NaN) if none overlaps (missed)."""
    missed: list[Interval]
    """Truth intervals no estimated interval overlaps."""
    false_alarms: list[Interval]
    """Estimated intervals that overlap no truth interval."""
    merged: list[tuple[Interval, list[Interval]]]
    """Estimated intervals that overlap two or more truth intervals, with those."""
    split: list[tuple[Interval, list[Interval]]]
    """Truth intervals that two or more estimated intervals overlap, with those."""

    @property
    def exact(self) -> bool:
        """No missed and no false alarm, none merged or split: one to one."""
        return not (self.missed or self.false_alarms or self.merged or self.split)

    @property
    def worst_offset(self) -> float:
        """The largest |start| or |end| offset [s]; inf if an interval is missed or a
        false alarm was raised (0 when neither side has an interval)."""
        if self.missed or self.false_alarms:
            return math.inf
        return max((abs(v) for pair in self.offsets for v in pair), default=0.0)

    def describe(self, truth: list[Interval]) -> list[str]:
        """One phrase per truth interval (its offsets, or missed), then one per false
        alarm and per merge."""
        parts = []
        for item, (start, end) in zip(truth, self.offsets):
            span = f"{item.start:.2f}-{item.end:.2f} s"
            parts.append(f"{span}: **missed**" if math.isnan(start)
                         else f"{span}: {start:+.2f} / {end:+.2f} s")
        parts += [f"false alarm {e.start:.2f}-{e.end:.2f} s" for e in self.false_alarms]
        parts += [f"{e.start:.2f}-{e.end:.2f} s merges {len(items)} true intervals"
                  for e, items in self.merged]
        parts += [f"{item.start:.2f}-{item.end:.2f} s split in {len(pieces)}"
                  for item, pieces in self.split]
        return parts


def _overlaps(a: Interval, b: Interval) -> bool:
    return min(a.end, b.end) >= max(a.start, b.start)


def match_intervals(estimated: list[Interval], truth: list[Interval]) -> IntervalMatch:
    """Every estimated interval against every truth interval (:class:`IntervalMatch`):
    a truth interval is met by the estimated intervals that overlap it, or missed; an
    estimated interval that overlaps none is a false alarm."""
    offsets, missed, split = [], [], []
    for item in truth:
        found = [e for e in estimated if _overlaps(e, item)]
        if not found:
            offsets.append((math.nan, math.nan))
            missed.append(item)
            continue
        offsets.append((found[0].start - item.start, found[-1].end - item.end))
        if len(found) > 1:
            split.append((item, found))
    false_alarms, merged = [], []
    for e in estimated:
        covered = [item for item in truth if _overlaps(e, item)]
        if not covered:
            false_alarms.append(e)
        elif len(covered) > 1:
            merged.append((e, covered))
    return IntervalMatch(offsets, missed, false_alarms, merged, split)
