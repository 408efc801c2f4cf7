# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""docs/development.md stays true where a test can hold it: every repository file it
names in backticks exists, and each task it promises has its recipe."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GUIDE = ROOT / 'docs' / 'development.md'
TASKS = ('a parameter', 'a fault case', 'a topic', 'a scenario', 'a node')
#: A backticked repository path: a known top folder or file, then a path.
PATH = re.compile(r'`((?:railload_ros|test|tools|docs|config|launch|bags|rviz|\.ci)/'
                  r'[\w./-]*|setup\.py|setup\.cfg|ruff\.toml|Makefile)`')


def named_paths(text: str) -> list[str]:
    """The repository paths a text names in backticks, in order."""
    return PATH.findall(text)


def test_every_file_the_guide_names_exists():
    named = named_paths(GUIDE.read_text(encoding='utf-8'))
    assert len(named) > 30
    assert [path for path in named if not (ROOT / path).exists()] == []


def test_the_path_pattern_finds_a_missing_file():
    assert named_paths('see `test/nowhere.py` and `railload_ros/core/params.py`') == [
        'test/nowhere.py', 'railload_ros/core/params.py']
    assert not (ROOT / 'test' / 'nowhere.py').exists()


def test_every_task_has_its_recipe():
    headings = re.findall(r'^## Add (.+)$', GUIDE.read_text(encoding='utf-8'), flags=re.M)
    assert sorted(headings) == sorted(TASKS)
