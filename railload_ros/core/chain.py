# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The whole computation on a recording: strokes + pressures -> loads -> wheels -> alarm.

:meth:`Chain.batch` runs the three stages of :mod:`.stages` on numpy arrays, with the
rate filter (centred, or the live causal one) and the alarm rule over the whole
recording; :meth:`Chain.live` gives the same chain sample by sample
(:class:`~railload_ros.core.live.LiveChain`, what the nodes run).

"Unknown" travels as NaN: an invalid input sample, or rates before the causal filter
is primed, give NaN loads, and a NaN load raises the alarm.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from railload_ros.core import alarm as alarm_rule
from railload_ros.core.kinematics import Geometry
from railload_ros.core.live import LiveChain
from railload_ros.core.params import MachineParams
from railload_ros.core.payload import payload_series
from railload_ros.core.rates import causal_derivatives, offline_derivatives
from railload_ros.core.stages import Ingest, LoadModel, WheelModel
from railload_ros.core.math_namespace import NUMPY


@dataclass
class BatchResult:
    """Every sample of a recording, arrays with N rows (NaN where unknown)."""

    stamps: np.ndarray
    valid: np.ndarray
    primed: np.ndarray
    theta: np.ndarray
    rate: np.ndarray
    accel: np.ndarray
    torque: np.ndarray
    edge: np.ndarray
    digging_force: np.ndarray
    w_residual: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    static_force: np.ndarray
    static_moment: np.ndarray
    wheel_force: np.ndarray        # (N, 4, 3)
    wheel_static_force: np.ndarray
    q: np.ndarray                  # (N, 4) model feeding the alarm
    q_paper: np.ndarray
    q_rigid: np.ndarray
    y: np.ndarray
    static_q: np.ndarray
    cop: np.ndarray                # (N, 2)
    margin: np.ndarray
    tipping: np.ndarray
    y_over_q: np.ndarray
    unloading: np.ndarray
    lift_off: np.ndarray
    payload_sample: np.ndarray     # (N,) one sample's mass in the bucket [kg]
    payload_weight: np.ndarray     # (N,) its weight in a mean over samples (core.dynamics)
    payload: np.ndarray            # (N,) the live payload rule (core.payload) [kg]
    extra: dict = field(default_factory=dict)

    @classmethod
    def empty(cls, stamps: np.ndarray, valid: np.ndarray) -> BatchResult:
        """A result of len(stamps) rows, all unknown (NaN, not primed, alarm raised)."""
        count = len(stamps)

        unknown = ~valid
        every = not unknown.any()

        def nan(*shape):
            # Column-major: the chunks write one component (column) at a time.  Rows of
            # valid samples are all written by the chain, so only the others need NaN.
            out = np.empty((count, *shape), order="F")
            if not every:
                out[unknown] = np.nan
            return out

        return cls(stamps=stamps, valid=valid, primed=np.zeros(count, dtype=bool),
                   theta=nan(4), rate=nan(4), accel=nan(4), torque=nan(4), edge=nan(3),
                   digging_force=nan(3), w_residual=nan(), force=nan(3), moment=nan(3),
                   static_force=nan(3), static_moment=nan(3), wheel_force=nan(4, 3),
                   wheel_static_force=nan(4, 3), q=nan(4), q_paper=nan(4), q_rigid=nan(4),
                   y=nan(4), static_q=nan(4), cop=nan(2), margin=nan(),
                   tipping=np.ones(count, dtype=bool), y_over_q=nan(4), unloading=nan(4),
                   lift_off=np.ones(count, dtype=bool), payload_sample=nan(),
                   payload_weight=nan(),
                   payload=np.full(count, np.nan))



class Chain:
    """The three stages together, for recordings and (via :meth:`live`) live samples."""

    def __init__(self, params: MachineParams):
        self.params = params
        self.geometry = Geometry(params)
        self.ingest = Ingest(params, self.geometry)
        self.load_model = LoadModel(params, self.geometry)
        self.wheel_model = WheelModel(params)

    def live(self) -> LiveChain:
        """A fresh live chain (its own filter and alarm state)."""
        return LiveChain(self)

    def batch(self, stamps: np.ndarray, strokes: np.ndarray, pressures: np.ndarray, *,
              causal: bool = False, periods: np.ndarray | None = None,
              gravity: np.ndarray | None = None) -> BatchResult:
        """Run a whole recording.

        Args:
            stamps: (N,) sample times [s], increasing (a jump restarts the rate filter).
            strokes: (N, 4) in STROKE_NAMES order; pressures: (N, 8) in PRESSURE_LINES
                order (NaN for a missing or stale reading).
            causal: use the live causal rate filter (as the nodes do) instead of the
                centred Savitzky-Golay filter.
            periods: (N,) the sampling period of each sample's stretch as measured on the
                whole recording, when this is a piece of it (``rates.*_period``); None:
                measured on ``stamps``.
            gravity: (N, 3) gravity in track_center at each sample (the undercarriage
                IMU's, core.track_tilt.tilt_series; NaN rows: unknown); None: the
                parameters' cant and gradient.
        """
        p = self.params
        stamps = np.asarray(stamps, dtype=float)
        strokes = np.asarray(strokes, dtype=float)
        pressures = np.asarray(pressures, dtype=float)
        count = len(stamps)
        valid = self.ingest.check_batch(strokes, pressures)
        stretch = None if periods is None else np.asarray(periods, dtype=float)
        out = BatchResult.empty(stamps, valid)
        rows = np.flatnonzero(valid)
        every = len(rows) == count

        def target(lo, hi):
            # Rows of the output for valid samples lo..hi (a slice when all are valid).
            return slice(lo, hi) if every else rows[lo:hi]

        # Stage 1 in chunks: the temporaries of a chunk stay in the cache, which is
        # worth 2-3x over whole-array numpy on a long recording.
        theta = np.empty((len(rows), 4), order="F")
        torque = np.empty((len(rows), 4), order="F")
        k_point = np.empty(len(rows), dtype=complex)
        d_k = np.empty(len(rows), dtype=complex)
        for lo in range(0, len(rows), CHUNK):
            hi = min(lo + CHUNK, len(rows))
            at = target(lo, hi)
            angles, torques, (k_chunk, dk_chunk) = self.ingest.convert(
                tuple(strokes[at].T), tuple(pressures[at].T), NUMPY)
            _put(theta, lo, hi, angles)
            _put(torque, lo, hi, torques)
            k_point[lo:hi], d_k[lo:hi] = k_chunk, dk_chunk
        if causal:
            rate, accel, primed = causal_derivatives(
                stamps[rows], theta, window=p.causal_window, max_gap=p.max_gap,
                periods=None if stretch is None else stretch[rows])
            rate[~primed] = np.nan
            accel[~primed] = np.nan
        else:
            rate, accel = offline_derivatives(
                stamps[rows], theta, window=p.offline_window, max_gap=p.max_gap,
                periods=None if stretch is None else stretch[rows])
            primed = np.ones(len(rows), dtype=bool)
        out.primed[rows] = primed
        for name, values in (("theta", theta), ("rate", rate), ("accel", accel),
                             ("torque", torque)):
            getattr(out, name)[rows] = values

        tilt = None if gravity is None else np.asarray(gravity, dtype=float)[rows]
        # Stages 2 and 3 in chunks, written straight into the output.
        for lo in range(0, len(rows), CHUNK):
            hi = min(lo + CHUNK, len(rows))
            at = target(lo, hi)
            loads = self.load_model.evaluate(
                tuple(theta[lo:hi].T), tuple(rate[lo:hi].T), tuple(accel[lo:hi].T),
                tuple(torque[lo:hi].T), NUMPY, linkage=(k_point[lo:hi], d_k[lo:hi]),
                gravity=None if tilt is None else tuple(tilt[lo:hi].T))
            wheels = self.wheel_model.evaluate(loads.force, loads.moment, loads.static_force,
                                               loads.static_moment, NUMPY)
            for name in ("edge", "digging_force", "force", "moment", "static_force",
                         "static_moment"):
                _put(getattr(out, name), at, None, getattr(loads, name))
            out.w_residual[at] = loads.w_residual
            out.payload_sample[at] = loads.payload_sample
            out.payload_weight[at] = loads.payload_weight
            for k in range(4):
                _put(out.wheel_force[:, k], at, None, wheels.force[k])
                _put(out.wheel_static_force[:, k], at, None, wheels.static_force[k])
            for name in ("q", "q_paper", "q_rigid", "y", "static_q", "y_over_q", "unloading",
                         "cop"):
                _put(getattr(out, name), at, None, getattr(wheels, name))
            out.margin[at] = wheels.margin
            out.tipping[at] = wheels.tipping

        min_q = out.q.min(axis=1)
        known = valid & out.primed & np.isfinite(min_q)
        bad, good = alarm_rule.conditions(self.wheel_model.limits, min_q, out.tipping, known)
        out.lift_off[:] = alarm_rule.alarm_series(self.wheel_model.limits, stamps, bad, good)
        sample = np.where(known, out.payload_sample, np.nan)
        out.payload[:] = payload_series(stamps, sample, out.edge[:, 2], p.payload_window,
                                        p.payload_clearance, out.payload_weight)
        return out


#: Samples per chunk of the batch path (temporaries of ~100 kB stay in the L2 cache).
CHUNK = 4096


def _put(array: np.ndarray, lo, hi, components) -> None:
    """Write the column ``components`` into rows ``lo:hi`` (or index ``lo``) of ``array``."""
    rows = slice(lo, hi) if hi is not None else lo
    for column, values in enumerate(components):
        array[rows, column] = values
