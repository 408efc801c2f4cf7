# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""logbook_node in this process, fed by the harness's driver: what it writes for an alarm
episode, a permit change, a fault and a weighed cycle, the weighing's services, and a
logbook that cannot be written (SQLite's max_page_count: SQLITE_FULL, as a full disk)."""

from __future__ import annotations

import math

import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue  # noqa: E402
from geometry_msgs.msg import InertiaStamped  # noqa: E402
from railload_msgs.msg import AlarmState  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Bool  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from railload_ros.logbook.store import read_records, verify  # noqa: E402
from railload_ros.nodes.alarm_state import STATE_NAMES, state_message  # noqa: E402
from railload_ros.nodes.qos import latched_qos  # noqa: E402

pytestmark = pytest.mark.ros

T0 = 1_800_000_000.0


def _node(harness, folder, **extra):
    from railload_ros.nodes.logbook_node import LogbookNode

    overrides = [Parameter("folder", value=str(folder)),
                 *(Parameter(k.replace("__", "."), value=v) for k, v in extra.items())]
    return harness.add(LogbookNode(context=harness.context, parameter_overrides=overrides))


def _state(stamp, lift_off, q, wheel=2, reason=None, margin=0.4):
    values = dict.fromkeys(STATE_NAMES, 0.0)
    values.update(reason=float(reason if reason is not None else (2 if lift_off else 0)),
                  wheel_at_risk=float(wheel), min_q=q, stability_margin=margin,
                  utilisation=(37e3 - q) / 35e3, time_to_lift_off=math.inf,
                  lift_off=1.0 if lift_off else 0.0)
    msg = state_message(values)
    msg.header.stamp.sec = int(stamp)
    msg.header.stamp.nanosec = int(round((stamp - int(stamp)) * 1e9))
    return msg


def _records(folder, kind=None):
    return [r for r in read_records([folder]) if kind is None or r.kind == kind]


def test_an_alarm_episode_is_one_start_and_one_end_with_its_extremes(harness, tmp_path):
    _node(harness, tmp_path)
    pub = harness.publisher(AlarmState, "alarm/state")
    # clear, then raised for 1 s with the smallest Q at t0+1.4 on wheel D, then clear
    qs = [30e3, 20e3, 1.5e3, -0.8e3, 0.5e3, 1.9e3, 25e3]
    raised = [False, False, True, True, True, True, False]
    wheels = [2, 2, 2, 3, 3, 2, 2]
    stamps = [T0 + 0.2 * k for k in range(len(qs))]
    for stamp, q, up, wheel in zip(stamps, qs, raised, wheels):
        pub.publish(_state(stamp, up, q, wheel=wheel, margin=0.3 - q / 1e5))
    assert harness.spin_until(lambda: len(_records(tmp_path, "alarm_end")) == 1)
    (start,), (end,) = _records(tmp_path, "alarm_start"), _records(tmp_path, "alarm_end")
    assert start.stamp == pytest.approx(stamps[2], abs=1e-6)
    assert start.data["wheel"] == "C" and start.data["reason"] == "lift_off"
    assert start.data["q"] == pytest.approx(1.5e3)
    assert end.data["start"] == pytest.approx(stamps[2], abs=1e-6)
    assert end.data["end"] == pytest.approx(stamps[6], abs=1e-6)
    assert end.data["duration"] == pytest.approx(stamps[6] - stamps[2], abs=1e-6)
    assert end.data["wheel"] == "D" and end.data["min_q"] == pytest.approx(-0.8e3)
    assert end.data["max_utilisation"] == pytest.approx((37e3 + 0.8e3) / 35e3)
    assert end.data["min_margin"] == pytest.approx(0.3 - 1.9e3 / 1e5)
    assert verify(tmp_path).ok


def test_a_state_of_unknown_load_opens_an_episode(harness, tmp_path):
    """The load unknown (NaN loads, reason LOAD_UNKNOWN, the alarm raised) is an alarm
    episode like a lift-off: the logbook never takes "unknown" for safe."""
    _node(harness, tmp_path)
    pub = harness.publisher(AlarmState, "alarm/state")
    pub.publish(_state(T0, True, math.nan, wheel=-1, reason=AlarmState.REASON_LOAD_UNKNOWN,
                       margin=math.nan))
    assert harness.spin_until(lambda: len(_records(tmp_path, "alarm_start")) == 1)


def _permit_status(prefix, permitted, reason, stamp=T0):
    array = DiagnosticArray()
    array.header.stamp.sec = int(stamp)
    array.status = [DiagnosticStatus(
        name=f"{prefix}: permit_node", level=DiagnosticStatus.OK if permitted else
        DiagnosticStatus.WARN, message=("permitted: " if permitted else "NOT PERMITTED: ")
        + reason, hardware_id="excavator_17t",
        values=[KeyValue(key="motion_permit", value="true" if permitted else "false")])]
    return array


def test_a_permit_change_is_written_with_permit_nodes_reason(harness, tmp_path):
    _node(harness, tmp_path)
    permit = harness.publisher(Bool, "motion_permit", latched_qos())
    diagnostics = harness.publisher(DiagnosticArray, "/diagnostics")
    permit.publish(Bool(data=True))
    harness.spin_for(0.05)
    diagnostics.publish(_permit_status("railload", True, "lift_off false and fresh"))
    assert harness.spin_until(lambda: len(_records(tmp_path, "permit")) == 1)
    permit.publish(Bool(data=False))     # no status follows: written without a reason
    assert harness.spin_until(lambda: len(_records(tmp_path, "permit")) == 2, timeout=3.0)
    first, second = _records(tmp_path, "permit")
    assert first.data == {"permitted": True, "reason": "lift_off false and fresh"}
    assert second.data["permitted"] is False and "no status" in second.data["reason"]


def test_faults_of_this_machine_are_written_and_cleared_and_others_ignored(harness,
                                                                          tmp_path):
    _node(harness, tmp_path, lost_after=0.5)
    diagnostics = harness.publisher(DiagnosticArray, "/diagnostics")

    def status(name, level, message):
        array = DiagnosticArray()
        array.status = [DiagnosticStatus(name=name, level=level, message=message,
                                         hardware_id="excavator_17t")]
        return array

    diagnostics.publish(status("railload: ingest_node", DiagnosticStatus.OK, "ok"))
    diagnostics.publish(status("railload /other_machine: ingest_node",
                               DiagnosticStatus.ERROR, "not ours"))
    diagnostics.publish(status("railload: ingest_node", DiagnosticStatus.ERROR,
                               "no strokes for 0.3 s"))
    diagnostics.publish(status("railload: ingest_node", DiagnosticStatus.OK, "ok"))
    # then silence: after lost_after the node counts as lost
    assert harness.spin_until(lambda: len(_records(tmp_path, "fault")) == 2, timeout=3.0)
    faults = _records(tmp_path, "fault")
    assert [f.data["status"] for f in faults] == ["railload: ingest_node"] * 2
    assert faults[0].data["message"] == "no strokes for 0.3 s"
    assert faults[1].data["level"] == "LOST"
    assert [c.data["level"] for c in _records(tmp_path, "fault_cleared")] == ["OK"]


def _payload(stamp, kg):
    msg = InertiaStamped()
    msg.inertia.m = kg
    return msg


def _call(harness, name):
    client = harness.driver.create_client(Trigger, name)
    assert client.wait_for_service(timeout_sec=5.0)
    future = client.call_async(Trigger.Request())
    assert harness.spin_until(future.done)
    return future.result()


def test_weighing_counts_cycles_takes_the_tare_and_resets_the_shift(harness, tmp_path):
    _node(harness, tmp_path)
    totals = harness.collect(JointState, "weighing/totals")
    pub = harness.publisher(InertiaStamped, "payload")
    pub.publish(_payload(T0, 40.0))
    assert harness.spin_until(lambda: len(totals) == 1)
    assert _call(harness, "weighing/tare").success
    # two cycles of 900 and 450 kg net (the readings ramp up and down around them)
    readings = [40, 300, 900, 940, 940, 940, 940, 500, 60, 40,
                40, 490, 490, 490, 200, 40]
    for k, kg in enumerate(readings):
        pub.publish(_payload(T0 + 0.1 * (k + 1), float(kg)))
    assert harness.spin_until(lambda: len(totals) == len(readings) + 1)
    cycles = _records(tmp_path, "cycle")
    assert [c.data["payload"] for c in cycles] == [pytest.approx(900.0),
                                                   pytest.approx(450.0)]
    last = dict(zip(totals[-1].name, totals[-1].position))
    assert last == {"bucket": pytest.approx(0.0), "tare": pytest.approx(40.0),
                    "last_cycle": pytest.approx(450.0), "shift_total": pytest.approx(1350.0),
                    "shift_cycles": 2.0}
    reply = _call(harness, "weighing/reset_shift")
    assert reply.success and "1350 kg in 2 cycles" in reply.message
    (reset,) = _records(tmp_path, "shift_reset")
    assert reset.data["shift_total"] == pytest.approx(0.0)
    assert verify(tmp_path).ok


def test_a_restarted_node_goes_on_with_the_shift_it_recorded(harness, tmp_path):
    node = _node(harness, tmp_path)
    node.weighing.restore(1234.0, 3, 12.0)
    node._write(node._weighing_event(node.weighing.reset_shift(T0)))   # noqa: SLF001
    node.weighing.restore(0.0, 0, 12.0)
    for kg in (500.0, 500.0, 20.0):
        node._write_all(node.weighing.update(T0 + 1, kg))   # noqa: SLF001
    again = _node(harness, tmp_path)
    assert (again.weighing.shift_total, again.weighing.shift_cycles,
            again.weighing.tare) == (pytest.approx(488.0), 1, pytest.approx(12.0))


def test_a_full_logbook_is_a_diagnosed_error_and_the_node_goes_on(harness, tmp_path):
    node = _node(harness, tmp_path, max_page_count=4)
    statuses = []
    harness.driver.create_subscription(
        DiagnosticArray, "/diagnostics",
        lambda a: statuses.extend(s for s in a.status if s.name.endswith("logbook_node")),
        10)
    pub = harness.publisher(AlarmState, "alarm/state")
    for k in range(200):
        pub.publish(_state(T0 + 0.01 * k, k % 2 == 1, 1e3 if k % 2 else 30e3))
    assert harness.spin_until(lambda: any(s.level == DiagnosticStatus.ERROR
                                          for s in statuses), timeout=5.0)
    error = next(s for s in statuses if s.level == DiagnosticStatus.ERROR)
    assert "cannot write the logbook" in error.message and "full" in error.message
    assert harness.spin_until(lambda: node.lost > 0 and node.written > 0)
    values = {kv.key: kv.value for kv in error.values}
    assert int(values["records lost"]) >= 1
    assert verify(tmp_path).ok    # what it could write is intact
