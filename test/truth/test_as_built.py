# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""config/excavator_17t_as_built.yaml: a machine that is not its nominal file, within
the stated magnitudes; read by the core's loader unharmed, its truth: block by the
synthesizer; and ``railload synth --truth`` simulates it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.cli.main import main as railload
from railload_ros.core.params import ParameterError
from railload_ros.core.params import load_params
from railload_ros.synth import synthesize
from railload_ros.synth.truth import effects_from_flat, load_effects, TruthEffects

AS_BUILT = Path(__file__).resolve().parents[2] / 'config' / 'excavator_17t_as_built.yaml'


@pytest.fixture(scope='module')
def machines():
    return load_params(), load_params(AS_BUILT)


def test_as_built_differs_from_nominal_by_the_stated_magnitudes(machines):
    nominal, built = machines
    masses = [('undercarriage_mass',), ('platform_mass',), ('boom', 'mass'),
              ('stick', 'mass'), ('bucket', 'mass'), ('boom_cylinder', 'mass'),
              ('stick_cylinder', 'mass'), ('bucket_cylinder', 'mass'), ('motor_mass',)]

    def value(params, path):
        item = params
        for name in path:
            item = getattr(item, name)
        return item

    for path in masses:
        change = value(built, path) / value(nominal, path) - 1.0
        assert 0.10 - 1e-9 <= abs(change) <= 0.20, (path, change)
    for member in ('boom', 'stick', 'bucket'):
        moved = abs(getattr(built, member).com - getattr(nominal, member).com)
        assert 0.05 <= moved <= 0.15, (member, moved)
        ratio = np.divide(getattr(built, member).inertia, getattr(nominal, member).inertia)
        assert np.all(np.abs(ratio - 1.0) <= 0.30 + 1e-9) and np.all(ratio != 1.0)
    for point in ('undercarriage_com', 'platform_com'):
        moved = np.linalg.norm(np.subtract(getattr(built, point), getattr(nominal, point)))
        assert 0.05 <= moved <= 0.15, (point, moved)
    # Everything else, the geometry above all, is the nominal machine's.
    differing = {name for name in nominal.flat if nominal.flat[name] != built.flat[name]}
    assert all(name.split('.')[-1] in ('mass', 'com', 'inertia', 'motor_mass')
               for name in differing), differing


def test_truth_block_gives_a_few_percent_of_friction_and_every_effect(machines):
    effects = load_effects(AS_BUILT)
    assert effects.cylinder_inertia and effects.linkage_inertia
    ideal = synthesize(machines[1], scenario='paper', rate=20.0, noise=False)
    largest = np.abs(ideal.truth.cylinder_force).max(axis=0)
    for friction, peak in zip(effects.cylinder_friction, largest):
        at_speed = friction.coulomb + friction.viscous * 0.15
        assert 0.01 <= at_speed / peak <= 0.05
    assert np.any(effects.pressure_offset) and np.any(effects.pressure_gain)
    assert np.any(effects.stroke_offset)
    assert TruthEffects().any is False and effects.any
    for name in ('cylinder_friction', 'stroke_offsets'):
        single = effects.only(name)
        assert single.any and single != effects


def test_truth_block_errors_are_named():
    with pytest.raises(ParameterError, match='truth.boom_cylinder.colomb'):
        effects_from_flat({'truth.boom_cylinder.colomb': 1.0})
    with pytest.raises(ParameterError, match='truth.pressure_gain'):
        effects_from_flat({'truth.pressure_gain': [0.0] * 7})
    assert effects_from_flat({'boom.mass': 1.0}) == TruthEffects()


def test_synth_truth_simulates_the_as_built_machine(tmp_path, machines):
    nominal_bag, built_bag = tmp_path / 'nominal', tmp_path / 'built'
    common = ['--rate', '10', '--seed', '3']
    assert railload(['synth', '--out', str(nominal_bag), *common]) == 0
    assert railload(['synth', '--out', str(built_bag), '--truth', str(AS_BUILT),
                     *common]) == 0
    nominal, built = read_sensor_recording(nominal_bag), read_sensor_recording(built_bag)
    # The machine is heavier: the truth's vertical load says so (the payload, the same
    # on both, makes the ratio a little smaller while the bucket is full).
    ratio = built.truth_load_total.force[:, 2] / nominal.truth_load_total.force[:, 2]
    heavier = machines[1].total_mass / machines[0].total_mass
    assert heavier > 1.05
    assert np.median(ratio) == pytest.approx(heavier, rel=0.01)
    with pytest.raises(SystemExit):   # one machine: --truth or --params
        railload(['synth', '--out', str(tmp_path / 'both'), '--truth', str(AS_BUILT),
                  '--params', str(AS_BUILT)])
    assert not (tmp_path / 'both').exists()
