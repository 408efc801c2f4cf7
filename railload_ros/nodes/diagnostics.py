# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The nodes' status on ``/diagnostics``, the rate meter behind it, the throttle of
their warnings, and the status of a node on sim time that has no clock."""

from __future__ import annotations

import math
import time
from collections import deque
from typing import Any, Mapping

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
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


def steady_clock() -> Clock:
    """The monotonic clock of this computer, for timers that must run whatever the ROS
    time does (a node on ``use_sim_time`` whose ``/clock`` stopped or never came)."""
    return Clock(clock_type=ClockType.STEADY_TIME)


class SimClockWatch:
    """On ``use_sim_time``, a WARN status ``<prefix>: <node> clock`` every ``period`` s
    (steady) while no ``/clock`` has arrived, and one OK status once it has.

    With sim time and no clock the ROS time stands at 0: what the node stamps with it
    carries 0, and a timer on it never fires; the node's own timers run on the steady
    clock (nodes.parameters.MachineNode), so its watchdog and heartbeats still work, and
    this status says why its stamps do not move.  Nothing is published, and no publisher
    made, on ROS time (the usual case) or once the clock runs.

    Args:
        node: the node (its ``use_sim_time`` parameter is read once, here).
        hardware_id: of the status (the machine's id).
        period: seconds between two statuses.
    """

    def __init__(self, node: Node, hardware_id: str = "", period: float = 1.0):
        self.node = node
        self.hardware_id = hardware_id
        self.started = time.monotonic()
        self.reported = False
        self._publisher = None
        self.timer = None
        if node.get_parameter("use_sim_time").value:
            self.timer = node.create_timer(period, self._check, clock=steady_clock())

    def _check(self) -> None:
        waited = time.monotonic() - self.started
        if self.node.get_clock().now().nanoseconds > 0:
            if self.reported:
                self._publish(OK, "use_sim_time: /clock received", waited)
            self.node.destroy_timer(self.timer)
            self.timer = None
            return
        if not self.reported:
            self.node.get_logger().warn(
                "use_sim_time is true and no /clock has arrived: the ROS time stands at 0 "
                "(play the bag with its clock: bag_replay publish_clock, ros2 bag play "
                "--clock)")
        self.reported = True
        self._publish(WARN, f"use_sim_time is true and no /clock for {waited:.0f} s: "
                            "stamps on the ROS clock stand at 0", waited)

    def _publish(self, level: bytes, message: str, waited: float) -> None:
        if self._publisher is None:
            from railload_ros.nodes.qos import output_qos
            self._publisher = self.node.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC,
                                                         output_qos(10))
        array = DiagnosticArray()
        array.status = [diagnostic_status(
            f"{status_prefix(self.node)}: {self.node.get_name()} clock", level, message,
            self.hardware_id, {"use_sim_time": True, "waited [s]": waited})]
        self._publisher.publish(array)
