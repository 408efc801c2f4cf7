# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""ingest_node in-process: the join, the conversion, one output per strokes message."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("rclpy")

from railload_ros.core.names import JOINT_NAMES, STROKE_NAMES  # noqa: E402
from railload_ros.core.rates import CausalDerivatives, window_samples  # noqa: E402
from railload_ros.core.stages import Ingest  # noqa: E402
from railload_ros.core.math_namespace import SCALAR  # noqa: E402
from railload_ros.nodes.ingest import strokes_from_message  # noqa: E402
from support.ingest_rig import Rig, strokes_msg  # noqa: E402
from support.synthetic import sensor_samples  # noqa: E402

pytestmark = pytest.mark.ros


@pytest.fixture
def rig(harness):
    return Rig(harness)


#: ingest.max_pressure_age of the tests of the join's wait [s]: the age is also how long a
#: sample waits in wall time, and the bundled 0.05 s is shorter than a stall of this test
#: process on a busy machine (the wait would end by the clock in the middle of a test of
#: what ends it otherwise).
PATIENT_AGE = 2.0


@pytest.fixture
def patient_rig(harness):
    return Rig(harness, max_pressure_age=PATIENT_AGE)


@pytest.fixture(scope="module")
def samples(params):
    return sensor_samples(params, duration=0.3)


def test_each_sample_is_joined_and_converted_as_the_core_does(rig, params, samples):
    stamps, strokes, pressures = samples
    shuffled = ("bucket_cylinder", "swing", "stick_cylinder", "boom_cylinder")
    sent = []
    for i in range(len(stamps)):
        msg = strokes_msg(float(stamps[i]), strokes[i], shuffled if i % 2 else STROKE_NAMES)
        sent.append(msg.header.stamp)
        rig.strokes.publish(msg)
        rig.pressures(float(stamps[i]), pressures[i])
        rig.harness.spin_for(0.005)
    rig.wait(len(stamps))
    rig.harness.spin_for(0.2)
    assert len(rig.out) == len(stamps)  # exactly one output per strokes message
    ingest = Ingest(params)
    rates = CausalDerivatives(4, window=params.causal_window, max_gap=params.max_gap)
    for i, msg in enumerate(rig.out):
        assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (
            sent[i].sec, sent[i].nanosec)
        assert list(msg.name) == list(JOINT_NAMES)
        theta, torque, _ = ingest.convert(tuple(strokes[i]), tuple(pressures[i]), SCALAR)
        rate, _, primed = rates.update(float(stamps[i]), theta)
        assert list(msg.position) == pytest.approx(theta, rel=1e-12, abs=1e-12)
        assert list(msg.effort) == pytest.approx(torque, rel=1e-12, abs=1e-9)
        if primed:
            assert list(msg.velocity) == pytest.approx(rate, rel=1e-9, abs=1e-12)
        else:  # not primed: left out rather than NaN
            assert list(msg.velocity) == []
    assert i + 1 >= window_samples(stamps[:5], params.causal_window)
    assert rig.node.invalid_count == 0


def test_a_sample_waits_for_its_pressures(patient_rig, samples):
    rig = patient_rig
    stamps, strokes, pressures = samples
    rig.pressures(float(stamps[0]) - 0.03, pressures[0] * 0.5)   # older readings
    rig.harness.spin_for(0.05)
    rig.strokes.publish(strokes_msg(float(stamps[0]), strokes[0]))
    rig.harness.spin_for(0.01)
    assert not rig.out  # waiting: no line has a reading at or after the stamp yet
    rig.pressures(float(stamps[0]) + 0.001, pressures[0])   # nearer: these are joined
    rig.wait(1)
    reference = strokes_msg(float(stamps[0]), strokes[0])
    assert strokes_from_message(reference)[0] == tuple(strokes[0])
    assert rig.node.last_reason == ""
    joined = rig.node.join.join(float(stamps[0]))
    assert joined == pytest.approx(tuple(pressures[0]))


def test_without_pressures_the_wait_ends_and_the_sample_is_unknown(rig, params, samples):
    stamps, strokes, _ = samples
    rig.strokes.publish(strokes_msg(float(stamps[0]), strokes[0]))
    rig.wait(1, timeout=2.0 + params.max_pressure_age)
    (msg,) = rig.out
    # Unknown, and no valid sample before it: no joints at all (never NaN).
    assert (list(msg.name), list(msg.position), list(msg.velocity), list(msg.effort)) == \
        ([], [], [], [])
    assert "pressure/swing_a" in rig.node.last_reason


def test_a_strokes_sample_beyond_the_pressure_age_ends_the_wait(patient_rig, samples):
    # The wait ends once a strokes sample stamped more than ingest.max_pressure_age
    # later arrives (no reading that could still join the first is due then); the next
    # sample alone does not end it, since late pressures may still be on their way.
    rig = patient_rig
    stamps, strokes, pressures = samples
    rig.pressures(float(stamps[0]) - 0.005, pressures[0])  # all before the stamp
    rig.harness.spin_for(0.05)
    rig.strokes.publish(strokes_msg(float(stamps[0]), strokes[0]))
    rig.harness.spin_for(0.005)
    rig.strokes.publish(strokes_msg(float(stamps[1]), strokes[1]))
    rig.harness.spin_for(0.005)
    assert not rig.out
    later = float(stamps[1]) + PATIENT_AGE + 0.01
    rig.strokes.publish(strokes_msg(later, strokes[2]))
    rig.wait(2, timeout=PATIENT_AGE / 2)   # well before the clock would end the wait
    assert rig.node.last_reason == ""   # joined with the readings 5 ms before
    assert np.isfinite(list(rig.out[0].position)).all()


@pytest.mark.parametrize("names, positions, why", [
    (("swing", "swing", "stick_cylinder", "bucket_cylinder"), 4, "duplicate"),
    (("swing", "boom_cylinder", "stick_cylinder", "arm"), 4, "unknown"),
    (("swing", "boom_cylinder", "stick_cylinder"), 3, "missing"),
    (STROKE_NAMES, 3, "positions"),
])
def test_a_bad_message_gives_one_unknown_output_with_the_reason(rig, samples, names,
                                                                positions, why):
    stamps, strokes, pressures = samples
    msg = strokes_msg(float(stamps[0]), strokes[0], names)
    msg.position = list(msg.position)[:positions]
    rig.strokes.publish(msg)
    rig.pressures(float(stamps[0]), pressures[0])
    rig.wait(1)
    rig.harness.spin_for(0.1)
    assert len(rig.out) == 1
    assert list(rig.out[0].position) == [] and list(rig.out[0].effort) == []
    assert why in rig.node.last_reason
    assert rig.node.invalid_count == 1


def test_an_implausible_pressure_makes_the_sample_unknown(rig, params, samples):
    stamps, strokes, pressures = samples
    bad = np.array(pressures[0])
    bad[2] = params.max_pressure * 1.5
    rig.strokes.publish(strokes_msg(float(stamps[0]), strokes[0]))
    rig.pressures(float(stamps[0]), bad)
    rig.wait(1)
    assert list(rig.out[0].effort) == []  # unknown: left out, never NaN
    assert not any(math.isnan(v) for v in [*rig.out[0].position, *rig.out[0].velocity])
    assert "pressure/boom_head" in rig.node.last_reason
