# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""How fast the motion permit drops when a node of the suite dies: the rig and the figure.

:class:`KillRig` runs the suite as ``ros2 run`` starts it (ingest_node, dynamics_node,
wheel_load_node and permit_node from the install space, each in a process group of its
own), bag_replay playing a bag in a loop (with its ground truth), and a watcher node in
this process on a private context: a subscriber of ``motion_permit`` that follows
docs/permit.md's relay rule (energised only while the latest permit is True; opened by a
False, a missed deadline or a fall of its publisher's liveliness), a *plain*
subscriber of ``lift_off`` with the documented QoS (nodes.heartbeat.heartbeat_qos)
and the DDS events "requested deadline missed" and "liveliness changed", and
subscribers of each node's per-sample output (``joint_states``, ``load/total``,
``alarm/state``) and of ``truth/load/total``.  :meth:`KillRig.fault` kills (SIGKILL)
or stops (SIGSTOP) one node while the permit is given and measures, on
``time.monotonic()`` of this process, the delay from the signal to the relay's opening,
to the arrival of ``motion_permit`` = False and to the watcher's deadline and liveliness
events; :meth:`KillRig.recover` starts the node again (or continues it) and measures the
delay from the new process's start to its first per-sample output at the watcher.

``railload bench`` prints, from :func:`figures`,

``permit_drop_after_kill_ms`` max, p50 and p99 [ms]
    over :data:`FAULTS` faults: SIGKILL and SIGSTOP of each of the four nodes
    (permit_node included) in turn while the safe cycle plays: from the signal to the
    watcher's relay opening.  The QoS bound is the deadline (two heartbeat periods,
    200 ms) or ``ingest.input_timeout`` (200 ms) plus one evaluation step of
    permit_node (20 ms): the rest is delivery.  The requirement is 500 ms.  The note
    counts the faults after which the permit did not come back within
    :data:`RESTART_WAIT` s and every process had to be started again.
"""

from __future__ import annotations

import contextlib
import math
import os
import signal
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterator

import numpy as np

from railload_ros.core.params import MachineParams, default_params_path

from .bags import bundled_bag
from .processes import (
    COMPUTE_NODES,
    find_install_space,
    install_env,
    Processes,
    signal_group,
)

#: The computing nodes.
SUITE = COMPUTE_NODES
#: Every node of the rig's suite, in the order the faults take turns.
NODES = (*COMPUTE_NODES, "permit_node")
#: Faults measured by ``railload bench`` (SIGKILL and SIGSTOP of each of NODES in turn).
FAULTS = 200
#: Seconds the permit may take to come back before ``railload bench`` starts every
#: process again (counted: a full restart is a failure of the suite, not of the rig).
RESTART_WAIT = 30.0
#: Each node's per-sample output: a message of it proves the node has its input.
OUTPUTS = {"ingest_node": "joint_states", "dynamics_node": "load/total",
           "wheel_load_node": "alarm/state", "permit_node": "motion_permit"}


@dataclass
class FaultResult:
    """One fault: delays from the signal [s] (NaN: did not come)."""

    node: str
    signal_name: str
    permit_drop: float                 #: motion_permit False arrived
    relay_open: float = math.nan       #: the watcher's relay opened (docs/permit.md's rule)
    deadline_missed: float = math.nan  #: on the plain lift_off subscriber
    liveliness_lost: float = math.nan  #: on the plain lift_off subscriber


@dataclass
class Watched:
    """What the watcher received: (monotonic time, ...) tuples."""

    permit: list = field(default_factory=list)          # (t, value)
    permit_deadline: list = field(default_factory=list)  # (t, total_count)
    permit_liveliness: list = field(default_factory=list)  # (t, alive, change)
    outputs: dict = field(default_factory=lambda: {name: [] for name in OUTPUTS})  # [t]
    lift_off: list = field(default_factory=list)        # (t, value)
    deadline: list = field(default_factory=list)        # (t, total_count)
    liveliness: list = field(default_factory=list)      # (t, alive_count, alive change)
    state: list = field(default_factory=list)           # (t, stamp [s], lift_off)
    truth: list = field(default_factory=list)           # (t, stamp [s], force, torque)
    #: permit_node's status values: the longest gap between two of its evaluations and
    #: the longest graph query it made, per process (by the status's arrival) [s]
    permit_gaps: list = field(default_factory=list)     # (t, evaluation gap, graph query)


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
        #: How often every process was started again (:meth:`restart_all`).
        self.full_restarts = 0
        self.started_at = math.inf
        self.context = Context()
        with suite_transport():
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
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Bool

        from railload_ros.nodes.alarm_state import STATE_TOPIC
        from railload_ros.nodes.heartbeat import heartbeat_qos
        from railload_ros.nodes.messages import stamp_seconds
        from railload_ros.nodes.qos import output_qos
        from railload_ros.nodes.parameters import nudges_safely
        from railload_ros.nodes.runtime import DiscoveryNudge

        seen, now, qos = self.seen, time.monotonic, heartbeat_qos(self.params)
        # As every subscriber of the suite (nodes.parameters.MachineNode): a restarted
        # node's publishers learn of the watcher's subscriptions at once.  Not on the
        # subscriptions with a liveliness lease (nodes.parameters.nudges_safely): one of
        # the others matches each node's publishers too (its output, /diagnostics).
        self.nudge = DiscoveryNudge(self.node)
        create = self.node.create_subscription

        def subscribe(kind, name, callback, profile, **events):
            if nudges_safely(profile):
                events["matched"] = self.nudge.matched
            return create(kind, name, callback, profile,
                          event_callbacks=SubscriptionEventCallbacks(**events))

        def topic(name: str) -> str:
            return f"{self.namespace}/{name}"

        permit_events = dict(
            deadline=lambda s: seen.permit_deadline.append((now(), s.total_count)),
            liveliness=lambda s: seen.permit_liveliness.append(
                (now(), s.alive_count, s.alive_count_change)))

        def on_permit(message: Bool) -> None:
            at = now()
            seen.permit.append((at, message.data))
            seen.outputs["permit_node"].append(at)

        subscribe(Bool, topic("motion_permit"), on_permit, qos, **permit_events)
        subscribe(Bool, topic("lift_off"), lambda m: seen.lift_off.append((now(), m.data)),
                  qos, deadline=lambda s: seen.deadline.append((now(), s.total_count)),
                  liveliness=lambda s: seen.liveliness.append(
                      (now(), s.alive_count, s.alive_count_change)))

        def on_state(message: AlarmState) -> None:
            at = now()
            seen.state.append((at, stamp_seconds(message.header.stamp),
                               float(message.lift_off)))
            seen.outputs["wheel_load_node"].append(at)

        subscribe(AlarmState, topic(STATE_TOPIC), on_state, output_qos())
        for name, kind in (("ingest_node", JointState), ("dynamics_node", WrenchStamped)):
            arrivals = seen.outputs[name]
            subscribe(kind, topic(OUTPUTS[name]), lambda _, into=arrivals: into.append(now()),
                      output_qos())
        from diagnostic_msgs.msg import DiagnosticArray
        permit_status = f"railload {self.namespace}: permit_node"

        def on_diagnostics(array: DiagnosticArray) -> None:
            for status in array.status:
                if status.name == permit_status:
                    values = {kv.key: kv.value for kv in status.values}
                    seen.permit_gaps.append(
                        (now(), float(values.get("longest evaluation gap [s]", "nan")),
                         float(values.get("longest graph query [s]", "nan"))))

        subscribe(DiagnosticArray, "/diagnostics", on_diagnostics, output_qos(100))
        subscribe(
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
        for name in NODES:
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
        """Whether the watcher's relay is closed and has been for ``seconds``: the
        permit True since the last False, missed deadline or lost liveliness of it,
        counting only what came since the processes were last started."""
        seen = self.seen
        opened = max([self.started_at, *(t for t, _ in seen.permit_deadline[-1:]),
                      *(e[0] for e in seen.permit_liveliness[-5:] if _lost(e))])
        first = None
        for t, value in reversed(seen.permit):
            if not value or t < opened:
                break
            first = t
        return first is not None and time.monotonic() - first >= seconds

    def wait_permitted(self, timeout: float = 60.0) -> bool:
        """Spin until the permit has been given for 0.3 s."""
        return self.spin_until(lambda: self.permitted_for(0.3), timeout)

    def relay_opened(self, marks: tuple[int, int, int]) -> float:
        """When the watcher's relay opened after the list lengths ``marks`` (of
        ``permit``, ``permit_deadline``, ``permit_liveliness``): the first False, missed
        deadline or fall of the permit's liveliness (docs/permit.md); NaN if none."""
        seen = self.seen
        times = [t for t, value in seen.permit[marks[0]:] if not value]
        times += [t for t, _ in seen.permit_deadline[marks[1]:]]
        times += [event[0] for event in seen.permit_liveliness[marks[2]:] if _lost(event)]
        return min(times, default=math.nan)

    # ------------------------------------------------------------------ faults
    def fault(self, name: str, kind: signal.Signals = signal.SIGKILL,
              wait: float = 2.0) -> FaultResult:
        """Send ``kind`` to node ``name`` (the permit given); the delays to the events."""
        seen = self.seen
        marks = (len(seen.permit), len(seen.deadline), len(seen.liveliness))
        relay = (len(seen.permit), len(seen.permit_deadline), len(seen.permit_liveliness))
        at = time.monotonic()
        signal_group(self.running[name], kind)
        if name == "permit_node":   # no False can come: the relay's rule opens it
            self.spin_until(lambda: math.isfinite(self.relay_opened(relay)), wait)
        dropped = name != "permit_node" and self.spin_until(
            lambda: any(not v for _, v in seen.permit[marks[0]:]), wait)
        watch_events = name == "wheel_load_node"
        if watch_events:
            self.spin_until(lambda: len(seen.deadline) > marks[1] and any(
                map(_lost, seen.liveliness[marks[2]:])), wait)
        permit_drop = (next(t for t, v in seen.permit[marks[0]:] if not v) - at
                       if dropped else math.nan)
        deadline = next((t - at for t, _ in seen.deadline[marks[1]:]), math.nan)
        lost = next((event[0] - at for event in seen.liveliness[marks[2]:] if _lost(event)),
                    math.nan)
        return FaultResult(name, kind.name, permit_drop, self.relay_opened(relay) - at,
                           deadline if watch_events else math.nan,
                           lost if watch_events else math.nan)

    def recover(self, name: str, kind: signal.Signals = signal.SIGKILL,
                wait: float = 2.0) -> float:
        """A killed node started again, a stopped one continued.

        Returns the delay from the restarted process's start to the arrival of its
        first per-sample output (:data:`OUTPUTS`) at the watcher [s], NaN if none came
        within ``wait`` s (and for a continued one).
        """
        process = self.running[name]
        if kind == signal.SIGSTOP:
            signal_group(process, signal.SIGCONT)
            return math.nan
        process.wait(timeout=10.0)
        arrivals = self.seen.outputs[name]
        self._drain(arrivals)
        mark = len(arrivals)
        started = time.monotonic()
        self._start(name)
        if not self.spin_until(lambda: len(arrivals) > mark, wait):
            return math.nan
        return arrivals[mark] - started


    def _drain(self, arrivals: list, quiet: float = 0.3, longest: float = 5.0) -> None:
        """Spin until a killed node's ``arrivals`` had nothing new for ``quiet`` s (at
        most ``longest``): what it sent must not pass for its successor's output."""
        deadline, count = time.monotonic() + longest, len(arrivals)
        while time.monotonic() < deadline:
            self.spin_until(lambda: len(arrivals) > count, quiet)
            if len(arrivals) == count:
                return
            count = len(arrivals)


@contextlib.contextmanager
def suite_transport() -> Iterator[None]:
    """This process's next DDS participant on the suite's transport and discovery
    settings (nodes.runtime.use_udp_transport), the environment restored after it: the
    processes this one starts choose their own (a watcher on other settings measures
    its own discovery, not the node's)."""
    from railload_ros.nodes.runtime import use_fastdds_profile, use_udp_transport
    from railload_ros.nodes.runtime import with_participant

    before = dict(os.environ)
    try:
        participant = use_udp_transport()
        if participant:
            use_fastdds_profile(profile=with_participant(None, participant),
                                qos_from_xml=False)
        yield
    finally:
        os.environ.clear()
        os.environ.update(before)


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


def fault_plan(count: int) -> list[tuple[str, signal.Signals]]:
    """``count`` faults: SIGKILL and SIGSTOP of each of :data:`NODES` in turn."""
    every = [(name, kind) for kind in (signal.SIGKILL, signal.SIGSTOP) for name in NODES]
    return [every[k % len(every)] for k in range(count)]


def figures(params: MachineParams, *, faults: int = FAULTS, bag: str = "safe_cycle"
            ) -> list[tuple[str, float, str, str]]:
    """``permit_drop_after_kill_ms`` max, p50 and p99 over ``faults`` faults (module
    docstring): (name, value, unit, note) rows for railload bench."""
    with tempfile.TemporaryDirectory(prefix="railload_bench_permit_") as work:
        rig = KillRig(params, bundled_bag(bag), f"/bench_permit_{int(time.time())}",
                      Path(work))
        delays, missed, results = [], 0, []
        try:
            rig.start()
            if not rig.wait_permitted(90.0):
                raise RuntimeError("the permit was never given\n" + rig.logs())
            for k, (name, kind) in enumerate(fault_plan(faults)):
                if not rig.wait_permitted(RESTART_WAIT):
                    rig.restart_all()
                    if not rig.wait_permitted(90.0):
                        raise RuntimeError(f"no permit before fault {k + 1}\n" + rig.logs())
                result = rig.fault(name, kind)
                results.append(result)
                if math.isfinite(result.relay_open):
                    delays.append(result.relay_open)
                else:
                    missed += 1
                rig.recover(name, kind)
        finally:
            rig.close()
    bound = 1e3 * (max(params.deadline, params.input_timeout) + params.deadline / 10.0)
    gaps = [g for _, g, _ in rig.seen.permit_gaps if math.isfinite(g)]
    queries = [q for _, _, q in rig.seen.permit_gaps if math.isfinite(q)]
    slow = [f"{'none in 2 s' if math.isnan(r.relay_open) else f'{1e3 * r.relay_open:.0f}'}"
            f" {r.signal_name} {r.node}" for r in results if not r.relay_open < 0.5]
    note = (f"{len(delays)} faults (SIGKILL and SIGSTOP of {', '.join(NODES)} in turn), "
            f"{bag}, signal to the relay rule's opening; QoS bound {bound:.0f} ms, "
            f"requirement < 500 ms; {missed} without an opening within 2 s; every process "
            f"started again {rig.full_restarts} time(s) (no permit {RESTART_WAIT:.0f} s "
            "after a recovery); permit_node's longest evaluation gap "
            f"{1e3 * max(gaps, default=math.nan):.0f} ms, longest graph query "
            f"{1e3 * max(queries, default=math.nan):.0f} ms (its status); "
            f"faults not within 500 ms: {', '.join(slow) or 'none'}")
    return [("permit_drop_after_kill_ms_max", 1e3 * max(delays, default=math.nan), "ms",
             note),
            ("permit_drop_after_kill_ms_p50", percentile_ms(delays, 50), "ms", ""),
            ("permit_drop_after_kill_ms_p99", percentile_ms(delays, 99), "ms", "")]
