# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The helper processes of the pipeline benchmark (:mod:`railload_ros.bench.pipeline`).

Started as ``python -m railload_ros.bench.relay <role> ... [--ros-args ...]``:

``relay 1|2|3``
    The baseline: a bare chain of three rclpy relays with the suite's executor (the
    EventsExecutor through :func:`railload_ros.nodes.runtime.run_node`) and QoS.  Relay 1
    subscribes ``strokes`` and the eight ``pressure/<line>`` (sensor-data QoS, as
    ingest_node does; a pressure only updates a slot) and republishes each strokes
    message on ``relay/stage_1``; relay 2 relays that to ``relay/stage_2``, relay 3 to
    ``relay/out`` (reliable, keep last ``OUTPUT_DEPTH``, as the suite's internal topics).

``counter TOPIC TYPE OUT``
    The counting subscriber at the end of a chain: a raw (undeserialized) reliable
    subscription that keeps, per message, the header stamp (read from the CDR bytes)
    and the arrival time (``time.monotonic_ns()``, the same clock in every process of
    the machine).  It prints ``ready`` once its topic and every ``--wait-topic`` has a
    publisher and a subscriber in the graph, exits after ``--idle`` s without a message
    (once one came) and writes what it got to ``OUT`` (JSON).

``replay OUT``
    bag_replay (the node class of the installed ``bag_replay``, run by ``run_node`` in a
    process of its own, with the same parameters) whose ``strokes`` publisher notes the
    monotonic time just before each publish; the stamps and times go to ``OUT`` (JSON)
    when it ends.  This is the "publish time" of the latency figures.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from array import array
from typing import Any

from rclpy.node import Node

from railload_ros.cdr.layout import peek_stamp_ns
from railload_ros.core.names import PRESSURE_LINES, pressure_topic
from railload_ros.nodes.qos import output_qos, sensor_qos
from railload_ros.nodes.recorded_topics import message_class
from railload_ros.nodes.replay import BagReplayNode
from railload_ros.nodes.runtime import run_node

#: The topics of the baseline chain: relay k publishes RELAY_TOPICS[k - 1].
RELAY_TOPICS = ("relay/stage_1", "relay/stage_2", "relay/out")
JOINT_STATE = "sensor_msgs/msg/JointState"

# ----------------------------------------------------------------------------- relays
class FirstRelay(Node):
    """strokes + pressure/* -> relay/stage_1 (one message per strokes message)."""

    def __init__(self, **kwargs: Any):
        super().__init__("bench_relay_1", **kwargs)
        from sensor_msgs.msg import FluidPressure, JointState

        self.pressures = [0.0] * len(PRESSURE_LINES)
        self.publisher = self.create_publisher(JointState, RELAY_TOPICS[0], output_qos())
        self.create_subscription(JointState, "strokes", self.publisher.publish, sensor_qos())
        for index, line in enumerate(PRESSURE_LINES):
            self.create_subscription(FluidPressure, pressure_topic(line),
                                     lambda msg, index=index: self._on_pressure(index, msg),
                                     sensor_qos())

    def _on_pressure(self, index: int, msg: Any) -> None:
        self.pressures[index] = msg.fluid_pressure


class Relay(Node):
    """relay/stage_{k-1} -> RELAY_TOPICS[k - 1] (k = 2, 3), the message as received."""

    def __init__(self, stage: int, **kwargs: Any):
        super().__init__(f"bench_relay_{stage}", **kwargs)
        from sensor_msgs.msg import JointState

        qos = output_qos()
        self.publisher = self.create_publisher(JointState, RELAY_TOPICS[stage - 1], qos)
        self.create_subscription(JointState, RELAY_TOPICS[stage - 2], self.publisher.publish,
                                 qos)


# ----------------------------------------------------------------------------- counter
class Counter(Node):
    """Stamps and arrival times of every message on one topic (module docstring)."""

    def __init__(self, topic: str, msgtype: str, out: str, *, wait_topics: list[str],
                 idle: float, timeout: float, **kwargs: Any):
        super().__init__("bench_counter", **kwargs)
        self.out = out
        self.idle = idle
        self.deadline = time.monotonic() + timeout
        self.wait_topics = [self.resolve_topic_name(t) for t in [topic, *wait_topics]]
        self.stamps = array("q")
        self.arrivals = array("q")
        self.last = 0.0
        self.announced = False
        stamps, arrivals, clock = self.stamps.append, self.arrivals.append, time.monotonic_ns

        def on_message(raw: bytes) -> None:
            arrivals(clock())
            stamps(peek_stamp_ns(raw))

        self.subscription = self.create_subscription(message_class(msgtype), topic,
                                                     on_message, output_qos(1000), raw=True)
        self.create_timer(0.1, self._on_timer)

    def _on_timer(self) -> None:
        if self.arrivals:
            self.last = self.arrivals[-1] * 1e-9
        if not self.announced:
            if all(self.count_publishers(t) > 0 and self.count_subscribers(t) > 0
                   for t in self.wait_topics) and self.subscription.get_publisher_count():
                self.announced = True
                print("ready", flush=True)

    def finished(self) -> bool:
        """``idle`` s without a message after the first one, or the timeout."""
        now = time.monotonic()
        return now > self.deadline or (self.last > 0.0 and now - self.last > self.idle)

    def close(self) -> None:
        """Write the stamps and arrival times."""
        with open(self.out, "w") as stream:
            json.dump({"stamp_ns": self.stamps.tolist(),
                       "arrival_ns": self.arrivals.tolist()}, stream)


# ----------------------------------------------------------------------------- replay
class TimedReplay(BagReplayNode):
    """bag_replay noting the time of every ``strokes`` publish (module docstring)."""

    def __init__(self, out: str, **kwargs: Any):
        super().__init__(autostart=False, **kwargs)
        self.out = out
        self.publish_ns = array("q")
        self.published_raw: list[bytes] = []
        for name, publisher in self.publishers_by_topic.items():
            if name.lstrip("/") == "strokes":
                self._time(publisher)
        self.start()

    def _time(self, publisher: Any) -> None:
        publish, clock = publisher.publish, time.monotonic_ns
        times, raws = self.publish_ns.append, self.published_raw.append

        def timed_publish(raw: bytes) -> None:
            times(clock())
            publish(raw)
            raws(raw)

        publisher.publish = timed_publish

    def close(self) -> None:
        """Stop, then write the stamps and publish times of the strokes messages."""
        super().close()
        with open(self.out, "w") as stream:
            json.dump({"stamp_ns": [peek_stamp_ns(raw) for raw in self.published_raw],
                       "publish_ns": self.publish_ns.tolist()[:len(self.published_raw)]},
                      stream)


# ----------------------------------------------------------------------------- main
def main(argv: list[str] | None = None) -> int:
    """``python -m railload_ros.bench.relay relay|counter|replay ... [--ros-args ...]``."""
    argv = list(sys.argv[1:] if argv is None else argv)
    ros_args = argv[argv.index("--ros-args"):] if "--ros-args" in argv else []
    own = argv[:len(argv) - len(ros_args)]
    parser = argparse.ArgumentParser(prog="python -m railload_ros.bench.relay")
    roles = parser.add_subparsers(dest="role", required=True)
    relay = roles.add_parser("relay")
    relay.add_argument("stage", type=int, choices=(1, 2, 3))
    counter = roles.add_parser("counter")
    counter.add_argument("topic")
    counter.add_argument("type")
    counter.add_argument("out")
    counter.add_argument("--wait-topic", action="append", default=[])
    counter.add_argument("--idle", type=float, default=1.5)
    counter.add_argument("--timeout", type=float, default=120.0)
    replay = roles.add_parser("replay")
    replay.add_argument("out")
    args = parser.parse_args(own)
    rclpy_args = [sys.argv[0], *ros_args]
    if args.role == "relay":
        factory = FirstRelay if args.stage == 1 else (lambda: Relay(args.stage))
    elif args.role == "counter":
        def factory() -> Counter:
            return Counter(args.topic, args.type, args.out, wait_topics=args.wait_topic,
                           idle=args.idle, timeout=args.timeout)
    else:
        def factory() -> TimedReplay:
            return TimedReplay(args.out)
    return run_node(factory, rclpy_args)


if __name__ == "__main__":
    sys.exit(main())
