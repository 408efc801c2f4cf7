# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The colcon install space of this package for the tests: what it must hold, whether it
is up to date with the sources, and building one into a temporary folder (the
``install_space`` fixture of test/conftest.py uses these).
"""

from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
from glob import glob
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
PACKAGE = 'railload_ros'
#: The interface package beside it (railload_msgs/ in the repository).
INTERFACES = 'railload_msgs'
SITE_PACKAGES = Path('lib') / f'python{sys.version_info.major}.{sys.version_info.minor}' / \
    'site-packages'


def _prepend_path(name: str, entry: str, env: dict[str, str] | os._Environ = os.environ) -> None:
    """Put ``entry`` first in the path list ``env[name]``, without duplicating it."""
    parts = [part for part in env.get(name, '').split(os.pathsep) if part and part != entry]
    env[name] = os.pathsep.join([entry, *parts])


def console_script_names(setup_py: Path = REPO_ROOT / 'setup.py') -> list[str]:
    """Names of the console_scripts entry points written in setup.py (read with ast)."""
    tree = ast.parse(setup_py.read_text(encoding='utf-8'))
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict):
            for key, value in zip(node.keys, node.values):
                if isinstance(key, ast.Constant) and key.value == 'console_scripts':
                    specs = ast.literal_eval(value)
                    return [spec.split('=', 1)[0].strip() for spec in specs]
    return []


def expected_install_files(repo_root: Path = REPO_ROOT) -> dict[Path, Path]:
    """Map each file the install space must hold (relative path) to its source file.

    Covers the Python modules of every package (a folder with __init__.py under
    railload_ros/), the ament index marker, package.xml, config/*.yaml,
    launch/*.launch.py, rviz/*.rviz, plotjuggler/*.xml and every file under bags/.
    Executables are not listed (their content is generated); see
    :func:`console_script_names`.
    """
    share = Path('share') / PACKAGE
    files: dict[Path, Path] = {
        Path('share/ament_index/resource_index/packages') / PACKAGE:
            repo_root / 'resource' / PACKAGE,
        share / 'package.xml': repo_root / 'package.xml',
    }
    for pattern, folder in (('config/*.yaml', 'config'), ('launch/*.launch.py', 'launch'),
                            ('rviz/*.rviz', 'rviz'), ('plotjuggler/*.xml', 'plotjuggler')):
        for source in glob(str(repo_root / pattern)):
            files[share / folder / Path(source).name] = Path(source)
    for directory, _subdirs, names in os.walk(repo_root / 'bags'):
        for name in names:
            source = Path(directory) / name
            files[share / source.relative_to(repo_root)] = source
    for init in (repo_root / PACKAGE).rglob('__init__.py'):
        package_dir = init.parent
        parents = package_dir.relative_to(repo_root).parents
        if all((repo_root / parent / '__init__.py').is_file()
               for parent in parents if parent != Path('.')):
            for module in package_dir.glob('*.py'):
                files[SITE_PACKAGES / module.relative_to(repo_root)] = module
    return files


def installed_files_out_of_date(install_prefix: Path, repo_root: Path = REPO_ROOT) -> list[str]:
    """Installed files that are missing or differ from their sources (empty: up to date)."""
    stale = []
    for relative, source in sorted(expected_install_files(repo_root).items()):
        installed = install_prefix / relative
        if not installed.is_file() or installed.read_bytes() != source.read_bytes():
            stale.append(str(relative))
    for name in console_script_names(repo_root / 'setup.py'):
        if not (install_prefix / 'lib' / PACKAGE / name).is_file():
            stale.append(f'lib/{PACKAGE}/{name}')
    # The interface package beside it, built in the same install base: its message files.
    interfaces = install_prefix.parent / INTERFACES / 'share' / INTERFACES / 'msg'
    for source in sorted((repo_root / INTERFACES / 'msg').glob('*.msg')):
        installed = interfaces / source.name
        if not installed.is_file() or installed.read_bytes() != source.read_bytes():
            stale.append(f'../{INTERFACES}/share/{INTERFACES}/msg/{source.name}')
    return stale


def _colcon_command() -> list[str]:
    colcon = Path(sys.executable).parent / 'colcon'
    if colcon.is_file():
        return [str(colcon)]
    found = shutil.which('colcon')
    if found:
        return [found]
    return [sys.executable, '-c', 'import sys; from colcon_core.command import main; '
            'sys.argv[0] = "colcon"; sys.exit(main())']


def build_install_space(base: Path, repo_root: Path = REPO_ROOT) -> Path:
    """``colcon build`` this package and railload_msgs into ``base``/{build,install,log};
    return this package's prefix."""
    command = [
        *_colcon_command(), '--log-base', str(base / 'log'), 'build',
        '--paths', str(repo_root), str(repo_root / INTERFACES),
        '--build-base', str(base / 'build'), '--install-base', str(base / 'install'),
        '--event-handlers', 'console_cohesion-', 'status-', 'terminal_title-',
    ]
    env = dict(os.environ)
    _prepend_path('PATH', str(Path(sys.executable).parent), env)
    result = subprocess.run(
        command, cwd=base, env=env, stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=900)
    if result.returncode != 0:
        pytest.fail(f'colcon build into {base} failed ({result.returncode}):\n'
                    f'{" ".join(command)}\n{result.stdout}', pytrace=False)
    return base / 'install' / PACKAGE
