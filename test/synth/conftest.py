# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Fixtures of the synthesizer tests: the two tasks synthesized once per session.

``paper_ideal`` / ``safe_ideal``: one cycle at 100 Hz with ideal sensors
(``noise=False``: exact values, a uniform clock); ``paper_noisy``: seed 0, what
``railload synth`` writes into bags/paper_cycle.  ``chain``: the core chain of the
bundled machine.
"""

from __future__ import annotations

import pytest

from railload_ros.core.chain import Chain
from railload_ros.core.params import load_params
from railload_ros.synth import synthesize


@pytest.fixture(scope='session')
def params():
    """The bundled 17 t machine."""
    return load_params()


@pytest.fixture(scope='session')
def chain(params):
    return Chain(params)


@pytest.fixture(scope='session')
def paper_ideal(params):
    return synthesize(params, scenario='paper', noise=False)


@pytest.fixture(scope='session')
def safe_ideal(params):
    return synthesize(params, scenario='safe', noise=False)


@pytest.fixture(scope='session')
def paper_noisy(params):
    return synthesize(params, scenario='paper', seed=0)
