# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Case 10: a node killed (SIGKILL) mid-cycle and started again while bag_replay plays.

The three nodes run as processes from the install space, bag_replay plays
bags/safe_cycle in a loop (the alarm clears once primed and stays clear), and the test
watches the topics.  Each node in turn is killed with SIGKILL (no clean-up of any kind)
and started again.  Then:

* the alarm is raised while it is gone (ingest_node, dynamics_node: wheel_load_node's
  watchdog, no input; wheel_load_node: its successor starts raised; while it is gone
  no lift_off comes, which a subscriber with the heartbeat QoS notices by a missed
  deadline: test_permit.py, docs/permit.md);
* its outputs resume and the alarm clears again; downstream of a restarted ingest_node the loads
  resume unknown (NaN) until dynamics_node's filter, restarted by the gap in the
  stamps, is primed (what a restarted node publishes in its first few samples may not
  reach a subscriber that has still to discover it: DDS discovery takes its time);
* ``lift_off`` is latched right for a late subscriber: one joining after the restart of
  wheel_load_node, before the load is known, gets True; one joining once the alarm has
  cleared gets False.

The parameter file is the bundled one with ingest.input_timeout = 1 s (as in
test/nodes/test_suite_e2e.py: on a loaded two-core machine a process can stall for more
than the bundled 0.2 s, and a spurious watchdog alarm would blur what is checked here).
"""

from __future__ import annotations

import math
import os
import signal
import time

import pytest

pytest.importorskip("rclpy")

from geometry_msgs.msg import WrenchStamped  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Bool  # noqa: E402

from support.bags import bundled_bag  # noqa: E402
from support.failsafe_rig import flat_with, params_file, unique_namespace  # noqa: E402
from railload_ros.nodes.qos import latched_qos, output_qos  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.timing]

NODES = ("ingest_node", "dynamics_node", "wheel_load_node")
#: The causal window of the bundled parameters at 100 Hz [samples].
WINDOW = 9
#: The output each node is recognised by, and whether a message of it is known.
OUTPUTS = {
    "ingest_node": (JointState, "joint_states",
                    lambda m: all(math.isfinite(v) for v in m.velocity)),
    "dynamics_node": (WrenchStamped, "load/total", lambda m: math.isfinite(m.wrench.force.z)),
    "wheel_load_node": (WrenchStamped, "wheel/a/load",
                        lambda m: math.isfinite(m.wrench.force.z)),
}


class Watch:
    """Timestamped lift_off values and node outputs, received in the test process."""

    def __init__(self, harness, namespace: str):
        self.harness = harness
        self.namespace = namespace
        self.alarm: list[tuple[float, bool]] = []
        self.lift_off_subscriber(self.alarm)
        self.outputs = {}
        for node, (kind, topic, _) in OUTPUTS.items():
            received: list = []
            harness.driver.create_subscription(
                kind, f"{namespace}/{topic}",
                lambda m, r=received: r.append((time.monotonic(), m)), output_qos(1000))
            self.outputs[node] = received

    def lift_off_subscriber(self, into: list):
        return self.harness.driver.create_subscription(
            Bool, f"{self.namespace}/lift_off",
            lambda m: into.append((time.monotonic(), m.data)), latched_qos())

    def alarm_after(self, t: float) -> list[bool]:
        """The values received after ``t``, each change once (lift_off repeats its value
        with every sample and at the heartbeat rate)."""
        changes: list[bool] = []
        for at, value in self.alarm:
            if at > t and (not changes or changes[-1] != value):
                changes.append(value)
        return changes

    def wait(self, predicate, timeout: float, what: str, processes) -> None:
        assert self.harness.spin_until(predicate, timeout=timeout), \
            f"{what}\n{processes.summary()}"


def test_case10_a_node_killed_and_restarted_mid_cycle(processes, harness, tmp_path,
                                                      flat_params):
    bag = bundled_bag("safe_cycle")
    path = params_file(tmp_path / "params.yaml", flat_with(flat_params,
                                                           ingest__input_timeout=1.0))
    namespace = unique_namespace()   # other suites on the machine may share the domain
    ros = ["--ros-args", "--params-file", str(path), "-r", f"__ns:={namespace}"]
    running = {node: processes.start(node, *ros) for node in NODES}
    watch = Watch(harness, namespace)
    replay_args = (*ros, "-p", f"bag_path:={bag}", "-p", "loop:=true",
                   "-p", "wait_for_subscribers:=30.0")
    running["bag_replay"] = processes.start("bag_replay", *replay_args)
    watch.wait(lambda: watch.alarm[-1:] and watch.alarm[-1][1] is False, 60.0,
               "the alarm never cleared", processes)

    for number, node in enumerate(NODES):
        kind, topic, is_known = OUTPUTS[node]
        killed = time.monotonic()
        os.killpg(running[node].pid, signal.SIGKILL)
        running[node].wait(timeout=10)
        assert running[node].returncode == -signal.SIGKILL
        # Gone: its outputs stop, and the alarm is raised (the watchdog of
        # wheel_load_node; for wheel_load_node itself, its successor starts raised).
        if node != "wheel_load_node":
            watch.wait(lambda: True in watch.alarm_after(killed), 10.0,
                       f"no alarm after killing {node}", processes)
        harness.spin_for(0.5)
        outputs = watch.outputs[node]
        gone = len(outputs)
        harness.spin_for(0.5)
        assert len(outputs) == gone, f"{node} still publishing after SIGKILL"

        label = f"{node}_{number + 2}"
        restarted = time.monotonic()
        running[node] = processes.start(node, *ros, label=label)
        if node == "wheel_load_node":
            # Its successor's latched value, to a subscriber joining before it knows.
            assert processes.wait_for_line(label, "ready", timeout=30.0), processes.summary()
            early_late: list = []
            watch.lift_off_subscriber(early_late)
            watch.wait(lambda: early_late, 10.0, "no latched lift_off", processes)
            first_known = next((at for at, m in outputs[gone:] if is_known(m)), None)
            if first_known is None or early_late[0][0] < first_known:
                assert early_late[0][1] is True, early_late
        # Its outputs resume (no other process is started again: a restarted node
        # without input fails here), and the alarm clears again, after clear_delay at
        # least.
        watch.wait(lambda: len(outputs) > gone + 50, 30.0, f"{node}'s outputs did not "
                   "resume", processes)
        watch.wait(lambda: watch.alarm_after(restarted)[-1:] == [False], 30.0,
                   f"the alarm did not clear after restarting {node}", processes)
        changes = watch.alarm_after(killed)
        assert changes[-1] is False, changes
        if node == "wheel_load_node":
            # The successor starts raised; a subscriber that knew the old publisher may
            # discover the new one only after it has cleared (transient local keeps the
            # latest value only), so its own log tells: it cleared a raised alarm.
            assert "lift-off alarm cleared" in processes.log(label), processes.summary()
        else:
            assert True in changes, changes
        if node == "ingest_node":
            # Downstream, where no subscription had to match anew: dynamics_node's
            # filter restarted on the gap in the stamps, so the loads resume unknown
            # and stay so until it is primed.
            # (Received after the restart: what dynamics_node computed before the kill
            # has arrived by then, a second after its input stopped.)
            loads = [m for at, m in watch.outputs["dynamics_node"] if at > restarted]
            known = [OUTPUTS["dynamics_node"][2](m) for m in loads]
            assert known[0] is False, "the loads were known at once after the restart"
            first = known.index(True)
            assert all(known[first:]), "unknown again once primed"
            assert first >= WINDOW - 1, first
        # A subscriber joining now gets the latched value: the alarm is clear.
        late: list = []
        watch.lift_off_subscriber(late)
        watch.wait(lambda: late, 10.0, "no latched lift_off for a late subscriber",
                   processes)
        assert late[0][1] is watch.alarm[-1][1] is False, (late, watch.alarm[-3:])

    for node in NODES:
        assert running[node].poll() is None, processes.summary()
