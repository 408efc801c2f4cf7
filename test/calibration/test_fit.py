# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The fit on recordings of a machine that is not its file."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.calibration.fit import fit
from railload_ros.calibration.recordings import Samples
from railload_ros.calibration.regressor import regressor, standard_parameters
from railload_ros.core.hydraulics import friction_torques
from railload_ros.core.kinematics import Geometry
from railload_ros.core.params import load_params, params_from_flat
from railload_ros.core.math_namespace import NUMPY
from railload_ros.synth import synthesize

from support.machines import as_built, free_air

FRICTION = {"swing.friction_coulomb": 1500.0, "swing.friction_viscous": 3000.0,
            "boom_cylinder.friction_coulomb": 6000.0, "boom_cylinder.friction_viscous": 20e3,
            "stick_cylinder.friction_coulomb": 4000.0,
            "stick_cylinder.friction_viscous": 15e3,
            "bucket_cylinder.friction_coulomb": 3000.0,
            "bucket_cylinder.friction_viscous": 10e3}


def _with_friction(samples: Samples, machine) -> Samples:
    """The torques the pressures show when the drives have ``FRICTION``."""
    flat = dict(machine.flat)
    flat.update(FRICTION)
    rubbing = params_from_flat(flat)
    geometry = Geometry(rubbing)
    lost = friction_torques(rubbing, geometry, tuple(samples.theta.T), tuple(samples.rate.T),
                            geometry.linkage_velocity(samples.theta[:, 3], NUMPY), NUMPY)
    samples.torque = samples.torque + np.stack(lost, axis=1)
    return samples


@pytest.fixture(scope="module")
def routine():
    nominal = load_params()
    machine = as_built()
    parts = [free_air(machine, nominal, "calibration_empty", seed=1),
             free_air(machine, nominal, "calibration_half", seed=2)]
    return nominal, machine, _with_friction(Samples.join(parts), machine)


def test_friction_and_what_the_torques_see_are_recovered(routine):
    nominal, machine, samples = routine
    result = fit(nominal, samples)
    truth = standard_parameters(params_from_flat({**machine.flat, **FRICTION}))
    for name, value in FRICTION.items():
        drive, kind = name.split(".")
        index = result.names.index(name)
        assert result.excited[index], name
        # Coulomb within 10 % (the tanh is the same law); viscous within 15 %.
        share = 0.10 if kind == "friction_coulomb" else 0.15
        assert abs(result.fitted[index] - value) <= share * value, (name, result.fitted[index])
    # The bucket's first moment and in-plane inertia show alone: within 5 % of the truth.
    for name in ("bucket.s_u", "bucket.s_w", "bucket.I_nn"):
        index = result.names.index(name)
        assert result.excited[index], name
        assert abs(result.fitted[index] - truth[index]) <= 0.05 * abs(truth[index]), name
    # The rest shows in combinations: held out, the torques the pressures show during
    # the paper's task (another motion, the soil's force known from the truth) are
    # predicted far better than by the file.
    run = synthesize(machine, scenario="paper", rate=50.0, noise=False)
    exact = run.truth
    matrix, known = regressor(nominal, exact.theta, exact.rate, exact.accel,
                              exact.digging_force)
    shown = np.einsum("nkp,p->nk", matrix, truth) + known
    errors = {}
    for label, vector in (("nominal", result.nominal), ("fitted", result.fitted)):
        predicted = np.einsum("nkp,p->nk", matrix, vector) + known
        errors[label] = np.sqrt(np.mean((predicted - shown) ** 2, axis=0))
    # The arm's joints to a few % of the file's error; the swing less well (the routine
    # swings in two arm poses only, the paper's task in others).
    assert np.all(errors["fitted"][1:] < 0.05 * errors["nominal"][1:]), errors
    assert errors["fitted"][0] < 0.6 * errors["nominal"][0], errors
    assert np.all(result.residual_after < result.residual_before)
    assert result.rank_data < len(result.names)     # the member masses cannot all show
    assert np.isinf(result.condition_data) and np.isfinite(result.condition)


def test_a_recording_without_a_swing_leaves_the_swing_at_its_prior_and_says_so(routine):
    nominal, _, samples = routine
    # Only the boom sweeps (2-13 s of the routine): the platform never turns.
    t = samples.stamps - samples.stamps[0]
    keep = (samples.source == 0) & (t > 2.5) & (t < 12.5)
    result = fit(nominal, samples.subset(keep))
    for name in ("platform.I_zz_axis", "swing.friction_coulomb", "swing.friction_viscous",
                 "bucket_cylinder.friction_viscous"):
        index = result.names.index(name)
        assert not result.excited[index], name
        assert abs(result.fitted[index] - result.nominal[index]) < 0.05 * result.prior_sigma[
            index], name
        warning = next(w for w in result.warnings if w.startswith(name + ":"))
        assert "kept near its prior" in warning and "what would:" in warning
    assert result.excited[result.names.index("boom_cylinder.friction_coulomb")]
