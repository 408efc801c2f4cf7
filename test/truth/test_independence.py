# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The synthesizer's truth shares no dynamics code with the estimating model, and the
core and the nodes do not need Pinocchio: both checked on the import graph, by
walking every module's syntax tree (imports inside functions included) transitively
through the project's own modules."""

from __future__ import annotations

from support.imports import imports_of, PACKAGE


def test_no_synthesizer_module_reaches_the_core_dynamics():
    roots = sorted((PACKAGE / 'synth').rglob('*.py'))
    assert len(roots) >= 10
    reached = imports_of(roots)
    assert 'pinocchio' in reached                      # the walk does see imports
    assert 'railload_ros.core.params' in reached
    assert 'railload_ros.core.dynamics' not in reached
    assert 'railload_ros.core.kinematics' not in reached
    assert 'railload_ros.core.chain' not in reached


def test_the_walk_finds_the_dynamics_where_it_is_imported():
    """The check is not blind: from the core chain the walk reaches the dynamics."""
    assert 'railload_ros.core.dynamics' in imports_of([PACKAGE / 'core' / 'chain.py'])


def test_core_and_nodes_run_without_pinocchio():
    roots = sorted((PACKAGE / 'core').rglob('*.py')) + sorted((PACKAGE / 'nodes').rglob('*.py'))
    reached = imports_of(roots)
    assert 'pinocchio' not in reached
    assert not any(name.startswith('railload_ros.synth') for name in reached)
