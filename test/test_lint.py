# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""ruff (rules in ruff.toml) passes on the whole tree and mypy (setup.cfg [mypy]) on the
ROS-free packages core and cdr; each check is shown to fail on a seeded violation, a
copy of a project module with one fault added, checked in a temporary folder."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
#: A module of the core with no project import: its copy is checked on its own.
PLAIN_MODULE = ROOT / 'railload_ros' / 'core' / 'names.py'


def _tool(name: str) -> str:
    path = shutil.which(name, path=str(BIN)) or shutil.which(name)
    if path is None:
        pytest.fail(f'{name} is not installed (requirements.txt pins it; run make venv)')
    return path


def _run(*args: str | Path, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, 'NO_COLOR': '1'}
    return subprocess.run([str(arg) for arg in args], cwd=cwd, env=env, text=True,
                          capture_output=True, timeout=300, check=False)


def _seeded(tmp_path: Path, fault: str) -> Path:
    copy = tmp_path / 'seeded.py'
    copy.write_text(PLAIN_MODULE.read_text(encoding='utf-8') + '\n\n' + fault + '\n')
    return copy


def test_ruff_passes_on_the_tree():
    result = _run(_tool('ruff'), 'check', '--no-cache', '.')
    assert result.returncode == 0, result.stdout + result.stderr


def test_ruff_fails_on_an_unused_import(tmp_path):
    config = ROOT / 'ruff.toml'
    clean = _run(_tool('ruff'), 'check', '--no-cache', '--config', config,
                 _seeded(tmp_path, 'X = 1'), cwd=tmp_path)
    assert clean.returncode == 0, clean.stdout
    seeded = _run(_tool('ruff'), 'check', '--no-cache', '--config', config,
                  _seeded(tmp_path, 'import os'), cwd=tmp_path)
    assert seeded.returncode == 1 and 'F401' in seeded.stdout, seeded.stdout


def test_mypy_passes_on_the_ros_free_packages():
    result = _run(_tool('mypy'))
    assert result.returncode == 0, result.stdout + result.stderr


def test_mypy_fails_on_a_type_error(tmp_path):
    config = ROOT / 'setup.cfg'
    cache = tmp_path / 'cache'
    clean = _run(_tool('mypy'), '--config-file', config, '--cache-dir', cache,
                 _seeded(tmp_path, 'X: int = 1'), cwd=tmp_path)
    assert clean.returncode == 0, clean.stdout
    seeded = _run(_tool('mypy'), '--config-file', config, '--cache-dir', cache,
                  _seeded(tmp_path, 'X: int = "one"'), cwd=tmp_path)
    assert seeded.returncode == 1 and '[assignment]' in seeded.stdout, seeded.stdout
