# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""bags/paper_cycle, bags/safe_cycle and bags/paper_cycle_as_built exist, are what their
README says, and were made by the command it documents: remade into a temporary folder,
it holds the same recording: the same topics, message counts, bag times, stamps, names
and frame ids exactly, every float value within 1e-6 of its quantity's scale and every quantised
reading on the same level, or one step off where its underlying value sat at the
rounding boundary (the rule and why: support/same_bag.py).  Not the same bytes: the ground truth
goes through numpy's transcendental functions and SIMD reductions, whose last bits
differ between CPUs."""

from __future__ import annotations

import copy
import re
import shlex
from pathlib import Path

import numpy as np
import pytest

from railload_ros.bagio.info import bag_info
from railload_ros.cli.main import main as railload
from railload_ros.synth import SENSORS

from support.same_bag import RTOL, bag_differences, decode_bag, unquantised_readings

BAGS = Path(__file__).resolve().parents[2] / 'bags'
README = BAGS / 'README.md'


def documented_commands() -> dict[str, list[str]]:
    """Bag name -> the arguments of its ``railload synth`` line in bags/README.md."""
    commands = {}
    for line in README.read_text(encoding='utf-8').splitlines():
        if re.match(r'^railload synth --out bags/\w+ ', line):
            words = shlex.split(line)[1:]
            name = Path(words[words.index('--out') + 1]).name
            commands[name] = words
    return commands


def test_readme_documents_both_bags():
    text = README.read_text(encoding='utf-8')
    assert 'synthesized, not measured' in text
    commands = documented_commands()
    assert set(commands) == {'paper_cycle', 'safe_cycle', 'paper_cycle_as_built'}
    for name, words in commands.items():
        assert '--seed' in words and '--scenario' in words
        assert words[words.index('--scenario') + 1] == name.split('_')[0]


@pytest.mark.parametrize('name', ['paper_cycle', 'safe_cycle', 'paper_cycle_as_built'])
def test_bundled_bag_is_a_small_mcap_bag_at_100_hz(name):
    path = BAGS / name
    assert (path / 'metadata.yaml').is_file(), f'{path} is missing'
    info = bag_info(path)
    assert info.storage == 'mcap'
    assert info.topics['/strokes'].count == 2501
    assert 24.9 < info.duration < 25.1
    size = sum(file.stat().st_size for file in path.iterdir())
    assert size < 5e6


@pytest.mark.parametrize('name', ['paper_cycle', 'safe_cycle', 'paper_cycle_as_built'])
def test_bundled_bag_was_made_by_the_documented_command(tmp_path, name):
    words = documented_commands()[name]
    words[words.index('--out') + 1] = str(tmp_path / name)
    assert railload(words) == 0
    differences = bag_differences(decode_bag(tmp_path / name), decode_bag(BAGS / name),
                                  lambda: unquantised_readings(words))
    assert not differences, '\n'.join(differences[:20])


@pytest.fixture(scope='module')
def bundled_paper():
    return decode_bag(BAGS / 'paper_cycle')


def moved(topics, name, field, row, column, by):
    """A copy of decoded bag ``topics`` with one float value moved by ``by``."""
    topics = copy.deepcopy(topics)
    value = topics[name].floats[field][row]
    value[column] += by
    return topics


def test_the_comparison_tells_physically_same_from_different(bundled_paper):
    """The rule of support/same_bag.py on the bundled bag against copies of it with one value
    moved: the truth within RTOL of its scale, a reading by one step at a boundary."""
    assert bag_differences(bundled_paper, bundled_paper) == []
    effort = np.array(bundled_paper['/truth/joint_states'].floats['effort'])
    scale = np.max(np.abs(effort[:, 1]))   # the boom's torque
    for by, same in ((0.5 * RTOL * scale, True), (2 * RTOL * scale, False)):
        other = moved(bundled_paper, '/truth/joint_states', 'effort', 100, 1, by)
        assert (bag_differences(other, bundled_paper) == []) == same, by
    # A pressure reading one step (10 kPa) up: the same recording only if the underlying
    # value of the remade run lay at the boundary between the two levels.
    topic, field = '/pressure/boom_head', 'fluid_pressure'
    reading = bundled_paper[topic].floats[field][100][0]
    step = SENSORS.pressure_step
    up = moved(bundled_paper, topic, field, 100, 0, step)
    pressures = np.array(bundled_paper[topic].floats[field])
    allowed = RTOL * np.max(pressures)
    for x, same in ((reading + step / 2 - 0.5 * allowed, True),
                    (reading + step / 2 + 0.5 * allowed, True),
                    (reading + step / 2 - 2 * allowed, False), (reading, False)):
        underlying = pressures.copy()
        underlying[100, 0] = x
        found = bag_differences(up, bundled_paper, lambda: {(topic, field): underlying})
        assert (found == []) == same, (x - reading, found)
    assert bag_differences(up, bundled_paper) != []        # nothing to judge it by
    two_steps = moved(bundled_paper, topic, field, 100, 0, 2 * step)
    assert bag_differences(two_steps, bundled_paper, lambda: {(topic, field): pressures})
    # Stamps are exact: one nanosecond off is another recording.
    late = copy.deepcopy(bundled_paper)
    late['/strokes'].bag_ns[7] += 1
    assert bag_differences(late, bundled_paper) == ['/strokes: other bag times']
