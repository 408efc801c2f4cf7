"""How fast the motion permit drops when a node of the suite dies: the rig and the figure.

:class:`KillRig` runs the suite as ``ros2 run`` starts it (ingest_node, dynamics_node,
wheel_load_node and permit_node from the install space, each in a process group of its
own), bag_replay playing a bag in a loop (with its ground truth), and a watcher node in
this process on a private context: a subscriber of ``motion_permit`` and a *plain*
subscriber of ``lift_off`` with the documented QoS (nodes.heartbeat.heartbeat_qos)
and the DDS events "requested deadline missed" and "liveliness changed", as a relay
bridge would have it, and subscribers of ``alarm/state`` and ``truth/load/total``.
:meth:`KillRig.fault` kills (SIGKILL) or stops (SIGSTOP) one node while the permit is
given and measures, on ``time.monotonic()`` of this process, the delay from the signal
to the arrival of ``motion_permit`` = False and of the watcher's deadline and
liveliness events; :meth:`KillRig.recover` starts the node again (or continues it).

``railload bench`` prints, from :func:`figures`,

``permit_drop_after_kill_ms`` p50 and p99 [ms]
    over :data:`KILLS` SIGKILLs taking turns among the three computing nodes while the
    paper cycle plays: from the signal to the permit's False at the watcher.  The QoS
    bound is the deadline (two heartbeat periods, 200 ms) or ``ingest.input_timeout``
    (200 ms) plus one evaluation step of permit_node (20 ms): the rest is delivery.
"""

from __future__ import annotations

import math
import signal
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from railload_ros.core.params import MachineParams, default_params_path

from .processes import (
    COMPUTE_NODES,
    find_install_space,
    install_env,
    PACKAGE,
    Processes,
    signal_group,
)

#: The computing nodes, in the order the kills take turns.
SUITE = COMPUTE_NODES
#: Kills measured by ``railload bench``.
KILLS = 20
#: Seconds the permit may take to come back before :meth:`KillRig.ensure_permitted`
#: starts every process again.
RESTART_WAIT = 30.0


@dataclass
class FaultResult:
    """One fault: delays from the signal [s] (NaN: did not come)."""

    node: str
    signal_name: str
    permit_drop: float
    deadline_missed: float = math.nan
    liveliness_lost: float = math.nan


@dataclass
class Watched:
    """What the watcher received: (monotonic time, ...) tuples."""

    permit: list = field(default_factory=list)          # (t, value)
    lift_off: list = field(default_factory=list)        # (t, value)
    deadline: list = field(default_factory=list)        # (t, total_count)
    liveliness: list = field(default_factory=list)      # (t, alive_count, alive change)
    state: list = field(default_factory=list)           # (t, stamp [s], lift_off)
    truth: list = field(default_factory=list)           # (t, stamp [s], force, torque)


class KillRig:
    """The suite, permit_node, a looping replay and a watcher (module docstring).

    Args:
        params: the parameters (QoS, deadline); the nodes get ``params_file``.
        bag: the bag bag_replay plays in a loop.
        namespace: of the suite (a unique one keeps other suites on the machine out).
        work: folder for the logs.
        params_file: the nodes' parameter file (default: the bundled one).
    """

    def __init__(self, params: MachineParams, bag: Path, namespace: str, work: Path, *,
                 params_file: Path | None = None, install_space: Path | None = None):
        import rclpy
        from rclpy.context import Context

        from railload_ros.nodes.runtime import make_executor

        self.params = params
        self.namespace = namespace
        self.install = install_space or find_install_space()
        self.processes = Processes(self.install, install_env(self.install), work, cwd=work)
        self.ros = ["--ros-args", "--params-file", str(params_file or default_params_path()),
                    "-r", f"__ns:={namespace}"]
        self.bag = Path(bag).resolve()
        self.running: dict[str, object] = {}
        self.restarts = 0
        #: How often :meth:`ensure_permitted` started every process again.
        self.full_restarts = 0
        self.started_at = math.inf
        self.context = Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node("permit_watcher", context=self.context)
        self.executor = make_executor(self.context)
        self.executor.add_node(self.node)
        self.seen = Watched()
        self._subscribe()

    def _subscribe(self) -> None:
        from geometry_msgs.msg import WrenchStamped
        from railload_msgs.msg import AlarmState
        from rclpy.event_handler import SubscriptionEventCallbacks
        from std_msgs.msg import Bool

        from railload_ros.nodes.alarm_state import STATE_TOPIC
        from railload_ros.nodes.heartbeat import heartbeat_qos
        from railload_ros.nodes.messages import stamp_seconds
        from railload_ros.nodes.qos import output_qos

        seen, now, qos = self.seen, time.monotonic, heartbeat_qos(self.params)

        def topic(name: str) -> str:
            return f"{self.namespace}/{name}"

        self.node.create_subscription(Bool, topic("motion_permit"),
                                      lambda m: seen.permit.append((now(), m.data)), qos)
        events = SubscriptionEventCallbacks(
            deadline=lambda s: seen.deadline.append((now(), s.total_count)),
            liveliness=lambda s: seen.liveliness.append(
                (now(), s.alive_count, s.alive_count_change)))
        self.node.create_subscription(Bool, topic("lift_off"),
                                      lambda m: seen.lift_off.append((now(), m.data)), qos,
                                      event_callbacks=events)
        self.node.create_subscription(
            AlarmState, topic(STATE_TOPIC), lambda m: seen.state.append(
                (now(), stamp_seconds(m.header.stamp), float(m.lift_off))), output_qos())
        self.node.create_subscription(
            WrenchStamped, topic("truth/load/total"), lambda m: seen.truth.append(
                (now(), stamp_seconds(m.header.stamp),
                 (m.wrench.force.x, m.wrench.force.y, m.wrench.force.z),
                 (m.wrench.torque.x, m.wrench.torque.y, m.wrench.torque.z))), output_qos())

    # ------------------------------------------------------------------ processes
    def _start(self, name: str, *args: str) -> None:
        label = name if name not in self.running else f"{name}_{self.restarts}"
        self.restarts += 1
        self.running[name] = self.processes.start(name, *self.ros, *args, label=label)

    def start(self) -> None:
        """The four nodes, then the replay of the bag in a loop with its truth."""
        self.started_at = time.monotonic()
        for name in (*SUITE, "permit_node"):
            self._start(name)
        self._start("bag_replay", "-p", f"bag_path:={self.bag}", "-p", "loop:=true",
                    "-p", "play_truth:=true", "-p", "wait_for_subscribers:=60.0")

    def restart_all(self) -> None:
        """Every process of the rig stopped (SIGTERM) and started again."""
        for process in self.running.values():
            if process.poll() is None:
                signal_group(process, signal.SIGCONT)
        self.processes.stop_all(timeout=5.0)
        self.spin_until(lambda: False, 1.0)   # what the stopped ones sent, taken before
        self.full_restarts += 1
        self.start()

    def close(self) -> None:
        """Stop every process and the watcher."""
        for process in self.running.values():
            if process.poll() is None:
                signal_group(process, signal.SIGCONT)
        self.processes.stop_all(timeout=5.0)
        self.executor.shutdown()
        self.node.destroy_node()
        self.context.try_shutdown()

    def logs(self) -> str:
        """The end of every log (for a failure message)."""
        return self.processes.summary(tail=2000)

    # ------------------------------------------------------------------ watching
    def spin_until(self, predicate: Callable[[], bool], timeout: float) -> bool:
        """Spin the watcher until ``predicate()`` or ``timeout`` s; the predicate."""
        from railload_ros.nodes.runtime import spin_until
        return spin_until(self.executor, predicate, timeout, step=0.005)

    def permitted_for(self, seconds: float) -> bool:
        """Whether the permit is given and has been for ``seconds`` (by the watcher),
        counting only what came since the processes were last started."""
        first = None
        for t, value in reversed(self.seen.permit):
            if not value or t < self.started_at:
                break
            first = t
        return first is not None and time.monotonic() - first >= seconds

    def wait_permitted(self, timeout: float = 60.0) -> bool:
        """Spin until the permit has been given for 0.3 s."""
        return self.spin_until(lambda: self.permitted_for(0.3), timeout)

    def ensure_permitted(self, timeout: float = 90.0) -> bool:
        """:meth:`wait_permitted`; if the permit has not come :data:`RESTART_WAIT` s on,
        every process is started again once (:meth:`restart_all`) and waited for.

        A node restarted after a SIGKILL can get nothing over Fast DDS 2.14's shared
        memory from a writer that had served the killed process (eProsima/Fast-DDS#5053;
        docs/what_happens_when.md): the permit then rightly stays false, and fresh
        writers end it.
        """
        if self.wait_permitted(min(timeout, RESTART_WAIT)):
            return True
        self.restart_all()
        return self.wait_permitted(timeout)

    # ------------------------------------------------------------------ faults
    def fault(self, name: str, kind: signal.Signals = signal.SIGKILL,
              wait: float = 2.0) -> FaultResult:
        """Send ``kind`` to node ``name`` (the permit given); the delays to the events."""
        seen = self.seen
        marks = (len(seen.permit), len(seen.deadline), len(seen.liveliness))
        at = time.monotonic()
        signal_group(self.running[name], kind)
        dropped = self.spin_until(lambda: any(not v for _, v in seen.permit[marks[0]:]),
                                  wait)
        watch_events = name == "wheel_load_node"
        if watch_events:
            self.spin_until(lambda: len(seen.deadline) > marks[1] and any(
                map(_lost, seen.liveliness[marks[2]:])), wait)
        permit_drop = (next(t for t, v in seen.permit[marks[0]:] if not v) - at
                       if dropped else math.nan)
        deadline = next((t - at for t, _ in seen.deadline[marks[1]:]), math.nan)
        lost = next((event[0] - at for event in seen.liveliness[marks[2]:] if _lost(event)),
                    math.nan)
        return FaultResult(name, kind.name, permit_drop,
                           deadline if watch_events else math.nan,
                           lost if watch_events else math.nan)

    def recover(self, name: str, kind: signal.Signals = signal.SIGKILL) -> None:
        """A killed node started again, a stopped one continued."""
        process = self.running[name]
        if kind == signal.SIGSTOP:
            signal_group(process, signal.SIGCONT)
        else:
            process.wait(timeout=10.0)
            self._start(name)


def _lost(event: tuple) -> bool:
    """Whether a liveliness event says a publisher lost its liveliness.

    The change, not only the count: the count also holds the publishers of earlier
    processes that Fast DDS has not yet dropped from the match.
    """
    _, alive, change = event
    return alive == 0 or change < 0


def percentile_ms(delays: list[float], q: float) -> float:
    """The ``q``-th percentile of ``delays`` [s] in ms."""
    return float(np.percentile(np.asarray(delays) * 1e3, q))


def figures(params: MachineParams, *, kills: int = KILLS
            ) -> list[tuple[str, float, str, str]]:
    """``permit_drop_after_kill_ms`` p50 and p99 over ``kills`` SIGKILLs (module
    docstring): (name, value, unit, note) rows for railload bench."""
    bag = Path(__file__).resolve().parents[2] / "bags" / "paper_cycle"
    if not (bag / "metadata.yaml").is_file():
        from ament_index_python.packages import get_package_share_directory
        bag = Path(get_package_share_directory(PACKAGE)) / "bags" / "paper_cycle"
    with tempfile.TemporaryDirectory(prefix="railload_bench_permit_") as work:
        rig = KillRig(params, bag, f"/bench_permit_{int(time.time())}", Path(work))
        delays, missed = [], 0
        try:
            rig.start()
            if not rig.ensure_permitted(90.0):
                raise RuntimeError("the permit was never given\n" + rig.logs())
            for k in range(kills):
                name = SUITE[k % len(SUITE)]
                if not rig.ensure_permitted(60.0):
                    raise RuntimeError(f"no permit before kill {k + 1}\n" + rig.logs())
                result = rig.fault(name)
                if math.isfinite(result.permit_drop):
                    delays.append(result.permit_drop)
                else:
                    missed += 1
                rig.recover(name)
        finally:
            rig.close()
    bound = 1e3 * (max(params.deadline, params.input_timeout) + params.deadline / 10.0)
    note = (f"{len(delays)} kills of {', '.join(SUITE)} in turn, paper cycle; QoS bound "
            f"{bound:.0f} ms, requirement 500 ms; {missed} without a drop within 2 s; "
            f"every process started again {rig.full_restarts} time(s) for a restarted "
            "node that got no input (eProsima/Fast-DDS#5053)")
    return [("permit_drop_after_kill_ms_p50", percentile_ms(delays, 50), "ms", note),
            ("permit_drop_after_kill_ms_p99", percentile_ms(delays, 99), "ms", "")]
