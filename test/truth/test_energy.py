# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Conservation of energy on the truth model, frictionless: over a smooth trajectory
the work of the actuators and of the digging force W equals the change of the
machine's kinetic plus potential energy (Pinocchio's computeKineticEnergy /
computePotentialEnergy; the core's point weights, which have no inertia, add only
their potential m*g*h).  The power is integrated by Simpson's rule on a 4 ms grid
(its error is ~2e-7 of the change); the trajectory is the paper task's lift, swing and
unloading (5.5-16.5 s), where every joint moves and the arm rises by metres."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import simpson

from railload_ros.calibration.accuracy_table import as_built_path
from railload_ros.core.params import load_params
from railload_ros.synth import PAPER
from railload_ros.synth.model import Task
from railload_ros.synth.truth import load_effects, TruthEffects, TruthModel

AS_BUILT = as_built_path()



def _energy(model: TruthModel, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    tree = model.machine.model
    data = tree.createData()
    gravity = np.array(model.params.gravity)
    energy = np.empty(len(q))
    for k in range(len(q)):
        kinetic = pin.computeKineticEnergy(tree, data, q[k], v[k])
        potential = pin.computePotentialEnergy(tree, data, q[k])
        for weight in model.machine.point_weights:   # forwardKinematics ran in the calls
            potential -= weight.mass * gravity @ data.oMi[weight.joint].translation
        energy[k] = kinetic + potential
    return energy


@pytest.mark.parametrize('inertia', ['point_weights', 'bodies'])
def test_work_of_actuators_and_w_is_the_change_of_energy(inertia):
    params = load_params()
    effects = TruthEffects()
    if inertia == 'bodies':
        built = load_effects(AS_BUILT)
        effects = dataclasses.replace(
            effects, cylinder_inertia=True, cylinder_bodies=built.cylinder_bodies,
            linkage_inertia=True, rocker_mass=built.rocker_mass, link_mass=built.link_mass)
    task = Task(params, PAPER)
    model = TruthModel(params, effects)
    t = np.linspace(5.5, 16.5, 2751)
    theta, rate, accel = task.motion(t)
    kinematics = model.kinematics(theta, rate, accel)
    digging = np.stack([5e3 * np.sin(t), 3e3 * np.cos(0.7 * t), -8e3 + 2e3 * np.sin(0.3 * t)],
                       axis=1)
    forces = model.forces(kinematics, digging)
    work = simpson(model.power(kinematics, forces, digging), x=t)
    energy = _energy(model, kinematics.q, kinematics.v)
    change = energy[-1] - energy[0]
    assert abs(change) > 1e4          # J: the arm rises with the bucket
    assert abs(work - change) < 1e-5 * abs(change), (work, change)
    # Not trivially: the actuators' work alone is not the change.
    actuators = simpson(np.einsum('ni,ni->n', forces.net,
                                  kinematics.v[:, [0, 5, 7, 11]]), x=t)
    assert abs(actuators - change) > 1e-2 * abs(change)
