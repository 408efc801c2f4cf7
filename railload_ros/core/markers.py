# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""What RViz shows of the load on the track: the marker geometry, without ROS.

From one total load (F_I, M_I about O in ``track_center``) this computes, with the same
split the alarm uses (:func:`railload_ros.core.wheel_split.wheel_loads`):

* the **support rectangle** A-C-D-B through the four wheel-rail contacts, on the
  top-of-rail plane; red while the machine tips, white otherwise;
* the **centre of pressure** of the vertical load (x = M_y/Q, y = -M_x/Q), a sphere
  coloured by the stability margin (its signed distance to the rectangle's edge);
* each **wheel's load** Q_k as an arrow pressing down onto the rail at its contact point
  (length ``ARROW_PER_NOMINAL`` m for the nominal wheel load, a quarter of the weight),
  with a label, coloured by the wheel's margin to the alarm: red at or below
  ``alarm.min_wheel_load``, amber below ``alarm.warn_fraction`` of the nominal wheel
  load, green above (the levels of the wheel statuses on ``/diagnostics``).

While the load is unknown (NaN) everything is grey and the arrows and the centre of
pressure are left out: a display must not look safe when the monitor does not know.
Positions are in ``track_center`` [m]; colours are RGBA in [0, 1].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from railload_ros.core.names import WHEELS
from railload_ros.core.params import MachineParams
from railload_ros.core.wheel_split import WHEEL_SIGNS, wheel_loads
from railload_ros.core.math_namespace import SCALAR

Point3 = tuple[float, float, float]
RGBA = tuple[float, float, float, float]

#: Arrow length for the nominal wheel load [m] (a quarter of the machine's weight).
ARROW_PER_NOMINAL = 1.0
#: Marker colours (RGBA): the diagnostic levels, and unknown.
RED: RGBA = (0.9, 0.1, 0.1, 1.0)
AMBER: RGBA = (1.0, 0.65, 0.0, 1.0)
GREEN: RGBA = (0.1, 0.75, 0.25, 1.0)
GREY: RGBA = (0.55, 0.55, 0.55, 1.0)
WHITE: RGBA = (0.95, 0.95, 0.95, 1.0)

#: Marker namespaces (one marker id per wheel in the wheel namespaces).
SUPPORT, CENTRE_OF_PRESSURE, WHEEL_LOAD, WHEEL_LABEL = (
    "support", "centre_of_pressure", "wheel_load", "wheel_label")


@dataclass(frozen=True)
class Shape:
    """One marker: ``kind`` is ``line_strip``, ``sphere``, ``arrow`` or ``text``.

    ``points``: the line's vertices, the arrow's tail and head, or the one position of
    a sphere or a text.  ``scale``: line width; sphere diameter; arrow shaft and head
    diameters and head length; text height [m] (as visualization_msgs/Marker reads it).
    ``visible`` False: the marker is to be deleted (nothing known to show).
    """

    namespace: str
    ident: int
    kind: str
    points: tuple[Point3, ...]
    scale: Point3
    color: RGBA
    text: str = ""
    visible: bool = True


def contact_points(params: MachineParams) -> tuple[Point3, ...]:
    """The wheel-rail contacts A, B, C, D in ``track_center`` [m]."""
    half_l, half_h = 0.5 * params.wheelbase, 0.5 * params.gauge
    return tuple((sign_x * half_l, sign_y * half_h, 0.0) for sign_x, sign_y in WHEEL_SIGNS)


def support_outline(params: MachineParams) -> tuple[Point3, ...]:
    """The support rectangle as a closed line A-C-D-B-A (rail A-C, front axle C-D, ...)."""
    a, b, c, d = contact_points(params)
    return (a, c, d, b, a)


def wheel_color(params: MachineParams, q: float) -> RGBA:
    """The colour of a wheel load ``q`` [N] by its margin to the alarm (grey: unknown)."""
    if not math.isfinite(q):
        return GREY
    if not q > params.min_wheel_load:
        return RED
    if q < params.warn_fraction * params.nominal_wheel_load:
        return AMBER
    return GREEN


def margin_color(margin: float, tipping: bool) -> RGBA:
    """The colour of the centre of pressure: red outside the rectangle, else green."""
    if not math.isfinite(margin):
        return GREY
    return RED if tipping or margin <= 0.0 else GREEN


def scene(params: MachineParams, force: Sequence[float], moment: Sequence[float]
          ) -> list[Shape]:
    """The markers of one total load (force [N], moment about O [N*m])."""
    known = all(math.isfinite(value) for value in (*force, *moment)) and -force[2] > 0.0
    contacts = contact_points(params)
    if known:
        loads = wheel_loads(params, tuple(force), tuple(moment), SCALAR)
        q, cop, margin, tipping = loads.q, loads.cop, loads.margin, bool(loads.tipping)
    else:
        q, cop, margin, tipping = (math.nan,) * 4, (math.nan, math.nan), math.nan, True
    outline = GREY if not known else (RED if tipping else WHITE)
    shapes = [Shape(SUPPORT, 0, "line_strip", support_outline(params), (0.03, 0.0, 0.0),
                    outline)]
    shapes.append(Shape(CENTRE_OF_PRESSURE, 0, "sphere", ((cop[0], cop[1], 0.0),),
                        (0.15, 0.15, 0.15), margin_color(margin, tipping),  # type: ignore[arg-type]
                        visible=known))
    nominal = params.nominal_wheel_load
    for k, (wheel, contact) in enumerate(zip(WHEELS, contacts)):
        color = wheel_color(params, q[k])
        length = ARROW_PER_NOMINAL * q[k] / nominal if known else 0.0
        tail = (contact[0], contact[1], contact[2] + length)
        shapes.append(Shape(WHEEL_LOAD, k, "arrow", (tail, contact), (0.06, 0.12, 0.12),
                            color, visible=known and q[k] > 0.0))
        label = f"{wheel.upper()} {q[k] / 1e3:.1f} kN" if known else f"{wheel.upper()} ?"
        shapes.append(Shape(WHEEL_LABEL, k, "text",
                            ((contact[0], contact[1], max(length, 0.0) + 0.25),),
                            (0.0, 0.0, 0.2), color, text=label))
    return shapes
