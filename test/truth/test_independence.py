"""The synthesizer's truth shares no dynamics code with the estimating model, and the
core and the nodes do not need Pinocchio: both checked on the import graph, by
walking every module's syntax tree (imports inside functions included) transitively
through the project's own modules."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / 'railload_ros'


def _module_file(name: str) -> Path | None:
    """The source file of a project module (``railload_ros.x.y``), or None."""
    parts = name.split('.')
    if parts[0] != 'railload_ros':
        return None
    base = PACKAGE.joinpath(*parts[1:])
    for candidate in (base.with_suffix('.py'), base / '__init__.py'):
        if candidate.is_file():
            return candidate
    return None


def _module_name(path: Path) -> str:
    relative = path.relative_to(PACKAGE.parent).with_suffix('')
    parts = list(relative.parts)
    if parts[-1] == '__init__':
        parts.pop()
    return '.'.join(parts)


def _direct_imports(path: Path) -> set[str]:
    """Every module an ``import`` or ``from ... import`` in the file names (a name
    imported from a package counts as its submodule too, when there is one)."""
    tree = ast.parse(path.read_text(encoding='utf-8'))
    package = _module_name(path) if path.name == '__init__.py' else \
        _module_name(path).rpartition('.')[0]
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split('.')
                base = base[:len(base) - node.level + 1]
                module = '.'.join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ''
            names.add(module)
            names.update(f'{module}.{alias.name}' for alias in node.names)
    return names


def imports_of(roots: list[Path]) -> set[str]:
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
        for name in _direct_imports(path):
            parts = name.split('.')
            for end in range(1, len(parts) + 1):
                prefix = '.'.join(parts[:end])
                seen.add(prefix)
                found = _module_file(prefix)
                if found is not None:
                    todo.append(found)
    return seen


def test_no_synthesizer_module_reaches_the_core_dynamics():
    roots = sorted((PACKAGE / 'synth').rglob('*.py'))
    assert len(roots) >= 10
    reached = imports_of(roots)
    assert 'pinocchio' in reached                      # the walk does see imports
    assert 'railload_ros.core.params' in reached
    assert 'railload_ros.core.dynamics' not in reached
    assert 'railload_ros.core.kinematics' not in reached
    assert 'railload_ros.core.chain' not in reached
    assert 'railload_ros.core.support' not in reached      # the truth's own contacts
    assert 'railload_ros.core.alarm' not in reached


def test_the_truths_wheel_loads_and_alarm_are_not_the_cores():
    """analysis/truth.py (the truth's wheel loads and lift-off) and the weighbridge file
    of tools/calibration_bags.py use the synthesizer's contacts, not the core's split
    or alarm rule."""
    for path in (PACKAGE / 'analysis' / 'truth.py',
                 PACKAGE.parent / 'tools' / 'calibration_bags.py'):
        direct = _direct_imports(path)
        assert 'railload_ros.core.support' not in direct, path
        assert 'railload_ros.core.alarm' not in direct, path
        assert 'railload_ros.synth.truth.contacts' in direct, path


def test_the_walk_finds_the_dynamics_where_it_is_imported():
    """The check is not blind: from the core chain the walk reaches the dynamics."""
    assert 'railload_ros.core.dynamics' in imports_of([PACKAGE / 'core' / 'chain.py'])


def test_core_and_nodes_run_without_pinocchio():
    roots = sorted((PACKAGE / 'core').rglob('*.py')) + sorted((PACKAGE / 'nodes').rglob('*.py'))
    reached = imports_of(roots)
    assert 'pinocchio' not in reached
    assert not any(name.startswith('railload_ros.synth') for name in reached)
