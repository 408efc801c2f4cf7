# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""bag_replay: play a rosbag2 recording (MCAP or sqlite3) into the live suite.

Parameters:
    ``bag_path`` (string, required): the rosbag2 folder.
    ``rate`` (double, 1.0): playback speed, 1 = as recorded.
    ``loop`` (bool, false): start again at the end (the node then runs until stopped).
    ``start_offset`` (double, 0.0 s): skip this much of the beginning of the bag.
    ``wait_for_subscribers`` (double, 5.0 s): before playing, wait up to this long until
        every recorded sensor topic (``strokes``, ``pressure/*``) has ``min_subscribers``
        subscribers (discovery of a process started at the same time takes seconds),
        then :data:`SETTLE` s more for the subscribers' side of the discovery;
        0 = start at once.
    ``min_subscribers`` (int, 1): how many subscribers each sensor topic must have.
    ``play_truth`` (bool, false): also publish the synthesizer's ``truth/...`` topics.
    ``sensors_only`` (bool, false): publish only the sensor topics (``strokes``,
        ``pressure/*``), not the outputs of an earlier run that a bag made by
        ``railload record`` holds beside them (``railload monitor`` plays so).
    ``publish_clock`` (double, 0.0 Hz): publish the bag's time on ``/clock``
        (rosgraph_msgs/Clock, best effort, keep last 1) at up to this rate, as
        ``ros2 bag play --clock``: the recorded receive time of the message about to be
        published, before it; 0 = no clock.  For nodes on ``use_sim_time``.

Status: ``/diagnostics`` at 1 Hz, ``railload: bag_replay``: messages and strokes
published, passes over the bag done, how far behind the recorded timing the replay is
now and was at worst (OK on time, WARN more than :data:`BEHIND_WARN` s behind: the
replay cannot keep up with the bag's rate).  Behind its schedule (after a stall of its
process) the replay catches up at most :data:`CATCH_UP` times faster than recorded.

Every recorded topic (but ``truth/...`` without ``play_truth``, and all but the sensor
topics with ``sensors_only``) is published as the bytes recorded (the header stamps as
recorded) with the recorded timing (receive times, divided by ``rate``) and the recorded
QoS (the bag's offered_qos_profiles; without them sensor topics are best effort and
the others reliable).  Topic names are made relative (the leading ``/`` is dropped), so
``--ros-args -r __ns:=/excavator_7`` plays ``/strokes`` as ``/excavator_7/strokes``.

The node exits 0 at the end of the bag (unless looping), and with code 2 after one line
of error when the bag is missing, not a bag or damaged, or lacks what the suite needs:
``strokes`` and the eight ``pressure/<line>`` topics (in one namespace), of their types
(sensor_msgs/msg/JointState and FluidPressure).  Damage found while playing (a chunk
that does not decode) ends the replay with one error line and code 2.  Another topic of
a message type this installation does not know is skipped with a warning.
"""

from __future__ import annotations

import sys
import threading
import time
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
)
from rclpy.node import Node

from railload_ros.bagio.errors import BagError
from railload_ros.bagio.info import bag_info
from railload_ros.bagio.reader import iter_raw
from railload_ros.nodes.diagnostics import (
    DIAGNOSTICS_TOPIC,
    OK,
    WARN,
    diagnostic_status,
    status_prefix,
)
from railload_ros.nodes.qos import output_qos
from railload_ros.nodes.recorded_topics import (
    is_sensor_topic,
    is_truth_topic,
    message_class,
    publisher_qos,
    sensor_problem,
)
from railload_ros.nodes.runtime import EXIT_STARTUP, NodeStartupError, run_node

#: After the last message, keep the publishers this long so reliable readers get it all.
LINGER = 0.5
#: After every sensor topic has its subscribers, wait this long more [s]: the publisher
#: sees a subscription before the subscriber has matched the publisher, and a best-effort
#: message sent in between is lost.
SETTLE = 0.5
#: Behind the recorded timing by more than this [s], the status is WARN.
BEHIND_WARN = 0.1
#: Behind the recorded timing, the replay catches up at most this many times faster than
#: recorded (strokes messages no closer than their recorded spacing over this): after a
#: stall of this process a whole backlog published at once arrives as a burst that no
#: sensor makes, and on a busy two-core machine overflows the subscribers' transport
#: (a 10 min soak at 1 kHz lost 28 samples after the replay had fallen 0.33 s behind).
CATCH_UP = 2.0


def catch_up_pause(now: float, due: float, last_due: float, last_wall: float,
                   factor: float = CATCH_UP) -> float:
    """How long to wait before a strokes message that is already late (``due`` < ``now``,
    monotonic seconds), so that it follows the previous one (due ``last_due``, published
    at ``last_wall``) no sooner than their recorded spacing over ``factor``; 0 if at once.
    """
    return max(0.0, last_wall + (due - last_due) / factor - now)


class BagReplayNode(Node):
    """Replays a bag from a thread of its own; ``finished()`` tells ``run_node`` to end."""

    def __init__(self, node_name: str = "bag_replay", *, autostart: bool = True, **kwargs):
        super().__init__(node_name, **kwargs)
        self.exit_code = 0
        self._done = threading.Event()
        self._stop = threading.Event()
        self.published = 0
        self.strokes_published = 0
        self.passes = 0
        self._interrupted = False     # the playback ended by a stop or a shutdown
        self.behind = 0.0
        self.max_behind = 0.0
        try:
            self._declare()
            self._open()
        except Exception:
            self.destroy_node()
            raise
        self.diagnostics_publisher = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC,
                                                           output_qos(10))
        self.create_timer(1.0, self.publish_diagnostics)
        self._thread = threading.Thread(target=self._run, name="bag_replay", daemon=True)
        if autostart:
            self.start()

    # ------------------------------------------------------------------ setup
    def _declare(self) -> None:
        def descriptor(text: str, kind: int, *, low=None, high=None, integer=False):
            d = ParameterDescriptor(description=text, type=kind, read_only=True)
            if low is not None and integer:
                d.integer_range = [IntegerRange(from_value=low, to_value=high, step=1)]
            elif low is not None:
                d.floating_point_range = [FloatingPointRange(from_value=low, to_value=high,
                                                             step=0.0)]
            return d

        self.declare_parameter("bag_path", "", descriptor(
            "rosbag2 folder to play (MCAP or sqlite3)", ParameterType.PARAMETER_STRING))
        self.declare_parameter("rate", 1.0, descriptor(
            "playback speed [-], 1 = as recorded", ParameterType.PARAMETER_DOUBLE,
            low=0.01, high=100.0))
        self.declare_parameter("loop", False, descriptor(
            "start again at the end of the bag", ParameterType.PARAMETER_BOOL))
        self.declare_parameter("start_offset", 0.0, descriptor(
            "skip this much of the beginning of the bag [s]", ParameterType.PARAMETER_DOUBLE,
            low=0.0, high=1e9))
        self.declare_parameter("wait_for_subscribers", 5.0, descriptor(
            "wait up to this long for subscribers of every sensor topic [s]; 0 = do not wait",
            ParameterType.PARAMETER_DOUBLE, low=0.0, high=3600.0))
        self.declare_parameter("min_subscribers", 1, descriptor(
            "subscribers each sensor topic must have before playing [-]",
            ParameterType.PARAMETER_INTEGER, low=1, high=100, integer=True))
        self.declare_parameter("play_truth", False, descriptor(
            "also publish the synthesizer's truth/... topics", ParameterType.PARAMETER_BOOL))
        self.declare_parameter("sensors_only", False, descriptor(
            "publish only strokes and pressure/*, not the outputs of an earlier run",
            ParameterType.PARAMETER_BOOL))
        self.declare_parameter("publish_clock", 0.0, descriptor(
            "publish the bag's time on /clock at up to this rate [Hz]; 0 = no clock",
            ParameterType.PARAMETER_DOUBLE, low=0.0, high=10000.0))
        get = self.get_parameter
        self.bag_path = get("bag_path").value
        self.rate = float(get("rate").value)
        self.loop = bool(get("loop").value)
        self.start_offset = float(get("start_offset").value)
        self.wait_for_subscribers = float(get("wait_for_subscribers").value)
        self.min_subscribers = int(get("min_subscribers").value)
        self.play_truth = bool(get("play_truth").value)
        self.sensors_only = bool(get("sensors_only").value)
        clock_rate = float(get("publish_clock").value)
        self.clock_period_ns = int(1e9 / clock_rate) if clock_rate > 0.0 else 0
        self.clock_publisher = None
        if self.clock_period_ns:
            from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
            from rosgraph_msgs.msg import Clock
            self._clock_message = Clock()
            self.clock_publisher = self.create_publisher(
                Clock, "/clock", QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                                            reliability=ReliabilityPolicy.BEST_EFFORT))

    def _fail(self, message: str) -> None:
        self.get_logger().fatal(message)
        raise NodeStartupError(message)

    def _open(self) -> None:
        if not self.bag_path:
            self._fail("parameter 'bag_path' is not set: the rosbag2 folder to play")
        try:
            info = bag_info(self.bag_path)
        except BagError as error:
            self._fail(str(error))
        self.info = info
        problem = sensor_problem(self.bag_path, info.topics)
        if problem:
            self._fail(problem)
        self.publishers_by_topic: dict[str, Any] = {}
        self.sensor_publishers = []
        for name, topic in sorted(info.topics.items()):
            if is_truth_topic(name) and not self.play_truth:
                continue
            if self.sensors_only and not is_sensor_topic(name):
                continue
            try:
                kind = message_class(topic.msgtype)
            except (ImportError, AttributeError, ValueError):
                self.get_logger().warn(f"skipping {name}: unknown message type {topic.msgtype}")
                continue
            publisher = self.create_publisher(kind, name.lstrip("/"),
                                              publisher_qos(name, topic.connections))
            self.publishers_by_topic[name] = publisher
            if is_sensor_topic(name):
                self.sensor_publishers.append(publisher)
        if not self.publishers_by_topic:
            self._fail(f"bag '{self.bag_path}' has no topic to play")
        self.start_ns = info.start_ns + int(round(self.start_offset * 1e9))
        self.get_logger().info(
            f"bag '{self.bag_path}' ({info.storage}, {info.message_count} messages, "
            f"{info.duration:.2f} s): playing {len(self.publishers_by_topic)} topics at "
            f"rate {self.rate:g}{', looping' if self.loop else ''}")

    # ------------------------------------------------------------------ running
    def start(self) -> None:
        """Start playing (in a thread)."""
        self._thread.start()

    def finished(self) -> bool:
        """Whether the replay is over (end of the bag, or an error)."""
        return self._done.is_set()

    def close(self) -> None:
        """Stop playing and wait for the thread; if that interrupted the playback, say
        what was published (one line)."""
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=5.0)
        if self._interrupted:
            summary = (f"stopped: {self.published} messages published, "
                       f"{self.strokes_published} of them strokes, {self.passes} full "
                       "passes")
            if self.context.ok():
                self.get_logger().info(summary)
            else:  # after SIGINT/SIGTERM the logger can no longer reach /rosout
                print(f"[bag_replay] {summary}", file=sys.stderr, flush=True)

    def _run(self) -> None:
        try:
            self._wait_for_subscribers()
            if not self._stop.is_set():
                self.get_logger().info("starting playback")
            while not self._stop.is_set():
                self._play_once()
                if self._stop.is_set():
                    self._interrupted = self.published > 0
                    break
                self.passes += 1
                if not self.loop:
                    break
            if not self._stop.is_set():
                self.get_logger().info(f"end of the bag: {self.published} messages published")
                self._stop.wait(LINGER)
        except BagError as error:
            self.get_logger().error(str(error))
            self.exit_code = EXIT_STARTUP
        except Exception as error:  # noqa: BLE001 - the node must end, with a reason
            if self._stop.is_set() or not self.context.ok():
                self._interrupted = self.published > 0   # stopped while publishing
            else:
                self.get_logger().error(f"replay failed: {type(error).__name__}: {error}")
                self.exit_code = 1
        finally:
            self._done.set()
            # Wake the executor so that run_node sees finished() at once.
            try:
                if self.context.ok():
                    self.executor.wake()
            except Exception:  # noqa: BLE001 - no executor (in-process use), or shut down
                pass

    def _wait_for_subscribers(self) -> None:
        if self.wait_for_subscribers <= 0 or not self.sensor_publishers:
            return
        deadline = time.monotonic() + self.wait_for_subscribers
        while not self._stop.is_set():
            missing = [p.topic_name for p in self.sensor_publishers
                       if p.get_subscription_count() < self.min_subscribers]
            if not missing:
                self._stop.wait(SETTLE)
                return
            if time.monotonic() >= deadline:
                self.get_logger().warn(
                    f"playing without waiting longer: {len(missing)} sensor topics have "
                    f"fewer than {self.min_subscribers} subscribers ({', '.join(missing[:3])}"
                    f"{', ...' if len(missing) > 3 else ''})")
                return
            self._stop.wait(0.05)

    def _play_once(self) -> None:
        origin_ns = None
        origin_wall = 0.0
        publishers = self.publishers_by_topic
        strokes = {name for name in publishers if name.lstrip("/").endswith("strokes")
                   and not is_truth_topic(name)}
        last_strokes_due = last_strokes_wall = None
        clock_ns = None      # the bag time last published on /clock
        for message in iter_raw(self.bag_path, list(publishers), start_ns=self.start_ns):
            if self._stop.is_set():
                return
            if origin_ns is None:  # the clock starts with the first message, once read
                origin_ns = message.timestamp_ns
                origin_wall = time.monotonic()
            due = origin_wall + (message.timestamp_ns - origin_ns) * 1e-9 / self.rate
            is_strokes = message.topic in strokes
            now = time.monotonic()
            delay = due - now
            if delay > 0.0:
                self.behind = 0.0
                if self._stop.wait(delay):
                    return
            else:
                self.behind = -delay
                if -delay > self.max_behind:
                    self.max_behind = -delay
                if is_strokes and last_strokes_due is not None:
                    pause = catch_up_pause(now, due, last_strokes_due, last_strokes_wall)
                    if pause > 0.0 and self._stop.wait(pause):
                        return
            if is_strokes:
                last_strokes_due, last_strokes_wall = due, time.monotonic()
            if self.clock_publisher is not None and (
                    clock_ns is None or message.timestamp_ns < clock_ns
                    or message.timestamp_ns - clock_ns >= self.clock_period_ns):
                clock_ns = message.timestamp_ns
                stamp = self._clock_message.clock
                stamp.sec, stamp.nanosec = divmod(clock_ns, 1_000_000_000)
                self.clock_publisher.publish(self._clock_message)
            publishers[message.topic].publish(message.raw)
            self.published += 1
            if is_strokes:
                self.strokes_published += 1

    def publish_diagnostics(self) -> None:
        """The replay's status (see the module docstring)."""
        if not self.context.ok():
            return
        late = self.behind > BEHIND_WARN
        if self.finished():
            message = f"done: {self.published} messages published"
        elif self.published == 0:
            message = "waiting for subscribers"
        else:
            message = (f"{self.behind:.2f} s behind the recorded timing" if late
                       else "playing on time")
        values = {"messages published": self.published,
                  "strokes published": self.strokes_published,
                  "passes": self.passes,
                  "behind schedule [s]": self.behind,
                  "max behind schedule [s]": self.max_behind,
                  "rate": self.rate, "loop": self.loop, "bag": self.bag_path}
        array = DiagnosticArray()
        array.header.stamp = self.get_clock().now().to_msg()
        array.status = [diagnostic_status(f"{status_prefix(self)}: bag_replay",
                                          WARN if late else OK, message,
                                          self.get_fully_qualified_name(), values)]
        self.diagnostics_publisher.publish(array)


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run railload_ros bag_replay --ros-args -p bag_path:=BAG``."""
    return run_node(BagReplayNode, args)


if __name__ == "__main__":
    sys.exit(main())
