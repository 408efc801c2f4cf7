# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The rig of the fail-safe suite: the live nodes under bad input, missing sensors, faults.

The fixtures it works with are those of test/conftest.py: ``harness`` (a private
``rclpy.context.Context`` with an EventsExecutor and a driver node), ``processes``
(installed executables in process groups of their own, stopped by group), the
synthetic bags and the parameter fixtures.

Here: :class:`Suite`, the three computing nodes (ingest_node, dynamics_node,
wheel_load_node) in one private context, fed sample by sample by the driver with a
smooth, safe motion (support/synthetic.py: sines through the inverse dynamics, the
hydraulics and the inverse kinematics, so the chain recovers it), and watched through
their topics (``lift_off``, ``/diagnostics``, ``/rosout``, the loads) and wheel_load's
in-process sample listener (one :class:`~railload_ros.nodes.wheel_load.Sample` per
input sample: whether its load was known, the alarm after it).

Every case of docs/what_happens_when.md follows the same pattern: the alarm is brought
to "clear" with good input, the fault is applied, the alarm must be raised and the
diagnostics must name the cause, then good input again must clear the alarm (every node
still runs and computes).
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path
from typing import Callable

import numpy as np

from support.synthetic import motion

#: The suite's alarm clears this long after the load is known and high again [s]; the
#: bundled 0.5 s is shortened so that a test can clear the alarm between faults quickly
#: (the rule itself is the same; test/core and test/nodes hold the bundled value).
FAST_CLEAR_DELAY = 0.1
#: The suite's input watchdog (ingest.input_timeout, bundled 0.2 s) [s]: this test
#: process publishes, runs the suite and checks in one thread, and on a busy machine it
#: stalls for longer than 0.2 s now and then; the watchdog then rightly makes the load
#: unknown ("no strokes for 0.3 s") in the middle of a test about something else.  The
#: watchdog's own test (test_silence case 6) runs with this value as well.
LOADED_INPUT_TIMEOUT = 1.0
#: How long the suite's live join waits for a sample's pressures (ingest.max_pressure_age,
#: bundled 0.05 s) [s] in the tests that replay a whole bundled bag through node
#: processes and hold the outputs to the offline chain: a pressure delivered later than
#: the wait is joined with another reading, where the batch takes the one stamped with
#: the sample, and on a busy machine a process stalls for longer than 0.05 s.  Every
#: strokes sample of the bundled bags has a reading of each line with its very stamp,
#: so the longer age changes no reading the batch joins.  The wait itself is tested
#: in-process (test_ingest_node, test/core/test_live_join.py).
LOADED_JOIN_WAIT = 0.5
#: The parameter changes of those whole-bag tests, as ``flat_with`` and the
#: ``params_file_with`` fixture take them.
LOADED_SUITE = {"ingest__input_timeout": LOADED_INPUT_TIMEOUT,
                "ingest__max_pressure_age": LOADED_JOIN_WAIT}
#: Sampling rate of the synthetic motion [Hz].
RATE = 100.0
_NAMESPACES = iter(range(1, 1_000_000))


def unique_namespace() -> str:
    """A namespace of this process alone, e.g. ``/failsafe_4711_3``: the machine may run
    other suites (CI, other developers) whose topics must not meet this one's, should
    they share the ROS domain."""
    return f"/failsafe_{os.getpid()}_{next(_NAMESPACES)}"


def status_prefix(namespace: str) -> str:
    """The ``railload /ns:`` that the statuses of a suite in ``namespace`` begin with."""
    return f"railload {namespace}: "


def rss_bytes(pid: int | str = "self", part: str = "VmRSS") -> int:
    """Resident memory of a process [bytes] from /proc/<pid>/status: ``VmRSS`` (all of
    it) or one of its parts, ``RssAnon`` (the process's own heap and anonymous maps),
    ``RssFile`` (mapped files), ``RssShmem`` (shared memory mapped in, e.g. another
    process's Fast DDS segment)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith(f"{part}:"):
            return int(line.split()[1]) * 1024
    raise RuntimeError(f"no {part} for {pid}")


def flat_with(flat: dict, **changes) -> dict:
    """The flat parameters with changes (``alarm__clear_delay=0.1``; None removes)."""
    values = dict(flat)
    for key, value in changes.items():
        name = key.replace("__", ".")
        if value is None:
            values.pop(name, None)
        else:
            values[name] = value
    return values


def params_file(path: Path, flat: dict) -> Path:
    """Write a flat mapping as a ROS 2 parameter file (``/**: ros__parameters:``)."""
    import yaml

    tree: dict = {}
    for key, value in flat.items():
        parts = key.split(".")
        branch = tree
        for part in parts[:-1]:
            branch = branch.setdefault(part, {})
        branch[parts[-1]] = list(value) if isinstance(value, tuple) else value
    path.write_text(yaml.safe_dump({"/**": {"ros__parameters": tree}}))
    return path


class Suite:
    """The three computing nodes in-process, a sensor driver and output collectors.

    Args:
        harness: the private ROS world (the ``harness`` fixture).
        flat: machine parameters (flat mapping); default the bundled file with
            ``alarm.clear_delay`` = :data:`FAST_CLEAR_DELAY` and ``ingest.input_timeout``
            = :data:`LOADED_INPUT_TIMEOUT`.
        lift_force: the upward digging force of the synthetic motion [N] (0: safe).
        namespace: of the three nodes and their topics (default: a unique one).
    """

    def __init__(self, harness, flat: dict | None = None, *, lift_force: float = 0.0,
                 duration: float = 60.0, namespace: str | None = None):
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import WrenchStamped
        from rcl_interfaces.msg import Log
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from sensor_msgs.msg import FluidPressure, JointState
        from std_msgs.msg import Bool

        from railload_ros.core.names import PRESSURE_LINES, pressure_topic
        from railload_ros.core.params import default_params_path, params_from_flat
        from railload_ros.core.params import read_yaml_parameters
        from railload_ros.nodes.dynamics import DynamicsNode
        from railload_ros.nodes.ingest import IngestNode
        from railload_ros.nodes.parameters import machine_parameter_overrides
        from railload_ros.nodes.qos import latched_qos, sensor_qos
        from railload_ros.nodes.wheel_load import WheelLoadNode

        if flat is None:
            flat = flat_with(read_yaml_parameters(default_params_path()),
                             alarm__clear_delay=FAST_CLEAR_DELAY,
                             ingest__input_timeout=LOADED_INPUT_TIMEOUT)
        self.flat = flat
        self.params = params_from_flat(flat)
        self.harness = harness
        self.namespace = namespace or unique_namespace()
        self.prefix = status_prefix(self.namespace)
        kwargs = {"context": harness.context, "namespace": self.namespace,
                  "parameter_overrides": machine_parameter_overrides(flat)}
        self.ingest = harness.add(IngestNode(**kwargs))
        self.dynamics = harness.add(DynamicsNode(**kwargs))
        self.wheels = harness.add(WheelLoadNode(**kwargs))
        self.samples: list = []
        self.wheels.sample_listeners.append(self.samples.append)

        driver = harness.driver
        self.lift_off: list[tuple[float, bool]] = []
        driver.create_subscription(
            Bool, self.topic("lift_off"),
            lambda m: self.lift_off.append((time.monotonic(), m.data)),
            latched_qos())
        self.diagnostics = harness.collect(DiagnosticArray, "/diagnostics")
        self.logs: list = []
        driver.create_subscription(
            Log, "/rosout", self.logs.append,
            QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE))
        self.joint_states = harness.collect(JointState, self.topic("joint_states"))
        self.total = harness.collect(WrenchStamped, self.topic("load/total"))
        self.static = harness.collect(WrenchStamped, self.topic("load/static"))
        self.wheel_d = harness.collect(WrenchStamped, self.topic("wheel/d/load"))
        self.strokes = harness.publisher(JointState, self.topic("strokes"), sensor_qos())
        self.lines = [harness.publisher(FluidPressure, self.topic(pressure_topic(line)),
                                        sensor_qos())
                      for line in PRESSURE_LINES]
        self.line_names = PRESSURE_LINES
        assert harness.spin_until(lambda: (
            self.ingest.joint_publisher.get_subscription_count() >= 2
            and self.dynamics.total_publisher.get_subscription_count() >= 2
            and self.dynamics.static_publisher.get_subscription_count() >= 2
            and self.wheels.load_publishers[3].get_subscription_count() >= 1
            and self.wheels.lift_off_publisher.get_subscription_count() >= 1
            and self.wheels.diagnostics_publisher.get_subscription_count() >= 1)), \
            "the suite's topics did not match"
        assert harness.spin_until(lambda: self.lift_off[-1:] and self.lift_off[-1][1])

        data = motion(self.params, rate=RATE, duration=duration, lift_force=lift_force)
        self.stamps = data["stamps"]
        self.stroke_values = data["strokes"]
        self.pressure_values = data["pressures"]
        self.index = 0              # next sample of the motion
        self.offset = 0.0           # added to the motion's stamps
        self.sent = 0               # strokes messages published
        self.sent_stamps: list[float] = []

    def topic(self, name: str) -> str:
        """The absolute name of one of the suite's (relative) topics."""
        return f"{self.namespace}/{name}"

    # ------------------------------------------------------------------ sending
    def strokes_msg(self, stamp: float, strokes, names=None):
        """A strokes JointState (names in STROKE_NAMES order unless given)."""
        from sensor_msgs.msg import JointState

        from railload_ros.core.names import STROKE_NAMES
        from railload_ros.nodes.messages import seconds_stamp

        msg = JointState()
        msg.header.stamp = seconds_stamp(stamp)
        names = list(STROKE_NAMES if names is None else names)
        by_name = dict(zip(STROKE_NAMES, strokes))
        msg.name = names
        msg.position = [float(by_name.get(name, 0.0)) for name in names]
        return msg

    def pressure_msg(self, stamp: float, value: float):
        from sensor_msgs.msg import FluidPressure

        from railload_ros.nodes.messages import seconds_stamp

        msg = FluidPressure()
        msg.header.stamp = seconds_stamp(stamp)
        msg.fluid_pressure = float(value)
        return msg

    def next_sample(self) -> tuple[float, np.ndarray, np.ndarray]:
        """(stamp, strokes, pressures) of the next sample of the motion."""
        i = self.index
        self.index += 1
        return (float(self.stamps[i]) + self.offset, self.stroke_values[i].copy(),
                self.pressure_values[i].copy())

    def send(self, stamp: float, strokes, pressures, *, msg=None, lines=None,
             wait: bool = True, timeout: float = 3.0, publisher=None) -> float:
        """Publish one sample: its strokes (or ``msg``: a message or serialized bytes,
        by ``publisher`` if given) and its pressure readings (only the line indices in
        ``lines`` if given); with ``wait``, spin until wheel_load_node has processed it."""
        (publisher or self.strokes).publish(
            msg if msg is not None else self.strokes_msg(stamp, strokes))
        for index, publisher in enumerate(self.lines):
            if lines is None or index in lines:
                publisher.publish(self.pressure_msg(stamp, pressures[index]))
        self.sent += 1
        self.sent_stamps.append(stamp)
        if wait:
            self.wait_processed(timeout)
        else:
            self.harness.spin_for(0.002)
        return stamp

    def wait_processed(self, timeout: float = 3.0) -> None:
        """Spin until wheel_load_node has seen a sample for every strokes message sent."""
        assert self.harness.spin_until(lambda: len(self.samples) >= self.sent, timeout), \
            f"{len(self.samples)} of {self.sent} samples through the suite"

    def feed(self, count: int, **kwargs) -> None:
        """Send the next ``count`` good samples of the motion."""
        for _ in range(count):
            self.send(*self.next_sample(), **kwargs)

    def until_clear(self, limit: int = 400) -> int:
        """Send good samples until the alarm clears; the number sent."""
        for count in range(1, limit + 1):
            self.send(*self.next_sample())
            if not self.samples[-1].lift_off:
                assert self.harness.spin_until(lambda: self.alarm() is False), \
                    "lift_off did not follow the cleared alarm"
                return count
        raise AssertionError(f"the alarm did not clear within {limit} good samples "
                             f"(last reason: {self.samples[-1].reason})")

    # ------------------------------------------------------------------ watching
    def alarm(self) -> bool | None:
        """The latest lift_off value received (None before the first)."""
        return self.lift_off[-1][1] if self.lift_off else None

    def wait_alarm(self, value: bool, timeout: float = 2.0) -> bool:
        """Spin until lift_off has ``value``."""
        return self.harness.spin_until(lambda: self.alarm() is value, timeout)

    def statuses(self, node: str) -> list:
        """Every DiagnosticStatus received whose name ends with ``: <node>``."""
        return [status for array in self.diagnostics for status in array.status
                if status.name == self.prefix + node]

    def wait_status(self, node: str, predicate: Callable, timeout: float = 2.0,
                    since: int = 0):
        """The first status of ``node`` (among arrays from index ``since``) that
        satisfies ``predicate``; fails after ``timeout``."""
        found = []

        def look():
            for array in self.diagnostics[since:]:
                for status in array.status:
                    if status.name == self.prefix + node and predicate(status):
                        found.append(status)
                        return True
            return False

        if not self.harness.spin_until(look, timeout):
            shown = [f"{s.level!r} {s.message}" for s in self.statuses(node)[-3:]]
            raise AssertionError(f"no status of {node} as expected; latest: {shown}")
        return found[0]

    def log_lines(self, node: str | None = None) -> list[str]:
        """The /rosout messages received (of the logger ``node`` if given)."""
        ours = self.namespace.strip("/") + "."
        return [log.msg for log in self.logs if log.name.startswith(ours)
                and (node is None or log.name.endswith(node))]

    def inertial_force(self, rows=None) -> np.ndarray:
        """|F_I - F_Is| of every load/total received [N] (NaN where unknown)."""
        out = []
        for total, static in zip(self.total, self.static):
            assert total.header.stamp == static.header.stamp
            f, s = total.wrench.force, static.wrench.force
            out.append(math.hypot(f.x - s.x, f.y - s.y, f.z - s.z))
        return np.array(out)


def fault_then_recover(suite: Suite, inject: Callable[[Suite], float], *, names: str,
                       ingest_level, node: str = "ingest_node"):
    """The common pattern: clear, inject one fault, check alarm and status, recover.

    Args:
        inject: sends the faulty sample(s); returns the stamp of the (last) faulty one.
        names: text the status of ``node`` must contain (the cause).
        ingest_level: DiagnosticStatus level ``node`` must report.

    Returns:
        The matching status of ``node``.
    """
    from diagnostic_msgs.msg import DiagnosticStatus

    suite.until_clear()
    since = len(suite.diagnostics)
    inject(suite)
    sample = suite.samples[-1]
    assert sample.lift_off and not sample.known, sample
    assert suite.wait_alarm(True), "lift_off was not raised by the fault"
    status = suite.wait_status(node, lambda s: names in s.message, since=since)
    assert status.level == ingest_level, (status.level, status.message)
    alarm_status = suite.wait_status("wheel_load_node",
                                     lambda s: s.message.startswith("LIFT-OFF ALARM"),
                                     since=since)
    assert alarm_status.level == DiagnosticStatus.STALE, alarm_status
    assert "load unknown" in alarm_status.message
    # Every node still runs: good input clears the alarm again.
    suite.until_clear()
    return status


