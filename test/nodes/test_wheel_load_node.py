# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""wheel_load_node in-process: equilibrium of the wheel forces, the alarm, diagnostics."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import WrenchStamped  # noqa: E402
from std_msgs.msg import Bool  # noqa: E402

from railload_ros.core.names import TRACK_FRAME, WHEELS, wheel_frame  # noqa: E402
from railload_ros.nodes.messages import seconds_stamp, wrench_msg  # noqa: E402
from railload_ros.nodes.qos import latched_qos  # noqa: E402
from railload_ros.nodes.wheel_load import WheelLoadNode  # noqa: E402

pytestmark = pytest.mark.ros

G = 9.81
#: Sample period of the fed loads: a binary fraction, so that stamp differences are exact.
DT = 1.0 / 64.0


def load_at(params, fraction_of_weight: float, cop_x: float, cop_y: float,
            lateral: float = 0.0):
    """Force and moment about O of a vertical load with its centre of pressure at
    (cop_x, cop_y), plus a lateral force ``lateral`` at the rail top."""
    q = fraction_of_weight * params.total_mass * G
    return (0.0, lateral, -q), (-cop_y * q, cop_x * q, 0.0)


class Rig:
    def __init__(self, harness, **kwargs):
        self.harness = harness
        self.node = harness.add(WheelLoadNode(context=harness.context, **kwargs))
        self.loads = [harness.collect(WrenchStamped, f"wheel/{w}/load") for w in WHEELS]
        self.statics = [harness.collect(WrenchStamped, f"wheel/{w}/static_load")
                        for w in WHEELS]
        self.diagnostics = harness.collect(DiagnosticArray, "/diagnostics")
        self.total = harness.publisher(WrenchStamped, "load/total")
        self.static = harness.publisher(WrenchStamped, "load/static")
        # Every output matched before the first message (a busy machine takes its time to
        # discover; the static loads are read too).
        assert harness.spin_until(lambda: all(
            p.get_subscription_count() > 0
            for p in (*self.node.load_publishers, *self.node.static_publishers)),
            timeout=30.0)
        self.t = 100.0

    def lift_off_listener(self, every: list | None = None):
        """A late-joining latched subscriber: the list of the lift_off values it gets, each
        change once (the node repeats the value with every sample and at the heartbeat
        rate); ``every`` gets (monotonic time, value) of every message."""
        values = []

        def on_lift_off(msg):
            if every is not None:
                every.append((time.monotonic(), msg.data))
            if not values or values[-1] != msg.data:
                values.append(msg.data)

        self.harness.driver.create_subscription(Bool, "lift_off", on_lift_off, latched_qos())
        return values

    def send(self, force, moment, static=None, *, dt=DT, static_first=False):
        self.t += dt
        stamp = seconds_stamp(self.t)
        static_force, static_moment = static or (force, moment)
        total = wrench_msg(stamp, TRACK_FRAME, force, moment)
        still = wrench_msg(stamp, TRACK_FRAME, static_force, static_moment)
        for publisher, msg in ((self.static, still), (self.total, total)) if static_first \
                else ((self.total, total), (self.static, still)):
            publisher.publish(msg)
        self.harness.spin_for(0.002)
        return stamp

    def wait(self, count):
        """Until every wheel's load and static load topic has ``count`` messages."""
        assert self.harness.spin_until(lambda: all(
            len(received) >= count for received in (*self.loads, *self.statics)))


def test_the_wheel_forces_are_statically_equivalent_to_the_load(harness, params):
    rig = Rig(harness)
    half_l, half_h = params.wheelbase / 2.0, params.gauge / 2.0
    positions = {"a": (-half_l, half_h), "b": (-half_l, -half_h),
                 "c": (half_l, half_h), "d": (half_l, -half_h)}
    rng = np.random.default_rng(7)
    cases = []
    for _ in range(20):
        # Inside the diamond |xi| + |eta| < 1: all four wheels down.
        xi, eta = rng.uniform(-0.45, 0.45, 2)
        force, moment = load_at(params, rng.uniform(0.7, 1.3), xi * half_l, eta * half_h,
                                lateral=rng.uniform(-8e3, 8e3))
        force = (rng.uniform(-5e3, 5e3), force[1], force[2])
        moment = (moment[0], moment[1], rng.uniform(-4e3, 4e3))
        cases.append((rig.send(force, moment, static_first=bool(rng.integers(2))),
                      force, moment))
    rig.wait(len(cases))
    for i, (stamp, force, moment) in enumerate(cases):
        total_f = np.zeros(3)
        total_m = np.zeros(3)
        for k, wheel in enumerate(WHEELS):
            msg = rig.loads[k][i]
            assert msg.header.stamp == stamp
            assert msg.header.frame_id == wheel_frame(wheel)
            f = np.array([msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z])
            assert (msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z) == (0, 0, 0)
            assert -f[2] > params.min_wheel_load  # Q = -force.z, pressing
            x, y = positions[wheel]
            total_f += f
            total_m += np.cross([x, y, 0.0], f)
            assert rig.statics[k][i].header.stamp == stamp
        assert total_f == pytest.approx(force, abs=1e-6)
        assert total_m == pytest.approx(moment, abs=1e-6)


def test_the_alarm_starts_raised_clears_after_the_delay_and_fires_at_once(harness, params):
    rig = Rig(harness)
    samples = []
    rig.node.sample_listeners.append(samples.append)  # as an in-process monitor would
    early = rig.lift_off_listener()
    assert harness.spin_until(lambda: early == [True])  # latched: raised at start
    steady = load_at(params, 1.0, 0.0, 0.0)
    steps = math.ceil(params.clear_delay / DT)
    for _ in range(steps):
        rig.send(*steady)
    rig.wait(steps)
    harness.spin_for(0.05)
    assert rig.node.alarm.raised and early == [True]
    rig.send(*steady)  # clear_delay after the first good sample
    assert harness.spin_until(lambda: early == [True, False])
    diagnostics_before = len(rig.diagnostics)

    # The centre of pressure far to the front left: wheel B (rear right) lifts.
    lifting = load_at(params, 1.0, 0.6 * params.wheelbase / 2, 0.6 * params.gauge / 2)
    stamp = rig.send(*lifting)
    assert harness.spin_until(lambda: early == [True, False, True])
    assert "wheel B" in rig.node.alarm_reason
    assert samples[-1].stamp == stamp and samples[-1].lift_off
    assert samples[-1].wheels.q[1] <= params.min_wheel_load
    assert [s.lift_off for s in samples[:steps]] == [True] * steps
    assert samples[steps].lift_off is False
    # Diagnostics at once on the change, stamped with the sample that raised the alarm.
    assert harness.spin_until(lambda: any(a.header.stamp == stamp
                                          for a in rig.diagnostics[diagnostics_before:]))
    array = next(a for a in rig.diagnostics if a.header.stamp == stamp)
    levels = {s.name: s.level for s in array.status}
    assert levels["railload: wheel B"] == DiagnosticStatus.ERROR
    assert levels["railload: wheel C"] == DiagnosticStatus.OK
    assert levels["railload: wheel_load_node"] == DiagnosticStatus.ERROR
    values = {kv.key: kv.value for kv in array.status[1].values}
    assert float(values["Q [N]"]) <= params.min_wheel_load

    late = rig.lift_off_listener()  # a subscriber joining now gets the latest value
    assert harness.spin_until(lambda: late == [True])


def test_unknown_load_raises_the_alarm_and_the_watchdog_when_input_stops(harness, params):
    rig = Rig(harness)
    states = rig.lift_off_listener()
    steady = load_at(params, 1.0, 0.0, 0.0)
    for _ in range(math.ceil(params.clear_delay / DT) + 2):
        rig.send(*steady)
    assert harness.spin_until(lambda: states[-1:] == [False])
    # A NaN load (invalid input, filter not primed) is unknown: alarm, NaN wheel loads.
    rig.send((math.nan,) * 3, (math.nan,) * 3)
    assert harness.spin_until(lambda: states[-1:] == [True])
    # Each wheel topic is its own stream: wait for the sample on every one.
    assert harness.spin_until(lambda: all(math.isnan(rig.loads[k][-1].wrench.force.z)
                                          for k in range(4)))
    assert rig.node.alarm_reason.startswith("load unknown")
    for _ in range(math.ceil(params.clear_delay / DT) + 2):
        rig.send(*steady)
    assert harness.spin_until(lambda: states[-1:] == [False])
    # No input for ingest.input_timeout: the watchdog raises the alarm, STALE statuses.
    count = len(rig.diagnostics)
    assert harness.spin_until(lambda: states[-1:] == [True],
                              timeout=params.input_timeout + 1.0)
    assert "no input" in rig.node.alarm_reason
    # The next statuses are STALE (one published before the watchdog fired may still
    # arrive after it on a busy machine: the check waits for the STALE one).
    assert harness.spin_until(
        lambda: len(rig.diagnostics) > count
        and {s.level for s in rig.diagnostics[-1].status} == {DiagnosticStatus.STALE}), [
            {s.level for s in array.status} for array in rig.diagnostics[count:]]


def test_diagnostics_levels_follow_the_wheel_loads(harness, params):
    rig = Rig(harness)
    warn = params.warn_fraction * params.nominal_wheel_load
    # Lean to the left (y_p > 0) so that the right wheels B and D carry less than
    # the WARN level but more than the limit.
    half_h = params.gauge / 2.0
    q_total = params.total_mass * G
    eta = 1.0 - 2.0 * (0.5 * (warn + params.min_wheel_load)) / (q_total / 2.0)
    force, moment = load_at(params, 1.0, 0.0, eta * half_h)
    for _ in range(5):
        rig.send(force, moment)
    rig.wait(5)
    array = rig.node.diagnostic_array()
    levels = {s.name: s.level for s in array.status}
    assert levels["railload: wheel A"] == DiagnosticStatus.OK
    assert levels["railload: wheel B"] == DiagnosticStatus.WARN
    assert levels["railload: wheel C"] == DiagnosticStatus.OK
    assert levels["railload: wheel D"] == DiagnosticStatus.WARN
    node_status = array.status[-1]
    keys = {kv.key for kv in node_status.values}
    assert {"input age [s]", "message rate [Hz]", "alarm", "reason"} <= keys
    wheel_keys = {kv.key for kv in array.status[0].values}
    assert {"Q [N]", "Y [N]", "Y/Q", "dQ/Q", "stability margin [m]"} <= wheel_keys


def test_statuses_name_the_namespace(harness):
    node = harness.add(WheelLoadNode(context=harness.context, namespace="/excavator_7"))
    names = [s.name for s in node.diagnostic_array().status]
    assert names[0] == "railload /excavator_7: wheel A"
    assert names[-1] == "railload /excavator_7: wheel_load_node"
    assert node.load_publishers[0].topic_name == "/excavator_7/wheel/a/load"
    assert node.lift_off_publisher.topic_name == "/excavator_7/lift_off"
    assert node.diagnostics_publisher.topic_name == "/diagnostics"


def test_lift_off_comes_with_every_sample_and_at_the_heartbeat_rate(harness, params):
    rig = Rig(harness)
    every: list = []
    rig.lift_off_listener(every)
    assert harness.spin_until(lambda: every)
    steady = load_at(params, 1.0, 0.0, 0.0)
    before = rig.node.lift_off.count
    for _ in range(30):
        rig.send(*steady)
    rig.wait(30)
    # One per sample at least (the heartbeat may add some while the test paused).
    assert rig.node.lift_off.count - before >= 30
    # Input stops: the value still comes, at least once per heartbeat period.
    harness.spin_for(0.1)
    start = len(every)
    harness.spin_for(1.0)
    beats = [t for t, _ in every[start:]]
    period = 1.0 / params.heartbeat_rate
    assert len(beats) >= 5, beats
    assert max(np.diff(beats)) <= params.deadline, np.diff(beats)
    # Received on the harness's spin steps (0.05 s), a 0.1 s beat shows as 0.10 or 0.15 s;
    # the median must lie within a deadline (two periods), as every gap above.
    assert period / 2 <= float(np.median(np.diff(beats))) <= params.deadline


def test_alarm_state_holds_the_numbers_behind_the_alarm(harness, params):
    from railload_msgs.msg import AlarmState

    from railload_ros.core.alarm import Reason

    rig = Rig(harness)
    states = harness.collect(AlarmState, "alarm/state")
    half_l, half_h = params.wheelbase / 2.0, params.gauge / 2.0
    stamps = [rig.send(*load_at(params, 1.0, 0.0, 0.0))]
    # Centre of pressure to the front left, inside the diamond: all four wheels down,
    # Q_k = Q/4 (1 + xi_k xi + eta_k eta) (paper eq. 13-14), wheel B the least loaded.
    xi, eta = 0.3, 0.4
    stamps.append(rig.send(*load_at(params, 1.0, xi * half_l, eta * half_h)))
    assert harness.spin_until(lambda: len(states) >= 2)
    first, second = states[-2], states[-1]
    assert second.header.stamp == stamps[1] and second.header.frame_id == TRACK_FRAME
    quarter = params.total_mass * G / 4.0
    q = [quarter * (1 + sx * xi + sy * eta) for sx, sy in
         ((-1, 1), (-1, -1), (1, 1), (1, -1))]
    assert second.wheel_at_risk == AlarmState.WHEEL_B
    assert second.min_q == pytest.approx(q[1], rel=1e-9)
    span = params.nominal_wheel_load - params.min_wheel_load
    for k in range(4):
        expected = max(0.0, (params.nominal_wheel_load - q[k]) / span)
        assert second.wheel_utilisation[k] == pytest.approx(expected, abs=1e-9)
    assert second.utilisation == pytest.approx(max(second.wheel_utilisation))
    # The centre of pressure (0.3 L/2, 0.4 H/2): nearest edge the left rail.
    assert second.stability_margin == pytest.approx(
        min(half_l * (1 - xi), half_h * (1 - eta)), rel=1e-9)
    # Raised at start (clear delay not yet over): recovering, not clear.
    assert second.reason == AlarmState.REASON_RECOVERING == int(Reason.RECOVERING)
    assert second.lift_off and not second.lift_off_forecast
    assert math.isnan(second.time_to_lift_off)           # the trend window not full
    assert first.utilisation == pytest.approx(0.0, abs=1e-9)


def test_the_reason_constants_are_the_cores_reasons():
    from railload_msgs.msg import AlarmState

    from railload_ros.core.alarm import Reason

    constants = {name[len("REASON_"):]: getattr(AlarmState, name)
                 for name in dir(AlarmState) if name.startswith("REASON_")}
    assert constants == {("LOAD_UNKNOWN" if r is Reason.UNKNOWN else r.name): int(r)
                         for r in Reason}


def test_wheel_loads_hold_the_four_wheels_of_a_sample(harness, params):
    from railload_msgs.msg import WheelLoads

    rig = Rig(harness)
    together = harness.collect(WheelLoads, "wheel/loads")
    single = {wheel: harness.collect(WrenchStamped, f"wheel/{wheel}/load") for wheel in WHEELS}
    xi, eta = 0.3, 0.4
    half_l, half_h = params.wheelbase / 2.0, params.gauge / 2.0
    stamp = rig.send(*load_at(params, 1.0, xi * half_l, eta * half_h))
    assert harness.spin_until(lambda: together and all(single.values()))
    loads = together[-1]
    assert loads.known and loads.header.stamp == stamp
    assert loads.header.frame_id == TRACK_FRAME
    for k, wheel in enumerate(WHEELS):
        force = single[wheel][-1].wrench.force
        # The same sample as the per-wheel topic, and Q = -fz.
        assert (loads.force[k].x, loads.force[k].y, loads.force[k].z) == pytest.approx(
            (force.x, force.y, force.z), rel=1e-12, abs=1e-9)
        assert loads.q[k] == pytest.approx(-force.z, rel=1e-12)
    # The four vertical loads carry the machine's weight (no vertical digging load).
    assert sum(loads.q) == pytest.approx(params.total_mass * G, rel=1e-9)
