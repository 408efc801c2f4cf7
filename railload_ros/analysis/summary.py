# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The summary of a recorded cycle: peaks, lift-off intervals, stability, payload.

Everything here is computed from a :class:`railload_ros.core.chain.BatchResult` (the
chain's per-sample output) and the task's phases; all values are SI (N, N*m, m, s, kg).

Lift-off intervals are the stretches in which the chain's ``lift_off`` is raised.  The
alarm starts raised (a monitor that has seen nothing does not know the machine is
safe) and clears only after ``alarm.clear_delay`` of good samples, so every recording
begins with a raised stretch that says nothing about the wheels: the *priming*
stretch, the leading samples in which the alarm is raised while no wheel is at or
below ``alarm.min_wheel_load`` and the centre of pressure is inside the rectangle
(only unknown input, an unprimed filter, or the clear delay).  It is reported
separately (:attr:`Summary.priming`) and is not a lift-off interval.  A wheel that is
low from the first sample on makes a lift-off interval that starts at that sample.
Every other raised stretch, whatever raised it (a low wheel, tipping, invalid or stale
input in the middle of the recording), is a lift-off interval, with its causes.

An interval runs from its first raised sample to the first sample at which the alarm
is clear again (or to the last sample, ``open_end``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
import math

import numpy as np

from railload_ros.core.chain import BatchResult
from railload_ros.core.names import WHEELS
from railload_ros.core.params import MachineParams
from railload_ros.core.wheel_split import nadal_limit

from .cycle_payload import estimate_payload
from .phases import PhaseInterval, Phases

@dataclass
class Interval:
    """A stretch in which the alarm is raised."""

    start: float
    """[s] from the first sample."""
    end: float
    """[s], first sample with the alarm clear again (or the last sample)."""
    causes: tuple[str, ...]
    """What raised it: ``wheel A low`` ..., ``tipping``, ``invalid input``,
    ``rate filter not primed``."""
    min_q: float
    """Smallest wheel load in it [N] (NaN if never known)."""
    open_end: bool = False
    """Still raised at the last sample."""

    @property
    def duration(self) -> float:
        """[s]."""
        return self.end - self.start


@dataclass
class WheelSummary:
    """One wheel over the recording (the wheel-load model that feeds the alarm)."""

    wheel: str
    """``A`` ... ``D``."""
    q_max: float
    """Largest vertical load Q [N] ..."""
    t_q_max: float
    """... at [s]."""
    q_min: float
    t_q_min: float
    q_mean: float
    y_max: float
    """Largest lateral load |Y| [N] ..."""
    t_y_max: float
    y_over_q_max: float
    """Largest Y/Q while Q > ``alarm.min_wheel_load`` [-] ..."""
    t_y_over_q_max: float
    q_paper_max: float
    """Largest Q of the paper's split (eq. 13-14, clipped) [N]."""
    q_paper_min: float


@dataclass
class Summary:
    """What ``railload analyze`` reports (SI units)."""

    samples: int
    valid_samples: int
    """Samples with valid, fresh input."""
    duration: float
    """[s] first to last sample."""
    rate_hz: float
    """Median sample rate."""
    causal: bool
    """Rates from the live causal filter (as the nodes) instead of the centred one."""
    split: str
    """Wheel-load model feeding the alarm (``alarm.split``)."""
    min_wheel_load: float
    """``alarm.min_wheel_load`` [N]."""
    nominal_wheel_load: float
    """A quarter of the machine's weight [N]."""
    nadal_limit: float
    """Nadal's limit of Y/Q for the flange angle and friction [-]."""
    priming: Interval | None
    """The leading raised stretch without a wheel condition (module docstring)."""
    lift_off: list[Interval]
    """Lift-off intervals after priming."""
    lift_off_time: float
    """Total length of the lift-off intervals [s]."""
    wheels: list[WheelSummary]
    margin_min: float
    """Smallest stability margin [m] (< 0: centre of pressure outside) ..."""
    t_margin_min: float
    w_max: float
    """Largest |W| [N] ..."""
    t_w_max: float
    inertial_force_max: float
    """Largest |F_I - F_Is| [N] ..."""
    t_inertial_force_max: float
    inertial_moment_max: float
    """Largest |M_I - M_Is| [N*m] ..."""
    t_inertial_moment_max: float
    payload: float
    """Estimated payload [kg] (:func:`estimate_payload`), NaN without carrying samples."""
    payload_spread: float
    """Half the interquartile range of the per-sample estimates [kg]."""
    payload_samples: int
    payload_capacity: float
    """A full bucket: capacity * material density [kg]."""
    cycle_payloads: list[float]
    """Per carry (cycle) [kg], in the order of the recording."""
    payload_total: float
    """Their sum [kg]."""
    w_residual_median: float
    """Median RMS residual of the four joint equations behind W [N*m]."""
    w_residual_max: float
    phases: list[PhaseInterval] = field(default_factory=list)

    def to_dict(self) -> dict:
        """A JSON-ready dict (NaN and inf become None)."""
        data = asdict(self)
        data["priming"] = _interval_dict(self.priming) if self.priming else None
        data["lift_off"] = [_interval_dict(item) for item in self.lift_off]
        data["phases"] = [{"phase": p.phase, "start": p.start, "end": p.end}
                          for p in self.phases]
        return _jsonable(data)


def _interval_dict(interval: Interval) -> dict:
    data = asdict(interval)
    data["causes"] = list(interval.causes)
    data["duration"] = interval.duration
    return data


def _jsonable(value):
    if isinstance(value, dict):
        return {key: _jsonable(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(item) for item in value]
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


# ----------------------------------------------------------------------------- intervals
def alarm_intervals(t: np.ndarray, lift_off: np.ndarray, *, known: np.ndarray,
                    low: np.ndarray, tipping: np.ndarray, q: np.ndarray,
                    valid: np.ndarray | None = None) -> tuple[Interval | None, list[Interval]]:
    """The priming stretch and the lift-off intervals of an alarm series.

    Args:
        t: (N,) [s].
        lift_off: (N,) the alarm.
        known: (N,) the load was known (valid input, primed filter).
        low: (N, 4) wheel at or below the limit (while known).
        tipping: (N,) centre of pressure outside the rectangle (while known).
        q: (N, 4) wheel loads [N] (for the smallest load of an interval).
        valid: (N,) the input was valid (to tell invalid input from an unprimed
            filter); all valid if None.

    Returns:
        (priming, lift-off intervals), as the module docstring defines them.
    """
    count = len(t)
    lift_off = np.asarray(lift_off, dtype=bool)
    low = np.asarray(low, dtype=bool) & known[:, None]
    tipping = np.asarray(tipping, dtype=bool) & known
    condition = low.any(axis=1) | tipping
    valid = np.ones(count, dtype=bool) if valid is None else np.asarray(valid, dtype=bool)
    if count == 0:
        return None, []
    # Priming: leading raised samples before the alarm first clears or a condition.
    stop = np.flatnonzero(~lift_off | condition)
    first = int(stop[0]) if stop.size else count
    priming = None
    if first > 0:
        end_index = min(first, count - 1)
        priming = Interval(float(t[0]), float(t[end_index]),
                           _causes(slice(0, first), low, tipping, known, valid),
                           _min_q(q, known, slice(0, first)), open_end=bool(first == count))
    raised = lift_off.copy()
    raised[:first] = False
    edges = np.diff(raised.astype(np.int8), prepend=0, append=0)
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1)
    intervals = []
    for begin, end in zip(starts, ends):
        part = slice(begin, end)
        open_end = end >= count
        intervals.append(Interval(float(t[begin]), float(t[min(end, count - 1)]),
                                  _causes(part, low, tipping, known, valid),
                                  _min_q(q, known, part), open_end=bool(open_end)))
    return priming, intervals


def _causes(part: slice, low, tipping, known, valid) -> tuple[str, ...]:
    causes = [f"wheel {name.upper()} low" for name, column in zip(WHEELS, low[part].T)
              if column.any()]
    if tipping[part].any():
        causes.append("tipping")
    if (~valid[part]).any():
        causes.append("invalid input")
    if (valid[part] & ~known[part]).any():
        causes.append("rate filter not primed")
    return tuple(causes)


def _min_q(q: np.ndarray, known: np.ndarray, part: slice) -> float:
    values = q[part][known[part]]
    return float(np.min(values)) if values.size else math.nan


def result_intervals(result: BatchResult, t: np.ndarray, params: MachineParams
                     ) -> tuple[Interval | None, list[Interval]]:
    """:func:`alarm_intervals` of the chain's output."""
    known = result.valid & result.primed & np.isfinite(result.q).all(axis=1)
    with np.errstate(invalid="ignore"):
        low = ~(result.q > params.min_wheel_load)
    return alarm_intervals(t, result.lift_off, known=known, low=low,
                           tipping=np.asarray(result.tipping, dtype=bool), q=result.q,
                           valid=result.valid)


# ----------------------------------------------------------------------------- summary
def _arg_extreme(values: np.ndarray, t: np.ndarray, *, largest: bool = True
                 ) -> tuple[float, float]:
    """(value, t) of the largest (smallest) finite value; NaN, NaN if none."""
    finite = np.isfinite(values)
    if not finite.any():
        return math.nan, math.nan
    masked = np.where(finite, values, -np.inf if largest else np.inf)
    index = int(np.argmax(masked) if largest else np.argmin(masked))
    return float(values[index]), float(t[index])


def summarize(result: BatchResult, t: np.ndarray, phases: Phases, params: MachineParams, *,
              causal: bool = False, ground_height: float = 0.0) -> Summary:
    """The summary of one analysed recording.

    Args:
        result: the chain's output.
        t: (N,) [s] from the first sample.
        phases: of the task (:func:`railload_ros.analysis.phases.detect_phases`).
        params: the machine.
        causal: whether ``result`` came from the causal filter (reported only).
        ground_height: for the payload estimate's carrying samples [m].
    """
    count = len(t)
    priming, intervals = result_intervals(result, t, params)
    known = result.valid & result.primed
    wheels = []
    with np.errstate(invalid="ignore"):
        for column, name in enumerate(WHEELS):
            q = np.where(known, result.q[:, column], np.nan)
            y = np.abs(np.where(known, result.y[:, column], np.nan))
            ratio = np.where(known & (result.q[:, column] > params.min_wheel_load),
                             result.y_over_q[:, column], np.nan)
            q_paper = np.where(known, result.q_paper[:, column], np.nan)
            q_max, t_q_max = _arg_extreme(q, t)
            q_min, t_q_min = _arg_extreme(q, t, largest=False)
            y_max, t_y_max = _arg_extreme(y, t)
            yq_max, t_yq_max = _arg_extreme(ratio, t)
            wheels.append(WheelSummary(
                wheel=name.upper(), q_max=q_max, t_q_max=t_q_max, q_min=q_min,
                t_q_min=t_q_min, q_mean=float(np.nanmean(q)) if np.isfinite(q).any()
                else math.nan, y_max=y_max, t_y_max=t_y_max, y_over_q_max=yq_max,
                t_y_over_q_max=t_yq_max,
                q_paper_max=_arg_extreme(q_paper, t)[0],
                q_paper_min=_arg_extreme(q_paper, t, largest=False)[0]))
        margin = np.where(known, result.margin, np.nan)
        margin_min, t_margin_min = _arg_extreme(margin, t, largest=False)
        w_norm = np.where(known, np.linalg.norm(result.digging_force, axis=1), np.nan)
        w_max, t_w_max = _arg_extreme(w_norm, t)
        inertial_force = np.where(
            known, np.linalg.norm(result.force - result.static_force, axis=1), np.nan)
        inertial_moment = np.where(
            known, np.linalg.norm(result.moment - result.static_moment, axis=1), np.nan)
        f_i_max, t_f_i_max = _arg_extreme(inertial_force, t)
        m_i_max, t_m_i_max = _arg_extreme(inertial_moment, t)
        residual = np.where(known, result.w_residual, np.nan)
    payload = estimate_payload(result, t, phases, params, ground_height=ground_height)
    steps = np.diff(t)
    steps = steps[np.isfinite(steps) & (steps > 0)]
    return Summary(
        samples=count, valid_samples=int(result.valid.sum()),
        duration=float(t[-1] - t[0]) if count else 0.0,
        rate_hz=float(1.0 / np.median(steps)) if steps.size else math.nan,
        causal=causal, split=params.split, min_wheel_load=params.min_wheel_load,
        nominal_wheel_load=params.nominal_wheel_load, nadal_limit=nadal_limit(params),
        priming=priming, lift_off=intervals,
        lift_off_time=float(sum(item.duration for item in intervals)),
        wheels=wheels, margin_min=margin_min, t_margin_min=t_margin_min,
        w_max=w_max, t_w_max=t_w_max,
        inertial_force_max=f_i_max, t_inertial_force_max=t_f_i_max,
        inertial_moment_max=m_i_max, t_inertial_moment_max=t_m_i_max,
        payload=payload.payload, payload_spread=payload.spread,
        payload_samples=payload.samples, payload_capacity=params.payload_capacity,
        cycle_payloads=payload.cycles, payload_total=payload.total,
        w_residual_median=float(np.nanmedian(residual)) if np.isfinite(residual).any()
        else math.nan,
        w_residual_max=_arg_extreme(residual, t)[0],
        phases=list(phases.intervals))
