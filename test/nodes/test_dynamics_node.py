# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""dynamics_node in-process: loads from joint_states, causal rates, unknown as NaN."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("rclpy")

from geometry_msgs.msg import WrenchStamped  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from railload_ros.core.stages import Ingest, LoadModel  # noqa: E402
from railload_ros.core.names import JOINT_NAMES, TRACK_FRAME  # noqa: E402
from railload_ros.core.rates import CausalDerivatives, window_samples  # noqa: E402
from railload_ros.core.math_namespace import NUMPY, SCALAR  # noqa: E402
from railload_ros.nodes.dynamics import DynamicsNode  # noqa: E402
from railload_ros.nodes.messages import seconds_stamp  # noqa: E402
from support.synthetic import sensor_samples  # noqa: E402

pytestmark = pytest.mark.ros


def joint_msg(stamp, theta, effort):
    msg = JointState()
    msg.header.stamp = seconds_stamp(stamp)
    msg.name = list(JOINT_NAMES)
    msg.position = [float(v) for v in theta]
    msg.velocity = [math.nan] * 4
    msg.effort = [float(v) for v in effort]
    return msg


@pytest.fixture(scope="module")
def joints(params):
    """0.6 s of the synthetic motion while the 40 kN digging force acts."""
    stamps, strokes, pressures = sensor_samples(params, duration=3.0)
    rows = slice(240, 300)
    theta, torque, _ = Ingest(params).convert(tuple(strokes[rows].T),
                                              tuple(pressures[rows].T), NUMPY)
    return stamps[rows], np.stack(theta, axis=1), np.stack(torque, axis=1)


class Rig:
    def __init__(self, harness):
        self.harness = harness
        self.node = harness.add(DynamicsNode(context=harness.context))
        self.total = harness.collect(WrenchStamped, "load/total")
        self.static = harness.collect(WrenchStamped, "load/static")
        self.digging = harness.collect(WrenchStamped, "digging_force")
        self.joints = harness.publisher(JointState, "joint_states")
        assert harness.spin_until(lambda: all(
            p.get_subscription_count() > 0 for p in (
                self.node.total_publisher, self.node.static_publisher,
                self.node.digging_publisher)))

    def send(self, msg):
        self.joints.publish(msg)
        self.harness.spin_for(0.003)

    def wait(self, count):
        assert self.harness.spin_until(lambda: min(
            len(self.total), len(self.static), len(self.digging)) >= count)
        self.harness.spin_for(0.1)
        assert len(self.total) == len(self.static) == len(self.digging) == count


def vectors(msg):
    f, t = msg.wrench.force, msg.wrench.torque
    return (f.x, f.y, f.z), (t.x, t.y, t.z)


def test_loads_are_the_model_with_causal_rates(harness, params, joints):
    rig = Rig(harness)
    stamps, theta, torque = joints
    for i in range(len(stamps)):
        rig.send(joint_msg(float(stamps[i]), theta[i], torque[i]))
    rig.wait(len(stamps))
    model = LoadModel(params)
    rates = CausalDerivatives(4, window=params.causal_window, max_gap=params.max_gap)
    for i in range(len(stamps)):
        rate, accel, primed = rates.update(float(stamps[i]), tuple(theta[i]))
        total_force, total_moment = vectors(rig.total[i])
        static_force, static_moment = vectors(rig.static[i])
        w_force, w_torque = vectors(rig.digging[i])
        for msg in (rig.total[i], rig.static[i], rig.digging[i]):
            assert msg.header.frame_id == TRACK_FRAME
            assert msg.header.stamp == seconds_stamp(float(stamps[i]))
        assert w_torque == (0.0, 0.0, 0.0)
        if not primed:
            assert all(math.isnan(v) for v in (*total_force, *static_force, *w_force))
            continue
        loads = model.evaluate(tuple(theta[i]), rate, accel, tuple(torque[i]), SCALAR)
        assert total_force == pytest.approx(loads.force, rel=1e-12)
        assert total_moment == pytest.approx(loads.moment, rel=1e-12)
        assert static_force == pytest.approx(loads.static_force, rel=1e-12)
        assert static_moment == pytest.approx(loads.static_moment, rel=1e-12)
        assert w_force == pytest.approx(loads.digging_force, rel=1e-12, abs=1e-9)
        # The physics: the node recovers the 40 kN upward digging force the synthetic
        # pressures were made with (within the causal filter's lag), and the machine of
        # 16 950 kg loads the track statically with its weight less that force.
        assert w_force[2] == pytest.approx(40e3, abs=1.5e3)
        weight = params.total_mass * 9.81
        assert -static_force[2] == pytest.approx(weight - w_force[2], rel=1e-9)
        # ... and with the inertia of the slowly moving members, about the same.
        assert -total_force[2] == pytest.approx(weight - w_force[2], rel=1e-2)
    assert rig.node.unknown_count == window_samples(stamps[:5], params.causal_window) - 1


def test_an_invalid_sample_is_unknown_and_a_jump_restarts_the_filter(harness, params,
                                                                     joints):
    rig = Rig(harness)
    stamps, theta, torque = joints
    window = window_samples(stamps[:5], params.causal_window)
    sent = 0
    for i in range(window + 2):
        if i == window:
            rig.send(joint_msg(float(stamps[i]), [math.nan] * 4, [math.nan] * 4))
        else:
            rig.send(joint_msg(float(stamps[i]), theta[i], torque[i]))
        sent += 1
    # After a gap larger than rates.max_gap the filter needs a full window again.
    jump = float(stamps[window + 2]) + 10 * params.max_gap
    for k in range(window):
        rig.send(joint_msg(jump + 0.01 * k, theta[window + 2 + k], torque[window + 2 + k]))
        sent += 1
    rig.wait(sent)
    known = [math.isfinite(m.wrench.force.z) for m in rig.total]
    expected = ([False] * (window - 1) + [True, False, True]
                + [False] * (window - 1) + [True])
    assert known == expected


def test_payload_is_the_core_rule_at_most_every_tenth_of_a_second(harness, params, joints):
    from geometry_msgs.msg import InertiaStamped
    from railload_ros.core.payload import PayloadFilter
    from railload_ros.nodes.dynamics import PAYLOAD_PERIOD

    rig = Rig(harness)
    payload = harness.collect(InertiaStamped, "payload")
    stamps, theta, torque = joints
    for i in range(len(stamps)):
        rig.send(joint_msg(float(stamps[i]), theta[i], torque[i]))
    rig.wait(len(stamps))
    assert harness.spin_until(lambda: len(payload) >= 5)
    model = LoadModel(params)
    rates = CausalDerivatives(4, window=params.causal_window, max_gap=params.max_gap)
    rule = PayloadFilter(params.payload_window, params.payload_clearance)
    expected = {}
    for i in range(len(stamps)):
        rate, accel, primed = rates.update(float(stamps[i]), tuple(theta[i]))
        if primed:
            loads = model.evaluate(tuple(theta[i]), rate, accel, tuple(torque[i]), SCALAR)
            rule.update(float(stamps[i]), loads.payload_sample, loads.edge[2],
                        loads.payload_weight)
        stamp = seconds_stamp(float(stamps[i]))
        expected[(stamp.sec, stamp.nanosec)] = rule.value
    span = float(stamps[-1] - stamps[0])
    assert len(payload) <= span / PAYLOAD_PERIOD + 1
    for msg in payload:
        assert msg.header.frame_id == TRACK_FRAME
        value = expected[(msg.header.stamp.sec, msg.header.stamp.nanosec)]
        assert (math.isnan(msg.inertia.m) and math.isnan(value)) or (
            msg.inertia.m == pytest.approx(value, rel=1e-9, abs=1e-9))
        assert (msg.inertia.ixx, msg.inertia.iyy, msg.inertia.izz) == (0.0, 0.0, 0.0)


def test_with_the_undercarriage_imu_the_loads_carry_its_cant_and_gradient(harness, params,
                                                                         joints):
    """An IMU turned a quarter about z on canted, graded track: dynamics_node turns its
    readings into track_center, filters them and computes the loads with that gravity:
    what the load model gives with the same gravity (core.track_tilt on the same
    readings), and the weight's lateral and longitudinal parts are m g_y and m g_x."""
    from sensor_msgs.msg import Imu

    from railload_ros.core.params import params_from_flat, track_gravity
    from railload_ros.core.track_tilt import mounting_matrix, TiltSettings, TrackTilt
    from railload_ros.nodes.parameters import machine_parameter_overrides
    from railload_ros.nodes.qos import sensor_qos

    rpy = (0.0, 0.0, math.pi / 2)
    flat = dict(params.flat)
    flat.update({"imu.input": "undercarriage", "imu.mounting_rpy": list(rpy),
                 "imu.settle_time": 0.2, "imu.filter_time": 0.05,
                 "ingest.input_timeout": 1.0})
    imu_params = params_from_flat(flat)
    node = harness.add(DynamicsNode(context=harness.context,
                                    parameter_overrides=machine_parameter_overrides(flat)))
    total = harness.collect(WrenchStamped, "load/total")
    static = harness.collect(WrenchStamped, "load/static")
    joints_pub = harness.publisher(JointState, "joint_states")
    imu_pub = harness.publisher(Imu, "imu", sensor_qos())
    assert harness.spin_until(lambda: node.total_publisher.get_subscription_count() > 0)
    cant, gradient = math.radians(5.0), 0.025
    reading = np.array(mounting_matrix(*rpy)).T @ -np.array(track_gravity(cant, gradient))
    rng = np.random.default_rng(4)
    stamps, theta, torque = joints
    tilt = TrackTilt(TiltSettings.from_params(imu_params))
    model = LoadModel(imu_params)
    rates = CausalDerivatives(4, window=params.causal_window, max_gap=params.max_gap)
    expected = []
    for i in range(len(stamps)):
        stamp = float(stamps[i])
        # Ten IMU samples before each joint sample: 0.3 s of readings before the first.
        for k in range(10 if i else 30):
            at = stamp - (9 - k if i else 29 - k) * 0.001
            value = reading + rng.normal(0.0, 0.01, 3)
            msg = Imu()
            msg.header.stamp = seconds_stamp(at)
            msg.linear_acceleration.x, msg.linear_acceleration.y, \
                msg.linear_acceleration.z = (float(v) for v in value)
            imu_pub.publish(msg)
            tilt.update(at, tuple(value), (0.0, 0.0, 0.0))
        # Every reading taken before the sample (best effort, in-process: none is lost).
        assert harness.spin_until(lambda: node.tilt.samples >= tilt.samples)
        joints_pub.publish(joint_msg(stamp, theta[i], torque[i]))
        harness.spin_for(0.003)
        gravity, reason = tilt.gravity_at(stamp)
        rate, accel, primed = rates.update(stamp, tuple(theta[i]))
        expected.append((model.evaluate(tuple(theta[i]), rate, accel, tuple(torque[i]),
                                        SCALAR, gravity=gravity), gravity)
                        if primed and not reason else (None, None))
    assert harness.spin_until(lambda: len(total) >= len(stamps) and len(static) >= len(stamps))
    compared = 0
    for msg, static_msg, (loads, gravity) in zip(total, static, expected):
        if loads is None:
            assert math.isnan(msg.wrench.force.z)
            continue
        compared += 1
        force, moment = vectors(msg)
        assert force == pytest.approx(loads.force, rel=1e-9)
        assert moment == pytest.approx(loads.moment, rel=1e-9)
        # Statically the weight's tilt shows beside W: F_s = m g + W.
        static_force, _ = vectors(static_msg)
        g_x, g_y, _ = gravity
        weight = params.total_mass
        assert static_force[0] - loads.digging_force[0] == pytest.approx(weight * g_x,
                                                                         rel=1e-9)
        assert static_force[1] - loads.digging_force[1] == pytest.approx(weight * g_y,
                                                                         rel=1e-9)
    assert compared > len(stamps) // 2
    assert tilt.cant == pytest.approx(cant, abs=0.003)
    assert tilt.gradient == pytest.approx(gradient, abs=0.003)
