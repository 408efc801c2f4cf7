"""bags/paper_cycle, bags/safe_cycle and bags/paper_cycle_as_built exist, are what their README says, and were made
by the command it documents: remade into a temporary folder, every message (topic,
bag time, payload bytes) is the same."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from railload_ros.bagio.reader import bag_info
from railload_ros.cli.main import main as railload

from .test_bag import payload_digest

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
    assert payload_digest(tmp_path / name) == payload_digest(BAGS / name)
