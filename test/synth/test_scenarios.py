# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Every task synthesizes with any number of cycles, through ``railload synth`` and
``railload synth-archive``; a bad argument is a one-line error, never a traceback; the
tasks beyond the two do what their descriptions say, on the truth's own contacts.

Kept short: 2 Hz (the truth is evaluated at every sample; the cycles' joins and the
mass, soil and hook profiles do not depend on the rate)."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.bagio.info import bag_info
from railload_ros.cli.main import main as railload
from railload_ros.core.params import load_params
from railload_ros.synth import SCENARIOS, synthesize

RATE = '2'


@pytest.mark.parametrize('cycles', [1, 2, 3])
@pytest.mark.parametrize('scenario', sorted(SCENARIOS))
def test_every_scenario_synthesizes_with_any_cycles(scenario, cycles, tmp_path, capsys):
    out = tmp_path / 'bag'
    code = railload(['synth', '--out', str(out), '--scenario', scenario, '--cycles',
                     str(cycles), '--rate', RATE, '--seed', '3'])
    assert code == 0, capsys.readouterr().err
    period = SCENARIOS[scenario].period
    info = bag_info(out)
    assert info.topics['/strokes'].count == int(cycles * period * float(RATE)) + 1


def test_every_scenario_through_synth_archive(tmp_path, capsys):
    """One archive per scenario (1 machine, 1 shift), the cycles going round 1..3, and
    the issue's command (2 machines x 6 shifts x 2 cycles, default scenarios)."""
    for index, scenario in enumerate(sorted(SCENARIOS)):
        out = tmp_path / scenario
        code = railload(['synth-archive', '--out', str(out), '--machines', '1', '--shifts',
                         '1', '--cycles', str(1 + index % 3), '--rate', RATE,
                         '--scenarios', scenario])
        assert code == 0, capsys.readouterr().err
        assert (out / 'machine_01' / 'shift_01' / 'metadata.yaml').is_file()
    out = tmp_path / 'issue'
    code = railload(['synth-archive', '--out', str(out), '--machines', '2', '--shifts', '6',
                     '--cycles', '2', '--rate', RATE])
    assert code == 0, capsys.readouterr().err
    assert len((out / 'manifest.csv').read_text().splitlines()) == 13


BAD = [
    ['synth', '--cycles', '0'], ['synth', '--cycles', '-2'], ['synth', '--cycles', 'two'],
    ['synth', '--rate', '0'], ['synth', '--rate', 'nan'], ['synth', '--seed', '-1'],
    ['synth', '--scenario', 'nope'], ['synth', '--truth', '/no/such/file.yaml'],
    ['synth-archive', '--machines', '0', '--shifts', '1'],
    ['synth-archive', '--machines', '1', '--shifts', '1', '--cycles', '0'],
    ['synth-archive', '--machines', '1', '--shifts', '1', '--rate', '-5'],
    ['synth-archive', '--machines', '1', '--shifts', '1', '--seed', '-3'],
    ['synth-archive', '--machines', '1', '--shifts', '1', '--scenarios', 'nope'],
]


@pytest.mark.parametrize('arguments', BAD, ids=[' '.join(a) for a in BAD])
def test_a_bad_argument_is_a_one_line_error(arguments, tmp_path, capsys):
    out = tmp_path / 'out'
    try:
        code = railload([arguments[0], '--out', str(out), *arguments[1:]])
    except SystemExit as exit_:  # argparse's own check: its usage, then the error
        code = exit_.code
    err = capsys.readouterr().err
    assert code == 2
    assert 'Traceback' not in err
    message = [line for line in err.splitlines() if 'error:' in line]
    assert len(message) == 1, err
    assert not out.exists() or not any(out.iterdir())   # nothing half-written


@pytest.fixture(scope='module')
def params():
    return load_params()


def test_right_rail_nearly_tips_about_the_left_rail(params):
    run = synthesize(params, scenario='right_rail', rate=50.0, noise=False)
    t = run.truth.t
    q = run.contacts.q
    at = int(np.argmin(np.abs(t - 2.5)))
    target = 0.025 * params.nominal_wheel_load
    assert min(q[at, 1], q[at, 3]) == pytest.approx(target, rel=1e-6)   # B or D
    assert min(q[at, 0], q[at, 2]) > 10.0 * target                      # the left rail
    assert np.cos(params.zero_yaw + run.truth.theta[t < 5.8, 0]).max() < 1e-9
    assert (run.truth.edge[t < 5.8, 1] < -params.gauge / 2).all()         # over B-D


@pytest.mark.parametrize('name, loaded, unloaded', [('wagon_ahead', [2, 3], [0, 1]),
                                                    ('wagon_behind', [0, 1], [2, 3])])
def test_loading_a_wagon_moves_the_load_along_the_track(params, name, loaded, unloaded):
    run = synthesize(params, scenario=name, rate=50.0, noise=False)
    t, q, edge = run.truth.t, run.contacts.q, run.truth.edge
    over = (t > 15.0) & (t < 16.0)                       # emptying over the wagon
    sign = 1.0 if loaded == [2, 3] else -1.0
    assert (sign * edge[over, 0] > params.wheelbase / 2).all()   # beyond the axle
    assert run.truth.payload_mass[over].max() > 0.9 * params.payload_capacity
    axle = q[over][:, loaded].sum(axis=1)
    other = q[over][:, unloaded].sum(axis=1)
    assert (axle > 1.5 * other).all()
    assert not run.contacts.tipping.any()


def test_the_hook_load_hangs_from_the_edge_and_swings(params):
    run = synthesize(params, scenario='hook_lift', rate=50.0, noise=False)
    t, w = run.truth.t, run.truth.digging_force
    hook = run.spec.hook
    weight = hook.mass * 9.80665
    assert np.abs(w[t < hook.pick[0]]).max() == 0.0
    hanging = (t > hook.pick[1]) & (t < hook.release[0])
    np.testing.assert_allclose(w[hanging, 2].mean(), -weight, rtol=0.02)
    assert np.hypot(w[hanging, 0], w[hanging, 1]).max() > 0.05 * weight   # it swings
    assert np.abs(w[t > hook.release[1]]).max() == 0.0
    assert not run.contacts.tipping.any()
