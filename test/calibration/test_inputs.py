# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""What the calibration refuses or drops, the weighbridge fit and the written file."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.analysis import SensorArrays
from railload_ros.calibration.fit import fit
from railload_ros.calibration.output import fitted_values, write_parameter_file
from railload_ros.calibration.recordings import CalibrationError, samples_from_arrays
from railload_ros.calibration.weighbridge import fit_base, RestPose, total_weight_pose
from railload_ros.core.dynamics import Dynamics
from railload_ros.core.params import default_params_path, G, load_params
from railload_ros.core.wheel_split import WHEEL_SIGNS
from railload_ros.core.math_namespace import NUMPY
from railload_ros.synth import synthesize

from support.machines import as_built, free_air


@pytest.fixture(scope="module")
def routine():
    run = synthesize(load_params(), scenario="calibration_empty", rate=50.0, seed=1)
    return SensorArrays(run.stamps, run.strokes, run.pressures)


def test_nans_and_gaps_are_dropped_with_a_message(routine):
    params = load_params()
    clean = samples_from_arrays(routine, params, name="clean")
    strokes, pressures = routine.strokes.copy(), routine.pressures.copy()
    pressures[500:520, 3] = np.nan
    strokes[900, 2] = np.nan
    stamps = routine.stamps.copy()
    stamps[1500:] += 2.0                                # a 2 s gap
    broken = samples_from_arrays(SensorArrays(stamps, strokes, pressures), params,
                                 name="broken")
    text = " ".join(broken.messages)
    # The 0.4 s of NaN pressures is a gap as well as the 2 s one; the single NaN is not.
    assert "21 of 2401 samples invalid" in text and "2 gap(s)" in text
    assert not np.isnan(broken.torque).any() and not np.isnan(broken.accel).any()
    assert broken.count < clean.count - 21
    assert not np.isin(stamps[500:520], broken.stamps).any()


def test_a_recording_with_digging_is_refused_and_a_little_digging_dropped():
    params = load_params()
    run = synthesize(params, scenario="paper", rate=50.0, seed=1)
    t = run.stamps - run.stamps[0]
    dig = t < 5.5                                       # the cut: the edge below the rail
    with pytest.raises(CalibrationError, match="usable"):
        samples_from_arrays(SensorArrays(run.stamps[dig], run.strokes[dig],
                                         run.pressures[dig]), params, name="dig")
    partly = samples_from_arrays(SensorArrays(run.stamps, run.strokes, run.pressures),
                                 params, name="cycle")
    assert any("below 0 m (possible soil contact" in m for m in partly.messages)
    height = Dynamics(params).geometry.edge_position(*partly.theta[:, 1:].T, NUMPY)
    assert np.all(height.imag + params.swing_axis[2] >= 0.0)


def _readings(machine, poses):
    """Exact weighbridge readings of ``machine`` (four-point split of its weight)."""
    dynamics = Dynamics(machine)
    out = []
    for theta in poses:
        zero = tuple(np.zeros(1) for _ in range(4))
        loads = dynamics.evaluate(tuple(np.array([v]) for v in theta), zero, zero, NUMPY,
                                  digging_force=tuple(np.zeros(1) for _ in range(3)))
        fz, mx, my = (float(loads.static_force[2][0]), float(loads.static_moment[0][0]),
                      float(loads.static_moment[1][0]))
        wheels = tuple(-fz / 4 + sx * my / (2 * machine.wheelbase)
                       - sy * mx / (2 * machine.gauge) for sx, sy in WHEEL_SIGNS)
        out.append(RestPose(theta, wheels))
    return out


def test_the_weighbridge_finds_the_base_first_moments_and_the_total_mass():
    machine = as_built()
    nominal = load_params()
    # The arm as the machine has it (as if the torques had fitted it exactly).
    flat = dict(machine.flat)
    for key in ("undercarriage.mass", "undercarriage.com", "platform.mass", "platform.com"):
        flat[key] = nominal.flat[key]
    from railload_ros.core.params import params_from_flat
    arm_known = params_from_flat(flat)
    poses = _readings(machine, [(-0.5, 0.3, -1.6, -1.2), (1.0, 0.5, -1.0, -0.6),
                                (2.2, 0.2, -2.0, -2.5)])
    result = fit_base(arm_known, poses)
    m_u, m_p = machine.undercarriage_mass, machine.platform_mass
    assert abs(result.value("undercarriage.mass") + result.value("platform.mass")
               - (m_u + m_p)) < 5.0
    for name, truth in (("undercarriage.s_x", m_u * machine.undercarriage_com[0]),
                        ("undercarriage.s_y", m_u * machine.undercarriage_com[1]),
                        ("platform.s_rho", m_p * machine.platform_com[0]),
                        ("platform.s_lateral", m_p * machine.platform_com[1])):
        assert abs(result.value(name) - truth) < 10.0, name     # kg*m: 1 mm at 10 t
    assert not result.excited[result.names.index("platform.mass")]
    alone = fit_base(arm_known, [total_weight_pose(machine.total_mass)])
    assert abs(alone.value("undercarriage.mass") + alone.value("platform.mass")
               - (m_u + m_p)) < 5.0
    assert abs(machine.total_mass * G / 4 - total_weight_pose(1.0).wheels[0]
               * machine.total_mass) < 1e-6


def test_the_written_file_loads_and_says_what_was_fitted(tmp_path):
    nominal = load_params()
    result = fit(nominal, free_air(as_built(), nominal, "calibration_half", seed=2))
    values = fitted_values(nominal, result, None)
    out = tmp_path / "fitted.yaml"
    write_parameter_file(default_params_path(), out, values, ["from a test"])
    params = load_params(out)
    text = out.read_text()
    assert text.startswith("# from a test")
    assert abs(params.bucket.mass - values.values["bucket.mass"]) < 1e-3 * params.bucket.mass
    line = next(line for line in text.splitlines() if line.strip().startswith("torque_offset"))
    assert "fitted by railload calibrate" in line or "near prior" in line
    assert "near prior (not excited)" in text and "fitted by railload calibrate" in text
    assert params.boom.length == nominal.boom.length       # the geometry is not fitted
