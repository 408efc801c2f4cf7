# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The load on the track split onto the four rail wheels A-D, and stability.

Axes and wheels per docs/interfaces.md: A (-L/2, +H/2), B (-L/2, -H/2),
C (+L/2, +H/2), D (+L/2, -H/2) in track_center; Q = -force.z of a wheel (> 0 pressing).

Vertical loads.  With Q = -F_z and the centre of pressure (x_p, y_p) = (M_y/Q, -M_x/Q),
written xi = 2 x_p / L, eta = 2 y_p / H and the wheel signs (xi_k, eta_k) = (+-1, +-1):

* paper (eq. 13-14, least-norm four-point solution, clipped at 0 as the paper does):
  Q_k = Q/4 + x_k M_y / L^2 - y_k M_x / H^2 = Q/4 (1 + xi_k xi + eta_k eta)
* rigid (default): the split of the machine's own support (``support.*``: the wheel
  stiffnesses k_k, the chassis' torsional compliance C, an oscillating axle).  Every
  split in equilibrium with (Q, xi, eta) is the least-norm one plus a warp w (the one
  load pattern with no resultant, the wheel signs s_k = xi_k eta_k):

      Q_k = Q/4 (n_k + s_k w),   n_k = 1 + xi_k xi + eta_k eta,   w = sum s_k Q_k / Q.

  Four unilateral springs under axles joined by a torsion beam (each half 2/C, the
  load entering at the slewing ring between them) take the w of least complementary
  energy (Menabrea: sum Q_k^2 / (2 k_k) + the two halves' torques T^2 C / 4, T = H/2
  times the difference of an axle's two wheel loads) among those with every Q_k >= 0.
  Its unconstrained minimum is linear in the load,

      w_e = w_0 + w_xi xi + w_eta eta = -(sum s_k/k_k + xi sum eta_k/k_k
            + eta sum xi_k/k_k) / (sum 1/k_k + 4 C (H/2)^2),

  zero for equal stiffnesses (the paper's split, eq. 13-14); the constrained one is w_e
  clipped to the interval where every Q_k >= 0 (the energy is a parabola in w), so a
  wheel whose elastic load would go negative lifts and the other three carry the load
  by equilibrium alone, whatever the stiffnesses (the three-point split).  An axle on a
  free pivot carries no roll moment: its two wheels share equally, w = -eta (front) or
  +eta (rear), statically determinate; if that leaves a wheel < 0 the machine tips about
  the locked axle and the pivot.  The interval is empty once the centre of pressure is
  outside the rectangle (|xi| > 1 or |eta| > 1): the machine tips.

Lateral (flange) loads, eq. 9-12 with correction 2: the longitudinal force F_x is shared
in proportion to the vertical loads; what is left of the yaw moment,
M_z' = M_z + sum y_k F_xk, goes to the axles as F_y/2 -+ M_z'/L (rear -, front +); a
positive axle force is carried by the left wheel (A, C), a negative one by the right
wheel (B, D).  With all wheels down, sum F_k = F_I and sum r_k x F_k = M_I exactly.

Stability margin: signed distance of the centre of pressure to the edge of the support
rectangle (> 0 inside).  Y/Q per wheel against Nadal's limit
(tan b - mu) / (1 + mu tan b).  Wheel unloading dQ/Q = (Q_static - Q) / Q_static.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

from railload_ros.core.params import MachineParams
from railload_ros.core.math_namespace import SCALAR

#: Wheel contact signs (xi_k, eta_k): x_k = xi_k L/2, y_k = eta_k H/2.
WHEEL_SIGNS = ((-1.0, 1.0), (-1.0, -1.0), (1.0, 1.0), (1.0, -1.0))


@dataclass
class WheelLoads:
    """Per-wheel loads (4-tuples in the order A, B, C, D) and stability figures."""

    fx: tuple            # longitudinal force on the rail [N]
    fy: tuple            # Y, lateral force on the rail [N]
    q: tuple             # Q, vertical load (model chosen by alarm.split) [N]
    q_paper: tuple       # eq. 13-14 clipped at 0 [N]
    q_rigid: tuple       # three-point after lift-off [N]
    cop: tuple           # centre of pressure (x, y) in track_center [m]
    margin: object       # stability margin [m], < 0 outside the rectangle
    tipping: object      # centre of pressure outside the rectangle (or Q <= 0)
    lifted: tuple        # rigid model: the wheel has lifted (Q_k four-point < 0)


def nadal_limit(params: MachineParams) -> float:
    """Nadal's limit of Y/Q for the wheel's flange angle and friction."""
    tangent = math.tan(params.flange_angle)
    mu = params.flange_friction
    return (tangent - mu) / (1.0 + mu * tangent)


def wheel_loads(params: MachineParams, force, moment, xp, *, split: str | None = None
                ) -> WheelLoads:
    """Split the load (F_I, M_I about O, track_center) onto the wheels.

    Args:
        params: machine parameters (wheelbase, gauge, alarm.split).
        force, moment: 3-tuples of arrays or floats.
        xp: the namespace of the arguments.
        split: "rigid" or "paper" for ``q`` and the lateral split (default: the
            parameter ``alarm.split``).
    """
    half_l, half_h = 0.5 * params.wheelbase, 0.5 * params.gauge
    fx, fy, fz = force
    mx, my, mz = moment
    total = -fz
    pressing = total > 0.0
    safe_total = xp.where(pressing, total, 1.0)
    x_p = my / safe_total
    y_p = -mx / safe_total
    xi = x_p / half_l
    eta = y_p / half_h
    abs_xi, abs_eta = xp.abs(xi), xp.abs(eta)
    if xp is SCALAR:
        tipping = bool(abs_xi > 1.0 or abs_eta > 1.0 or not pressing)
    else:
        tipping = (abs_xi > 1.0) | (abs_eta > 1.0) | ~pressing
    # The warp of the machine's support (module docstring), clipped to where all wheels
    # press: A and D (s = -1) bound it from above, B and C (s = +1) from below.  Written
    # out per wheel: this is the live path's inner loop.
    w_0, w_xi, w_eta, fixed = _support_warp(params)
    n_a, n_b = 1.0 - xi + eta, 1.0 - xi - eta
    n_c, n_d = 1.0 + xi + eta, 1.0 + xi - eta
    elastic = w_0 + w_xi * xi + w_eta * eta
    above = xp.minimum(n_a, n_d)
    below = -xp.minimum(n_b, n_c)
    if fixed:
        warp = elastic
        if xp is SCALAR:
            tipping = bool(tipping or elastic > above or elastic < below)
        else:
            tipping = tipping | (elastic > above) | (elastic < below)
    else:
        warp = xp.minimum(xp.maximum(elastic, below), above)
    scale = 0.25 * total * pressing
    q_paper = (xp.maximum(scale * n_a, 0.0), xp.maximum(scale * n_b, 0.0),
               xp.maximum(scale * n_c, 0.0), xp.maximum(scale * n_d, 0.0))
    q_rigid = (xp.maximum(scale * (n_a - warp), 0.0), xp.maximum(scale * (n_b + warp), 0.0),
               xp.maximum(scale * (n_c + warp), 0.0), xp.maximum(scale * (n_d - warp), 0.0))
    if xp is SCALAR:
        lifted = (pressing and n_a < elastic, pressing and n_b < -elastic,
                  pressing and n_c < -elastic, pressing and n_d < elastic)
    else:
        lifted = (pressing & (n_a < elastic), pressing & (n_b < -elastic),
                  pressing & (n_c < -elastic), pressing & (n_d < elastic))
    q = q_rigid if (split or params.split) == "rigid" else q_paper

    # Longitudinal: shared in proportion to the vertical loads.
    share = xp.where(pressing, fx / safe_total, 0.0)
    fx_k = [share * qk for qk in q]
    # Yaw moment left after the longitudinal forces, to the axles (eq. 9-12).
    residual_yaw = mz + half_h * (fx_k[0] - fx_k[1] + fx_k[2] - fx_k[3])
    rear = 0.5 * fy - residual_yaw / params.wheelbase
    front = 0.5 * fy + residual_yaw / params.wheelbase
    fy_k = (xp.maximum(rear, 0.0), xp.minimum(rear, 0.0),
            xp.maximum(front, 0.0), xp.minimum(front, 0.0))

    # Signed distance to the rectangle's edge.
    out_x = xp.maximum(xp.abs(x_p) - half_l, 0.0)
    out_y = xp.maximum(xp.abs(y_p) - half_h, 0.0)
    inside = xp.minimum(half_l - xp.abs(x_p), half_h - xp.abs(y_p))
    margin = xp.where(tipping, -xp.sqrt(out_x * out_x + out_y * out_y), inside)
    margin = xp.where(pressing, margin, -math.inf)
    return WheelLoads(fx=tuple(fx_k), fy=fy_k, q=tuple(q), q_paper=tuple(q_paper),
                      q_rigid=tuple(q_rigid), cop=(x_p, y_p), margin=margin,
                      tipping=tipping, lifted=tuple(lifted))


#: The last parameters' warp coefficients (the live path asks twice per sample).
_LAST_WARP: list = [None, None]


def _support_warp(params: MachineParams) -> tuple[float, float, float, bool]:
    if _LAST_WARP[0] is not params:
        _LAST_WARP[1] = warp_coefficients(params.wheel_stiffness, params.chassis_compliance,
                                          params.oscillating_axle, params.gauge)
        _LAST_WARP[0] = params
    return _LAST_WARP[1]


@lru_cache(maxsize=16)
def warp_coefficients(stiffness: tuple[float, float, float, float], compliance: float,
                      oscillating_axle: str, gauge: float) -> tuple[float, float, float, bool]:
    """The support's elastic warp w_e = w_0 + w_xi xi + w_eta eta (module docstring).

    Args:
        stiffness: k_A..k_D [N/m] (only their ratios matter).
        compliance: C, the chassis' torsional compliance axle to axle [rad/(N*m)].
        oscillating_axle: "none", "front" or "rear".
        gauge: H [m].

    Returns:
        (w_0, w_xi, w_eta, fixed): ``fixed`` when an oscillating axle fixes w (a wheel
        cannot lift without the machine tipping).
    """
    if oscillating_axle == "front":
        return 0.0, 0.0, -1.0, True        # Q_C = Q_D
    if oscillating_axle == "rear":
        return 0.0, 0.0, 1.0, True         # Q_A = Q_B
    flex = [1.0 / k for k in stiffness]
    denominator = sum(flex) + 4.0 * compliance * (0.5 * gauge) ** 2
    shape = sum(sx * sy * f for (sx, sy), f in zip(WHEEL_SIGNS, flex))
    by_xi = sum(sy * f for (_, sy), f in zip(WHEEL_SIGNS, flex))     # s_k xi_k = eta_k
    by_eta = sum(sx * f for (sx, _), f in zip(WHEEL_SIGNS, flex))     # s_k eta_k = xi_k
    return -shape / denominator, -by_xi / denominator, -by_eta / denominator, False


def y_over_q(lateral, vertical, xp):
    """|Y|/Q of one wheel; infinite for a flange force on an unloaded wheel."""
    loaded = vertical > 0.0
    ratio = xp.abs(lateral) / xp.where(loaded, vertical, 1.0)
    return xp.where(loaded, ratio, xp.where(xp.abs(lateral) > 0.0, math.inf, 0.0))


def unloading(vertical, static_vertical, xp):
    """Wheel unloading dQ/Q = (Q_static - Q)/Q_static (> 0: lighter than static)."""
    loaded = static_vertical > 0.0
    return xp.where(loaded, (static_vertical - vertical)
                    / xp.where(loaded, static_vertical, 1.0), 0.0)
