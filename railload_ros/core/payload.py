# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The mass of the material in the bucket, weighed live while it is carried.

The material is a body at ``bucket.payload_com`` in the bucket's frame; each sample's
mass m_s comes from the joint torques the members' own weight and motion leave, by
least squares on the in-plane rows (:mod:`.dynamics`, module docstring).  One sample
is as noisy as the pressures; the published value is the mean over the last
``payload.window`` seconds the edge spent ``payload.clearance`` above the top of rail
(out of the soil), restarted each time the bucket leaves the soil, and held while it
is in the soil.  :class:`PayloadFilter` (live) and :func:`payload_series` (batch) are
the same rule.  :func:`bucket_point_acceleration` gives the acceleration of a point of
the bucket (the material's centre, the edge) for the weighing and the calibration.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from railload_ros.core.math_namespace import expi


def bucket_point_acceleration(geometry, point, theta, rate, accel, xp):
    """Acceleration (x, y, z) in track_center [m/s^2] of the bucket's point ``point``
    ([u, w] from O5 as u + 1j*w) (the acceleration of a planar point seen from
    track_center, :mod:`.dynamics` docstring)."""
    p = geometry.params
    _, theta3, theta4, theta5 = theta
    w2, a2 = rate[0], accel[0]
    w3 = rate[1]
    w4 = w3 + rate[2]
    w5 = w4 + rate[3]
    acc3 = accel[1]
    acc4 = acc3 + accel[2]
    acc5 = acc4 + accel[3]
    e3 = expi(theta3, xp)
    e4 = e3 * expi(theta4, xp)
    e5 = e4 * expi(theta5, xp)
    position = geometry.O3 + geometry.s3 * e3 + geometry.s4 * e4 + point * e5
    velocity = 1j * (geometry.s3 * w3 * e3 + geometry.s4 * w4 * e4 + point * w5 * e5)
    acceleration = (geometry.s3 * (1j * acc3 - w3 * w3) * e3
                    + geometry.s4 * (1j * acc4 - w4 * w4) * e4
                    + point * (1j * acc5 - w5 * w5) * e5)
    rho = xp.real(position)
    u_d = xp.real(acceleration) - rho * w2 * w2
    u_e = 2.0 * xp.real(velocity) * w2 + rho * a2
    psi = p.zero_yaw + theta[0]
    cos_psi, sin_psi = xp.cos(psi), xp.sin(psi)
    return (u_d * cos_psi - u_e * sin_psi, u_d * sin_psi + u_e * cos_psi,
            xp.imag(acceleration))


def edge_acceleration(geometry, theta, rate, accel, xp):
    """Acceleration of the cutting edge (x, y, z) in track_center [m/s^2]."""
    return bucket_point_acceleration(geometry, complex(geometry.s5, 0.0), theta, rate, accel,
                                     xp)


class PayloadFilter:
    """The live payload: a mean over the last ``window`` seconds out of the soil, each
    sample's mass weighted by its ``weight`` (``payload_weight`` of :mod:`.dynamics`:
    the mean is then sum N_s / sum D_s)."""

    def __init__(self, window: float, clearance: float):
        self.window = window
        self.clearance = clearance
        self.reset()

    def reset(self) -> None:
        """Forget everything (nothing weighed yet: NaN)."""
        self._samples: deque[tuple[float, float, float]] = deque()
        self._total = 0.0
        self._weights = 0.0
        self.value = math.nan

    def update(self, stamp: float, mass: float, edge_height: float,
               weight: float = 1.0) -> float:
        """Add one sample (NaN mass, height or weight: unknown, skipped); return the
        payload."""
        if not (edge_height == edge_height and mass == mass and weight == weight):
            return self.value
        if edge_height <= self.clearance:
            self._samples.clear()         # in the soil: hold, and start afresh after
            self._total = self._weights = 0.0
            return self.value
        self._samples.append((stamp, mass * weight, weight))
        self._total += mass * weight
        self._weights += weight
        while self._samples and self._samples[0][0] <= stamp - self.window:
            _, numerator, old = self._samples.popleft()
            self._total -= numerator
            self._weights -= old
        self.value = self._total / self._weights
        return self.value


def payload_series(stamps: np.ndarray, masses: np.ndarray, edge_height: np.ndarray,
                   window: float, clearance: float,
                   weights: np.ndarray | None = None) -> np.ndarray:
    """:class:`PayloadFilter` over a whole recording, vectorised: (N,) payloads [kg]
    (``weights`` None: 1 each)."""
    stamps = np.asarray(stamps, dtype=float)
    masses = np.asarray(masses, dtype=float)
    weights = np.ones(len(stamps)) if weights is None else np.asarray(weights, dtype=float)
    with np.errstate(invalid="ignore"):
        known = np.isfinite(masses) & np.isfinite(edge_height) & np.isfinite(weights)
        out_of_soil = known & (edge_height > clearance)
    in_soil = known & ~out_of_soil
    # Each out-of-soil sample belongs to the stretch since the last in-soil sample.
    stretch = np.cumsum(in_soil)
    rows = np.flatnonzero(out_of_soil)
    values = np.full(len(stamps), np.nan)
    if rows.size:
        t, m, s, w = stamps[rows], masses[rows], stretch[rows], weights[rows]
        sums = np.concatenate([[0.0], np.cumsum(m * w)])
        totals = np.concatenate([[0.0], np.cumsum(w)])
        # First row of the window: after stamp - window and in the same stretch.
        first = np.searchsorted(t, t - window, side="right")
        first = np.maximum(first, np.searchsorted(s, s, side="left"))
        last = np.arange(rows.size) + 1
        values[rows] = (sums[last] - sums[first]) / (totals[last] - totals[first])
    # Hold: every sample shows the latest value computed at or before it.
    held = np.where(np.isfinite(values), np.arange(len(stamps)), -1)
    held = np.maximum.accumulate(held)
    out = np.full(len(stamps), np.nan)
    ok = held >= 0
    out[ok] = values[held[ok]]
    return out
