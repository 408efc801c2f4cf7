# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Conservation of energy on the truth model.  Frictionless: over a smooth trajectory
the work of the actuators and of the digging force W equals the change of the
machine's kinetic plus potential energy (Pinocchio's computeKineticEnergy /
computePotentialEnergy; the core's point weights, which have no inertia, add only
their potential m*g*h).  The power is integrated by Simpson's rule on a 4 ms grid
(its error is ~2e-7 of the change); the trajectory is the paper task's lift, swing and
unloading (5.5-16.5 s), where every joint moves and the arm rises by metres.  With
the harsher machine's hydraulics, the oil's work at the transducers is that change
plus what friction, the line losses and the swing drive's efficiency dissipate."""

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
HARSHER = AS_BUILT.with_name('excavator_17t_as_built_harsher.yaml')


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


def test_work_at_the_transducers_is_the_change_of_energy_and_the_losses():
    """The harsher machine's hydraulics over the same stretch: the oil's work, sum of
    p * Q over the eight lines at the transducers (flows from the test's own areas and
    rates), equals the change of energy, less W's work, plus what friction, the line
    losses and the swing drive's efficiency took (each of them >= 0 over the cycle, the
    line and drive losses at every sample).  The carried material is a force at the
    edge here (a body whose mass changes is not a closed system)."""
    params = load_params(HARSHER)
    effects = dataclasses.replace(load_effects(HARSHER), load_body=False)
    assert effects.swing_power_flow and effects.line_loss.any
    assert all(seal.breakaway > 0 and seal.pressure_area > 0 for seal in effects.seals)
    task = Task(params, PAPER, effects=effects)
    model = task.model
    t = np.linspace(5.5, 16.5, 2751)
    truth = task.evaluate(t)
    kinematics = model.kinematics(truth.theta, truth.rate, truth.accel)
    rates = kinematics.v[:, [0, 5, 7, 11]]
    piston = np.array([c.piston_diameter for c in params.cylinders])
    rod = np.array([c.rod_diameter for c in params.cylinders])
    count = np.array([c.count for c in params.cylinders])
    motor = params.motor_displacement * params.gear_ratio / (2 * np.pi) * rates[:, 0]
    flows = [motor, -motor]
    for j in range(3):
        flows += [count[j] * np.pi / 4 * piston[j] ** 2 * rates[:, j + 1],
                  -count[j] * np.pi / 4 * (piston[j] ** 2 - rod[j] ** 2) * rates[:, j + 1]]
    flows = np.stack(flows, axis=1)
    oil = simpson(np.einsum('ni,ni->n', truth.pressures, flows), x=t)
    friction = simpson(np.einsum('ni,ni->n', truth.friction, rates), x=t)
    line_power = np.einsum('ni,ni->n', truth.pressures - truth.chamber_pressures, flows)
    lines = simpson(line_power, x=t)
    drive = simpson(truth.swing_loss, x=t)
    w_work = simpson(np.einsum('ni,ni->n', truth.digging_force, kinematics.edge_velocity), x=t)
    energy = _energy(model, kinematics.q, kinematics.v)
    change = energy[-1] - energy[0]
    assert abs(change) > 1e4
    assert np.all(line_power >= 0.0) and np.all(truth.swing_loss >= 0.0)
    assert friction > 0.0 and lines > 1.0 and drive > 1.0
    assert abs(oil - (change - w_work + friction + lines + drive)) < 1e-5 * abs(change), \
        (oil, change, w_work, friction, lines, drive)
    # Each loss counts: the balance without it is off by far more than the tolerance.
    for loss in (friction, lines, drive):
        assert abs(loss) > 1e-3 * abs(change)


def test_the_cores_symmetric_swing_efficiency_makes_energy_while_braking():
    """Why ``swing_power_flow`` is the physics: with eta applied the same way both
    ways (the core's assumption, the nominal truth), the oil's power at the motor is
    less than the platform's while the platform drives the motor, so the drive would
    give back more than it receives; by the direction of the power flow it never does."""
    params = load_params()
    t = np.linspace(0.0, PAPER.period, 2001)
    friction = load_effects(AS_BUILT).swing_friction
    losses = {}
    for by_flow in (False, True):
        effects = TruthEffects(swing_friction=friction, swing_power_flow=by_flow)
        losses[by_flow] = Task(params, PAPER, effects=effects).evaluate(t).swing_loss
    assert losses[False].min() < -100.0      # W: energy out of nothing while braking
    assert losses[True].min() >= 0.0
