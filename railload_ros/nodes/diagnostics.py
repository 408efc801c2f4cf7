# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The nodes' status on ``/diagnostics``, the rate meter behind it, and the throttle of
their warnings."""

from __future__ import annotations

import math
import time
from collections import deque
from typing import Any, Mapping

from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from rclpy.node import Node

#: The diagnostics topic (absolute: one per system, not per machine namespace).
DIAGNOSTICS_TOPIC = "/diagnostics"

#: DiagnosticStatus levels (bytes in rclpy).
OK, WARN, ERROR, STALE = (DiagnosticStatus.OK, DiagnosticStatus.WARN,
                          DiagnosticStatus.ERROR, DiagnosticStatus.STALE)


def status_prefix(node: Node) -> str:
    """``railload`` in the root namespace, ``railload /excavator_7`` under a namespace,
    so that several machines can share the absolute ``/diagnostics`` topic."""
    namespace = node.get_namespace()
    return "railload" if namespace in ("", "/") else f"railload {namespace}"


def diagnostic_status(name: str, level: bytes, message: str, hardware_id: str,
                      values: Mapping[str, Any]) -> DiagnosticStatus:
    """A DiagnosticStatus; floats in ``values`` are written with 6 significant digits."""
    status = DiagnosticStatus()
    status.name = name
    status.level = level
    status.message = message
    status.hardware_id = hardware_id
    status.values = [KeyValue(key=key, value=_shown(value)) for key, value in values.items()]
    return status


def _shown(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


class Throttle:
    """Lets an action through at most once per ``period`` seconds (wall time).

    rclpy's ``throttle_duration_sec`` decides only after it has located the caller
    (``inspect`` and ``os.path.realpath`` on every call): ~0.2 ms a suppressed message on
    this machine, a fifth of a core at 1 kHz for a node that meets a run of bad input.
    Deciding first keeps bad input as cheap as good input.
    """

    def __init__(self, period: float):
        self.period = period
        self._next = -math.inf

    def ready(self, now: float | None = None) -> bool:
        """Whether the action may happen now (and if so, the period starts again)."""
        now = time.monotonic() if now is None else now
        if now < self._next:
            return False
        self._next = now + self.period
        return True


class RateMeter:
    """Message rate over a sliding wall-clock window, and the age of the newest message."""

    def __init__(self, window: float = 2.0):
        self.window = window
        self._times: deque[float] = deque()
        self.last: float | None = None
        self.count = 0

    def tick(self, now: float | None = None) -> None:
        """Count one message received at ``now`` (monotonic seconds)."""
        now = time.monotonic() if now is None else now
        self._times.append(now)
        self.last = now
        self.count += 1
        self._trim(now)

    def _trim(self, now: float) -> None:
        while self._times and self._times[0] < now - self.window:
            self._times.popleft()

    def rate(self, now: float | None = None) -> float:
        """Messages per second over the window [Hz]."""
        now = time.monotonic() if now is None else now
        self._trim(now)
        return len(self._times) / self.window

    def age(self, now: float | None = None) -> float:
        """Seconds since the newest message (inf if none yet)."""
        now = time.monotonic() if now is None else now
        return math.inf if self.last is None else now - self.last
