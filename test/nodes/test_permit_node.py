# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""permit_node in-process beside wheel_load_node: false at start, true on a fresh clear
lift_off, false when the samples stop (stale stamp, then the watchdog), and a plain
subscriber of ``motion_permit`` with the documented QoS reads it.

The process faults (SIGKILL, SIGSTOP) are test/failsafe/test_permit.py.
"""

from __future__ import annotations

import math
import time

import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import WrenchStamped  # noqa: E402
from std_msgs.msg import Bool  # noqa: E402

from railload_ros.core.names import TRACK_FRAME  # noqa: E402
from railload_ros.nodes.heartbeat import heartbeat_qos  # noqa: E402
from railload_ros.nodes.messages import seconds_stamp, wrench_msg  # noqa: E402
from railload_ros.nodes.permit_node import PermitNode  # noqa: E402
from railload_ros.nodes.wheel_load import WheelLoadNode  # noqa: E402

pytestmark = pytest.mark.ros

DT = 1.0 / 64.0


def test_the_permit_follows_a_fresh_clear_lift_off_only(harness, params):
    wheels = harness.add(WheelLoadNode(context=harness.context))
    permit = harness.add(PermitNode(context=harness.context))
    values: list = []
    harness.driver.create_subscription(Bool, "motion_permit",
                                       lambda m: values.append((time.monotonic(), m.data)),
                                       heartbeat_qos(params))
    statuses: list = []
    harness.driver.create_subscription(
        DiagnosticArray, "/diagnostics",
        lambda a: statuses.extend(s for s in a.status if s.name.endswith("permit_node")), 10)
    total = harness.publisher(WrenchStamped, "load/total")
    static = harness.publisher(WrenchStamped, "load/static")
    assert harness.spin_until(lambda: values and permit.rule.seen.publishers)
    assert values[0][1] is False                       # its own start: not permitted

    weight = params.total_mass * 9.81
    load = ((0.0, 0.0, -weight), (0.0, 0.0, 0.0))
    t = 100.0
    for _ in range(math.ceil(params.clear_delay / DT) + 5):
        t += DT
        stamp = seconds_stamp(t)
        total.publish(wrench_msg(stamp, TRACK_FRAME, *load))
        static.publish(wrench_msg(stamp, TRACK_FRAME, *load))
        harness.spin_for(DT)
    assert harness.spin_until(lambda: values[-1][1] is True, timeout=2.0), permit.reason
    assert not wheels.alarm.raised
    given = next(at for at, value in values if value)

    # The samples stop: the stamp stops advancing, then the watchdog raises lift_off.
    stopped = time.monotonic()
    assert harness.spin_until(lambda: values[-1][1] is False, timeout=2.0)
    dropped = next(at for at, value in values if at > given and not value)
    print(f"permit dropped {1e3 * (dropped - stopped):.0f} ms after the last sample "
          f"(ingest.input_timeout {params.input_timeout:g} s): {permit.reason}")
    assert "stale stamp" in permit.reason or "alarm raised" in permit.reason
    # It keeps coming (the heartbeat), false, and the status says why.
    count = len(values)
    harness.spin_for(0.5)
    assert len(values) >= count + 3 and not any(v for _, v in values[count:])
    permit.publish_diagnostics()
    assert harness.spin_until(lambda: statuses and statuses[-1].level == DiagnosticStatus.WARN)
    assert statuses[-1].hardware_id == params.machine_id
