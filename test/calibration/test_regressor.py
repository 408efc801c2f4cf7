# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The regressor against the core's own inverse dynamics, and its friction and offset
columns against the virtual power of a force on the cylinder speed."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.calibration.regressor import columns, regressor, standard_parameters
from railload_ros.core.stages import LoadModel
from railload_ros.core.dynamics import Dynamics
from railload_ros.core.hydraulics import friction_torques
from railload_ros.core.kinematics import Geometry
from railload_ros.core.params import load_params, params_from_flat
from railload_ros.core.math_namespace import NUMPY

from support.machines import as_built

#: Agreement asked of regressor x parameters with the core [share of the largest torque].
TOLERANCE = 1e-9


def _states(params, count, rng):
    members = (params.boom, params.stick, params.bucket)
    theta = np.stack([rng.uniform(-3.0, 3.0, count)]
                     + [rng.uniform(m.angle_min + 0.05, m.angle_max - 0.05, count)
                        for m in members], axis=1)
    return theta, rng.normal(0.0, 0.6, (count, 4)), rng.normal(0.0, 3.0, (count, 4))


@pytest.mark.parametrize("cant", [0.0, 0.04])
@pytest.mark.parametrize("machine", ["nominal", "as_built"])
def test_regressor_times_the_parameters_is_the_core_inverse_dynamics(cant, machine):
    base = load_params() if machine == "nominal" else as_built()
    flat = dict(base.flat)
    flat["support.cant"] = cant
    params = params_from_flat(flat)
    rng = np.random.default_rng(7)
    theta, rate, accel = _states(params, 1000, rng)
    load = rng.normal(0.0, 8e3, (1000, 3))
    # A test load of 0..900 kg as a body inside the bucket.
    params = params_from_flat({**params.flat, "bucket.payload_com": [0.62, 0.27]})
    test_load = rng.uniform(0.0, 900.0, 1000)
    matrix, known = regressor(params, theta, rate, accel, load, test_load=test_load)
    assert matrix.shape == (1000, 4, len(columns()))
    torque = np.einsum("nkp,p->nk", matrix, standard_parameters(params)) + known
    core, _ = Dynamics(params).actuator_torques(tuple(theta.T), tuple(rate.T), tuple(accel.T),
                                                tuple(load.T), NUMPY, carried=test_load)
    core = np.stack(core, axis=1)
    scale = np.abs(core).max(axis=0)
    assert np.all(np.abs(torque - core).max(axis=0) <= TOLERANCE * scale)


def test_friction_columns_are_the_virtual_power_of_the_friction_force():
    flat = dict(load_params().flat)
    flat.update({"swing.friction_coulomb": 900.0, "swing.friction_viscous": 2500.0,
                 "boom_cylinder.friction_coulomb": 4000.0,
                 "boom_cylinder.friction_viscous": 9000.0,
                 "stick_cylinder.friction_coulomb": 3000.0,
                 "bucket_cylinder.friction_viscous": 5000.0,
                 "stick_cylinder.force_offset": -2500.0, "swing.torque_offset": 300.0})
    params = params_from_flat(flat)
    geometry = Geometry(params)
    rng = np.random.default_rng(3)
    theta, rate, accel = _states(params, 200, rng)
    matrix, _ = regressor(params, theta, rate, accel)
    drives = np.array([c.group in ("friction", "offset") for c in columns()])
    friction = np.einsum("nkp,p->nk", matrix[:, :, drives], standard_parameters(params)[drives])
    # Independently: the stroke speed by finite differences of the inverse kinematics,
    # F = F_c tanh(v / v_s) + F_v v, and tau = F dc/dtheta (virtual power F v = tau theta').
    step = 1e-6
    ahead = geometry.strokes_from_angles(*(theta[:, 1:] + step * rate[:, 1:]).T, NUMPY)
    back = geometry.strokes_from_angles(*(theta[:, 1:] - step * rate[:, 1:]).T, NUMPY)
    speed = (np.stack(ahead, axis=1) - np.stack(back, axis=1)) / (2 * step)
    for j, cylinder in enumerate(params.cylinders):
        force = (cylinder.friction_coulomb * np.tanh(speed[:, j] / params.friction_smoothing)
                 + cylinder.friction_viscous * speed[:, j] + cylinder.force_offset)
        expected = force * speed[:, j] / rate[:, 1 + j]
        assert np.allclose(friction[:, 1 + j], expected, rtol=1e-5, atol=1e-6 * 4000)
    swing = (900.0 * np.tanh(rate[:, 0] / params.swing_friction_smoothing)
             + 2500.0 * rate[:, 0] + 300.0)
    assert np.allclose(friction[:, 0], swing, rtol=1e-12)
    core = np.stack(friction_torques(params, geometry, tuple(theta.T), tuple(rate.T),
                                     geometry.linkage_velocity(theta[:, 3], NUMPY), NUMPY),
                    axis=1)
    assert np.allclose(core, friction, rtol=1e-9, atol=1e-9)


def test_the_w_estimate_takes_the_friction_off_live_and_batch():
    """Torques with friction added give the true W once the file has that friction."""
    flat = dict(load_params().flat)
    flat.update({"boom_cylinder.friction_coulomb": 5000.0,
                 "stick_cylinder.friction_coulomb": 3000.0,
                 "stick_cylinder.friction_viscous": 8000.0, "swing.friction_coulomb": 800.0})
    with_friction = params_from_flat(flat)
    frictionless = load_params()
    rng = np.random.default_rng(5)
    theta, rate, accel = _states(frictionless, 50, rng)
    w_true = rng.normal(0.0, 10e3, (50, 3))
    torques, _ = Dynamics(frictionless).actuator_torques(
        tuple(theta.T), tuple(rate.T), tuple(accel.T), tuple(w_true.T), NUMPY)
    geometry = Geometry(frictionless)
    lost = friction_torques(with_friction, geometry, tuple(theta.T), tuple(rate.T),
                            geometry.linkage_velocity(theta[:, 3], NUMPY), NUMPY)
    measured = tuple(t + f for t, f in zip(torques, lost))
    batch = LoadModel(with_friction).evaluate(tuple(theta.T), tuple(rate.T), tuple(accel.T),
                                              measured, NUMPY)
    w = np.stack(batch.digging_force, axis=1)
    assert np.allclose(w, w_true, atol=1e-6 * 10e3)
    naive = np.stack(LoadModel(frictionless).evaluate(
        tuple(theta.T), tuple(rate.T), tuple(accel.T), measured, NUMPY).digging_force, axis=1)
    assert np.abs(naive - w_true).max() > 500.0      # the friction matters without the fit
    live_model = LoadModel(with_friction)
    from railload_ros.core.math_namespace import SCALAR
    for k in range(0, 50, 7):
        one = live_model.evaluate(tuple(theta[k]), tuple(rate[k]), tuple(accel[k]),
                                  tuple(m[k] for m in measured), SCALAR)
        assert np.allclose(one.digging_force, w[k], rtol=1e-9, atol=1e-6)
