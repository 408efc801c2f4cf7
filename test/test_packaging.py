# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Facts about the package and its install layout, the way ``ros2 run`` and ament find it."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

PACKAGE = 'railload_ros'
SITE_PACKAGES = Path('lib') / f'python{sys.version_info.major}.{sys.version_info.minor}' / \
    'site-packages'
EXPECTED_EXECUTABLES = {
    'ingest_node': 'railload_ros.nodes.ingest:main',
    'dynamics_node': 'railload_ros.nodes.dynamics:main',
    'wheel_load_node': 'railload_ros.nodes.wheel_load:main',
    'permit_node': 'railload_ros.nodes.permit_node:main',
    'markers_node': 'railload_ros.nodes.markers:main',
    'bag_replay': 'railload_ros.nodes.replay:main',
    'logbook_node': 'railload_ros.nodes.logbook_node:main',
    'cab_display_node': 'railload_ros.nodes.cab_display:main',
    'railload': 'railload_ros.cli.main:main',
}
EXEC_DEPENDS = {
    'rclpy', 'std_msgs', 'sensor_msgs', 'geometry_msgs', 'diagnostic_msgs',
    'python3-numpy', 'python3-yaml', 'python3-scipy', 'python3-matplotlib',
    'python3-rosbags-pip',
}
TEST_DEPENDS = {'python3-pytest'}
ROS_FREE_PACKAGES = ('core', 'synth', 'cdr', 'logbook')


def _setup_call(repo_root: Path) -> ast.Call:
    tree = ast.parse((repo_root / 'setup.py').read_text(encoding='utf-8'))
    calls = [node for node in ast.walk(tree) if isinstance(node, ast.Call)
             and getattr(node.func, 'id', None) == 'setup']
    assert len(calls) == 1, 'setup.py must call setup() once'
    return calls[0]


def _setup_keyword(repo_root: Path, name: str) -> ast.expr | None:
    for keyword in _setup_call(repo_root).keywords:
        if keyword.arg == name:
            return keyword.value
    return None


def test_setup_py_declares_every_executable(repo_root: Path) -> None:
    entry_points = ast.literal_eval(_setup_keyword(repo_root, 'entry_points'))
    declared = dict(
        (part.strip() for part in spec.split('=', 1))
        for spec in entry_points['console_scripts'])
    assert declared == EXPECTED_EXECUTABLES


def test_setup_py_has_no_tests_require_but_a_pytest_extra(repo_root: Path) -> None:
    # colcon picks its pytest step from extras_require['test']; tests_require is deprecated.
    assert _setup_keyword(repo_root, 'tests_require') is None
    extras = ast.literal_eval(_setup_keyword(repo_root, 'extras_require'))
    assert 'pytest' in extras['test']


def test_setup_cfg_puts_scripts_where_ros2_run_looks(repo_root: Path) -> None:
    import configparser

    config = configparser.ConfigParser(interpolation=None)
    config.read(repo_root / 'setup.cfg')
    assert config['develop']['script_dir'] == f'$base/lib/{PACKAGE}'
    assert config['install']['install_scripts'] == f'$base/lib/{PACKAGE}'


def test_package_xml_is_format_3_ament_python_with_the_dependencies(repo_root: Path) -> None:
    root = ET.parse(repo_root / 'package.xml').getroot()
    assert root.tag == 'package'
    assert root.get('format') == '3'
    assert root.findtext('name') == PACKAGE
    assert root.findtext('export/build_type') == 'ament_python'
    exec_depends = {e.text for e in root.findall('exec_depend')}
    exec_depends |= {e.text for e in root.findall('depend')}
    assert EXEC_DEPENDS <= exec_depends, f'missing: {sorted(EXEC_DEPENDS - exec_depends)}'
    test_depends = {e.text for e in root.findall('test_depend')}
    assert TEST_DEPENDS <= test_depends


def test_every_executable_is_installed_where_ros2_run_finds_it(
        install_space: Path, console_scripts: list[str]) -> None:
    assert sorted(console_scripts) == sorted(EXPECTED_EXECUTABLES)
    for name in console_scripts:
        executable = install_space / 'lib' / PACKAGE / name
        assert executable.is_file(), f'{executable} missing'
        assert os.access(executable, os.X_OK), f'{executable} is not executable'
        first_line = executable.read_text(encoding='utf-8').splitlines()[0]
        assert first_line.startswith('#!') and 'python' in first_line


def test_ament_index_marks_the_package(install_space: Path) -> None:
    marker = install_space / 'share' / 'ament_index' / 'resource_index' / 'packages' / PACKAGE
    assert marker.is_file()


def test_package_xml_is_installed(package_share: Path) -> None:
    assert (package_share / 'package.xml').is_file()


def test_parameter_file_is_installed(repo_root: Path, package_share: Path) -> None:
    if not (repo_root / 'config' / 'excavator_17t.yaml').is_file():
        pytest.xfail('config/excavator_17t.yaml is not written yet')
    installed = package_share / 'config' / 'excavator_17t.yaml'
    assert installed.read_bytes() == (repo_root / 'config' / 'excavator_17t.yaml').read_bytes()


def test_install_space_holds_every_module_and_data_file(
        install_space: Path, stale_install_files: list[str]) -> None:
    # A module missing here is a subpackage without __init__.py, or an install space that
    # was not rebuilt (make build).
    assert stale_install_files == []
    assert (install_space / SITE_PACKAGES / PACKAGE / '__init__.py').is_file()


def test_tests_are_not_installed(install_space: Path) -> None:
    assert not (install_space / SITE_PACKAGES / 'test').exists()


def _rclpy_imports(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding='utf-8'), filename=str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            names = [node.module or '']
        else:
            continue
        found += [f'{path.name}:{node.lineno} {name}' for name in names
                  if name == 'rclpy' or name.startswith('rclpy.')]
    return found


@pytest.mark.parametrize('subpackage', ROS_FREE_PACKAGES)
def test_pure_packages_do_not_import_rclpy_in_source(repo_root: Path, subpackage: str) -> None:
    offenders = []
    for path in sorted((repo_root / PACKAGE / subpackage).rglob('*.py')):
        offenders += _rclpy_imports(path)
    assert offenders == []


@pytest.mark.parametrize('subpackage', ROS_FREE_PACKAGES)
def test_pure_packages_do_not_load_rclpy(repo_root: Path, subpackage: str) -> None:
    package = repo_root / PACKAGE / subpackage
    modules = sorted(
        '.'.join(path.relative_to(repo_root).with_suffix('').parts)
        for path in package.rglob('*.py') if path.name != '__init__.py')
    code = (
        'import importlib, sys\n'
        f'importlib.import_module("{PACKAGE}.{subpackage}")\n'
        f'for name in {modules!r}:\n'
        '    importlib.import_module(name)\n'
        'loaded = sorted(m for m in sys.modules if m == "rclpy" or m.startswith("rclpy."))\n'
        'print(",".join(loaded))\n'
    )
    result = subprocess.run(
        [sys.executable, '-c', code], cwd=repo_root, stdin=subprocess.DEVNULL,
        capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == '', f'rclpy loaded by {PACKAGE}.{subpackage}'
