# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Fixtures of the benchmark tests."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def params():
    """The bundled 17 t machine."""
    from railload_ros.core.params import load_params
    return load_params()
