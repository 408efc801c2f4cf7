# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Fixtures of the fail-safe suite (see test/support/failsafe_rig.py for the rig and the
pattern): ``suite`` is the in-process suite.  ``harness``, ``processes``, the bags and the
parameters are those of test/conftest.py.
"""

from __future__ import annotations

import pytest

from support.failsafe_rig import Suite


@pytest.fixture
def suite(harness):
    """The in-process suite with the bundled parameters (clear delay shortened)."""
    return Suite(harness)
