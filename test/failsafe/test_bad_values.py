# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Cases 1-3: NaN / inf, strokes out of range or unreachable, implausible pressures.

Each faulty reading makes its sample unknown: lift_off is raised at that sample,
ingest_node's status is ERROR and names the input (and its value), wheel_load_node's is
STALE ("load unknown"), and the next good samples clear the alarm again.
"""

from __future__ import annotations

import math

import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from support.failsafe_rig import fault_then_recover  # noqa: E402
from railload_ros.core.kinematics import KinematicsError  # noqa: E402
from railload_ros.core.names import PRESSURE_LINES, STROKE_NAMES  # noqa: E402

pytestmark = pytest.mark.ros

ERROR = DiagnosticStatus.ERROR


def bad_stroke(column: int, value: float):
    def inject(suite):
        stamp, strokes, pressures = suite.next_sample()
        strokes[column] = value
        return suite.send(stamp, strokes, pressures)
    return inject


def bad_pressure(column: int, value: float):
    def inject(suite):
        stamp, strokes, pressures = suite.next_sample()
        pressures[column] = value
        return suite.send(stamp, strokes, pressures)
    return inject


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
def test_case1_nan_or_inf_in_any_stroke_or_pressure(suite, value):
    for column, name in enumerate(STROKE_NAMES):
        status = fault_then_recover(suite, bad_stroke(column, value),
                                    names=f"{name} stroke is {value}", ingest_level=ERROR)
        assert status.message.startswith("invalid input:")
    for column, line in enumerate(PRESSURE_LINES):
        fault_then_recover(suite, bad_pressure(column, value),
                           names=f"pressure/{line} is {value}", ingest_level=ERROR)
    assert suite.ingest.invalid_count == len(STROKE_NAMES) + len(PRESSURE_LINES)


def test_case2_a_stroke_outside_its_cylinders_range(suite, params):
    cylinders = (params.boom_cylinder, params.stick_cylinder, params.bucket_cylinder)
    for column, (name, cylinder) in enumerate(zip(STROKE_NAMES[1:], cylinders), start=1):
        for value in (cylinder.min_length - 0.005, cylinder.max_length + 0.005):
            fault_then_recover(suite, bad_stroke(column, value),
                               names=f"{name} length {value:.4f} m is outside its range",
                               ingest_level=ERROR)


def test_case2_a_stroke_the_linkage_cannot_reach(suite, monkeypatch):
    """With a valid parameter file every length inside a cylinder's range is reachable
    (core.kinematics checks that when the parameters load), so the live path guards the
    rest defensively: a KinematicsError of the conversion makes the sample unknown,
    named, and the node carries on."""
    geometry = suite.ingest.ingest.geometry
    real = geometry.angles_from_strokes
    calls = []

    def unreachable(c3, c4, c5, xp):
        calls.append(c5)
        raise KinematicsError(f"bucket_cylinder length {c5:.4f} m: the linkage cannot "
                              "reach it")

    def inject(suite):
        monkeypatch.setattr(geometry, "angles_from_strokes", unreachable)
        try:
            return suite.send(*suite.next_sample())
        finally:
            monkeypatch.setattr(geometry, "angles_from_strokes", real)

    fault_then_recover(suite, inject, names="the linkage cannot reach it",
                       ingest_level=ERROR)
    assert len(calls) == 1


def test_case3_a_negative_pressure_or_one_above_the_maximum(suite, params):
    top = params.max_pressure / 1e6
    for column, line in enumerate(PRESSURE_LINES):
        for value in (-0.2e6, params.max_pressure * 1.01):
            fault_then_recover(
                suite, bad_pressure(column, value),
                names=f"pressure/{line} = {value / 1e6:.3f} MPa is outside 0..{top:g} MPa",
                ingest_level=ERROR)
    # The limit itself is a valid reading (0..max_pressure is closed).
    suite.until_clear()
    stamp, strokes, pressures = suite.next_sample()
    pressures[0] = params.max_pressure
    pressures[1] = 0.0
    suite.send(stamp, strokes, pressures)
    assert suite.ingest.last_reason == ""
