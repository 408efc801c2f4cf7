# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The synthesized undercarriage IMU: gravity where the machine stands, the chassis'
own motion on its springs, the sensor's errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.core.params import G, load_params
from railload_ros.synth.imu import at_site, ImuSpec, undercarriage_imu

PARAMS = load_params()
IDEAL = ImuSpec(mounting_error=(0.0, 0.0, 0.0), bias=(0.0, 0.0, 0.0), noise=0.0,
                gyro_bias=(0.0, 0.0, 0.0), gyro_noise=0.0)


def test_at_rest_an_ideal_imu_reads_minus_gravity_of_the_site():
    cant, gradient = math.radians(5), 0.02
    site = at_site(PARAMS, cant, gradient)
    t = np.arange(0.0, 2.0, 0.01)
    still = np.full((len(t), 4), 4e-3)
    imu = undercarriage_imu(t, 100.0, site, still, IDEAL)
    beta = math.atan(gradient)
    expected = G * np.array([math.sin(beta), math.cos(beta) * math.sin(cant),
                             math.cos(beta) * math.cos(cant)])
    assert np.abs(imu.accel - expected).max() < 1e-9
    assert np.abs(imu.rate).max() < 1e-12
    assert imu.stamps[0] == pytest.approx(100.0)


def test_a_heaving_chassis_adds_its_own_acceleration():
    """Every wheel deflecting A sin(w t): the chassis moves down by that, the IMU reads
    f_z = G + A w^2 sin(w t) (to the second difference's accuracy)."""
    t = np.arange(0.0, 4.0, 0.001)
    amplitude, omega = 1e-3, 2 * math.pi * 2.0
    deflection = 4e-3 + amplitude * np.sin(omega * t)[:, None] * np.ones(4)
    imu = undercarriage_imu(t, 0.0, PARAMS, deflection, IDEAL)
    inner = slice(10, -10)
    expected = G + amplitude * omega ** 2 * np.sin(omega * t)
    assert np.abs(imu.accel[inner, 2] - expected[inner]).max() < 1e-3 * amplitude * omega ** 2
    assert np.abs(imu.accel[inner, :2]).max() < 1e-9


def test_a_rolling_chassis_tilts_the_imu_and_turns_it():
    """The left wheels compressed more (b > 0): the chassis rolls left down by -b, the
    IMU's gravity tilts with it and its gyro reads the roll rate."""
    t = np.arange(0.0, 1.0, 0.001)
    roll_rate = 0.002                         # b' [rad/s]
    b = roll_rate * t
    half = 0.5 * PARAMS.gauge
    signs = np.array([1.0, -1.0, 1.0, -1.0])  # y_k / (H/2) of A, B, C, D
    deflection = 4e-3 + half * b[:, None] * signs[None, :]
    imu = undercarriage_imu(t, 0.0, PARAMS, deflection, IDEAL)
    # Rolled by -b about x: gravity seen in the IMU's axes turns by +b about its x axis.
    assert np.allclose(imu.chassis_tilt[:, 0], -b, atol=1e-15)
    expected_y = -G * np.sin(b)
    assert np.abs(imu.accel[5:-5, 1] - expected_y[5:-5]).max() < 1e-9
    assert np.allclose(imu.rate[5:-5, 0], -roll_rate, rtol=1e-9)


def test_the_sensors_errors_are_as_specified():
    t = np.arange(0.0, 60.0, 0.01)
    spec = ImuSpec(mounting_error=(0.0, 0.0, 0.0))
    imu = undercarriage_imu(t, 0.0, PARAMS, np.full((len(t), 4), 4e-3), spec, seed=3)
    error = imu.accel - np.array([0.0, 0.0, G])
    assert np.allclose(error.mean(axis=0), spec.bias, atol=5 * spec.noise / math.sqrt(len(t)))
    assert np.allclose(error.std(axis=0), spec.noise, rtol=0.05)


def test_a_synthesized_bag_carries_the_imu_as_recorded(tmp_path):
    """``railload synth --cant 4 --gradient 2 --imu``: the bag's ``imu`` topic holds every
    reading once, in order, with its stamp, and the IMU tilts as the site does."""
    from rosbags.highlevel import AnyReader

    from railload_ros.cli.main import main
    from railload_ros.cdr.typestore import typestore

    out = tmp_path / "canted"
    assert main(["synth", "--out", str(out), "--rate", "50", "--cant", "4",
                 "--gradient", "2", "--imu"]) == 0
    with AnyReader([out], default_typestore=typestore()) as reader:
        connections = [c for c in reader.connections if c.topic == "/imu"]
        assert [c.msgtype for c in connections] == ["sensor_msgs/msg/Imu"]
        messages = [reader.deserialize(raw, c.msgtype)
                    for c, _, raw in reader.messages(connections=connections)]
        strokes = sum(1 for _ in reader.messages(
            connections=[c for c in reader.connections if c.topic == "/strokes"]))
    stamps = np.array([m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in messages])
    assert len(messages) == strokes                       # one per sample of the task
    assert np.all(np.diff(stamps) > 0)
    accel = np.array([[m.linear_acceleration.x, m.linear_acceleration.y,
                       m.linear_acceleration.z] for m in messages])
    mean = accel.mean(axis=0)
    # Within the mounting error (0.5 deg) and the bias of the sensor's specification.
    assert math.degrees(math.atan2(mean[1], mean[2])) == pytest.approx(4.0, abs=0.5)
    assert mean[0] / np.linalg.norm(mean) == pytest.approx(math.sin(math.atan(0.02)),
                                                           abs=0.01)
    assert all(m.orientation_covariance[0] == -1.0 for m in messages)


def test_railload_analyze_takes_cant_and_gradient_from_the_bags_imu(tmp_path,
                                                                    params_file_with):
    """A bag of the machine on 4 deg of cant with its IMU, analysed with a file that
    reads the IMU (support.cant left at 0): the wheel loads are those of the true cant
    (the file given it), not those of level track; a file that reads an IMU refuses a bag
    without one unless it falls back to the parameters."""
    from railload_ros.analysis import analyze
    from railload_ros.analysis.sensor_arrays import AnalysisError
    from railload_ros.cli.main import main
    from railload_ros.core.params import load_params

    canted, level = tmp_path / "canted", tmp_path / "level"
    assert main(["synth", "--out", str(canted), "--rate", "50", "--cant", "4", "--imu"]) == 0
    assert main(["synth", "--out", str(level), "--rate", "50"]) == 0
    reads_imu = load_params(params_file_with(imu__input="undercarriage"))
    with_imu = analyze(canted, reads_imu).result
    true_cant = analyze(canted, load_params(params_file_with(support__cant=math.radians(4))))
    flat = analyze(canted, load_params()).result
    known = np.all(np.isfinite(with_imu.q), axis=1)
    assert known.mean() > 0.8            # unknown only while the IMU settles
    reference = true_cant.result.q[known]
    scale = load_params().nominal_wheel_load
    # Within 1 % of a wheel's share RMS of the true cant's loads (the IMU's own tilt
    # error is about 0.1 deg; 0.4 % measured); level track is off by some 13 % there.
    imu_error = np.sqrt(np.mean((with_imu.q[known] - reference) ** 2)) / scale
    flat_error = np.sqrt(np.mean((flat.q[known] - reference) ** 2)) / scale
    print(f"IMU {100 * imu_error:.2f} %, level track {100 * flat_error:.2f} % RMS")
    assert imu_error < 0.01 and flat_error > 0.05, (imu_error, flat_error)
    with pytest.raises(AnalysisError, match="has no /imu"):
        analyze(level, reads_imu)
    fallback = load_params(params_file_with(imu__input="undercarriage",
                                            imu__fallback="parameter"))
    assert np.all(np.isfinite(analyze(level, fallback).result.q[10:]))
