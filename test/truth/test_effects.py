# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The truth's effects beyond the calibration's machine, each checked on its own against
physics (not against the core): the carried material as a body in the bucket, seal
stiction, the attachment, the pins' tolerances, the line losses."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from railload_ros.calibration.accuracy_table import as_built_path
from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.cli.main import main as railload
from railload_ros.core.params import ParameterError
from railload_ros.core.params import G, load_params
from railload_ros.synth import PAPER, SAFE, synthesize
from railload_ros.synth.model import Task
from railload_ros.synth.scenario import calibration_task
from railload_ros.synth.truth import effects_from_flat, load_effects, TruthEffects, TruthModel
from railload_ros.synth.truth.effects import Attachment, LineLoss, LoadBody, PINS

HARSHER = as_built_path().with_name('excavator_17t_as_built_harsher.yaml')
FIELDS = ('torque', 'digging_force', 'force', 'moment', 'static_force', 'static_moment',
          'strokes', 'pressures', 'cylinder_force')


@pytest.fixture(scope='module')
def harsher():
    return load_params(HARSHER), load_effects(HARSHER)


@pytest.mark.parametrize('spec', [PAPER, SAFE], ids=['paper', 'safe'])
def test_a_load_body_at_the_edge_without_inertia_is_todays_truth(spec):
    """The material as a body with its centre at the cutting edge and no inertia of its
    own is the point force m (g - u_edge) at the edge: every output of the truth to
    1e-9 of its largest value."""
    params = load_params()
    t = np.linspace(0.0, spec.period, 801)
    at_edge = TruthEffects(load_body=True, load=LoadBody(com=(params.bucket.length, 0.0)))
    point = Task(params, spec).evaluate(t)
    body = Task(params, spec, effects=at_edge).evaluate(t)
    assert point.payload_mass.max() > 100.0
    for name in FIELDS:
        reference = getattr(point, name)
        assert np.abs(getattr(body, name) - reference).max() <= 1e-9 * np.abs(reference).max(), \
            name


def test_w_of_a_load_body_is_its_weight_and_dalembert_force(harsher):
    """W's force is the soil's plus m (g - a_c), a_c the acceleration of the material's
    centre of mass, here by a central difference of its position in time (the position
    from the edge and the bucket's orientation); with the centre inside the bucket it
    is not m (g - u_edge)."""
    params, effects = harsher
    effects = TruthEffects(load_body=True, load=effects.load)
    task = Task(params, PAPER, effects=effects)
    t = np.linspace(8.0, 12.0, 41)          # carrying a full bucket while swinging
    step = 1e-3
    truth = task.evaluate(t)
    mass = truth.payload_mass
    assert np.all(mass == pytest.approx(params.payload_capacity))
    offset = np.array([effects.load.com[0] - params.bucket.length, effects.load.com[1], 0.0])

    def centre(times):
        theta, rate, accel = task.motion(times)
        kinematics = task.model.kinematics(theta, rate, accel)
        return kinematics.edge + np.einsum('nij,j->ni', kinematics.bucket_rotation, offset)

    accel = (centre(t + step) - 2.0 * centre(t) + centre(t - step)) / step ** 2
    expected = truth.soil_force + mass[:, None] * (np.array(params.gravity) - accel)
    scale = params.payload_capacity * G
    assert np.abs(truth.digging_force - expected).max() < 1e-5 * scale
    at_edge = truth.soil_force + mass[:, None] * (np.array(params.gravity) - truth.edge_accel)
    assert np.abs(truth.digging_force - at_edge).max() > 1e-2 * scale


def _holds(rates: np.ndarray, t: np.ndarray, start: float, stop: float):
    """Samples of [start, stop] at which a rod is at rest, with the sign of its last
    motion before start."""
    moving = np.abs(rates) > 1e-4
    rest = (t >= start) & (t <= stop)
    for drive in range(rates.shape[1]):
        if np.any(moving[rest, drive]):
            continue
        before = np.flatnonzero(moving[:, drive] & (t < start))
        if before.size == 0:
            continue
        yield drive, rest, np.sign(rates[before[-1], drive])


def test_at_rest_the_seal_holds_up_to_its_breakaway_on_the_side_of_the_last_motion(harsher):
    """The hysteresis a weighing system sees: in each hold of the paper task and of the
    calibration routine, a cylinder's force differs from the force that holds the load
    by no more than its breakaway force at its chamber pressures, on the side of the
    last motion (the seal holds part of the load), and stays so throughout the hold.
    The tanh law of the calibration's machine holds nothing at rest."""
    params, built = harsher
    effects = TruthEffects(cylinder_friction=built.cylinder_friction, seals=built.seals)
    checked, signs = 0, set()
    for spec, holds in ((PAPER, ((14.55, 14.85), (16.5, 17.9))),
                        (calibration_task('calibration_loaded', 0.5), None)):
        t = np.linspace(0.0, spec.period, int(spec.period * 50) + 1)
        task = Task(params, spec, effects=effects)
        truth = task.evaluate(t)
        tanh = Task(params, spec, effects=dataclasses.replace(
            effects, seals=TruthEffects().seals)).evaluate(t)
        kinematics = task.model.kinematics(truth.theta, truth.rate, truth.accel)
        rates = task.model.drive_rates(kinematics)[:, 1:]
        if holds is None:   # the routine's rest poses
            still = np.all(np.abs(truth.rate[:, 1:]) < 1e-9, axis=1)
            edges = np.flatnonzero(np.diff(still.astype(int)))
            holds = [(t[a + 1] + 0.1, t[b] - 0.1) for a, b in zip(edges[::2], edges[1::2])
                     if t[b] - t[a + 1] > 0.5]
        for start, stop in holds:
            for drive, rest, sign in _holds(rates, t, start, stop):
                held = sign * (truth.cylinder_force[rest, drive]
                               - truth.net_force[rest, drive + 1])
                head, rod = truth.chamber_pressures[rest, 2 + 2 * drive], \
                    truth.chamber_pressures[rest, 3 + 2 * drive]
                seal = effects.seals[drive]
                breakaway = seal.breakaway + seal.pressure_area * (head + rod)
                assert np.all(held > 0.1 * effects.cylinder_friction[drive].coulomb), \
                    (spec.name, start, drive)
                assert np.all(held <= breakaway * (1 + 1e-6)), (spec.name, start, drive)
                untouched = tanh.cylinder_force[rest, drive] - tanh.net_force[rest, drive + 1]
                assert np.abs(untouched).max() < 1e-6 * effects.cylinder_friction[drive].coulomb
                checked += 1
                signs.add(sign)
    assert checked >= 6 and signs == {-1.0, 1.0}


def test_the_attachment_weighs_on_the_track_with_the_machine(harsher):
    params, built = harsher
    effects = TruthEffects(attachment=built.attachment)
    assert 300.0 <= effects.attachment.mass <= 500.0
    model = TruthModel(params, effects)
    assert model.total_mass == pytest.approx(params.total_mass + effects.attachment.mass,
                                             rel=1e-12)
    theta = np.array([[0.3, 0.2, -1.5, -1.0]])
    kinematics = model.kinematics(theta, np.zeros((1, 4)), np.zeros((1, 4)))
    forces = model.forces(kinematics, np.zeros((1, 3)))
    plain = TruthModel(params).forces(kinematics, np.zeros((1, 3)))
    assert forces.static[0, 2] == pytest.approx(-model.total_mass * G, rel=1e-12)
    # Its weight, beyond the pins, turns the bucket: the bucket cylinder feels it.
    assert abs(forces.net[0, 3] - plain.net[0, 3]) > 0.2 * effects.attachment.mass * G


def test_pin_offsets_move_the_pins_and_the_strokes_by_millimetres(harsher):
    params, built = harsher
    offsets = np.array(built.pin_offsets)
    assert len(offsets) == len(PINS)
    assert np.all((np.abs(offsets) >= 0.003 - 1e-12) & (np.abs(offsets) <= 0.005 + 1e-12))
    moved = TruthModel(params, TruthEffects(pin_offsets=built.pin_offsets))
    plain = TruthModel(params)
    theta = np.array([[0.0, 0.2, -1.5, -1.0], [1.0, -0.3, -1.0, -2.0]])
    zero = np.zeros_like(theta)
    a, b = (m.kinematics(theta, zero, zero) for m in (moved, plain))
    change = np.abs(a.strokes[:, 1:] - b.strokes[:, 1:])
    assert np.all(change > 1e-4) and np.all(change < 0.02)
    residual, _, _ = moved.closure._constraints(a.q)
    assert np.abs(residual).max() < 1e-11
    model = moved.machine.model
    rod_pin = model.frames[moved.machine.frame('stick_rod_pin')].placement.translation
    assert rod_pin[:2] == pytest.approx([params.stick_cylinder.rod_pin.real + offsets[4, 0],
                                         params.stick_cylinder.rod_pin.imag + offsets[4, 1]])


def test_the_line_loss_follows_the_flow_and_its_direction():
    loss = LineLoss(rated_flow=5e-3, into_chamber=3e5, out_of_chamber=4e5,
                    laminar_fraction=0.3)
    assert loss.drop(5e-3) == pytest.approx(3e5) and loss.drop(-5e-3) == pytest.approx(-4e5)
    assert loss.drop(0.0) == 0.0
    # Laminar at small flows (linear), an orifice at large ones (quadratic).
    assert loss.drop(5e-6) == pytest.approx(0.3 * 3e5 * 1e-3, rel=1e-2)
    assert loss.drop(1e-2) == pytest.approx(3e5 * (0.3 * 2 + 0.7 * 4))


def test_new_truth_parameters_are_checked():
    with pytest.raises(ParameterError, match='breakaway'):
        effects_from_flat({'truth.stick_cylinder.coulomb': 2000.0,
                           'truth.stick_cylinder.breakaway': 1000.0})
    with pytest.raises(ParameterError, match='line_loss'):
        effects_from_flat({'truth.line_loss.laminar_fraction': 1.5})
    with pytest.raises(ParameterError, match='attachment'):
        effects_from_flat({'truth.attachment.mass': -1.0})
    with pytest.raises(ParameterError, match='truth.pin_offsets.boom_pivot'):
        effects_from_flat({'truth.pin_offsets.boom_pivot': [0.004]})
    with pytest.raises(ParameterError, match='truth.load_body.enabled'):
        effects_from_flat({'truth.load_body.enabled': 1})
    assert effects_from_flat({'truth.attachment.mass': 0.0}) == TruthEffects()
    assert Attachment() == TruthEffects().attachment


def test_the_harsher_machine_has_every_effect_in_its_stated_range(harsher):
    params, effects = harsher
    nominal = load_effects(as_built_path())
    for name in ('load_body', 'seals', 'line_loss', 'swing_power_flow', 'pin_offsets',
                 'attachment', 'support', 'sensor_timing'):
        assert effects.only(name).any and not nominal.only(name).any, name
    # The support: springs within +-20 % of their mean, a finite chassis torsion; the
    # transducers: lag 10-20 ms, skew 5-20 ms, coloured noise, 10 ms CAN frames.
    springs = np.array(effects.support.stiffness)
    assert np.all(np.abs(springs / springs.mean() - 1.0) <= 0.2) and springs.std() > 0.0
    assert 0.0 < effects.support.chassis_torsion < float('inf')
    timing = effects.sensor_timing
    assert 0.01 <= timing.pressure_lag <= 0.02
    assert all(0.005 <= skew <= 0.02 for skew in timing.pressure_skew)
    assert timing.noise > 0.0 and timing.noise_time > 0.0 and timing.bus_period == 0.01
    # As for the as-built machine, all else is the same.
    for name in ('cylinder_friction', 'swing_friction', 'cylinder_inertia', 'pressure_errors',
                 'stroke_offsets', 'linkage_inertia'):
        assert effects.only(name) == nominal.only(name), name
    assert load_params(as_built_path()).flat == params.flat
    for seal, friction in zip(effects.seals, effects.cylinder_friction):
        assert 1.3 * friction.coulomb <= seal.breakaway <= 2.0 * friction.coulomb
        assert 2e3 <= seal.breakaway <= 6e3


def test_synth_simulates_the_harsher_machine(tmp_path, harsher):
    """``railload synth --truth`` takes the harsher file: the paper cycle synthesizes,
    and the truth's vertical load says the machine is the as-built one plus its
    attachment (the payload, the same on both, makes the ratio a little smaller while
    the bucket is full; the median sample has an empty bucket)."""
    params, effects = harsher
    bag = tmp_path / 'harsher'
    assert railload(['synth', '--out', str(bag), '--truth', str(HARSHER), '--rate', '10',
                     '--seed', '3']) == 0
    nominal = synthesize(scenario='paper', rate=10.0, seed=3, noise=False)
    recorded = read_sensor_recording(bag)
    ratio = recorded.truth_load_total.force[:, 2] / nominal.truth.force[:, 2]
    heavier = (params.total_mass + effects.attachment.mass) / load_params().total_mass
    assert np.median(ratio) == pytest.approx(heavier, rel=0.01)
