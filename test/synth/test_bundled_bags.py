# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""bags/paper_cycle, bags/safe_cycle, bags/paper_cycle_as_built and bags/right_rail_harsher
exist, are what their README says, and were made by the command it documents: remade
into a temporary folder, it holds the same recording: the same topics, message counts,
bag times, stamps, names and frame ids exactly, every float value within 1e-6 of its
quantity's scale and every quantised reading on the same level, or one step off where
its underlying value sat at the rounding boundary (the rule and why: support/same_bag.py).
Not the same bytes: the ground truth goes through numpy's transcendental functions and
SIMD reductions, whose last bits differ between CPUs."""

from __future__ import annotations

import copy
import re
import shlex
from pathlib import Path

import numpy as np
import pytest

from railload_ros.analysis.truth import truth_alarm
from railload_ros.bagio.info import bag_info
from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.cli.main import main as railload
from railload_ros.core.params import load_params
from railload_ros.synth import SCENARIOS, SENSORS, synthesize
from railload_ros.synth.truth import load_effects

from support.same_bag import RTOL, bag_differences, decode_bag, unquantised_readings

BAGS = Path(__file__).resolve().parents[2] / 'bags'
README = BAGS / 'README.md'
BUNDLED = ('paper_cycle', 'safe_cycle', 'paper_cycle_as_built', 'right_rail_harsher')
HARSHER = BAGS.parent / 'config' / 'excavator_17t_as_built_harsher.yaml'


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
    assert set(commands) == set(BUNDLED)
    for name, words in commands.items():
        assert '--seed' in words and '--scenario' in words
        scenario = words[words.index('--scenario') + 1]
        assert name.startswith(scenario + '_') and scenario in SCENARIOS, (name, scenario)


@pytest.mark.parametrize('name', BUNDLED)
def test_bundled_bag_is_a_small_mcap_bag_at_100_hz(name):
    path = BAGS / name
    assert (path / 'metadata.yaml').is_file(), f'{path} is missing'
    info = bag_info(path)
    assert info.storage == 'mcap'
    assert info.topics['/strokes'].count == 2501
    assert 24.9 < info.duration < 25.1
    size = sum(file.stat().st_size for file in path.iterdir())
    assert size < 5e6


@pytest.mark.parametrize('name', BUNDLED)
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


def test_right_rail_harsher_is_the_harsher_machine_nearly_tipping_about_the_left_rail():
    """The hardest task on the harsher machine (bags/README.md): its recorded truth is
    the harsher machine's (the vertical load of the as-built masses and the attachment,
    against the nominal machine's on the same task), and at the task's tip time the
    truth's own contacts (the harsher file's unequal springs and twisting chassis) leave
    the lightest of the right wheels B, D at the calibrated near-tipping share of the
    nominal wheel load."""
    params, effects = load_params(HARSHER), load_effects(HARSHER)
    assert effects.support.chassis_torsion < np.inf and effects.sensor_timing.any
    recorded = read_sensor_recording(BAGS / 'right_rail_harsher')
    total = recorded.truth_load_total
    nominal = synthesize(scenario='right_rail', rate=100.0, seed=0, noise=False)
    assert len(total.stamp) == len(nominal.stamps)
    ratio = total.force[:, 2] / nominal.truth.force[:, 2]
    heavier = (params.total_mass + effects.attachment.mass) / load_params().total_mass
    assert np.median(ratio) == pytest.approx(heavier, rel=0.01)
    q, _, _ = truth_alarm(params, total.stamp, total.force, total.torque,
                          start=total.stamp[0], support=effects.support)
    spec = SCENARIOS['right_rail']
    row = int(np.argmin(np.abs(total.stamp - total.stamp[0] - spec.tip_time)))
    assert np.isfinite(q[row]).all()
    lightest = int(np.argmin(q[row]))
    assert lightest in (1, 3), q[row]                      # B or D: the right rail
    target = spec.tip_fraction * params.nominal_wheel_load
    assert q[row, lightest] == pytest.approx(target, abs=300.0), q[row]
