# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Fixtures of the analysis tests.

``demo_bag`` / ``demo_safe_bag``: one 25 s cycle of the ``paper`` / ``safe`` task at
100 Hz written by the synthesizer (``railload_ros.synth``: sensor noise and the truth
topics) with seed 1, another noise realisation than the bundled bags' seed 0, for the
plumbing tests.  ``paper_analysis`` /
``safe_analysis``: the bundled bags ``bags/paper_cycle`` and ``bags/safe_cycle`` (made
with ``railload synth``) analysed; a missing bundled bag fails the tests that need it
(support.bags.bundled_bag names the command that makes it).  ``RAILLOAD_TEST_BAGS=<folder>``
points them at another folder holding ``paper_cycle`` and ``safe_cycle`` (bags made with
``railload synth``, say).

The synthesizer (Pinocchio) is imported by the demo bags' fixtures only: the tests of
the bundled bags run where it is not installed (the reduced-version environment,
``make test-min``), and those of the demo bags skip there, saying why.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from railload_ros.analysis import analyze
from railload_ros.core.params import load_params
from support.bags import bundled_bag

#: Seed of the demo bags' noise (the bundled bags have seed 0).
DEMO_SEED = 1

def _synthesizer():
    """railload_ros.synth's synthesize and write_bag (skips the test without Pinocchio)."""
    pytest.importorskip('pinocchio', reason='the synthesizer needs Pinocchio (pin)')
    from railload_ros.synth import synthesize, write_bag
    return synthesize, write_bag


@pytest.fixture(scope='session')
def params():
    """The bundled 17 t machine."""
    return load_params()


@pytest.fixture(scope='session')
def demo_bag(tmp_path_factory, params) -> Path:
    """One hard cycle (a wheel lifts) at 100 Hz with truth."""
    synthesize, write_bag = _synthesizer()
    path = tmp_path_factory.mktemp('demo') / 'demo_paper'
    write_bag(synthesize(params, scenario='paper', rate=100.0, seed=DEMO_SEED), path)
    return path


@pytest.fixture(scope='session')
def demo_safe_bag(tmp_path_factory, params) -> Path:
    """The same cycle done gently (no wheel near lift-off)."""
    path = tmp_path_factory.mktemp('demo') / 'demo_safe'
    synthesize, write_bag = _synthesizer()
    write_bag(synthesize(params, scenario='safe', rate=100.0, seed=DEMO_SEED), path)
    return path


@pytest.fixture(scope='session')
def demo_analysis(demo_bag, params):
    return analyze(demo_bag, params)


@pytest.fixture(scope='session')
def paper_analysis(params):
    return analyze(bundled_bag('paper_cycle'), params)


@pytest.fixture(scope='session')
def safe_analysis(params):
    return analyze(bundled_bag('safe_cycle'), params)
