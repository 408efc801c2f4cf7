# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The truth's support: four unilateral wheel contacts under a compliant undercarriage.

Four wheels on two rails are statically indeterminate: how a load on the track divides
onto them depends on the stiffnesses.  The truth solves it from a small-deflection
model of its own (no code shared with the estimator's wheel split):

* wheel k at (x_k, y_k) in track_center (A (-L/2, +H/2), B (-L/2, -H/2), C (+L/2, +H/2),
  D (+L/2, -H/2)) rests on a vertical spring of stiffness ``k_k`` (tyre of the rail
  wheel, rail-gear spring, rail and sleeper), a unilateral contact: it pushes, never
  pulls (Q_k = k_k * delta_k while the deflection delta_k > 0, else 0: lifted);
* the undercarriage moves by a heave u (down), a pitch a and a roll per part:
  delta_k = u + x_k * a + y_k * b_axle(k), where the rear and the front axle each roll
  with b_rear, b_front and the chassis under the slewing ring with b_chassis;
* the chassis is a torsion beam between the axles (``chassis_torsion`` k_t end to end,
  N*m/rad; infinite = rigid): each half, slewing ring to axle, has 2 k_t;
* an axle is locked (its roll joined to the chassis by that half) or oscillating
  (``oscillating_axle``: a free pivot about x, it carries no roll moment);
* the machine's load on the track (F_I, M_I about O) enters at the slewing ring: the
  generalised forces on (u, a, b_chassis) are (-F_z, M_y, -M_x), from the virtual work
  of the vertical load (Q = -force.z; M_x = -sum y_k Q_k, M_y = sum x_k Q_k).

The equilibrium K q = f of each set of wheels in contact is linear; the active set is
the one whose forces are all >= 0 with every lifted wheel clear of its rail
(delta_k <= 0): a linear complementarity problem with a positive definite K, whose
solution is unique.  With four wheels, the 15 sets are tried, largest first.  When no
set can hold the load (the centre of pressure outside what the wheels in contact span)
the machine is tipping: no static answer, NaN loads and ``tipping`` True.

Cant: track_center is the track's frame (tilted with the rails), the contact normals
are its z axis; the cant shows in the load itself (gravity tilted, F_I's y component).

Lateral and longitudinal forces (a stated assumption, not solved from stiffness): the
braked wheels share F_x in proportion to their contact force (equal use of adhesion);
each axle's wheelset, with the lateral play of its flanges, touches one rail with one
flange, the left wheel's for a force to +y, the right one's for -y.  The two axle
forces then follow from statics alone: their sum is F_y and their moment about O
balances M_z less the longitudinal forces' part,
Y_rear = F_y/2 - M_z'/L, Y_front = F_y/2 + M_z'/L, M_z' = M_z + sum y_k X_k.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from railload_ros.core.params import ParameterError

#: Wheel positions as signs of (L/2, H/2), in the order A, B, C, D.
WHEEL_SIGNS = ((-1.0, 1.0), (-1.0, -1.0), (1.0, 1.0), (1.0, -1.0))
#: The axle of each wheel: 0 rear (A, B), 1 front (C, D).
WHEEL_AXLE = (0, 0, 1, 1)
#: Choices of ``oscillating_axle``.
AXLE_CHOICES = ("none", "front", "rear")
#: Default vertical stiffness of one wheel contact [N/m]: assumed, rail-gear spring in
#: series with wheel, rail and sleeper of a rail-road machine, ~ 1e7 N/m (the split of a
#: rigid chassis does not depend on it, only on the ratios).
DEFAULT_STIFFNESS = 1.0e7
#: Relative tolerance of the complementarity conditions (force >= 0, gap >= 0).
TOLERANCE = 1e-12


@dataclass(frozen=True)
class Support:
    """The undercarriage's compliance (module docstring).

    Attributes:
        stiffness: vertical stiffness of each wheel contact A, B, C, D [N/m].
        chassis_torsion: torsional stiffness of the chassis, axle to axle [N*m/rad]
            (``math.inf``: rigid).
        oscillating_axle: "none" (both locked), "front" or "rear".
    """

    stiffness: tuple[float, float, float, float] = (DEFAULT_STIFFNESS,) * 4
    chassis_torsion: float = math.inf
    oscillating_axle: str = "none"

    def __post_init__(self):
        if len(self.stiffness) != 4 or not all(math.isfinite(k) and k > 0.0
                                               for k in self.stiffness):
            raise ParameterError(f"wheel stiffness {self.stiffness!r}: expected four "
                                 "finite numbers > 0 [N/m]")
        if not self.chassis_torsion > 0.0:
            raise ParameterError(f"chassis torsion {self.chassis_torsion!r}: must be > 0 "
                                 "[N*m/rad] (.inf: rigid)")
        if self.oscillating_axle not in AXLE_CHOICES:
            raise ParameterError(f"oscillating axle {self.oscillating_axle!r}: choose one of "
                                 f"{', '.join(AXLE_CHOICES)}")


#: Equal stiffness, rigid chassis, both axles locked.
RIGID = Support()


@dataclass
class ContactForces:
    """The forces of the four wheels on the rails, N samples (order A, B, C, D)."""

    q: np.ndarray          # (N, 4) vertical contact force Q = -force.z [N]; NaN tipping
    x: np.ndarray          # (N, 4) longitudinal force on the rail [N]
    y: np.ndarray          # (N, 4) lateral (flange) force on the rail, Y = force.y [N]
    lifted: np.ndarray     # (N, 4) bool: the wheel carries nothing (clear of its rail)
    tipping: np.ndarray    # (N,) bool: no set of wheels holds the load statically
    deflection: np.ndarray  # (N, 4) delta_k [m] (< 0: the gap of a lifted wheel)


class _Layout:
    """The generalised coordinates of a support: u, a and the roll groups."""

    def __init__(self, support: Support, wheelbase: float, gauge: float):
        # Roll variables 0 chassis, 1 rear axle, 2 front axle; links chassis-axle.
        links = []
        for axle, name in ((1, "rear"), (2, "front")):
            if support.oscillating_axle == name:
                continue  # a free pivot: no link
            links.append((0, axle, 2.0 * support.chassis_torsion))
        groups = [0, 1, 2]
        for i, j, k in links:
            if math.isinf(k):
                old, new = groups[j], groups[i]
                groups = [new if g == old else g for g in groups]
        names = sorted(set(groups))
        self.roll_of = [2 + names.index(g) for g in groups]   # coordinate of each roll
        self.size = 2 + len(names)
        self.springs = [(self.roll_of[i], self.roll_of[j], k) for i, j, k in links
                        if math.isfinite(k)]
        self.stiffness = np.array(support.stiffness, dtype=float)
        rows = np.zeros((4, self.size))
        for wheel, (sign_x, sign_y) in enumerate(WHEEL_SIGNS):
            rows[wheel, 0] = 1.0
            rows[wheel, 1] = sign_x * 0.5 * wheelbase
            rows[wheel, self.roll_of[1 + WHEEL_AXLE[wheel]]] += sign_y * 0.5 * gauge
        self.rows = rows                       # delta = rows @ q
        self.chassis = self.roll_of[0]

    def matrix(self, active: tuple[int, ...]) -> np.ndarray:
        """K of the wheels ``active`` and the chassis springs."""
        matrix = np.zeros((self.size, self.size))
        for wheel in active:
            row = self.rows[wheel]
            matrix += self.stiffness[wheel] * np.outer(row, row)
        for i, j, k in self.springs:
            matrix[i, i] += k
            matrix[j, j] += k
            matrix[i, j] -= k
            matrix[j, i] -= k
        return matrix


def contact_forces(wheelbase: float, gauge: float, force: np.ndarray, moment: np.ndarray,
                   support: Support = RIGID) -> ContactForces:
    """The wheels' contact forces under the load (F_I, M_I about O, (N, 3) each).

    Raises:
        ValueError: arrays of the wrong shape or a non-positive wheelbase or gauge.
    """
    force = np.atleast_2d(np.asarray(force, dtype=float))
    moment = np.atleast_2d(np.asarray(moment, dtype=float))
    if force.shape != moment.shape or force.shape[1:] != (3,):
        raise ValueError(f"force {force.shape} and moment {moment.shape}: expected (N, 3) "
                         "each")
    if not (wheelbase > 0.0 and gauge > 0.0):
        raise ValueError(f"wheelbase {wheelbase}, gauge {gauge}: both must be > 0")
    layout = _Layout(support, wheelbase, gauge)
    count = len(force)
    load = -force[:, 2]
    generalised = np.zeros((count, layout.size))
    generalised[:, 0] = load
    generalised[:, 1] = moment[:, 1]
    generalised[:, layout.chassis] = -moment[:, 0]
    scale = np.maximum(np.abs(load), np.hypot(moment[:, 0] / gauge, moment[:, 1] / wheelbase))
    scale = np.where(scale > 0.0, scale, 1.0)
    gap_scale = scale / float(layout.stiffness.min())
    q = np.full((count, 4), np.nan)
    deflection = np.full((count, 4), np.nan)
    found = np.zeros(count, dtype=bool)
    for size in (4, 3, 2, 1):
        for active in itertools.combinations(range(4), size):
            matrix = layout.matrix(active)
            if np.linalg.matrix_rank(matrix, tol=1e-9 * np.abs(matrix).max()) < layout.size:
                continue  # these wheels cannot hold every load (a mechanism)
            coordinates = np.linalg.solve(matrix, generalised.T).T
            delta = coordinates @ layout.rows.T
            contact = np.zeros((count, 4))
            idle = [wheel for wheel in range(4) if wheel not in active]
            for wheel in active:
                contact[:, wheel] = layout.stiffness[wheel] * delta[:, wheel]
            admissible = ~found
            for wheel in active:
                admissible &= contact[:, wheel] >= -TOLERANCE * scale
            for wheel in idle:
                admissible &= delta[:, wheel] <= TOLERANCE * gap_scale
            q[admissible] = np.maximum(contact[admissible], 0.0)
            deflection[admissible] = delta[admissible]
            found |= admissible
    tipping = ~found
    lifted = np.zeros((count, 4), dtype=bool)
    lifted[found] = q[found] <= 0.0
    longitudinal, lateral = _tangential(wheelbase, gauge, force, moment, q)
    return ContactForces(q=q, x=longitudinal, y=lateral, lifted=lifted, tipping=tipping,
                         deflection=deflection)


def _tangential(wheelbase: float, gauge: float, force: np.ndarray, moment: np.ndarray,
                q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """X and Y of every wheel (module docstring: shared F_x, one flange per axle)."""
    total = q.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        share = np.where(total > 0.0, force[:, 0] / total, np.nan)
    longitudinal = share[:, None] * q
    y_signs = np.array([s for _, s in WHEEL_SIGNS])
    residual = moment[:, 2] + 0.5 * gauge * (longitudinal @ y_signs)
    rear = 0.5 * force[:, 1] - residual / wheelbase
    front = 0.5 * force[:, 1] + residual / wheelbase
    lateral = np.stack([np.maximum(rear, 0.0), np.minimum(rear, 0.0),
                        np.maximum(front, 0.0), np.minimum(front, 0.0)], axis=1)
    return longitudinal, lateral


def linear_wheel_loads(wheelbase: float, gauge: float, force: np.ndarray, moment: np.ndarray,
                       support: Support = RIGID) -> np.ndarray:
    """(N, 4) the contact forces with every wheel held to its rail (bilateral: may be
    < 0), for calibrating a load that brings a wheel near lift-off from above."""
    force = np.atleast_2d(np.asarray(force, dtype=float))
    moment = np.atleast_2d(np.asarray(moment, dtype=float))
    layout = _Layout(support, wheelbase, gauge)
    generalised = np.zeros((len(force), layout.size))
    generalised[:, 0] = -force[:, 2]
    generalised[:, 1] = moment[:, 1]
    generalised[:, layout.chassis] = -moment[:, 0]
    coordinates = np.linalg.solve(layout.matrix((0, 1, 2, 3)), generalised.T).T
    return (coordinates @ layout.rows.T) * layout.stiffness


def support_from_flat(values: Mapping[str, Any], source: str = "") -> tuple[Support, set[str]]:
    """The ``truth.support.*`` parameters (keys without the ``truth.`` prefix) and the
    keys it used.

    Raises:
        ParameterError: a value of the wrong type.
    """
    used = set()
    where = f" in {source}" if source else ""
    stiffness = (DEFAULT_STIFFNESS,) * 4
    if "support.wheel_stiffness" in values:
        used.add("support.wheel_stiffness")
        value = values["support.wheel_stiffness"]
        if (not isinstance(value, (list, tuple)) or len(value) != 4
                or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in value)):
            raise ParameterError(f"parameter 'truth.support.wheel_stiffness' = {value!r}"
                                 f"{where}: expected a list of 4 numbers [N/m]")
        stiffness = tuple(float(v) for v in value)
    torsion = math.inf
    if "support.chassis_torsion" in values:
        used.add("support.chassis_torsion")
        value = values["support.chassis_torsion"]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"parameter 'truth.support.chassis_torsion' = {value!r}"
                                 f"{where}: expected a number [N*m/rad] (.inf: rigid)")
        torsion = float(value)
    axle = "none"
    if "support.oscillating_axle" in values:
        used.add("support.oscillating_axle")
        axle = values["support.oscillating_axle"]
        if not isinstance(axle, str):
            raise ParameterError(f"parameter 'truth.support.oscillating_axle' = {axle!r}"
                                 f"{where}: expected one of {', '.join(AXLE_CHOICES)}")
    try:
        return Support(stiffness, torsion, axle), used
    except ParameterError as error:
        raise ParameterError(f"truth.support{where}: {error}") from None
