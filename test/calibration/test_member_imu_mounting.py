# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The member IMUs' mounting angles and gyro biases from the calibration routine."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.calibration.member_imu_mounting import (fit_mounting, MountingError,
                                                          REST_EDGE, REST_TIME, rest_mask)
from railload_ros.core.params import load_params
from railload_ros.synth import synthesize
from railload_ros.synth.member_imu import MemberImuSpec, member_imus

SPEC = MemberImuSpec()


@pytest.fixture(scope="module")
def routine():
    run = synthesize(load_params(), scenario="calibration_empty", seed=1)
    recording = member_imus(run, SPEC, seed=12)
    return run, [(recording.stamps, recording.accel[i], recording.rate[i])
                 for i in range(3)]


def test_the_rest_poses_give_the_mounting_errors_and_the_gyro_biases(routine):
    """The synthesized IMUs are turned by 1 deg, -0.6 deg, 1.5 deg against the file's 0
    and have z gyro biases of 2, -1.5, 1 mrad/s: the fit finds them within 0.2 deg
    (the strokes' own noise and the accelerometer's bias, which the few distinct rest
    poses separate from the angle only roughly) and 0.3 mrad/s (the gyro noise's mean
    over the rest samples)."""
    run, readings = routine
    fit = fit_mounting(run.params, run.stamps, run.strokes, readings)
    assert fit.poses >= 3
    assert np.abs(np.array(fit.mounting) - SPEC.mounting_error).max() < math.radians(0.2)
    assert np.abs(np.array(fit.gyro_bias) - SPEC.gyro_bias).max() < 3e-4
    assert np.abs(np.array(fit.scale) - 1.0).max() < 0.01
    fitted = fit.params(run.params)
    assert fitted.member_imu_mounting == pytest.approx(fit.mounting)


def test_the_rest_windows_are_where_every_gyro_is_quiet(routine):
    run, readings = routine
    mask = rest_mask(run.stamps, [rate for _, _, rate in readings])
    truth_still = np.abs(run.truth.rate).max(axis=1) < 0.01
    assert truth_still[mask].all()
    for begin, end in run.spec.notes["rest_poses"]:
        if end - begin < REST_TIME + 2 * REST_EDGE + 0.2:
            continue        # a hold too short to tell from a slow turn
        middle = np.abs(run.truth.t - 0.5 * (begin + end)) < 0.2 * (end - begin)
        assert mask[middle].all()


def test_one_rest_pose_cannot_tell_the_mounting_from_the_bias(routine):
    run, readings = routine
    first = run.truth.t < 3.0          # the routine's first hold only
    cut = [(s[first], a[first], r[first]) for s, a, r in readings]
    with pytest.raises(MountingError, match="1 rest pose"):
        fit_mounting(run.params, run.stamps[first], run.strokes[first], cut)


def test_a_calibration_bag_with_strokes_and_member_imus_gives_the_same_fit(routine,
                                                                          tmp_path):
    """Through a bag (what railload calibrate reads; float64 on the wire): the fit of the
    arrays again; a bag without member IMUs gives none."""
    from railload_ros.calibration.member_imu_mounting import fit_mounting_from_bag
    from railload_ros.synth.bag import write_bag
    from railload_ros.synth.member_imu import MemberImuRecording

    run, readings = routine
    recording = MemberImuRecording(readings[0][0], tuple(a for _, a, _ in readings),
                                   tuple(r for _, _, r in readings))
    write_bag(run, tmp_path / "with", truth=False, members=recording)
    write_bag(run, tmp_path / "without", truth=False)
    direct = fit_mounting(run.params, run.stamps, run.strokes, readings)
    through = fit_mounting_from_bag(run.params, tmp_path / "with")
    assert through is not None
    assert through.mounting == pytest.approx(direct.mounting, abs=1e-9)
    assert through.gyro_bias == pytest.approx(direct.gyro_bias, abs=1e-9)
    assert fit_mounting_from_bag(run.params, tmp_path / "without") is None
