# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The live suite composed in one process: its nodes on one context and one executor.

ingest_node, dynamics_node, wheel_load_node (and bag_replay when a bag is given) are
constructed on one rclpy context and spun by one ``EventsExecutor``, as ros2/examples
composes nodes in one process.  They talk over their normal topics, so ``ros2 topic
echo`` and ``railload record`` see the outputs (under the namespace if given).
``railload monitor`` runs it.

The replay plays only the sensor topics of the bag (bag_replay's ``sensors_only``): a bag
made by ``railload record`` also holds the outputs of an earlier run, which must not mix
with this run's.  A bag recorded under a namespace is remapped into the suite's.
"""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.parameter import Parameter

from railload_ros.nodes.dynamics import DynamicsNode
from railload_ros.nodes.ingest import IngestNode
from railload_ros.nodes.parameters import machine_parameter_overrides
from railload_ros.nodes.runtime import make_executor
from railload_ros.nodes.wheel_load import WheelLoadNode

#: The names of the suite's computing nodes (one of each per namespace).
SUITE_NODES = ("ingest_node", "dynamics_node", "wheel_load_node")
#: How long the executor waits for an event before the caller's loop looks around [s].
SPIN_PERIOD = 0.05
#: Longest wait for the in-process subscriptions to match the publishers [s].
MATCH_TIMEOUT = 5.0
#: After another process subscribed: wait this long more, while the rest of its
#: subscriptions match [s].
SETTLE = 0.5
#: At the end: longest wait for other processes (railload record) to acknowledge the
#: last reliable outputs [s]; a busy subscriber can be seconds behind.
ACK_TIMEOUT = 10.0


class ComposedSuite:
    """The suite's nodes on one context and one EventsExecutor.

    Args:
        context: an initialized rclpy context (the caller's: it shuts it down).
        namespace: the suite's namespace ('' for the root).
        params_path: the parameter file (None: the bundled one).
        bag: a bag to replay through the suite (None: the live topics).
        bag_namespace: the namespace prefix the bag was recorded under (``excavator_7/``),
            remapped into ``namespace``.
        bag_topics: the bag's topic names (for those remaps).
        rate: replay speed.
        stop: set by a signal handler: :meth:`spin_once` then ends the spin.
    """

    def __init__(self, context: Any, *, namespace: str = "", params_path: Path | None = None,
                 bag: Path | None = None, bag_namespace: str = "",
                 bag_topics: Sequence[str] = (), rate: float = 1.0,
                 stop: threading.Event | None = None):
        self.context = context
        self.namespace = namespace
        self.stop = stop or threading.Event()
        self.nodes: list[Any] = []
        self.replay = None
        self.executor = make_executor(context)
        overrides = machine_parameter_overrides(str(params_path) if params_path else None)
        common = {"context": context, "namespace": namespace or "/"}
        try:
            self.ingest = self._add(IngestNode(parameter_overrides=overrides, **common))
            self.dynamics = self._add(DynamicsNode(parameter_overrides=overrides, **common))
            self.wheel_load = self._add(WheelLoadNode(parameter_overrides=overrides,
                                                      **common))
            if bag is not None:
                from railload_ros.nodes.replay import BagReplayNode

                replay_overrides = [
                    Parameter("bag_path", value=str(bag)),
                    Parameter("rate", value=float(rate)),
                    Parameter("wait_for_subscribers", value=MATCH_TIMEOUT),
                    Parameter("sensors_only", value=True),
                ]
                self.replay = self._add(BagReplayNode(
                    autostart=False, parameter_overrides=replay_overrides,
                    cli_args=prefix_remaps(bag_namespace, bag_topics), **common))
        except Exception:
            self.close()
            raise

    def _add(self, node: Any) -> Any:
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    # ------------------------------------------------------------------ matching
    def _internal_matched(self) -> bool:
        return (self.ingest.joint_publisher.get_subscription_count() >= 1
                and self.dynamics.total_publisher.get_subscription_count() >= 1
                and self.dynamics.static_publisher.get_subscription_count() >= 1)

    def _external_subscribed(self) -> bool:
        """Whether ``strokes`` and every output topic have a subscriber outside the
        suite's own chain (in-process: ingest on the sensors, dynamics on joint_states,
        wheel_load on load/*)."""
        strokes = [publisher for publisher in self.replay.sensor_publishers
                   if publisher.topic_name.endswith("/strokes")]
        wanted = [(publisher, 2) for publisher in strokes]
        wanted += [(self.ingest.joint_publisher, 2), (self.dynamics.total_publisher, 2),
                   (self.dynamics.static_publisher, 2), (self.dynamics.digging_publisher, 1),
                   (self.wheel_load.lift_off_publisher, 1)]
        wanted += [(publisher, 1) for publisher in (*self.wheel_load.load_publishers,
                                                    *self.wheel_load.static_publishers)]
        return all(publisher.get_subscription_count() >= count
                   for publisher, count in wanted)

    # ------------------------------------------------------------------ spinning
    def spin_once(self) -> None:
        """One turn of the executor.

        Raises:
            ExternalShutdownException: SIGINT or SIGTERM came (:attr:`stop`), or the
                context was shut down, also when that made a callback fail half-way (its
                publisher became invalid).
        """
        if self.stop.is_set():
            raise ExternalShutdownException()
        try:
            self.executor.spin_once(timeout_sec=SPIN_PERIOD)
        except ExternalShutdownException:
            raise
        except Exception:
            if not self.context.ok():
                raise ExternalShutdownException() from None
            raise

    def spin_until(self, predicate: Callable[[], bool], timeout: float,
                   tick: Callable[[], None] | None = None) -> bool:
        """Spin until ``predicate()`` or ``timeout``; ``tick()`` after each spin."""
        deadline = time.monotonic() + timeout
        while self.context.ok():
            if predicate():
                return True
            if time.monotonic() >= deadline:
                return False
            self.spin_once()
            if tick is not None:
                tick()
        return False

    def start_replay(self, external_wait: float,
                     tick: Callable[[], None] | None = None) -> str:
        """Start playing once the subscriptions match; a warning text ('' if none).

        ``external_wait`` > 0: first wait up to that long until another process
        subscribes to ``strokes`` and to every output (a recorder started before)."""
        warning = ""
        if not self.spin_until(self._internal_matched, MATCH_TIMEOUT, tick):
            warning = "the in-process subscriptions did not all match"
        if external_wait > 0:
            if self.spin_until(self._external_subscribed, external_wait, tick):
                # The rest of the other process's subscriptions match meanwhile.
                self.spin_until(lambda: False, SETTLE, tick)
            else:
                warning = (f"no other process subscribed to strokes and every output "
                           f"topic within {external_wait:g} s; played anyway")
        if self.context.ok() and not self.stop.is_set():
            self.replay.start()
        return warning

    # ------------------------------------------------------------------ the graph
    def duplicate_node(self) -> str:
        """The name of one of the suite's nodes that runs twice in its namespace (here and
        in another process: every output would go out twice); '' if none."""
        where = self.namespace or "/"
        ours = {node.get_name() for node in self.nodes}
        seen: dict[str, int] = {}
        for name, space in self.wheel_load.get_node_names_and_namespaces():
            if space == where and name in ours:
                seen[name] = seen.get(name, 0) + 1
        return next((name for name, count in sorted(seen.items()) if count > 1), "")

    def stage_counts(self) -> str:
        """How many samples each stage has seen (where samples were lost)."""
        strokes = getattr(getattr(self.ingest, "strokes_meter", None), "count", "?")
        return (f"strokes received {strokes}, joint_states published "
                f"{getattr(self.ingest, 'output_count', '?')}, received "
                f"{getattr(self.dynamics, 'input_count', '?')}, wheel loads computed "
                f"{self.wheel_load.sample_count}")

    # ------------------------------------------------------------------ the end
    def _wait_for_acknowledgements(self) -> None:
        """Until every reliable subscriber has the outputs (at most ACK_TIMEOUT s): a
        process that ends takes with it what its subscribers have not acknowledged."""
        deadline = time.monotonic() + ACK_TIMEOUT
        for node in self.nodes:
            for publisher in node.publishers:
                if publisher.topic_name in ("/rosout", "/parameter_events"):
                    continue  # rclpy's own, not the suite's outputs
                left = deadline - time.monotonic()
                if left <= 0.0 or not publisher.wait_for_all_acked(Duration(seconds=left)):
                    return

    def close(self) -> None:
        """Stop the replay, deliver the last outputs, destroy the nodes (the context is
        the caller's)."""
        if self.replay is not None:
            self.replay.close()
        if self.context.ok():
            self._wait_for_acknowledgements()
        for node in reversed(self.nodes):
            try:
                self.executor.remove_node(node)
            except Exception:  # noqa: BLE001 - shutting down anyway
                pass
            node.destroy_node()
        self.nodes.clear()
        shutdown = getattr(self.executor, "shutdown", None)
        if shutdown is not None:
            try:
                shutdown()
            except Exception:  # noqa: BLE001 - shutting down anyway
                pass


def prefix_remaps(bag_namespace: str, topics: Sequence[str]) -> list[str]:
    """ROS arguments that remap a bag's topics from the namespace it was recorded under
    (``excavator_7/``) to the relative names the replay publishes in the suite's."""
    if not bag_namespace:
        return []
    rules = ["--ros-args"]
    for name in topics:
        relative = name.lstrip("/")
        if relative.startswith(bag_namespace):
            rules += ["-r", f"{relative}:={relative[len(bag_namespace):]}"]
    return rules if len(rules) > 1 else []


def running_suite_node(context: Any, namespace: str, wait: float,
                       stop: threading.Event) -> str:
    """The name of a suite node that already runs in ``namespace`` ('' if none seen
    within ``wait`` seconds): a second suite there would publish every output twice."""
    import rclpy

    where = namespace or "/"
    probe = rclpy.create_node("railload_monitor", context=context, namespace=where)
    try:
        deadline = time.monotonic() + wait
        while context.ok() and not stop.is_set():
            found = sorted(name for name, space in probe.get_node_names_and_namespaces()
                           if space == where and name in SUITE_NODES)
            if found or time.monotonic() >= deadline:
                return found[0] if found else ""
            time.sleep(0.05)
        return ""
    finally:
        probe.destroy_node()
