# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The synthesized member IMUs: gravity at the members' angles, the gyros' rates, the
estimator's angles back from them, and a bag without strokes."""

from __future__ import annotations


import numpy as np
import pytest

from railload_ros.core.member_angles import member_angle_series
from railload_ros.core.params import G
from railload_ros.synth.member_imu import MemberImuSpec, member_imus
from railload_ros.synth.truth.machine import COORDINATES

#: Noise of 1e-6 only: a reading never repeats exactly (the estimator's frozen check).
IDEAL = MemberImuSpec(mounting_error=(0.0, 0.0, 0.0), tilt_error=(0.0, 0.0),
                      bias=(0.0, 0.0, 0.0), noise=1e-6, gyro_bias=(0.0, 0.0, 0.0),
                      gyro_noise=1e-6)
ROCKER = COORDINATES.index("rocker")


@pytest.fixture(scope="module")
def ideal_imus(paper_ideal):
    return member_imus(paper_ideal, IDEAL)


def _absolute(synthesis, which="q"):
    """The boom's, the stick's and the rocker's absolute angles (or rates) of the truth's
    closed tree."""
    truth = synthesis.truth
    kinematics = synthesis.task.model.kinematics(truth.theta, truth.rate, truth.accel)
    joints = kinematics.q if which == "q" else kinematics.v
    boom, stick = joints[:, 1], joints[:, 1] + joints[:, 2]
    return np.stack([boom, stick, stick + joints[:, ROCKER]], axis=1)


def test_each_imu_reads_gravity_turned_to_its_member_plus_its_own_acceleration(
        paper_ideal, ideal_imus):
    """Where the arm is still (no rate, no acceleration), f_x + i f_y is -g's in-plane
    part (i G on level track) turned by the member's angle; |f| is G there."""
    phi = _absolute(paper_ideal)
    truth = paper_ideal.truth
    slow = ((np.abs(truth.rate).max(axis=1) < 1e-3)
            & (np.abs(truth.accel).max(axis=1) < 1e-3))
    assert slow.sum() > 20
    for index in range(3):
        f = ideal_imus.accel[index][slow]
        expected = 1j * G * np.exp(-1j * phi[slow, index])
        assert np.abs(f[:, 0] + 1j * f[:, 1] - expected).max() < 0.02
        assert np.abs(np.linalg.norm(f, axis=1) - G).max() < 0.02


def test_each_z_gyro_reads_its_member_s_absolute_rate(paper_ideal, ideal_imus):
    rates = _absolute(paper_ideal, "v")
    for index in range(3):
        assert np.abs(ideal_imus.rate[index][:, 2] - rates[:, index]).max() < 1e-5


def test_the_estimator_gives_the_truth_s_angles_back_from_ideal_imus(paper_ideal,
                                                                    ideal_imus):
    """Two independent models (the truth's Pinocchio tree, the estimator's planar chain):
    the angles agree to a few mrad RMS over the paper task (what is left is the
    compensation of the members' own acceleration, from differenced gyros)."""
    readings = [(ideal_imus.stamps, ideal_imus.accel[i], ideal_imus.rate[i])
                for i in range(3)]
    theta, rates, reasons = member_angle_series(paper_ideal.params, readings,
                                                paper_ideal.stamps,
                                                paper_ideal.truth.theta[:, 0])
    known = np.array([not r for r in reasons])
    assert known.mean() > 0.85         # the first 3 s settle (of 25 s)
    error = np.asarray(theta)[known] - paper_ideal.truth.theta[known, 1:]
    rms = np.sqrt(np.mean(error ** 2, axis=0))
    assert rms.max() < 6e-3 and rms[0] < 2e-3
    rate_error = np.asarray(rates)[known] - paper_ideal.truth.rate[known, 1:]
    assert np.sqrt(np.mean(rate_error ** 2, axis=0)).max() < 5e-3


def test_the_mounting_error_turns_the_reading(paper_ideal):
    turned = member_imus(paper_ideal, MemberImuSpec(
        mounting_error=(0.02, 0.0, 0.0), tilt_error=(0.0, 0.0), bias=(0.0, 0.0, 0.0),
        noise=0.0, gyro_bias=(0.0, 0.0, 0.0), gyro_noise=0.0))
    straight = member_imus(paper_ideal, IDEAL)
    a = turned.accel[0][:, 0] + 1j * turned.accel[0][:, 1]
    b = straight.accel[0][:, 0] + 1j * straight.accel[0][:, 1]
    assert np.abs(np.angle(a / b) + 0.02).max() < 1e-5   # x at +m from u: e^{-i m}


def test_a_bag_with_member_imus_has_no_strokes(paper_ideal, ideal_imus, tmp_path):
    from railload_ros.bagio.info import bag_info
    from railload_ros.synth.bag import message_count, write_bag

    written = write_bag(paper_ideal, tmp_path / "bag", members=ideal_imus, strokes=False,
                        truth=False)
    assert written == message_count(paper_ideal, members=ideal_imus, strokes=False,
                                    truth=False)
    topics = set(bag_info(tmp_path / "bag").topics)
    assert "/strokes" not in topics
    assert {"/imu/boom", "/imu/stick", "/imu/bucket_link", "/swing"} <= topics
