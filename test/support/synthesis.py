# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Helpers for the tests of railload_ros.synth."""

from __future__ import annotations


def relative_time(synthesis):
    """Seconds from t = 0 of the task."""
    return synthesis.stamps - synthesis.start
