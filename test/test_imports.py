# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""One direction of imports: a package of railload_ros imports only itself and the
packages listed above it in the layout of docs/design.md (imports inside functions
included), so the layers read top-down are the order in which the code builds up."""

from __future__ import annotations

from pathlib import Path

from support.design_map import layers
from support.imports import direct_imports, PACKAGE


def upward_imports(package: Path, order: list[str]) -> list[str]:
    """Every import of a package in ``package`` of one listed after it in ``order``,
    as ``"file: imported module"``."""
    rank = {name: index for index, name in enumerate(order)}
    found = []
    for path in sorted(package.rglob('*.py')):
        parts = path.relative_to(package).parts
        if parts == ('__init__.py',) or '__pycache__' in parts:
            continue
        here = parts[0].removesuffix('.py')
        for name in direct_imports(path, package):
            target = name.split('.')
            if target[0] != package.name or len(target) < 2 or target[1] not in rank:
                continue
            if rank[target[1]] > rank[here]:
                found.append(f'{path.relative_to(package.parent)}: {name}')
    return sorted(set(found))


def test_every_package_has_a_layer():
    tops = {path.name.removesuffix('.py') for path in PACKAGE.iterdir()
            if (path.suffix == '.py' and path.name != '__init__.py')
            or (path / '__init__.py').is_file()}
    assert sorted(tops - set(layers())) == []


def test_no_package_imports_one_below_it_in_the_layout():
    order = layers()
    assert order.index('core') < order.index('cdr') < order.index('bagio') < order.index('cli')
    assert upward_imports(PACKAGE, order) == []


def test_the_check_sees_an_upward_import_inside_a_function(tmp_path):
    package = tmp_path / 'railload_ros'
    for name in ('low', 'high'):
        (package / name).mkdir(parents=True)
        (package / name / '__init__.py').write_text('')
    (package / 'high' / 'top.py').write_text('from railload_ros.low import base\n')
    (package / 'low' / 'base.py').write_text(
        'def late():\n    from ..high.top import x\n    return x\n')
    assert upward_imports(package, ['low', 'high']) == [
        'railload_ros/low/base.py: railload_ros.high.top',
        'railload_ros/low/base.py: railload_ros.high.top.x']
    assert upward_imports(package, ['high', 'low']) == [
        'railload_ros/high/top.py: railload_ros.low',
        'railload_ros/high/top.py: railload_ros.low.base']
