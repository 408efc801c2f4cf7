# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The pre-warning and the alarm events.

* A wheel falling below alarm.warn_fraction x the nominal wheel load
  (MachineParams.nominal_wheel_load, a quarter of the machine's weight) gets a WARN
  status, published at once, before it reaches the alarm limit; and a "pre-warning" log
  line names it.
* Every alarm event (raised, cleared, why, the smallest wheel load and where) is logged
  through the ROS logger, so it goes to /rosout; ``railload record`` records /rosout by
  default, so a recording of bags/paper_cycle holds the raised and the cleared events,
  at the samples where the offline chain (Chain.batch causal) changes the alarm.
"""

from __future__ import annotations

import re

import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from support.bags import bundled_bag  # noqa: E402
from support.failsafe_rig import Suite, flat_with, params_file  # noqa: E402
from support.failsafe_rig import LOADED_SUITE, unique_namespace  # noqa: E402
from railload_ros.nodes.messages import stamp_seconds  # noqa: E402

pytestmark = pytest.mark.ros

WARN, ERROR = DiagnosticStatus.WARN, DiagnosticStatus.ERROR


def test_a_wheel_below_the_warn_fraction_is_warned_before_the_alarm(harness):
    # The synthetic motion with an upward digging force of 40 kN ramped in over 0.3 s
    # from t = 2 s: the right-hand wheels unload gradually until they lift.
    suite = Suite(harness, lift_force=40e3)
    p = suite.params
    warn_level = p.warn_fraction * p.nominal_wheel_load
    suite.until_clear()
    raised_at = None
    while raised_at is None and suite.index < 400:
        suite.send(*suite.next_sample())
        if suite.samples[-1].lift_off:
            raised_at = stamp_seconds(suite.samples[-1].stamp)
    assert raised_at is not None, "the lifting force did not raise the alarm"
    assert "at or below the limit" in suite.samples[-1].reason
    suite.feed(200)                       # the force goes again: the alarm clears
    assert not suite.samples[-1].lift_off
    # Until the log of this second clearing is in (the log lines come over /rosout,
    # behind the samples on a busy machine).
    assert harness.spin_until(lambda: sum(
        line.startswith("lift-off alarm cleared at t = ")
        for line in suite.log_lines("wheel_load_node")) >= 2, timeout=10.0), \
        suite.log_lines("wheel_load_node")

    # The first WARN of a wheel came before the alarm, published at once (the array is
    # stamped with the sample that crossed), with Q between the two levels.
    warned = [(stamp_seconds(array.header.stamp), status) for array in suite.diagnostics
              for status in array.status
              if status.name.startswith(suite.prefix + "wheel ") and status.level == WARN]
    assert warned, "no WARN status of a wheel"
    first_warn, status = warned[0]
    assert first_warn < raised_at
    q = float({kv.key: kv.value for kv in status.values}["Q [N]"])
    assert p.min_wheel_load < q < warn_level
    crossing = next(s for s in suite.samples if s.known and min(s.wheels.q) < warn_level)
    assert first_warn == stamp_seconds(crossing.stamp)

    # The log: the pre-warning, then the alarm raised and cleared with why and min Q.
    lines = suite.log_lines("wheel_load_node")
    events = [line for line in lines if line.startswith(("pre-warning", "LIFT-OFF ALARM",
                                                         "lift-off alarm cleared"))
              and " at t = " in line]   # not the watchdog's, once the input stopped
    kinds = [line.split(" at t = ")[0] for line in events]
    assert kinds[:2] == ["lift-off alarm cleared", "pre-warning"], events
    raised = events[kinds.index("LIFT-OFF ALARM raised")]
    assert re.fullmatch(r"LIFT-OFF ALARM raised at t = [0-9.]+ s: lift-off: wheel [A-D]"
                        r"(, [A-D])* at or below the limit \(min Q = -?[0-9.]+ kN at "
                        r"wheel [A-D]\)", raised), raised
    assert float(raised.split(" at t = ")[1].split(" s")[0]) == pytest.approx(raised_at,
                                                                               abs=1e-3)
    assert kinds.index("pre-warning") < kinds.index("LIFT-OFF ALARM raised")
    assert kinds[-1] == "lift-off alarm cleared"
    assert "of the nominal wheel load" in events[kinds.index("pre-warning")]


@pytest.mark.slow
@pytest.mark.timing   # one lost sample un-primes the rate filter: an alarm the batch lacks
def test_a_recording_of_paper_cycle_holds_the_alarm_events(processes, tmp_path,
                                                          flat_params):
    from railload_ros.analysis.sensor_arrays import load_recording
    from railload_ros.cdr.typestore import typestore
    from railload_ros.bagio.reader import iter_raw
    from railload_ros.core.chain import Chain
    from railload_ros.core.params import params_from_flat

    bag = bundled_bag("paper_cycle")
    flat = flat_with(flat_params, **LOADED_SUITE)
    path = params_file(tmp_path / "params.yaml", flat)
    namespace = unique_namespace()   # other suites on the machine may share the domain
    ros = ["--ros-args", "--params-file", str(path), "-r", f"__ns:={namespace}"]
    nodes = [processes.start(name, *ros)
             for name in ("ingest_node", "dynamics_node", "wheel_load_node")]
    out = tmp_path / "recorded"
    recorder = processes.start("railload", "record", str(out), "--namespace", namespace,
                               label="record")
    assert processes.wait_for_line("record", "every output topic has a publisher",
                                   timeout=60.0), processes.summary()
    # At twice the recorded speed, as test_monitor: the alarm works on header stamps.
    player = processes.start("bag_replay", *ros, "-p", f"bag_path:={bag}", "-p", "rate:=2.0",
                             "-p", "min_subscribers:=2", "-p", "wait_for_subscribers:=30.0")
    player.wait(timeout=120.0)
    assert player.returncode == 0, processes.summary()
    assert processes.wait_for_line("wheel_load_node", "no input for", timeout=10.0)
    for label, process in zip(("ingest_node", "dynamics_node", "wheel_load_node", "record"),
                              [*nodes, recorder]):
        assert processes.stop(process) == 0, f"{label} did not end on SIGTERM\n" + \
            processes.summary()

    store = typestore()
    logs = [store.deserialize_cdr(m.raw, "rcl_interfaces/msg/Log")
            for m in iter_raw(out, ["/rosout"])]
    events = [log.msg for log in logs
              if log.name == f"{namespace.strip('/')}.wheel_load_node"
              and log.msg.startswith(("LIFT-OFF ALARM raised at", "lift-off alarm cleared"))]
    live = [(msg.startswith("LIFT-OFF"), float(msg.split(" at t = ")[1].split(" s")[0]))
            for msg in events]

    params = params_from_flat(flat)
    stamps, strokes, pressures = load_recording(bag, params)
    batch = Chain(params).batch(stamps, strokes, pressures, causal=True)
    expected = [(bool(batch.lift_off[i]), float(stamps[i])) for i in range(1, len(stamps))
                if batch.lift_off[i] != batch.lift_off[i - 1]]
    assert any(raised for raised, _ in expected), "paper_cycle must raise the alarm"
    assert [raised for raised, _ in live] == [raised for raised, _ in expected], events
    for (_, t_live), (_, t_batch) in zip(live, expected):
        assert t_live == pytest.approx(t_batch, abs=1e-3), processes.log("ingest_node")
    for msg in events:
        assert "min Q = " in msg and (": " in msg)
    raised = [msg for msg in events if msg.startswith("LIFT-OFF")]
    assert all("at or below the limit" in msg or "outside the support" in msg
               for msg in raised), raised
