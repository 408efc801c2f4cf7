# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The payload of each cycle from a whole recording (the live rule is core.payload).

Each sample's mass in the bucket, m = W.(g - u_edge) / |g - u_edge|^2, comes from the
core chain (``BatchResult.payload_sample``, :mod:`railload_ros.core.payload`).  A cycle's
payload is the median of its carrying samples: phases ``lift`` and ``swing_out`` (from
the end of digging to the start of unloading), the edge at least
:data:`CARRY_CLEARANCE` above ``ground_height`` and accelerating less than
:data:`CARRY_MAX_ACCEL`.  A carry is one unbroken stretch of such phases; the
recording's payload is the median over all carrying samples, the total the sum of
the cycles'.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from railload_ros.core.chain import BatchResult
from railload_ros.core.kinematics import Geometry
from railload_ros.core.params import MachineParams
from railload_ros.core.payload import edge_acceleration
from railload_ros.core.math_namespace import NUMPY

from .phases import Phases

#: The bucket edge must be this far above ``ground_height`` for a carrying sample [m].
CARRY_CLEARANCE = 0.5
#: ... and accelerate less than this [m/s^2] (the payload is lumped at the edge, so
#: its inertia is modelled only roughly).
CARRY_MAX_ACCEL = 2.0
#: A carry with fewer samples than this has no payload.
MIN_CARRY_SAMPLES = 3


@dataclass
class PayloadEstimate:
    """:func:`estimate_payload`'s result [kg]."""

    payload: float
    spread: float
    """Half the interquartile range of the per-sample estimates."""
    samples: int
    cycles: list[float] = field(default_factory=list)
    """Per carry, in the order of the recording."""

    @property
    def total(self) -> float:
        """Sum of the cycles' payloads (0 without a carry)."""
        return float(sum(self.cycles))


def estimate_payload(result: BatchResult, t: np.ndarray, phases: Phases, params: MachineParams,
                     *, ground_height: float = 0.0) -> PayloadEstimate:
    """The mass in the bucket while it is carried, per cycle (module docstring)."""
    usable = (np.isfinite(result.payload_sample) & np.isfinite(result.edge).all(axis=1)
              & result.valid & result.primed)
    carrying = usable & phases.mask("lift", "swing_out")
    carrying &= np.where(usable, result.edge[:, 2], -np.inf) > ground_height + CARRY_CLEARANCE
    starts = carrying & ~np.concatenate([[False], carrying[:-1]])
    carry = np.cumsum(starts)
    rows = np.flatnonzero(carrying)
    if rows.size:
        accel = np.stack(edge_acceleration(Geometry(params), tuple(result.theta[rows].T),
                                           tuple(result.rate[rows].T),
                                           tuple(result.accel[rows].T), NUMPY), axis=1)
        with np.errstate(invalid="ignore"):
            rows = rows[np.linalg.norm(accel, axis=1) < CARRY_MAX_ACCEL]
    if rows.size < MIN_CARRY_SAMPLES:
        return PayloadEstimate(math.nan, math.nan, 0)
    masses = result.payload_sample[rows]
    cycles = []
    for index in np.unique(carry[rows]):
        chosen = masses[carry[rows] == index]
        if chosen.size >= MIN_CARRY_SAMPLES:
            cycles.append(float(np.median(chosen)))
    low, median, high = np.percentile(masses, [25, 50, 75])
    return PayloadEstimate(float(median), float(0.5 * (high - low)), int(rows.size), cycles)
