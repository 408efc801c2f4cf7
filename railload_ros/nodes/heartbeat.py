# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Safety signals a relay can trust: a Bool sent with every sample and at a fixed rate.

``lift_off`` (wheel_load_node) and ``motion_permit`` (permit_node) are published with
:func:`heartbeat_qos`: reliable, transient local, keep last 1 (a late subscriber gets
the state at once), and two QoS contracts that make a silent publisher visible:

* deadline = two periods of ``alarm.heartbeat_rate`` (0.2 s at 10 Hz): the publisher
  promises a sample at least that often.  :class:`HeartbeatPublisher` sends one with
  every input sample and, when the input stops, every period.
* liveliness AUTOMATIC with lease ``alarm.liveliness_lease`` (0.3 s): the DDS asserts
  the writer alive as long as its process runs.

A subscriber that requests the same (:func:`heartbeat_qos` again; a requested deadline
or lease may be longer than the offered one, not shorter) gets "requested deadline
missed" two periods after the last sample, and "liveliness changed" with
``alive_count`` 0 a lease after the publisher's process died or was stopped: measured
here (rmw_fastrtps, 10 Hz, lease 0.3 s), deadline missed 0.11-0.16 s and liveliness
lost 0.21-0.26 s after a SIGKILL or SIGSTOP.  docs/permit.md shows the subscriber.
"""

from __future__ import annotations

import time

from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
)
from std_msgs.msg import Bool

from railload_ros.core.params import MachineParams


def heartbeat_qos(params: MachineParams) -> QoSProfile:
    """The QoS of a heartbeat signal, offered and requested (module docstring)."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL,
                      deadline=Duration(seconds=params.deadline),
                      liveliness=LivelinessPolicy.AUTOMATIC,
                      liveliness_lease_duration=Duration(seconds=params.liveliness_lease))


class HeartbeatPublisher:
    """A Bool topic sent on every :meth:`publish` and at least once a heartbeat period.

    Args:
        node: the publishing node.
        topic: the (relative) topic.
        params: ``alarm.heartbeat_rate`` and ``alarm.liveliness_lease``.
        value: the first value, sent at once.
    """

    def __init__(self, node: Node, topic: str, params: MachineParams, value: bool):
        self.period = 1.0 / params.heartbeat_rate
        self.publisher = node.create_publisher(Bool, topic, heartbeat_qos(params))
        self.value = value
        self.count = 0
        self._sent_at = -float("inf")
        self.publish(value)
        # Ticks at half the period, so that a repeat goes out no later than 1.5 periods
        # after the last sample, well inside the deadline of two.
        self.timer = node.create_timer(self.period / 2.0, self._on_tick)

    def publish(self, value: bool) -> None:
        """Send ``value`` now."""
        self.value = bool(value)
        self._sent_at = time.monotonic()
        self.count += 1
        self.publisher.publish(Bool(data=self.value))

    def _on_tick(self) -> None:
        if time.monotonic() - self._sent_at >= self.period:
            self.publish(self.value)

    def get_subscription_count(self) -> int:
        """Subscriptions matched to the topic."""
        return self.publisher.get_subscription_count()
