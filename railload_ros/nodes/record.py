# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The recorder behind ``railload record``: the suite's topics into a rosbag2 bag.

Every topic is subscribed with ``raw=True`` and its CDR bytes go into the bag (bagio's
``BagWriter.write_raw``) as they arrive, stamped with the receive time: rclpy's
re-serialisation of some messages adds padding that rosbags rejects, the raw bytes are
what was sent.  Topics of unknown type (``--topics`` beyond the suite's) are subscribed
as soon as the ROS graph tells their type.  ``close()`` (called on SIGINT, SIGTERM, the
end of ``--duration``) closes the bag, which writes its metadata: the bag is readable
and holds every message received up to the stop.

Ready: once every output topic has a publisher and the latched ``lift_off`` state has
arrived, it logs "recording: every output topic has a publisher, the latched state is
in" (what a script waits for before it starts the input).  ``motion_permit`` is recorded
whenever permit_node runs but not waited for (:data:`OPTIONAL_OUTPUTS`): the compute
chain runs and is recorded without it.  A latched state that Fast
DDS did not deliver is fetched by subscribing again (``_await_latched_states``).

``/rosout`` is recorded by default: the nodes log every alarm event there (raised,
cleared, why, the smallest wheel load), every pre-warning and the first of every run of
invalid input samples with its reason, so a recording tells what happened and why.
"""

from __future__ import annotations

import signal
import sys
import threading
import time
from typing import Any, Callable, Sequence

import rclpy
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

from railload_ros.bagio.errors import BagError
from railload_ros.cdr.typestore import BOOL, FLUID_PRESSURE, JOINT_STATE, WRENCH_STAMPED
from railload_ros.cdr.own_messages import ALARM_STATE, WHEEL_LOADS
from railload_ros.bagio.writer import BagWriter
from railload_ros.core.names import PRESSURE_LINES, WHEELS, pressure_topic
from railload_ros.nodes.diagnostics import DIAGNOSTICS_TOPIC
from railload_ros.nodes.recorded_topics import message_class
from railload_ros.nodes.runtime import EXIT_STARTUP, NodeStartupError, make_executor, spin

DIAGNOSTIC_ARRAY = "diagnostic_msgs/msg/DiagnosticArray"
LOG = "rcl_interfaces/msg/Log"
INERTIA_STAMPED = "geometry_msgs/msg/InertiaStamped"
#: The ROS log topic (absolute: every node of the system logs there).
ROSOUT_TOPIC = "/rosout"

#: The suite's inputs: relative topic -> message type (recorded best effort).
INPUT_TOPICS: dict[str, str] = {
    "strokes": JOINT_STATE,
    **{pressure_topic(line): FLUID_PRESSURE for line in PRESSURE_LINES},
}

#: The suite's outputs: topic -> message type.
OUTPUT_TOPICS: dict[str, str] = {
    "joint_states": JOINT_STATE,
    "load/total": WRENCH_STAMPED,
    "load/static": WRENCH_STAMPED,
    "digging_force": WRENCH_STAMPED,
    **{f"wheel/{wheel}/load": WRENCH_STAMPED for wheel in WHEELS},
    **{f"wheel/{wheel}/static_load": WRENCH_STAMPED for wheel in WHEELS},
    "wheel/loads": WHEEL_LOADS,
    "payload": INERTIA_STAMPED,
    "lift_off": BOOL,
    "alarm/state": ALARM_STATE,
    "motion_permit": BOOL,
    DIAGNOSTICS_TOPIC: DIAGNOSTIC_ARRAY,
    ROSOUT_TOPIC: LOG,
}

#: The synthesizer's ground truth (recorded when asked for by --topics).
TRUTH_TOPICS: dict[str, str] = {
    "truth/joint_states": JOINT_STATE,
    "truth/digging_force": WRENCH_STAMPED,
    "truth/load/total": WRENCH_STAMPED,
}

KNOWN_TOPICS: dict[str, str] = {**INPUT_TOPICS, **OUTPUT_TOPICS, **TRUTH_TOPICS}

#: Outputs recorded when published but not waited for before "ready": permit_node's.
OPTIONAL_OUTPUTS = frozenset({"motion_permit"})
#: The latched (transient local) heartbeat topics.
LATCHED_TOPICS = frozenset({"lift_off", "motion_permit"})

#: Subscription queue depth: bursts of 100 Hz samples on twenty topics.
RECORD_DEPTH = 1000
#: Seconds a latched topic may have a publisher and no state before it is subscribed
#: again (RecorderNode._await_latched_states).
LATCHED_WAIT = 2.0
#: After SIGINT/SIGTERM the recorder takes what is still queued for it (for at most
#: DRAIN_LIMIT s), then closes the bag: on a busy machine it can be seconds of messages
#: behind, received by the middleware but not yet taken, and a stop must not drop them.
DRAIN_LIMIT = 20.0


def default_topics() -> list[str]:
    """The inputs and outputs of the suite (no ground truth)."""
    return [*INPUT_TOPICS, *OUTPUT_TOPICS]


def _qos_of(topic: str) -> tuple[QoSProfile, str]:
    """Subscription QoS and the offered profile kind to store in the bag."""
    key = topic.lstrip("/")
    if key in LATCHED_TOPICS:
        # Deep, though latched: lift_off comes with every sample, and a reader of depth 1
        # behind by two messages would keep only the newer (a change lost).
        return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=RECORD_DEPTH,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL), "latched"
    if topic == ROSOUT_TOPIC:
        # Transient local, as rclpy's /rosout publishers are (they keep their last 1000
        # lines for 10 s): a line logged before this subscription matched its publisher
        # (discovery of a process takes seconds on a busy machine) still gets recorded.
        return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=RECORD_DEPTH,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL), "reliable"
    if key in INPUT_TOPICS or topic not in KNOWN_TOPICS:
        # Best effort matches every publisher (sensor drivers, bag_replay).
        return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=RECORD_DEPTH,
                          reliability=ReliabilityPolicy.BEST_EFFORT,
                          durability=DurabilityPolicy.VOLATILE), (
                              "sensor" if key in INPUT_TOPICS else "reliable")
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=RECORD_DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE), "reliable"


class RecorderNode(Node):
    """Records topics raw into a bag.

    Args:
        out: the rosbag2 folder to create (must not exist).
        topics: topic names (relative ones resolve in the node's namespace).
        storage: ``mcap`` or ``sqlite3``.
        duration: stop after this many seconds (None: until stopped).
        kwargs: for ``rclpy.node.Node`` (``namespace``, ``context``, ...).
    """

    def __init__(self, out: str, topics: Sequence[str] | None = None, *,
                 storage: str = "mcap", duration: float | None = None,
                 node_name: str = "railload_record", **kwargs: Any):
        super().__init__(node_name, **kwargs)
        self.out = out
        self.duration = duration
        self.requested = list(topics) if topics else default_topics()
        self.counts: dict[str, int] = {}
        #: topic -> messages the middleware reported lost before they reached this node
        self.lost: dict[str, int] = {}
        self._subscriptions_by_topic: dict[str, Any] = {}
        self.ready = False  #: see ``_on_timer``
        #: latched topic -> monotonic time its publisher was seen without a state yet
        self._latched: dict[str, float | None] = {}
        self._types: dict[str, str] = {}
        self._closed = False
        try:
            self.writer = BagWriter(out, storage=storage)
            self.writer.open()
        except BagError as error:
            self.get_logger().fatal(str(error))
            self.destroy_node()
            raise NodeStartupError(str(error)) from None
        self.started = time.monotonic()
        for topic in self.requested:
            if topic in KNOWN_TOPICS:
                self._subscribe(topic, KNOWN_TOPICS[topic])
        self._discover()
        self.create_timer(0.5, self._on_timer)
        self.get_logger().info(f"recording {len(self.requested)} topics to '{out}' "
                               f"({storage})")

    # ------------------------------------------------------------------ subscriptions
    def _subscribe(self, topic: str, msgtype: str) -> None:
        qos, kind = _qos_of(topic)
        name = self.resolve_topic_name(topic)
        self.writer.add_topic(name, msgtype, kind)
        self.counts[name] = 0
        if kind == "latched":
            self._latched[topic] = None
        self._create_subscription(topic, msgtype, qos, name)

    def _create_subscription(self, topic: str, msgtype: str, qos: QoSProfile,
                             name: str) -> None:
        write = self.writer.write_raw
        counts = self.counts

        def record(raw: bytes, name: str = name) -> None:
            if self._closed:
                return
            write(name, time.time_ns(), raw)
            counts[name] += 1

        def count_lost(status: Any, name: str = name) -> None:
            self.lost[name] = self.lost.get(name, 0) + status.total_count_change

        self._subscriptions_by_topic[topic] = self.create_subscription(
            message_class(msgtype), topic, record, qos, raw=True,
            event_callbacks=SubscriptionEventCallbacks(message_lost=count_lost))
        self._types[topic] = msgtype

    def _await_latched_states(self) -> None:
        """Subscribe again to a latched topic whose state has not come.

        Fast DDS now and then matches a reader without handing it a transient-local
        writer's history (cf. eProsima/Fast-DDS#3822).  Starting the suite and this
        recorder here (tools/latched_state_starts.sh) with the recorder under an XML
        profile, lift_off's state had not come 2 s after its publisher appeared in 14
        of 160 starts (once not in 20 s; the recording then began with the first
        change, not the True at start).  ``railload record`` therefore runs with
        rmw_fastrtps' defaults (runtime.LATCHED_READER_PROFILE; 0 of 119 starts).
        Should it still happen, live samples flow to such a reader, and a new reader
        had the history within 1 s each time (13 of the 14 timed): after
        :data:`LATCHED_WAIT` s with a publisher and no state, the subscription is made
        anew.
        """
        now = time.monotonic()
        for topic, seen in self._latched.items():
            subscription = self._subscriptions_by_topic[topic]
            name = self.resolve_topic_name(topic)
            if self.counts[name] or not subscription.get_publisher_count():
                self._latched[topic] = None
                continue
            if seen is None:
                self._latched[topic] = now
            elif now - seen >= LATCHED_WAIT:
                self.get_logger().info(
                    f"{name}: no latched state {now - seen:.1f} s after its publisher "
                    "appeared (a history lost in discovery): subscribing again")
                self.destroy_subscription(subscription)
                self._create_subscription(topic, self._types[topic], _qos_of(topic)[0],
                                          name)
                self._latched[topic] = None

    def _discover(self) -> None:
        """Subscribe to requested topics of unknown type once the graph shows them."""
        missing = [t for t in self.requested if t not in self._subscriptions_by_topic]
        if not missing:
            return
        types = dict(self.get_topic_names_and_types())
        for topic in missing:
            found = types.get(self.resolve_topic_name(topic))
            if found:
                try:
                    self._subscribe(topic, found[0])
                except (BagError, ImportError, AttributeError, ValueError) as error:
                    self.get_logger().warn(f"cannot record {topic}: {error}")
                    self.requested.remove(topic)

    def _on_timer(self) -> None:
        self._discover()
        self._await_latched_states()
        if not self.ready and len(self._subscriptions_by_topic) == len(self.requested):
            outputs = [s for t, s in self._subscriptions_by_topic.items()
                       if t.lstrip("/") not in INPUT_TOPICS
                       and t.lstrip("/") not in OPTIONAL_OUTPUTS]
            # A publisher counted is not a state received: Fast DDS may match without
            # handing over the latched history (_await_latched_states), and a recording
            # whose input started then would lack lift_off's True at start.  So ready
            # waits for the state itself.
            if (all(s.get_publisher_count() > 0 for s in outputs)
                    and all(self.counts[self.resolve_topic_name(topic)]
                            for topic in self._latched
                            if topic.lstrip("/") not in OPTIONAL_OUTPUTS)):
                self.ready = True
                self.get_logger().info("recording: every output topic has a publisher"
                                       + (", the latched state is in" if self._latched
                                          else ""))

    # ------------------------------------------------------------------ running
    def finished(self) -> bool:
        """True after ``duration`` seconds."""
        return self.duration is not None and time.monotonic() - self.started >= self.duration

    def drain(self) -> None:
        """Take what is queued for the subscriptions now (see :data:`DRAIN_LIMIT`).

        Taken directly, queue by queue until each is empty, without the executor: what
        arrives meanwhile has hardly time to join, so a stop mid-run stays a stop.
        """
        deadline = time.monotonic() + DRAIN_LIMIT
        taken = True
        while taken and time.monotonic() < deadline:
            taken = False
            for subscription in self._subscriptions_by_topic.values():
                with subscription.handle:
                    got = subscription.handle.take_message(subscription.msg_type, True)
                if got is not None:
                    subscription.callback(got[0])
                    taken = True

    def close(self) -> None:
        """Close the bag (writes its metadata); idempotent."""
        if self._closed:
            return
        self._closed = True
        self.writer.close()
        total = sum(self.counts.values())
        busy = sum(1 for count in self.counts.values() if count)
        summary = f"recorded {total} messages on {busy} topics to '{self.out}'"
        lost = {name: count for name, count in self.lost.items() if count}
        if lost:
            summary += "; lost before they arrived: " + ", ".join(
                f"{count} on {name}" for name, count in sorted(lost.items()))
        if self.context.ok():
            self.get_logger().info(summary)
        else:
            print(f"[railload_record] {summary}", file=sys.stderr)


def run_recorder(factory: Callable[[], RecorderNode]) -> int:
    """Record until SIGINT, SIGTERM or the end of ``--duration``; the exit code.

    Unlike ``runtime.run_node``, a signal does not shut ROS down at once: it ends the
    recording, the recorder takes what is still queued (:meth:`RecorderNode.drain`),
    then closes the bag.  rmw_fastrtps' default profile (runtime.LATCHED_READER_PROFILE).
    """
    stop = threading.Event()
    rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
    previous = {sig: signal.signal(sig, lambda *_: stop.set())
                for sig in (signal.SIGINT, signal.SIGTERM)}
    node = None
    try:
        node = factory()
        executor = make_executor(node.context)
        executor.add_node(node)
        spin(executor, node.context, until=lambda: stop.is_set() or node.finished())
        if stop.is_set():
            node.drain()
        return 0
    except NodeStartupError:
        return EXIT_STARTUP
    finally:
        if node is not None:
            node.close()
            node.destroy_node()
        rclpy.try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
