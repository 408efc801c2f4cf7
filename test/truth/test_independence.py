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


#: Core modules whose model the synthesizer must not share (issue #20).
CORE_MODEL = ('hydraulics', 'support', 'alarm', 'dynamics', 'kinematics', 'chain')


def test_no_synthesizer_module_reaches_the_core_model():
    roots = sorted((PACKAGE / 'synth').rglob('*.py'))
    assert len(roots) >= 10
    reached = imports_of(roots)
    assert 'pinocchio' in reached                      # the walk does see imports
    assert 'railload_ros.core.params' in reached
    for name in CORE_MODEL:
        assert f'railload_ros.core.{name}' not in reached, name


def test_the_synthesizer_takes_only_names_and_parameters_from_the_core():
    """Not even the numeric helpers (core.xp): of the core, the synthesizer reaches the
    parameter file's loader (params, its schema and checks) and the shared names only."""
    reached = imports_of(sorted((PACKAGE / 'synth').rglob('*.py')))
    core = {name for name in reached
            if name.startswith('railload_ros.core.') and _module_file(name) is not None}
    assert 'railload_ros.core.names' in core
    assert core <= {'railload_ros.core.params', 'railload_ros.core.param_schema',
                    'railload_ros.core.param_checks', 'railload_ros.core.names'}, sorted(core)


def test_the_walk_finds_the_core_model_where_it_is_imported():
    """The check is not blind: from the core chain the walk reaches every module of
    the model."""
    reached = imports_of([PACKAGE / 'core' / 'chain.py'])
    for name in CORE_MODEL:
        assert f'railload_ros.core.{name}' in reached, name


def test_core_and_nodes_run_without_pinocchio():
    roots = sorted((PACKAGE / 'core').rglob('*.py')) + sorted((PACKAGE / 'nodes').rglob('*.py'))
    reached = imports_of(roots)
    assert 'pinocchio' not in reached
    assert not any(name.startswith('railload_ros.synth') for name in reached)
