# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""core/markers.py: the RViz geometry against statics worked out by hand.

A weight W standing at a point p of the top-of-rail plane loads the track with
F = (0, 0, -W) and M = p x F; its centre of pressure is p, the wheel loads sum to W and
their moments about O are M (checked here with numpy, not with the split's formulas).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.core.markers import (
    AMBER,
    ARROW_PER_NOMINAL,
    CENTRE_OF_PRESSURE,
    GREEN,
    GREY,
    RED,
    SUPPORT,
    WHEEL_LABEL,
    WHEEL_LOAD,
    contact_points,
    scene,
    support_outline,
    wheel_color,
)
from railload_ros.core.params import load_params

#: Positions and forces are reproduced to rounding of a few operations on ~1e5 N.
TOLERANCE = 1e-9


@pytest.fixture(scope="module")
def params():
    return load_params()


def load_at(point, weight):
    force = np.array([0.0, 0.0, -weight])
    moment = np.cross(np.array([point[0], point[1], 0.0]), force)
    return tuple(force), tuple(moment)


def by_namespace(shapes, namespace):
    return sorted((s for s in shapes if s.namespace == namespace), key=lambda s: s.ident)


def test_the_rectangle_runs_through_the_contracts_contact_points(params):
    half_l, half_h = params.wheelbase / 2, params.gauge / 2
    assert contact_points(params) == ((-half_l, half_h, 0.0), (-half_l, -half_h, 0.0),
                                      (half_l, half_h, 0.0), (half_l, -half_h, 0.0))
    outline = np.array(support_outline(params))
    assert (outline[0] == outline[-1]).all()
    sides = np.linalg.norm(np.diff(outline, axis=0), axis=1)
    # A-C and D-B along the rails (L), C-D and B-A across (H): a rectangle, no diagonal.
    assert sides == pytest.approx([params.wheelbase, params.gauge, params.wheelbase,
                                   params.gauge])


@pytest.mark.parametrize("point", [(0.0, 0.0), (0.8, 0.2), (-1.1, -0.4), (1.5, 0.6)])
def test_centre_of_pressure_and_wheel_arrows_follow_the_statics(params, point):
    weight = params.total_mass * 9.81
    force, moment = load_at(point, weight)
    shapes = scene(params, force, moment)
    (cop,) = by_namespace(shapes, CENTRE_OF_PRESSURE)
    assert cop.visible and cop.points[0][:2] == pytest.approx(point, abs=TOLERANCE)
    arrows = by_namespace(shapes, WHEEL_LOAD)
    q = []
    for arrow, contact in zip(arrows, contact_points(params)):
        tail, head = np.array(arrow.points[0]), np.array(arrow.points[1])
        assert head == pytest.approx(contact)            # pressing on the rail
        assert tail[:2] == pytest.approx(contact[:2])     # straight down
        q.append((tail[2] - head[2]) / ARROW_PER_NOMINAL * params.nominal_wheel_load)
    q = np.array(q)
    assert q.sum() == pytest.approx(weight, rel=TOLERANCE)
    r = np.array(contact_points(params))
    wheel_forces = np.column_stack([np.zeros(4), np.zeros(4), -q])
    assert np.cross(r, wheel_forces).sum(axis=0) == pytest.approx(moment, abs=1e-6 * weight)


def test_colours_follow_the_margin_to_the_alarm(params):
    nominal, limit = params.nominal_wheel_load, params.min_wheel_load
    assert wheel_color(params, limit) == RED
    assert wheel_color(params, limit + 1.0) == (
        AMBER if limit + 1.0 < params.warn_fraction * nominal else GREEN)
    assert wheel_color(params, nominal) == GREEN
    assert wheel_color(params, math.nan) == GREY


def test_a_machine_tipping_over_rail_a_c_shows_red(params):
    # The centre of pressure beyond the left rail: wheels B and D lift.
    force, moment = load_at((0.0, params.gauge / 2 + 0.2), params.total_mass * 9.81)
    shapes = scene(params, force, moment)
    (outline,) = by_namespace(shapes, SUPPORT)
    (cop,) = by_namespace(shapes, CENTRE_OF_PRESSURE)
    assert outline.color == RED and cop.color == RED
    labels = by_namespace(shapes, WHEEL_LABEL)
    assert [labels[k].color for k in (1, 3)] == [RED, RED]


def test_an_unknown_load_is_grey_and_shows_no_loads(params):
    shapes = scene(params, (math.nan,) * 3, (math.nan,) * 3)
    assert {s.color for s in shapes} == {GREY}
    assert not any(s.visible for s in shapes if s.namespace in (WHEEL_LOAD,
                                                                 CENTRE_OF_PRESSURE))
    assert all(s.text.endswith("?") for s in by_namespace(shapes, WHEEL_LABEL))
