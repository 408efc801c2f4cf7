# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""An in-process ROS world for one test: a private ``rclpy.context.Context`` (as ros2cli's
``test_echo_pub.py`` does), an EventsExecutor on it and a ``driver`` node that publishes
inputs and collects outputs; ``spin_until(predicate)`` spins.  The ``harness`` fixture
(test/conftest.py) makes one per test and closes it.
"""

from __future__ import annotations

import gc
import time
from typing import Callable


class Harness:
    """A private context, an EventsExecutor and a driver node."""

    def __init__(self):
        import rclpy
        from rclpy.context import Context

        from railload_ros.nodes.runtime import make_executor

        self.rclpy = rclpy
        self.context = Context()
        rclpy.init(context=self.context)
        self.executor = make_executor(self.context)
        self.nodes = []
        self.driver = self.add(rclpy.create_node("test_driver", context=self.context))

    def add(self, node):
        """Spin ``node`` too (and destroy it at the end)."""
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    def spin_until(self, predicate: Callable[[], bool], timeout: float = 5.0) -> bool:
        """Spin until ``predicate()`` is true or ``timeout`` s passed; the predicate."""
        from railload_ros.nodes.runtime import spin_until
        return spin_until(self.executor, predicate, timeout)

    def spin_for(self, seconds: float) -> None:
        """Spin for ``seconds``."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.01)

    def collect(self, msg_type, topic: str, qos=None) -> list:
        """Subscribe the driver to ``topic``; the list the messages arrive in."""
        from railload_ros.nodes.qos import output_qos

        received: list = []
        self.driver.create_subscription(msg_type, topic, received.append,
                                        qos if qos is not None else output_qos(1000))
        return received

    def publisher(self, msg_type, topic: str, qos=None, *, subscribers: int = 1):
        """A driver publisher, once ``subscribers`` subscriptions have matched it."""
        from railload_ros.nodes.qos import output_qos

        pub = self.driver.create_publisher(msg_type, topic,
                                           qos if qos is not None else output_qos(1000))
        assert self.spin_until(lambda: pub.get_subscription_count() >= subscribers), \
            f"no subscriber matched {topic}"
        return pub

    def close(self) -> None:
        for node in reversed(self.nodes):
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown()
        self.rclpy.try_shutdown(context=self.context)
        self.nodes.clear()
        self.executor = self.driver = None
        # rmw_fastrtps deletes a context's DDS participant with its last node, and the
        # nodes sit in reference cycles (callbacks that hold their node) that only a
        # full collection frees, which a long pytest session seldom makes.  Without
        # this the participants of ended tests pile up in this process; past 32 on the
        # domain, the processes started later get participant ids beyond the localhost
        # discovery range of rmw_fastrtps (maxInitialPeersRange 32) and two such
        # processes never discover each other.
        gc.collect()
