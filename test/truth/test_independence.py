# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The synthesizer's truth shares no dynamics code with the estimating model, and the
core and the nodes do not need Pinocchio: both checked on the import graph, by
walking every module's syntax tree (imports inside functions included) transitively
through the project's own modules."""

from __future__ import annotations

from support.imports import direct_imports, imports_of, module_file, PACKAGE


#: Core modules whose model the synthesizer must not share (issue #20).
CORE_MODEL = ('hydraulics', 'wheel_split', 'alarm', 'dynamics', 'kinematics', 'chain')


def test_no_synthesizer_module_reaches_the_core_model():
    roots = sorted((PACKAGE / 'synth').rglob('*.py'))
    assert len(roots) >= 10
    reached = imports_of(roots)
    assert 'pinocchio' in reached                      # the walk does see imports
    assert 'railload_ros.core.params' in reached
    for name in CORE_MODEL:
        assert f'railload_ros.core.{name}' not in reached, name


def test_the_truths_wheel_loads_and_alarm_are_not_the_cores():
    """analysis/truth.py (the truth's wheel loads and lift-off) and the weighbridge file
    of synth/calibration_recordings.py use the synthesizer's contacts, not the core's split
    or alarm rule."""
    for path in (PACKAGE / 'analysis' / 'truth.py',
                 PACKAGE / 'synth' / 'calibration_recordings.py'):
        direct = direct_imports(path)
        assert 'railload_ros.core.wheel_split' not in direct, path
        assert 'railload_ros.core.alarm' not in direct, path
        assert 'railload_ros.synth.truth.contacts' in direct, path


def test_the_synthesizer_takes_only_names_and_parameters_from_the_core():
    """Not even the numeric helpers (core.math_namespace): of the core, the synthesizer
    reaches the parameter file's loader (params) and the shared names only."""
    reached = imports_of(sorted((PACKAGE / 'synth').rglob('*.py')))
    core = {name for name in reached
            if name.startswith('railload_ros.core.') and module_file(name) is not None}
    assert 'railload_ros.core.names' in core
    assert core <= {'railload_ros.core.params', 'railload_ros.core.names'}, sorted(core)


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
