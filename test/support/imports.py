# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The project's import graph from the syntax trees: every ``import`` and ``from ...
import`` of a module (inside functions too), and the modules reached from a set of files."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / 'railload_ros'


def module_file(name: str, package: Path = PACKAGE) -> Path | None:
    """The source file of a project module (``railload_ros.x.y``), or None."""
    parts = name.split('.')
    if parts[0] != package.name:
        return None
    base = package.joinpath(*parts[1:])
    for candidate in (base.with_suffix('.py'), base / '__init__.py'):
        if candidate.is_file():
            return candidate
    return None


def module_name(path: Path, package: Path = PACKAGE) -> str:
    """The dotted name of the module in ``path`` (a file under ``package``)."""
    relative = path.relative_to(package.parent).with_suffix('')
    parts = list(relative.parts)
    if parts[-1] == '__init__':
        parts.pop()
    return '.'.join(parts)


def direct_imports(path: Path, package: Path = PACKAGE) -> set[str]:
    """Every module an ``import`` or ``from ... import`` in the file names (a name
    imported from a package counts as its submodule too, when there is one)."""
    tree = ast.parse(path.read_text(encoding='utf-8'))
    name = module_name(path, package)
    here = name if path.name == '__init__.py' else name.rpartition('.')[0]
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here.split('.')
                base = base[:len(base) - node.level + 1]
                module = '.'.join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ''
            names.add(module)
            names.update(f'{module}.{alias.name}' for alias in node.names)
    return names


def imports_of(roots: list[Path], package: Path = PACKAGE) -> set[str]:
    """Every module reached from the files ``roots``, following project modules (and
    the packages above them, whose ``__init__`` runs first)."""
    seen: set[str] = set()
    todo = list(roots)
    done: set[Path] = set()
    while todo:
        path = todo.pop()
        if path in done:
            continue
        done.add(path)
        for name in direct_imports(path, package):
            parts = name.split('.')
            for end in range(1, len(parts) + 1):
                prefix = '.'.join(parts[:end])
                seen.add(prefix)
                found = module_file(prefix, package)
                if found is not None:
                    todo.append(found)
    return seen
