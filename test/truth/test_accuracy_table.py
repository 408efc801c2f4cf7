# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""railload_ros.calibration.accuracy_table: the cases of the table, and two of them evaluated.

The nominal machine without effects is the monitor's own assumption: its errors are
noise and filtering only, and its alarm meets the truth's within a few samples.  A
pressure-transducer error of 0.5 % of full scale alone already moves the wheel loads
by several kN.  (The whole table: ``railload accuracy``, docs/accuracy.md.)"""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.calibration.accuracy_table import as_built_path, cases, evaluate, format_tables
from railload_ros.cli.main import main as railload
from railload_ros.core.params import load_params
from railload_ros.synth.truth import EFFECTS, load_effects


@pytest.fixture(scope='module')
def table_cases():
    return {case.name: case for case in cases()}


@pytest.fixture(scope='module')
def nominal_and_pressure(table_cases):
    params = load_params()
    return params, [evaluate(table_cases[name], params)
                    for name in ('nominal', 'pressure_errors')]


def test_cases_are_nominal_as_built_and_each_effect_alone(table_cases):
    """Each effect the as-built file switches on has its row (the bundled file: the six
    of the calibration's machine; the others are off in it)."""
    built = load_effects(as_built_path())
    on = {name for name in EFFECTS if built.only(name).any}
    assert {'cylinder_friction', 'swing_friction', 'cylinder_inertia', 'linkage_inertia',
            'pressure_errors', 'stroke_offsets'} <= on
    assert set(table_cases) == {'nominal', 'as_built', 'as_built_params', *on}
    assert not table_cases['nominal'].effects.any
    assert table_cases['as_built'].effects.any
    nominal_mass = table_cases['nominal'].params.total_mass
    assert table_cases['as_built'].params.total_mass > nominal_mass
    for name in on:
        assert table_cases[name].params.total_mass == nominal_mass
        assert table_cases[name].effects.any


def test_nominal_machine_errors_are_noise_and_filtering_only(nominal_and_pressure):
    params, (nominal, _) = nominal_and_pressure
    wheel = params.nominal_wheel_load
    assert nominal.samples > 2000
    assert nominal.force[0] < 0.01 * nominal.force[2]          # RMS under 1 % of the peak
    assert np.all(nominal.q_rms < 0.03 * wheel)
    assert len(nominal.truth_lift_off) == 1                     # the near-tip at 2.3-3.3 s
    (truth,) = nominal.truth_lift_off
    assert 2.0 < truth.start < 2.6 and 3.0 < truth.end < 3.6
    overlapping = [e for e in nominal.lift_off if e.end >= truth.start and e.start <= truth.end]
    assert len(overlapping) == 1
    assert abs(overlapping[0].start - truth.start) < 0.1
    assert abs(overlapping[0].end - truth.end) < 0.1


def test_pressure_errors_alone_move_the_wheel_loads_by_kilonewtons(nominal_and_pressure):
    params, (nominal, pressure) = nominal_and_pressure
    assert np.all(pressure.q_rms > 2.0 * nominal.q_rms)
    assert pressure.q_worst.max() > 3e3
    text = format_tables([nominal, pressure], params)
    assert text.count('\n|') >= 6 and 'pressure offsets and gains alone' in text


def test_the_calibrated_file_brings_the_as_built_machine_to_the_nominal_figures(table_cases):
    """The calibrated row (issue: calibration): the as-built machine with every effect,
    analysed live with the file fitted to bags/calibration, meets the calibration's
    targets for the wheel loads and the alarm: every wheel's Q within 2 % of the nominal
    wheel load (RMS), the alarm's start and end within 50 ms of the truth's, no false
    alarm.  (W's 5 % target is for the offline filter of ``railload analyze``:
    test/calibration/test_as_built.py; the live filter's lag alone costs ~4.5 % of the
    peak on the nominal machine, so W is printed here, not held to it.)"""
    from railload_ros.calibration.accuracy_table import calibrated_row

    params = load_params()
    row = calibrated_row(table_cases['as_built'], params)
    assert 'calibrated' in row.case.label
    assert np.all(row.q_rms < 0.02 * params.nominal_wheel_load), row.q_rms
    print(f"calibrated, live filter: W RMS {100 * row.w[0] / row.w[2]:.2f} % of the peak, "
          f"Q RMS {np.round(row.q_rms / 1e3, 2).tolist()} kN")
    (truth,) = row.truth_lift_off
    (found,) = row.lift_off
    assert abs(found.start - truth.start) <= 0.05 and abs(found.end - truth.end) <= 0.05


def test_accuracy_command_rejects_a_bad_truth_file(tmp_path, capsys):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('/**:\n  ros__parameters:\n    truth:\n      friction: 1\n')
    assert railload(['accuracy', '--as-built', str(bad)]) == 2
    assert 'error' in capsys.readouterr().err
