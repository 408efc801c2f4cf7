# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Waiting for a process to have worked through what was sent to it.

A recorder stopped "a moment" after its input ended loses what it has not taken yet: on
a loaded machine it can be seconds behind (a monitor run lost 249 of 2501 strokes
messages stopped 0.5 s after the end).  Instead of a fixed sleep, wait until the
process is idle: its CPU time (all threads) has hardly grown over a quiet window, which
a process still taking a backlog does not do, however slowly the machine lets it run.
"""

from __future__ import annotations

import time

from railload_ros.bench.processes import cpu_seconds


def wait_until_idle(pid: int, *, quiet: float = 1.0, busy_share: float = 0.03,
                    timeout: float = 60.0) -> bool:
    """Until process ``pid`` used less than ``busy_share`` of a core over ``quiet``
    seconds (True), or ``timeout`` passed or it ended (False)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        start = cpu_seconds(pid)
        if start is None:
            return False      # it ended
        time.sleep(quiet)
        end = cpu_seconds(pid)
        if end is None:
            return False
        if end - start < busy_share * quiet:
            return True
    return False
