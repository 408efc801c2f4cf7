# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""ingest_node in-process with publishers of its inputs and a collector of its output."""

from __future__ import annotations

from sensor_msgs.msg import FluidPressure, JointState

from railload_ros.core.names import PRESSURE_LINES, STROKE_NAMES, pressure_topic
from railload_ros.nodes.ingest import IngestNode
from railload_ros.nodes.messages import seconds_stamp
from railload_ros.nodes.qos import sensor_qos


def strokes_msg(stamp, values, names=STROKE_NAMES):
    msg = JointState()
    msg.header.stamp = seconds_stamp(stamp) if isinstance(stamp, float) else stamp
    msg.name = list(names)
    by_name = dict(zip(STROKE_NAMES, values))
    msg.position = [float(by_name.get(name, 0.0)) for name in names]
    return msg


def pressure_msg(stamp, value):
    msg = FluidPressure()
    msg.header.stamp = seconds_stamp(stamp)
    msg.fluid_pressure = float(value)
    return msg


class Rig:
    """ingest_node with publishers of its inputs and a collector of joint_states."""

    def __init__(self, harness, max_pressure_age: float | None = None):
        from railload_ros.core.params import default_params_path, read_yaml_parameters
        from railload_ros.nodes.parameters import machine_parameter_overrides

        self.harness = harness
        overrides = []
        if max_pressure_age is not None:
            flat = read_yaml_parameters(default_params_path())
            flat["ingest.max_pressure_age"] = max_pressure_age
            overrides = machine_parameter_overrides(flat)
        self.node = harness.add(IngestNode(context=harness.context,
                                           parameter_overrides=overrides))
        self.out = harness.collect(JointState, "joint_states")
        self.strokes = harness.publisher(JointState, "strokes", sensor_qos())
        self.lines = [harness.publisher(FluidPressure, pressure_topic(line), sensor_qos())
                      for line in PRESSURE_LINES]
        assert harness.spin_until(
            lambda: self.node.joint_publisher.get_subscription_count() > 0)

    def pressures(self, stamp, values):
        for publisher, value in zip(self.lines, values):
            publisher.publish(pressure_msg(stamp, value))

    def wait(self, count, timeout=5.0):
        assert self.harness.spin_until(lambda: len(self.out) >= count, timeout), \
            f"{len(self.out)} of {count} joint_states"
