# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The installed ``railload`` executable (install/railload_ros/lib/railload_ros/railload),
one subprocess per command: it starts, loads the command and exits as documented.  What
each command does is tested in this process (``main(argv)``, the ``railload`` fixture)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from railload_ros.cli.main import COMMANDS


def _run(install_space: Path, install_env: dict, *args: object) -> subprocess.CompletedProcess:
    executable = install_space / 'lib' / 'railload_ros' / 'railload'
    return subprocess.run([str(executable), *map(str, args)], env=install_env,
                          capture_output=True, text=True, timeout=120,
                          stdin=subprocess.DEVNULL, check=False)


@pytest.mark.parametrize('command', list(COMMANDS))
def test_each_command_shows_its_help_and_exits_0(install_space, install_env, command):
    done = _run(install_space, install_env, command, '--help')
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith(f'usage: railload {command}'), done.stdout[:200]
    assert 'examples:' in done.stdout
    assert 'Traceback' not in done.stderr, done.stderr


def test_without_a_command_it_exits_2_with_the_usage(install_space, install_env):
    done = _run(install_space, install_env)
    assert done.returncode == 2
    assert done.stderr.startswith('usage: railload'), done.stderr
    assert done.stdout == ''


def test_a_bad_input_is_one_line_and_exit_2(install_space, install_env, tmp_path):
    done = _run(install_space, install_env, 'analyze', tmp_path / 'no_such_bag')
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('railload analyze: error: '), done.stderr
