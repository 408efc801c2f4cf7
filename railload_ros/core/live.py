# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The chain sample by sample: the stages the three nodes run, and their composition.

* ingest_node: :meth:`.stages.Ingest.sample` (check, strokes -> theta, tau);
* dynamics_node: :class:`LiveLoads` (causal rates, the loads of paper eq. 4-8, payload);
* wheel_load_node: :class:`LiveWheels` (wheel loads, then the one alarm decision,
  :class:`~.decision.AlarmDecision`).

:class:`LiveChain` is exactly these three, in one process (what ``railload bench``
measures as ``core_stream_latency``).  Between nodes only the messages travel: the
bucket linkage that ingest computes is recomputed by dynamics_node (``linkage=None``),
and an unknown sample reaches the next stage as NaN (or, at ingest_node, as a
joint_states message without efforts).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from railload_ros.core.decision import AlarmDecision
from railload_ros.core.kinematics import KinematicsError
from railload_ros.core.names import JOINT_NAMES
from railload_ros.core.params import MachineParams
from railload_ros.core.payload import PayloadFilter
from railload_ros.core.rates import CausalDerivatives
from railload_ros.core.risk import UNKNOWN as FORECAST_UNKNOWN
from railload_ros.core.risk import Forecast
from railload_ros.core.stages import NAN3, NAN4, LoadModel, LoadResult, WheelModel, WheelResult
from railload_ros.core.math_namespace import SCALAR

if TYPE_CHECKING:
    from railload_ros.core.chain import Chain

#: Why the rates, hence the loads, are not known yet.
NOT_PRIMED = "rate filter not primed"
#: Why the load is unknown when it reaches the wheel stage as NaN.
UNKNOWN_LOADS = "invalid input or rate filter not primed"
#: What the load model may raise on input that no check catches.
LOAD_MODEL_ERRORS = (KinematicsError, ValueError, ZeroDivisionError, OverflowError)


def causal_filter(params: MachineParams,
                  current: CausalDerivatives | None = None) -> CausalDerivatives:
    """The live rate filter of the four joints: ``current`` if ``rates.*`` have not
    changed (it keeps its window), otherwise a new one."""
    if (current is not None and current.window == params.causal_window
            and current.max_gap == params.max_gap):
        return current
    return CausalDerivatives(len(JOINT_NAMES), window=params.causal_window,
                             max_gap=params.max_gap)


class LiveLoads:
    """Stage 2 live: the causal rate filter, the load model and the payload filter."""

    def __init__(self, model: LoadModel):
        self.rates: CausalDerivatives | None = None
        self.payload: PayloadFilter | None = None
        self.configure(model)

    def configure(self, model: LoadModel) -> None:
        """Use ``model`` (new parameters); a filter restarts only if its own changed."""
        p = model.params
        self.model = model
        self.rates = causal_filter(p, self.rates)
        if (self.payload is None or self.payload.window != p.payload_window
                or self.payload.clearance != p.payload_clearance):
            self.payload = PayloadFilter(p.payload_window, p.payload_clearance)

    def reset(self) -> None:
        """Restart both filters."""
        self.rates.reset()  # type: ignore[union-attr]
        self.payload.reset()  # type: ignore[union-attr]

    def step(self, stamp: float, theta, torque, linkage=None, gravity=None
             ) -> tuple[LoadResult | None, tuple, tuple, bool, str]:
        """(loads, rate, accel, primed, reason) of one valid sample.

        The loads are NaN until the filter is primed (rate and accel NaN then); None,
        with the reason, if the load model fails on the sample.  ``gravity``: the
        sample's in track_center (core.track_tilt), default the parameters'.
        """
        rate, accel, primed = self.rates.update(stamp, theta)  # type: ignore[union-attr]
        if not primed:
            rate = accel = NAN4
        try:
            loads = self.model.evaluate(theta, rate, accel, torque, SCALAR, linkage, gravity)
        except LOAD_MODEL_ERRORS as error:
            return None, rate, accel, primed, f"load model: {error}"
        self.payload.update(stamp, loads.payload_sample,  # type: ignore[union-attr, arg-type]
                            loads.edge[2], loads.payload_weight)  # type: ignore[arg-type]
        return loads, rate, accel, primed, ""


class LiveWheels:
    """Stage 3 live: the wheel model, then the alarm decision (:attr:`decision`)."""

    def __init__(self, model: WheelModel):
        self.model = model
        self.decision = AlarmDecision(model.params)

    def configure(self, model: WheelModel) -> None:
        """Use ``model`` (new parameters); the alarm keeps its state."""
        self.model = model
        self.decision.configure(model.params)

    def step(self, stamp: float, force, moment, static_force, static_moment,
             unknown: str = "") -> WheelResult | None:
        """The wheels of one sample's loads (None while unknown), and the decision on it.

        Args:
            unknown: why the loads are unknown ('' if they are; a NaN in them makes
                them unknown too).
        """
        wheels = None
        if not unknown:
            if _finite(force, moment, static_force, static_moment):
                wheels = self.model.evaluate(force, moment, static_force, static_moment,
                                             SCALAR)
            else:
                unknown = UNKNOWN_LOADS
        self.decision.update(stamp, wheels, unknown)
        return wheels


def _finite(*vectors) -> bool:
    return all(math.isfinite(value) for vector in vectors for value in vector)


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
    forecast: Forecast = FORECAST_UNKNOWN


class LiveChain:
    """The three live stages of the nodes composed (module docstring)."""

    def __init__(self, chain: Chain):
        self.chain = chain
        self.ingest = chain.ingest
        self.loads = LiveLoads(chain.load_model)
        self.wheels = LiveWheels(chain.wheel_model)

    def reset(self) -> None:
        """Restart: the filters refill and the alarm is unknown until primed."""
        self.loads.reset()
        self.wheels.decision.reset()

    def step(self, stamp: float, strokes, pressures) -> SampleResult:
        """Process one sample: strokes (4 floats), pressures (8 floats, NaN if stale)."""
        reason, theta, torque, linkage = self.ingest.sample(strokes, pressures)
        rate = accel = NAN4
        primed = False
        loads = None
        if not reason:
            loads, rate, accel, primed, reason = self.loads.step(stamp, theta, torque,
                                                                 linkage)
        if loads is None:
            wheels = self.wheels.step(stamp, NAN3, NAN3, NAN3, NAN3, reason)
        else:
            wheels = self.wheels.step(stamp, loads.force, loads.moment, loads.static_force,
                                      loads.static_moment, "" if primed else NOT_PRIMED)
        decision = self.wheels.decision
        return SampleResult(stamp, not reason, primed, reason, theta, rate, accel, torque,
                            loads, wheels, decision.alarm.raised, decision.reason,
                            self.loads.payload.value, decision.forecast_now)  # type: ignore[union-attr]
