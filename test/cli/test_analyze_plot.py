# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload analyze`` and ``railload plot`` as a user runs them (``main(argv)`` in this
process; the installed executable: test_installed_commands.py)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from railload_ros.analysis import analyze, COLUMNS, CONTRACT_COLUMNS, load_recording
from railload_ros.core.chain import Chain
from railload_ros.core.params import load_params

FIGURES = ('fig6a_cutting_edge.png', 'fig6b_digging_force.png', 'fig7a_force.png',
           'fig7b_moment.png', 'fig8_wheels_ab.png', 'fig9_wheels_cd.png', 'cycle.png')
BAD = ('missing', 'truncated', 'corrupt', 'not_a_bag', 'missing_topics', 'unknown_type')


def _one_line_error(done, command: str) -> str:
    assert done.returncode != 0
    assert 'Traceback' not in done.stderr, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith(f'railload {command}: error: '), lines[0]
    return lines[0]


def test_analyze_prints_a_labelled_summary(railload, cycle_bag):
    done = railload('analyze', cycle_bag)
    assert done.returncode == 0, done.stderr
    text = done.stdout
    for wheel in 'ABCD':
        assert f'\n  {wheel} ' in text
    for needle in ('kN', 'lift-off', 'stability', 'min margin', ' m ', "Nadal's limit",
                   '|W|', 'payload', 'kg', 'priming', 'ground truth'):
        assert needle in text, needle
    assert 'wheel A low' in text or 'wheel C low' in text


def test_analyze_json_is_si(railload, cycle_bag):
    done = railload('analyze', cycle_bag, '--json')
    assert done.returncode == 0, done.stderr
    data = json.loads(done.stdout)
    summary = analyze(cycle_bag, load_params()).summary
    assert data['samples'] == summary.samples
    assert data['wheels'][0]['q_max'] == pytest.approx(summary.wheels[0].q_max)  # N
    assert data['payload'] == pytest.approx(summary.payload)                     # kg
    assert len(data['lift_off']) == len(summary.lift_off)
    assert data['truth']['force']['relative'] < 0.02


def test_analyze_csv_has_the_contract_columns(railload, cycle_bag, tmp_path):
    csv = tmp_path / 'out.csv'
    done = railload('analyze', cycle_bag, '--csv', csv)
    assert done.returncode == 0, done.stderr
    assert str(csv) in done.stdout
    lines = csv.read_text().splitlines()
    header = lines[0].split(',')
    assert header[:len(CONTRACT_COLUMNS)] == list(CONTRACT_COLUMNS)
    assert header == list(COLUMNS)
    samples = len(load_recording(cycle_bag, load_params()).stamps)
    assert len(lines) - 1 == samples


def test_analyze_causal_csv_equals_chain_batch_causal(railload, cycle_bag, tmp_path):
    csv = tmp_path / 'causal.csv'
    done = railload('analyze', cycle_bag, '--causal', '--csv', csv)
    assert done.returncode == 0, done.stderr
    assert 'causal' in done.stdout
    params = load_params()
    inputs = load_recording(cycle_bag, params)
    expected = Chain(params).batch(inputs.stamps, inputs.strokes, inputs.pressures, causal=True)
    data = np.genfromtxt(csv, delimiter=',', names=True)
    np.testing.assert_allclose(data['Q_a'], expected.q[:, 0], rtol=1e-6, atol=1e-3)
    np.testing.assert_allclose(data['ddtheta3'], expected.accel[:, 1], rtol=1e-6, atol=1e-9)
    np.testing.assert_array_equal(data['lift_off'], expected.lift_off.astype(float))


def test_analyze_with_a_parameter_file(railload, cycle_bag, tmp_path, repo_root):
    changed = tmp_path / 'params.yaml'
    text = (repo_root / 'config' / 'excavator_17t.yaml').read_text()
    changed.write_text(text.replace('min_wheel_load: 2000.0', 'min_wheel_load: 9000.0'))
    done = railload('analyze', cycle_bag, '--params', changed)
    assert done.returncode == 0, done.stderr
    assert 'limit 9.0 kN' in done.stdout
    bad = tmp_path / 'bad.yaml'
    bad.write_text(text.replace('wheelbase: 4.610', 'wheelbase: -1.0'))
    line = _one_line_error(railload('analyze', cycle_bag, '--params', bad), 'analyze')
    assert 'support.wheelbase' in line


@pytest.mark.parametrize('kind', BAD)
def test_analyze_refuses_bad_bags_in_one_line(railload, broken_bags, kind):
    line = _one_line_error(railload('analyze', broken_bags[kind]), 'analyze')
    expected = {'missing': 'no such rosbag2 folder', 'truncated': 'corrupt or truncated',
                'corrupt': 'corrupt or truncated', 'not_a_bag': 'not a rosbag2 folder',
                'missing_topics': 'lacks the topics', 'unknown_type': 'unknown message type'}
    assert expected[kind] in line, line


@pytest.mark.parametrize('kind', ('missing', 'truncated', 'missing_topics', 'unknown_type'))
def test_plot_refuses_bad_bags_in_one_line(railload, broken_bags, kind, tmp_path):
    _one_line_error(railload('plot', broken_bags[kind], '--out', tmp_path / 'figs'), 'plot')


def test_plot_writes_the_figures(railload, cycle_bag, tmp_path):
    out = tmp_path / 'figures'
    done = railload('plot', cycle_bag, '--out', out)
    assert done.returncode == 0, done.stderr
    printed = done.stdout.split()
    assert [Path(p).name for p in printed] == list(FIGURES)
    for name in FIGURES:
        data = (out / name).read_bytes()
        assert data[:8] == b'\x89PNG\r\n\x1a\n' and len(data) > 20_000, name


def test_plot_needs_a_writable_folder(railload, cycle_bag, tmp_path):
    blocker = tmp_path / 'file'
    blocker.write_text('x')
    _one_line_error(railload('plot', cycle_bag, '--out', blocker / 'sub'), 'plot')


def test_help_shows_examples(railload):
    for command in ('analyze', 'plot'):
        done = railload(command, '--help')
        assert done.returncode == 0
        assert 'examples:' in done.stdout and f'railload {command} bags/paper_cycle' in \
            done.stdout
