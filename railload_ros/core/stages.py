# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The three stages of the computation, each one arithmetic for batch and live.

1. :class:`Ingest`  strokes + line pressures -> theta2..theta5, actuator torques
   (validated: a bad sample becomes NaN, with a reason, never an exception downstream)
2. :class:`LoadModel`  theta, tau (+ rates) -> W, F_I, M_I, F_Is, M_Is
3. :class:`WheelModel`  loads -> wheel forces, stability, Y/Q, dQ/Q, alarm limits

Each takes whole recordings (numpy arrays, ``xp`` = NUMPY) and one live sample (floats,
``xp`` = SCALAR).  They hold no state from sample to sample: the filters and the alarm
live in :mod:`.live` (sample by sample) and :mod:`.chain` (a whole recording).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from railload_ros.core import alarm as alarm_rule
from railload_ros.core.dynamics import Dynamics
from railload_ros.core.hydraulics import (cylinder_force, friction_torques,
                                         swing_power_flow_factor, swing_torque_per_pascal)
from railload_ros.core.kinematics import Geometry, KinematicsError
from railload_ros.core.names import PRESSURE_LINES, STROKE_NAMES
from railload_ros.core.params import MachineParams
from railload_ros.core.wheel_split import nadal_limit, unloading, wheel_loads, y_over_q
from railload_ros.core.math_namespace import SCALAR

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

    def sample(self, strokes, pressures) -> tuple[str, tuple, tuple, tuple | None]:
        """(reason, theta, tau, linkage) of one live sample: :meth:`check`, then
        :meth:`convert`; NaN and the reason ('' if usable) when it cannot be used."""
        reason = self.check(strokes, pressures)
        if not reason:
            try:
                theta, torques, linkage = self.convert(strokes, pressures, SCALAR)
            except KinematicsError as error:
                reason = str(error)
            else:
                return "", theta, torques, linkage
        return reason, NAN4, NAN4, None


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
    payload_sample: object    # one sample's mass in the bucket [kg] (core.dynamics: m_s)
    payload_weight: object    # its weight D_s in a mean over samples (core.dynamics)
    payload_centre: tuple     # the material's centre (bucket.payload_com) in track_center


class LoadModel:
    """Joint states and torques -> W and the load on the track (paper eq. 4-8)."""

    def __init__(self, params: MachineParams, geometry: Geometry | None = None):
        self.params = params
        self.geometry = geometry or Geometry(params)
        self.dynamics = Dynamics(params, self.geometry)

    def evaluate(self, theta, rate, accel, torques, xp, linkage=None, gravity=None
                 ) -> LoadResult:
        """Loads for one sample or N samples (NaN rates give NaN loads); ``gravity`` in
        track_center (a measured cant and gradient, core.track_tilt), default the
        parameters'.

        The swing torque is the braking one where the platform drives the motor
        (:func:`~railload_ros.core.hydraulics.swing_power_flow_factor`), and the drives'
        friction (params, fitted by ``railload calibrate``) is taken off the measured
        torques (:func:`~railload_ros.core.hydraulics.friction_torques`).
        """
        p = self.params
        if p.swing_efficiency * p.swing_braking_efficiency != 1.0:
            torques = (torques[0] * swing_power_flow_factor(p, torques[0], rate[0], xp),
                       *torques[1:])
        if self.params.has_friction():
            if linkage is None:
                linkage = self.geometry.linkage_velocity(theta[3], xp)
            lost = friction_torques(self.params, self.geometry, theta, rate, linkage, xp)
            torques = tuple(tau - f for tau, f in zip(torques, lost))
        loads = self.dynamics.evaluate(theta, rate, accel, xp, torques=torques,
                                       linkage=linkage, gravity=gravity)
        return LoadResult(loads.edge, loads.digging_force, loads.w_residual, loads.force,
                          loads.moment, loads.static_force, loads.static_moment,
                          loads.payload_sample, loads.payload_weight, loads.payload_centre)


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

