"""Fixtures of the node tests.

In-process (unit) tests: ``harness`` gives a private ``rclpy.context.Context`` (as
ros2cli's ``test_echo_pub.py`` does), an EventsExecutor on it and a ``driver`` node that
publishes inputs and collects outputs; ``harness.spin_until(predicate)`` spins.

End-to-end tests: ``processes`` (railload_ros.bench.processes.Processes) starts
installed executables (``install_space``, as ``ros2 run`` finds them) in process groups
of their own and stops them by group (SIGTERM, then SIGKILL) in the fixture's
``finally``.

Bags: ``synthetic_bag`` is a small Chain-consistent recording (test/nodes/synthetic.py);
``bundled_bag(name)`` is ``bags/<name>`` or a skip saying that it is not made yet.
"""

from __future__ import annotations

import gc
import os
import sys
import time
from pathlib import Path
from typing import Callable

import pytest

from railload_ros.bench.processes import Processes

sys.path.insert(0, str(Path(__file__).resolve().parent))

from synthetic import write_sensor_bag  # noqa: E402

REPO_ROOT = Path(__file__).resolve().parents[2]
BAGS = Path(os.environ.get("RAILLOAD_TEST_BAGS") or REPO_ROOT / "bags")


def bundled_bag(name: str) -> Path:
    """``bags/<name>``, or skip the test with the reason."""
    path = BAGS / name
    if not (path / "metadata.yaml").is_file():
        pytest.skip(f"{path} does not exist yet (it is made with railload synth); "
                    "this test runs once it does")
    return path


@pytest.fixture(scope="session")
def synthetic_bag(tmp_path_factory) -> Path:
    """6 s at 100 Hz: the alarm clears once primed, fires in the middle, clears again."""
    return write_sensor_bag(tmp_path_factory.mktemp("synthetic") / "lift")


@pytest.fixture(scope="session")
def synthetic_safe_bag(tmp_path_factory) -> Path:
    """The same motion without the lifting digging force: no lift-off once primed."""
    return write_sensor_bag(tmp_path_factory.mktemp("synthetic") / "safe", lift_force=0.0)


# ----------------------------------------------------------------------------- in-process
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
        deadline = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > deadline:
                return bool(predicate())
            self.executor.spin_once(timeout_sec=0.01)
        return True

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


@pytest.fixture
def harness():
    """A fresh in-process ROS world for one test."""
    world = Harness()
    try:
        yield world
    finally:
        world.close()


@pytest.fixture(scope="session")
def params():
    """The bundled 17 t machine."""
    from railload_ros.core.params import load_params
    return load_params()


@pytest.fixture(scope="session")
def flat_params():
    """The bundled parameter file, flat (``{"boom.mass": 1270.0, ...}``)."""
    from railload_ros.core.params import default_params_path, read_yaml_parameters
    return read_yaml_parameters(default_params_path())


# ----------------------------------------------------------------------------- processes
@pytest.fixture
def processes(install_space, install_env, tmp_path):
    """Start installed executables; all of them are stopped (by group) at the end."""
    started = Processes(install_space, install_env, tmp_path)
    try:
        yield started
    finally:
        started.stop_all()
