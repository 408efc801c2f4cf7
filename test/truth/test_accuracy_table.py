# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""railload_ros.calibration.accuracy_table: the cases of the table, and a few evaluated.

The nominal machine without effects is the monitor's own assumption: its errors are
noise and filtering only, and its alarm meets the truth's within a few samples.  A
pressure-transducer error of 0.5 % of full scale alone already moves the wheel loads
by several kN.  The harsher machine's calibration, on recordings synthesized of it,
brings W and F_I closer than the nominal file.  (The whole table: ``railload
accuracy``, docs/accuracy.md.)"""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.calibration.accuracy_table import (accuracy_table, as_built_path, cases,
                                                     effect_cases, evaluate, format_tables,
                                                     harsher_cases, harsher_path,
                                                     scenario_cases, synthesized_calibration,
                                                     TABLE_EFFECTS, TABLE_SCENARIOS, with_file)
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


def test_every_effect_of_the_harsher_file_has_its_row_alone_on_the_nominal_machine():
    harsher = load_effects(harsher_path())
    rows = {case.name: case for case in effect_cases()}
    assert set(rows) == {name for name in TABLE_EFFECTS if harsher.only(name).any}
    assert {'load_body', 'seals', 'support', 'sensor_timing', 'attachment'} <= set(rows)
    nominal = load_params()
    for name, case in rows.items():
        assert case.params.flat == nominal.flat and case.scenario == 'paper'
        assert case.effects.any, name


def test_scenario_and_harsher_rows_cover_every_task():
    scenarios = scenario_cases()
    assert [case.scenario for case in scenarios] == list(TABLE_SCENARIOS)
    assert not any(case.effects.any for case in scenarios)
    harsher = harsher_cases(scenarios=('paper', 'hook_lift'))
    assert [case.scenario for case in harsher] == ['paper', 'hook_lift']
    assert all(case.effects.support.chassis_torsion < np.inf for case in harsher)
    with pytest.raises(ValueError, match='unknown scenario'):
        scenario_cases(('paper', 'moon_landing'))


def _alarm_entries(text: str, label: str) -> list[str]:
    """The alarm cell of the row ``label`` of the wheel-load table, split in entries."""
    line = next(row for row in text.splitlines()[::-1] if row.startswith(f'| {label} |'))
    cell = line.rstrip(' |').split(' | ')[-1]
    return [] if cell == 'none' else cell.split('; ')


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
    alarm; and, live, W within 4 % of its peak (RMS; 6.6 % with the 0.09 s causal fit of
    before, 3.5 % with the 0.12 s one: docs/model.md, "Rates")."""
    from railload_ros.calibration.accuracy_table import calibrated_row

    params = load_params()
    row = calibrated_row(table_cases['as_built'], params)
    assert 'calibrated' in row.case.label
    assert np.all(row.q_rms < 0.02 * params.nominal_wheel_load), row.q_rms
    assert row.w[0] < 0.04 * row.w[2], row.w
    print(f"calibrated, live filter: W RMS {100 * row.w[0] / row.w[2]:.2f} % of the peak, "
          f"Q RMS {np.round(row.q_rms / 1e3, 2).tolist()} kN")
    (truth,) = row.truth_lift_off
    (found,) = row.lift_off
    assert abs(found.start - truth.start) <= 0.05 and abs(found.end - truth.end) <= 0.05


def test_the_safe_task_lifts_no_wheel_in_truth_nor_in_the_estimate():
    """A scenario row through the table builder: the safe task keeps every true wheel
    loaded, and the monitor raises no lift-off (its cell: none)."""
    rows, text = accuracy_table(parts=('scenarios',), scenarios=('safe',))
    (row,) = rows
    assert row.case.scenario == 'safe' and row.truth_lift_off == [] and row.lift_off == []
    assert row.smallest_q[0] > load_params().min_wheel_load
    assert _alarm_entries(text, row.case.label) == []


def test_the_harsher_machine_calibrated_on_its_own_recordings_beats_the_nominal_file():
    """The harsher rows: the file ``railload calibrate`` fits to the routine synthesized
    on the harsher machine brings W and F_I closer to the truth than the nominal file
    (the 1.8 t, the coupler and the material the nominal file does not know); every
    truth interval of each row is in its alarm cell, matched or missed, and the false
    alarms besides."""
    (case,) = harsher_cases(scenarios=('paper',))
    params = load_params()
    plain = evaluate(case, params)
    fitted = with_file(case, synthesized_calibration(case, params), 'calibrated')
    assert fitted.w[0] < 0.7 * plain.w[0], (fitted.w, plain.w)
    assert fitted.force[0] < 0.5 * plain.force[0], (fitted.force, plain.force)
    # The worst wheel too (the material a body in the soil as well: 24.8 % of the
    # nominal wheel load with it read as W at the edge there, 43.7 % nominal file).
    assert fitted.q_worst.max() < 0.5 * plain.q_worst.max(), (fitted.q_worst,
                                                             plain.q_worst)
    text = format_tables([plain, fitted], params)
    for row in (plain, fitted):
        assert row.truth_lift_off                     # the near-tip of the paper's task
        entries = _alarm_entries(text, row.case.label)
        truth = [e for e in entries if ' s: ' in e]
        false = [e for e in entries if e.startswith('false alarm')]
        assert len(truth) == len(row.truth_lift_off), entries
        assert len(false) == sum(
            not any(min(e.end, i.end) >= max(e.start, i.start) for i in row.truth_lift_off)
            for e in row.lift_off)
    print(f"harsher paper: W RMS {100 * plain.w[0] / plain.w[2]:.1f} -> "
          f"{100 * fitted.w[0] / fitted.w[2]:.1f} % of the peak")


def test_accuracy_command_rejects_a_bad_part_or_scenario(capsys):
    assert railload(['accuracy', '--parts', 'machines,everything']) == 2
    assert 'unknown part' in capsys.readouterr().err
    assert railload(['accuracy', '--parts', 'scenarios', '--scenarios', 'moon']) == 2
    err = capsys.readouterr().err
    assert 'unknown scenario' in err and len(err.strip().splitlines()) == 1


def test_accuracy_command_rejects_a_bad_truth_file(tmp_path, capsys):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('/**:\n  ros__parameters:\n    truth:\n      friction: 1\n')
    assert railload(['accuracy', '--as-built', str(bad)]) == 2
    assert 'error' in capsys.readouterr().err
