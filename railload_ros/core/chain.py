"""The whole computation: strokes + pressures -> joint states -> loads -> wheels -> alarm.

Three stages, matching the three nodes, each usable on a whole recording (numpy arrays)
and on one live sample (floats) with the same arithmetic:

1. :class:`Ingest`  strokes + line pressures -> theta2..theta5, actuator torques
   (validated: a bad sample becomes NaN, with a reason, never an exception downstream)
2. :class:`LoadModel`  theta, tau (+ rates) -> W, F_I, M_I, F_Is, M_Is
3. :class:`WheelModel`  loads -> wheel forces, stability, Y/Q, dQ/Q, alarm conditions

"Unknown" travels as NaN: an invalid input sample, or rates before the causal filter
is primed, give NaN loads, and a NaN load raises the alarm.  :class:`Chain` runs all
three on a recording (:meth:`Chain.batch`) or sample by sample (:class:`LiveChain`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from railload_ros.core import alarm as alarm_rule
from railload_ros.core.dynamics import Dynamics
from railload_ros.core.hydraulics import (cylinder_force, friction_torques,
                                         swing_torque_per_pascal)
from railload_ros.core.kinematics import Geometry, KinematicsError
from railload_ros.core.names import PRESSURE_LINES, STROKE_NAMES
from railload_ros.core.params import MachineParams
from railload_ros.core.payload import edge_acceleration, PayloadFilter, payload_series, sample_mass
from railload_ros.core.rates import CausalDerivatives, causal_derivatives, offline_derivatives
from railload_ros.core.support import nadal_limit, unloading, wheel_loads, y_over_q
from railload_ros.core.xp import NUMPY, SCALAR

NAN3 = (math.nan, math.nan, math.nan)
NAN4 = (math.nan,) * 4


# ============================================================================ stage 1
class Ingest:
    """Strokes and pressures -> joint angles and actuator torques (paper eq. 17 set U)."""

    def __init__(self, params: MachineParams, geometry: Geometry | None = None):
        self.params = params
        self.geometry = geometry or Geometry(params)
        self.swing_gain = swing_torque_per_pascal(params)

    def check(self, strokes, pressures) -> str:
        """Reason a live sample cannot be used, or '' if it can."""
        p = self.params
        for name, value in zip(STROKE_NAMES, strokes):
            if not math.isfinite(value):
                return f"{name} stroke is {value}"
        for line, value in zip(PRESSURE_LINES, pressures):
            if not math.isfinite(value):
                return f"pressure/{line} is {value}"
            if value < 0.0 or value > p.max_pressure:
                return (f"pressure/{line} = {value / 1e6:.3f} MPa is outside 0.."
                        f"{p.max_pressure / 1e6:g} MPa")
        for name, cylinder, value in zip(STROKE_NAMES[1:], (p.boom_cylinder, p.stick_cylinder,
                                                             p.bucket_cylinder), strokes[1:]):
            if not cylinder.min_length <= value <= cylinder.max_length:
                return (f"{name} length {value:.4f} m is outside its range "
                        f"{cylinder.min_length}..{cylinder.max_length} m")
        return ""

    def check_batch(self, strokes: np.ndarray, pressures: np.ndarray) -> np.ndarray:
        """Validity mask of (N, 4) strokes and (N, 8) pressures (reasons: :meth:`check`)."""
        p = self.params
        with np.errstate(invalid="ignore"):
            valid = np.isfinite(strokes).all(axis=1) & np.isfinite(pressures).all(axis=1)
            valid &= ((pressures >= 0.0) & (pressures <= p.max_pressure)).all(axis=1)
            for column, cylinder in ((1, p.boom_cylinder), (2, p.stick_cylinder),
                                     (3, p.bucket_cylinder)):
                valid &= ((strokes[:, column] >= cylinder.min_length)
                          & (strokes[:, column] <= cylinder.max_length))
        return valid

    def convert(self, strokes, pressures, xp):
        """theta (4) [rad], tau (4) [N*m] and the bucket linkage (K, dK) of valid input."""
        p = self.params
        geo = self.geometry
        swing, c3, c4, c5 = strokes
        theta3, theta4, theta5 = geo.angles_from_strokes(c3, c4, c5, xp)
        lever3, lever4, lever5, k_point, d_k = geo.levers(theta3, theta4, theta5,
                                                          c3, c4, c5, xp)
        p21, p22, p31, p32, p41, p42, p51, p52 = pressures
        torques = (
            (p21 - p22) * self.swing_gain,
            cylinder_force(p.boom_cylinder, p31, p32) * lever3,
            cylinder_force(p.stick_cylinder, p41, p42) * lever4,
            cylinder_force(p.bucket_cylinder, p51, p52) * lever5,
        )
        return (swing, theta3, theta4, theta5), torques, (k_point, d_k)


# ============================================================================ stage 2
@dataclass
class LoadResult:
    """Stage-2 output; components are arrays (batch) or floats (live)."""

    edge: tuple
    digging_force: tuple
    w_residual: object
    force: tuple
    moment: tuple
    static_force: tuple
    static_moment: tuple
    payload_sample: object    # m = W.(g - u_edge) / |g - u_edge|^2 [kg] (core.payload)


class LoadModel:
    """Joint states and torques -> W and the load on the track (paper eq. 4-8)."""

    def __init__(self, params: MachineParams, geometry: Geometry | None = None):
        self.params = params
        self.geometry = geometry or Geometry(params)
        self.dynamics = Dynamics(params, self.geometry)

    def evaluate(self, theta, rate, accel, torques, xp, linkage=None) -> LoadResult:
        """Loads for one sample or N samples (NaN rates give NaN loads).

        The drives' friction (params, fitted by ``railload calibrate``) is taken off the
        measured torques first (:func:`~railload_ros.core.hydraulics.friction_torques`).
        """
        if self.params.has_friction:
            if linkage is None:
                linkage = self.geometry.linkage_velocity(theta[3], xp)
            lost = friction_torques(self.params, self.geometry, theta, rate, linkage, xp)
            torques = tuple(tau - f for tau, f in zip(torques, lost))
        loads = self.dynamics.evaluate(theta, rate, accel, xp, torques=torques,
                                       linkage=linkage)
        mass = sample_mass(self.params.gravity, loads.digging_force,
                           edge_acceleration(self.geometry, theta, rate, accel, xp))
        return LoadResult(loads.edge, loads.digging_force, loads.w_residual, loads.force,
                          loads.moment, loads.static_force, loads.static_moment, mass)


# ============================================================================ stage 3
@dataclass
class WheelResult:
    """Stage-3 output (tuples in wheel order A, B, C, D)."""

    force: tuple          # per wheel (fx, fy, fz) on the rail, total load
    static_force: tuple   # the same from the static load
    q: tuple
    q_paper: tuple
    q_rigid: tuple
    y: tuple
    static_q: tuple
    cop: tuple
    margin: object
    tipping: object
    y_over_q: tuple
    unloading: tuple
    min_q: object


class WheelModel:
    """Loads -> wheel forces, stability margin, Y/Q and dQ/Q."""

    def __init__(self, params: MachineParams):
        self.params = params
        self.nadal = nadal_limit(params)
        self.limits = alarm_rule.AlarmLimits.from_params(params)

    def evaluate(self, force, moment, static_force, static_moment, xp) -> WheelResult:
        """Split both loads onto the wheels."""
        total = wheel_loads(self.params, force, moment, xp)
        static = wheel_loads(self.params, static_force, static_moment, xp)
        per_wheel = tuple((total.fx[k], total.fy[k], -total.q[k]) for k in range(4))
        static_wheel = tuple((static.fx[k], static.fy[k], -static.q[k]) for k in range(4))
        ratio = tuple(y_over_q(total.fy[k], total.q[k], xp) for k in range(4))
        unload = tuple(unloading(total.q[k], static.q[k], xp) for k in range(4))
        if xp is SCALAR:
            min_q = min(total.q) if all(q == q for q in total.q) else math.nan
        else:
            min_q = np.min(np.stack(total.q), axis=0)
        return WheelResult(per_wheel, static_wheel, total.q, total.q_paper, total.q_rigid,
                           total.fy, static.q, total.cop, total.margin, total.tipping,
                           ratio, unload, min_q)


# ============================================================================ the chain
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
                   payload=np.full(count, np.nan))


@dataclass
class SampleResult:
    """One live sample through the chain (floats and tuples)."""

    stamp: float
    valid: bool
    primed: bool
    reason: str
    theta: tuple
    rate: tuple
    accel: tuple
    torque: tuple
    loads: LoadResult | None
    wheels: WheelResult | None
    lift_off: bool
    alarm_reason: str
    payload: float = math.nan   # the live payload (core.payload) [kg]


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
              causal: bool = False, periods: np.ndarray | None = None) -> BatchResult:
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

        # Stages 2 and 3 in chunks, written straight into the output.
        for lo in range(0, len(rows), CHUNK):
            hi = min(lo + CHUNK, len(rows))
            at = target(lo, hi)
            loads = self.load_model.evaluate(
                tuple(theta[lo:hi].T), tuple(rate[lo:hi].T), tuple(accel[lo:hi].T),
                tuple(torque[lo:hi].T), NUMPY, linkage=(k_point[lo:hi], d_k[lo:hi]))
            wheels = self.wheel_model.evaluate(loads.force, loads.moment, loads.static_force,
                                               loads.static_moment, NUMPY)
            for name in ("edge", "digging_force", "force", "moment", "static_force",
                         "static_moment"):
                _put(getattr(out, name), at, None, getattr(loads, name))
            out.w_residual[at] = loads.w_residual
            out.payload_sample[at] = loads.payload_sample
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
                                        p.payload_clearance)
        return out


#: Samples per chunk of the batch path (temporaries of ~100 kB stay in the L2 cache).
CHUNK = 4096


def _put(array: np.ndarray, lo, hi, components) -> None:
    """Write the column ``components`` into rows ``lo:hi`` (or index ``lo``) of ``array``."""
    rows = slice(lo, hi) if hi is not None else lo
    for column, values in enumerate(components):
        array[rows, column] = values


class LiveChain:
    """The chain one sample at a time, with the causal filter and the alarm state."""

    def __init__(self, chain: Chain):
        p = chain.params
        self.chain = chain
        self.rates = CausalDerivatives(4, window=p.causal_window, max_gap=p.max_gap)
        self.alarm = alarm_rule.AlarmState(chain.wheel_model.limits)
        self.payload = PayloadFilter(p.payload_window, p.payload_clearance)

    def reset(self) -> None:
        """Restart: the filter refills and the alarm is unknown until primed."""
        self.rates.reset()
        self.alarm.reset()
        self.payload.reset()

    def step(self, stamp: float, strokes, pressures) -> SampleResult:
        """Process one sample: strokes (4 floats), pressures (8 floats, NaN if stale)."""
        chain = self.chain
        reason = chain.ingest.check(strokes, pressures)
        theta = torque = rate = accel = NAN4
        linkage = None
        if not reason:
            try:
                theta, torque, linkage = chain.ingest.convert(strokes, pressures, SCALAR)
            except KinematicsError as error:
                reason = str(error)
        primed = False
        if not reason:
            rate, accel, primed = self.rates.update(stamp, theta)
            if not primed:
                rate = accel = NAN4
        loads = wheels = None
        if not reason:
            loads = chain.load_model.evaluate(theta, rate, accel, torque, SCALAR, linkage)
            wheels = chain.wheel_model.evaluate(loads.force, loads.moment, loads.static_force,
                                                loads.static_moment, SCALAR)
        return self._decide(stamp, reason, primed, theta, rate, accel, torque, loads, wheels)

    def _decide(self, stamp, reason, primed, theta, rate, accel, torque, loads, wheels):
        known = not reason and primed and wheels is not None and wheels.min_q == wheels.min_q
        min_q = wheels.min_q if wheels is not None else math.nan
        tipping = wheels.tipping if wheels is not None else True
        bad, good = alarm_rule.conditions(self.alarm.limits, min_q, tipping, known)
        raised = self.alarm.update(stamp, bad, good)
        payload = self.payload.value
        if known:
            payload = self.payload.update(stamp, loads.payload_sample, loads.edge[2])
        return SampleResult(stamp, not reason, primed, reason, theta, rate, accel, torque,
                            loads, wheels, raised,
                            alarm_reason_of(self.alarm.limits, reason, known, wheels, raised),
                            payload)


def alarm_reason_of(limits, reason: str, known: bool, wheels: WheelResult | None,
                    raised: bool) -> str:
    """Why the alarm is in its state, for /diagnostics and the terminal view."""
    code = alarm_rule.reason_code(limits, known and not reason,
                                  wheels.q if wheels is not None else (),
                                  wheels is not None and bool(wheels.tipping), raised)
    if code is alarm_rule.Reason.UNKNOWN:
        return f"{alarm_rule.REASON_UNKNOWN}: {reason or 'rate filter not primed'}"
    if code is alarm_rule.Reason.TIPPING:
        return alarm_rule.REASON_TIPPING
    if code is alarm_rule.Reason.LIFT_OFF:
        low = [name for name, q in zip("ABCD", wheels.q) if not q > limits.min_wheel_load]
        return "lift-off: wheel " + ", ".join(low) + " at or below the limit"
    if code is alarm_rule.Reason.RECOVERING:
        return alarm_rule.REASON_RECOVERING
    return alarm_rule.REASON_OK
