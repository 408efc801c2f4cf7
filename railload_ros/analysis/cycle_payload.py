# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The payload of each cycle from a whole recording (the live rule is core.payload).

Each sample's mass in the bucket, m_s = N_s / D_s (the material a body at
``bucket.payload_com``), comes from the core chain (``BatchResult.payload_sample`` and
``payload_weight`` D_s, :mod:`railload_ros.core.dynamics`).  A cycle's payload is the
mean of its carrying samples taken as sum N_s / sum D_s (no bias from the noise of the
differentiated accelerations, unlike a median or mean of the ratios): phases ``lift``
and ``swing_out`` (from the end of digging to the start of unloading), the edge at
least :data:`CARRY_CLEARANCE` above ``ground_height`` and accelerating less than
:data:`CARRY_MAX_ACCEL`.  A carry is one unbroken stretch of such phases; the
recording's payload is the same mean over all carrying samples, the total the sum of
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
#: ... and accelerate less than this [m/s^2] (the material's rotational inertia is
#: not modelled, and fast motion is where the model's other errors show most).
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
    usable = (np.isfinite(result.payload_sample) & np.isfinite(result.payload_weight)
              & np.isfinite(result.edge).all(axis=1) & result.valid & result.primed)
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
    weights = result.payload_weight[rows]
    cycles = []
    for index in np.unique(carry[rows]):
        chosen = carry[rows] == index
        if chosen.sum() >= MIN_CARRY_SAMPLES:
            cycles.append(_ratio_of_sums(masses[chosen], weights[chosen]))
    low, high = np.percentile(masses, [25, 75])
    return PayloadEstimate(_ratio_of_sums(masses, weights), float(0.5 * (high - low)),
                           int(rows.size), cycles)


def _ratio_of_sums(masses: np.ndarray, weights: np.ndarray) -> float:
    """sum N_s / sum D_s of samples m_s = N_s / D_s [kg]."""
    return float(np.sum(masses * weights) / np.sum(weights))
