# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The check tier (test/check_tier.txt, make check) is what it claims: its paths exist,
its tests reach no rclpy through their imports (the project's, test/support's and the
folder conftests'), and make check and make test read the list (make test leaves it out).
At run time the root conftest refuses rclpy and the install space to the tier too."""

from __future__ import annotations

from pathlib import Path

from support.imports import direct_imports, module_file, PACKAGE

ROOT = Path(__file__).resolve().parents[1]
TEST = ROOT / 'test'
TIER_FILE = TEST / 'check_tier.txt'


def tier_paths() -> list[str]:
    """The paths of test/check_tier.txt, in order."""
    lines = TIER_FILE.read_text(encoding='utf-8').splitlines()
    return [line.strip() for line in lines if line.strip() and not line.startswith('#')]


def _tier_files() -> list[Path]:
    files: list[Path] = []
    for entry in tier_paths():
        path = ROOT / entry
        files += sorted(path.rglob('*.py')) if path.is_dir() else [path]
    return files


def reached_from(roots: list[Path]) -> set[str]:
    """Every module reached from ``roots``, following railload_ros and test/support."""
    seen: set[str] = set()
    todo, done = list(roots), set()
    while todo:
        path = todo.pop()
        if path in done:
            continue
        done.add(path)
        package = PACKAGE if PACKAGE in path.parents else TEST
        for name in direct_imports(path, package):
            parts = name.split('.')
            for end in range(1, len(parts) + 1):
                prefix = '.'.join(parts[:end])
                seen.add(prefix)
                found = module_file(prefix)
                if found is None and parts[0] == 'support':
                    candidate = TEST.joinpath(*parts[:end]).with_suffix('.py')
                    found = candidate if candidate.is_file() else None
                if found is not None:
                    todo.append(found)
    return seen


def test_every_path_of_the_tier_exists_once():
    paths = tier_paths()
    assert len(paths) == len(set(paths))
    assert [p for p in paths if not (ROOT / p).exists()] == []


def test_no_module_of_the_tier_reaches_rclpy():
    files = _tier_files()
    assert len(files) > 20
    reached = {str(f.relative_to(ROOT)): reached_from([f]) for f in files}
    assert [f for f, names in reached.items() if 'rclpy' in names] == []


def test_the_walk_sees_rclpy_where_a_test_reaches_it():
    assert 'rclpy' in reached_from([TEST / 'nodes' / 'test_wire.py'])


def test_make_check_runs_the_tier_and_make_test_leaves_it_out():
    makefile = (ROOT / 'Makefile').read_text(encoding='utf-8')
    assert 'test/check_tier.txt' in makefile
    assert '--ignore=' in makefile
