# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Strokes <-> joint angles through the cylinder triangles and the bucket four-bar."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.core.kinematics import Geometry, KinematicsError
from railload_ros.core.params import load_params
from railload_ros.core.math_namespace import NUMPY, SCALAR

PARAMS = load_params()
GEO = Geometry(PARAMS)
CYLINDERS = (PARAMS.boom_cylinder, PARAMS.stick_cylinder, PARAMS.bucket_cylinder)


def _grid(count=2001):
    return [np.linspace(c.min_length, c.max_length, count) for c in CYLINDERS]


def test_stroke_angle_stroke_round_trip_over_the_whole_range():
    strokes = _grid()
    angles = GEO.angles_from_strokes(*strokes, NUMPY)
    back = GEO.strokes_from_angles(*angles, NUMPY)
    for original, again in zip(strokes, back):
        assert np.abs(again - original).max() < 1e-9


def test_angles_stay_in_the_joint_ranges_and_are_monotonic_in_the_stroke():
    for angles, member in zip(GEO.angles_from_strokes(*_grid(), NUMPY),
                              (PARAMS.boom, PARAMS.stick, PARAMS.bucket)):
        assert member.angle_min <= angles.min() and angles.max() <= member.angle_max
        steps = np.diff(angles)
        assert np.all(steps > 0) or np.all(steps < 0)


def test_scalar_and_array_paths_agree():
    strokes = [s[::97] for s in _grid()]
    batch = GEO.angles_from_strokes(*strokes, NUMPY)
    for i in range(len(strokes[0])):
        live = GEO.angles_from_strokes(*(float(s[i]) for s in strokes), SCALAR)
        assert np.allclose(live, [b[i] for b in batch], rtol=0, atol=1e-12)


def test_levers_are_the_derivative_of_the_stroke():
    angles = [np.linspace(m.angle_min + 0.1, m.angle_max - 0.1, 50)
              for m in (PARAMS.boom, PARAMS.stick, PARAMS.bucket)]
    strokes = GEO.strokes_from_angles(*angles, NUMPY)
    levers = GEO.levers(*angles, *strokes, NUMPY)[:3]
    step = 1e-6
    for j in range(3):
        plus = [a + step * (k == j) for k, a in enumerate(angles)]
        minus = [a - step * (k == j) for k, a in enumerate(angles)]
        numeric = (GEO.strokes_from_angles(*plus, NUMPY)[j]
                   - GEO.strokes_from_angles(*minus, NUMPY)[j]) / (2 * step)
        assert np.abs(levers[j] - numeric).max() < 1e-7


def test_a_stroke_outside_the_range_is_an_error_not_a_nan():
    good = [c.min_length + 0.1 for c in CYLINDERS]
    for index, cylinder in enumerate(CYLINDERS):
        for value in (cylinder.max_length + 0.01, cylinder.min_length - 0.01, math.nan):
            strokes = list(good)
            strokes[index] = value
            with pytest.raises(KinematicsError, match="outside its range"):
                GEO.angles_from_strokes(*strokes, SCALAR)
            arrays = [np.full(3, s) for s in strokes]
            with pytest.raises(KinematicsError, match="sample 0"):
                GEO.angles_from_strokes(*arrays, NUMPY)


def test_a_length_the_linkage_cannot_reach_is_an_error():
    with pytest.raises(KinematicsError, match="cannot reach"):
        GEO.boom.angle(10.0, SCALAR)
    with pytest.raises(KinematicsError, match="sample 1"):
        GEO.boom.angle(np.array([2.0, 0.01]), NUMPY)


def test_cutting_edge_at_the_digging_pose_is_below_the_rail():
    edge = GEO.edge_position(-0.17, -1.57, -0.7, SCALAR)
    height = PARAMS.swing_axis[2] + edge.imag
    assert -2.0 < height < -1.0 and 3.0 < edge.real < 5.0
