# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""permit_node: the reference consumer of ``lift_off``; publishes ``motion_permit``.

Subscribed: ``lift_off`` (std_msgs/Bool) with the QoS its publisher offers
(nodes.heartbeat: reliable, transient local, deadline, liveliness) and the DDS events
"requested deadline missed", "liveliness changed" and "matched"; ``alarm/state``
(railload_msgs/AlarmState, reliable) for the stamp of the latest sample.
Published: ``motion_permit`` (std_msgs/Bool, the same heartbeat QoS): True only while
core.motion_permit's rule holds (a fresh ``lift_off`` = False from wheel_load_node, alive,
within the deadline, with an advancing stamp), False from the start and on every
fault; sent on every change, on every lift_off sample and at ``alarm.heartbeat_rate``.
The rule is evaluated on every event and every tenth of the deadline (20 ms at 10 Hz).
``/diagnostics`` every ``diagnostics.period`` and at once on every change of the
permit: ``railload: permit_node`` (OK permitted, WARN not permitted, STALE while no
lift_off arrives within the deadline; the reason, lift_off's publishers and their
liveliness, the missed deadlines, the longest gap between two evaluations and the
longest graph query), hardware_id ``machine_id``.

Nothing on the path from an event to the permit waits on discovery: the ROS graph
(which nodes publish lift_off) is read by :class:`PublisherWatch` in a thread of its
own, never in a callback of the executor.  A graph query takes the graph cache's lock,
which discovery holds while it updates the cache; in the executor it would hold up the
deadline and liveliness events and the 20 ms evaluation behind it.

A relay board or PLC bridge mirrors it: subscribe ``motion_permit`` with the same QoS,
energise the permit relay only while the latest value is True and younger than the
deadline, and de-energise on a missed deadline or lost liveliness (docs/permit.md).
"""

from __future__ import annotations

import math
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
from railload_msgs.msg import AlarmState
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from std_msgs.msg import Bool

from railload_ros.core.params import MachineParams
from railload_ros.core.motion_permit import SOURCE_NODE, Permit
from railload_ros.nodes.alarm_state import STATE_TOPIC
from railload_ros.nodes.diagnostics import (
    DIAGNOSTICS_TOPIC,
    OK,
    STALE,
    WARN,
    diagnostic_status,
    status_prefix,
)
from railload_ros.nodes.heartbeat import HeartbeatPublisher, heartbeat_qos
from railload_ros.nodes.messages import stamp_seconds
from railload_ros.nodes.parameters import MachineNode, MachineParameters
from railload_ros.nodes.qos import output_qos
from railload_ros.nodes.runtime import LATCHED_READER_PROFILE, log_info, run_node


def qualified_name(namespace: str, name: str) -> str:
    """``/excavator_7/wheel_load_node`` (``/wheel_load_node`` in the root namespace)."""
    return f"{namespace.rstrip('/')}/{name}"


class PublisherWatch:
    """The publishers of a topic, read from the ROS graph in a thread of its own.

    Every ``period`` s, and at once after :meth:`wake`, it asks the graph for the
    topic's publishers and hands their sorted, fully qualified node names to
    ``on_change`` when they differ from the last ones (a tuple, replaced whole: the
    executor's thread reads it without a lock).  ``longest_query`` is the longest time
    one graph query took [s].

    Args:
        node: the node whose graph view is read.
        topic: the fully qualified topic.
        period: seconds between two reads.
        on_change: called with the new names (in this thread).
    """

    def __init__(self, node: Node, topic: str, period: float, on_change):
        self.node = node
        self.topic = topic
        self.period = period
        self.on_change = on_change
        self.names: tuple[str, ...] | None = None
        self.queries = 0
        self.longest_query = 0.0
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="lift_off publishers",
                                        daemon=True)
        self._thread.start()

    def wake(self) -> None:
        """Read the graph now (a "matched" event: a publisher came or went)."""
        self._wake.set()

    def stop(self) -> None:
        """End the thread (before the node is destroyed)."""
        self._stop.set()
        self._wake.set()
        self._thread.join(timeout=2.0)

    def _run(self) -> None:
        while not self._stop.is_set():
            started = time.monotonic()
            try:
                infos = self.node.get_publishers_info_by_topic(self.topic)
            except Exception:  # noqa: BLE001 - the context shut down under us
                if self._stop.is_set() or not self.node.context.ok():
                    return
                raise
            self.queries += 1
            self.longest_query = max(self.longest_query, time.monotonic() - started)
            names = tuple(sorted(qualified_name(info.node_namespace, info.node_name)
                                 for info in infos))
            if names != self.names:
                self.names = names
                self.on_change(names)
            self._wake.wait(self.period)
            self._wake.clear()


class PermitNode(MachineNode):
    """motion_permit from lift_off; see the module docstring."""

    def __init__(self, node_name: str = "permit_node", **kwargs):
        super().__init__(node_name, **kwargs)
        self.machine = MachineParameters.of(self, on_change=self._configure)
        p = self.params
        self.rule = Permit(qualified_name(self.get_namespace(), SOURCE_NODE), p.deadline,
                           p.input_timeout)
        self.reason = "starting"
        self.deadlines_missed = 0
        self.liveliness_lost = 0
        self.changes = 0
        self.permit = HeartbeatPublisher(self, "motion_permit", p, False)
        #: The longest time between two runs of the evaluation timer [s]: how long the
        #: executor was held up (by a callback, or by a machine that gave no CPU).
        self.longest_gap = 0.0
        self._evaluated_at = math.nan
        events = SubscriptionEventCallbacks(deadline=self._on_deadline,
                                            liveliness=self._on_liveliness,
                                            matched=lambda _: self.lift_off_publishers.wake())
        self.lift_off_subscription = self.create_subscription(
            Bool, "lift_off", self._on_lift_off, heartbeat_qos(p), event_callbacks=events)
        self.create_subscription(AlarmState, STATE_TOPIC, self._on_state, output_qos(10))
        self.diagnostics_publisher = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC,
                                                           output_qos(10))
        self.create_timer(p.deadline / 10.0, self._on_tick)
        self.create_timer(p.diagnostics_period, self.publish_diagnostics)
        # The names are taken by the 20 ms evaluation (self.rule reads the tuple).
        self.lift_off_publishers = PublisherWatch(
            self, self.lift_off_subscription.topic_name, 1.0 / p.heartbeat_rate,
            self.rule.on_publishers)
        log_info(self, f"permit_node ready: lift_off of {self.rule.source} -> "
                       "motion_permit (false until a fresh lift_off = false)")

    def _configure(self, params: MachineParams) -> None:
        # The rule follows the current parameters; the heartbeat QoS is fixed at start.
        self.rule.stamp_timeout = params.input_timeout

    # ------------------------------------------------------------------ events
    def _on_lift_off(self, msg: Bool) -> None:
        self.rule.on_lift_off(msg.data, time.monotonic())
        self._evaluate(resend=True)

    def _on_state(self, msg: AlarmState) -> None:
        self.rule.on_state(stamp_seconds(msg.header.stamp), time.monotonic())

    def _on_deadline(self, status) -> None:
        self.deadlines_missed += 1
        self.rule.on_deadline_missed(time.monotonic())
        self._evaluate()

    def _on_liveliness(self, status) -> None:
        if status.alive_count_change < 0 and status.alive_count == 0:
            self.liveliness_lost += 1
        self.rule.on_liveliness(status.alive_count)
        self._evaluate()

    def _on_tick(self) -> None:
        now = time.monotonic()
        self.longest_gap = max(self.longest_gap, now - self._evaluated_at)  # 0 at first (NaN)
        self._evaluated_at = now
        self._evaluate()

    def destroy_node(self) -> None:
        """Stop the graph thread, then destroy the node."""
        self.lift_off_publishers.stop()
        super().destroy_node()

    # ------------------------------------------------------------------ the permit
    def _evaluate(self, resend: bool = False) -> None:
        """Decide; publish on a change (and with every lift_off sample: ``resend``)."""
        permitted, reason = self.rule.decide(time.monotonic())
        self.reason = reason
        if permitted != self.permit.value:
            self.changes += 1
            if permitted:  # one severity per call site (rclpy's logger insists)
                self.get_logger().info(f"motion permit GIVEN: {reason}")
            else:
                self.get_logger().warn(f"motion permit WITHDRAWN: {reason}")
            self.permit.publish(permitted)
            self.publish_diagnostics()
        elif resend:
            self.permit.publish(permitted)

    # ------------------------------------------------------------------ diagnostics
    def publish_diagnostics(self) -> None:
        """The node's status (module docstring)."""
        seen = self.rule.seen
        age = time.monotonic() - seen.lift_off_at
        if age > self.rule.deadline:
            level = STALE
        else:
            level = OK if self.permit.value else WARN
        state = "permitted" if self.permit.value else "NOT PERMITTED"
        values = {
            "motion_permit": self.permit.value,
            "reason": self.reason,
            "lift_off": "none yet" if seen.lift_off is None else seen.lift_off,
            "lift_off age [s]": age if age < 1e9 else "inf",
            "lift_off publishers": ", ".join(seen.publishers) or "-",
            "live publishers": seen.alive,
            "deadlines missed": self.deadlines_missed,
            "liveliness lost": self.liveliness_lost,
            "permit changes": self.changes,
            "deadline [s]": self.rule.deadline,
            "longest evaluation gap [s]": self.longest_gap,
            "longest graph query [s]": self.lift_off_publishers.longest_query,
        }
        array = DiagnosticArray()
        array.header.stamp = self.get_clock().now().to_msg()
        array.status = [diagnostic_status(f"{status_prefix(self)}: permit_node", level,
                                          f"{state}: {self.reason}", self.params.machine_id,
                                          values)]
        self.diagnostics_publisher.publish(array)


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run railload_ros permit_node``."""
    # rmw_fastrtps' defaults, not the suite's XML profile: under it a reader of a
    # transient-local topic (lift_off) at times never got a restarted writer's samples
    # (nodes.runtime.LATCHED_READER_PROFILE).
    return run_node(PermitNode, args, fastdds_profile=LATCHED_READER_PROFILE)


if __name__ == "__main__":
    import sys
    sys.exit(main())
