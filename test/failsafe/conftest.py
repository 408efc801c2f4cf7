"""Fixtures of the fail-safe suite (see failsafe_rig.py for the rig and the pattern).

``harness``, ``processes``, ``params``, ``flat_params``, ``synthetic_bag`` and
``synthetic_safe_bag`` are those of test/nodes; ``railload``, ``cycle_bag`` and
``broken_bags`` those of test/cli; ``suite`` is the in-process suite.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from failsafe_rig import CLI_FIXTURES, NODES_FIXTURES, Suite  # noqa: E402

harness = NODES_FIXTURES.harness
processes = NODES_FIXTURES.processes
params = NODES_FIXTURES.params
flat_params = NODES_FIXTURES.flat_params
synthetic_bag = NODES_FIXTURES.synthetic_bag
synthetic_safe_bag = NODES_FIXTURES.synthetic_safe_bag
railload = CLI_FIXTURES.railload
cycle_bag = CLI_FIXTURES.cycle_bag
broken_bags = CLI_FIXTURES.broken_bags


@pytest.fixture
def suite(harness):
    """The in-process suite with the bundled parameters (clear delay shortened)."""
    return Suite(harness)
