# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The load on the track split onto the four rail wheels A-D, and stability.

Axes and wheels per docs/interfaces.md: A (-L/2, +H/2), B (-L/2, -H/2),
C (+L/2, +H/2), D (+L/2, -H/2) in track_center; Q = -force.z of a wheel (> 0 pressing).

Vertical loads.  With Q = -F_z and the centre of pressure (x_p, y_p) = (M_y/Q, -M_x/Q),
written xi = 2 x_p / L, eta = 2 y_p / H and the wheel signs (xi_k, eta_k) = (+-1, +-1):

* paper (eq. 13-14, least-norm four-point solution, clipped at 0 as the paper does):
  Q_k = Q/4 + x_k M_y / L^2 - y_k M_x / H^2 = Q/4 (1 + xi_k xi + eta_k eta)
* rigid (default): while all four are >= 0 the same; once the wheel opposite the centre
  of pressure would go negative (|xi| + |eta| > 1) it lifts and the machine rests on
  three points, whose loads follow from equilibrium alone:
  the wheel in the centre of pressure's quadrant Q (|xi| + |eta|)/2, its neighbour on
  the same rail Q (1 - |xi|)/2, its neighbour on the same axle Q (1 - |eta|)/2, the
  lifted wheel 0.  Outside the rectangle (|xi| > 1 or |eta| > 1) the machine tips.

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
    # Indicators (bool * float) instead of where(): the same arithmetic for arrays and
    # for the floats of the live path, without a function call per branch.
    three_point = abs_xi + abs_eta > 1.0
    quarter = 0.25 * total
    corner = 0.5 * total * (abs_xi + abs_eta)     # wheel in the centre of pressure's quadrant
    same_axle = 0.5 * total * (1.0 - abs_eta)      # its neighbour on the same axle
    same_rail = 0.5 * total * (1.0 - abs_xi)       # its neighbour on the same rail
    q_paper = []
    q_rigid = []
    lifted = []
    for sign_x, sign_y in WHEEL_SIGNS:
        along, across = sign_x * xi, sign_y * eta
        four = quarter * (1.0 + along + across)
        q_paper.append(xp.maximum(four, 0.0) * pressing)
        same_x, same_y = along >= 0.0, across >= 0.0
        rigid = (same_x * same_y * corner + same_x * (1.0 - same_y) * same_axle
                 + (1.0 - same_x) * same_y * same_rail)
        rigid = four + three_point * (xp.maximum(rigid, 0.0) - four)
        q_rigid.append(rigid * pressing)
        lifted.append(three_point * (1.0 - same_x) * (1.0 - same_y) > 0.5)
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
