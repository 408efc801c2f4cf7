# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""What an integrator meets first: -p without a parameter file, suite-wide parameters,
frame_prefix, the Fast DDS profile switch and joint_states without NaN."""

from __future__ import annotations

import math

import pytest

pytest.importorskip("rclpy")

from geometry_msgs.msg import WrenchStamped  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from railload_ros.core.names import JOINT_NAMES, WHEELS, frame_prefix_problem  # noqa: E402
from railload_ros.core.params import ParameterError  # noqa: E402
from railload_ros.core.params import SUITE_WIDE  # noqa: E402
from railload_ros.nodes import parameters  # noqa: E402
from railload_ros.nodes.dynamics import DynamicsNode, joints_from_message  # noqa: E402
from railload_ros.nodes.ingest import IngestNode  # noqa: E402
from railload_ros.nodes.messages import seconds_stamp  # noqa: E402
from railload_ros.nodes.parameters import (  # noqa: E402
    command_line_parameters,
    machine_parameter_overrides,
)
from railload_ros.nodes.runtime import (  # noqa: E402
    FASTDDS_PROFILE,
    PROFILE_SWITCH,
    use_fastdds_profile,
)
from railload_ros.nodes.wheel_load import WheelLoadNode  # noqa: E402
from support.ingest_rig import Rig, strokes_msg  # noqa: E402
from support.synthetic import sensor_samples  # noqa: E402

pytestmark = pytest.mark.ros


# ----------------------------------------------------------------------------- -p alone
def test_command_line_parameters_are_read_as_rcl_reads_them():
    argv = ["wheel_load_node", "--ros-args", "-p", "alarm.min_wheel_load:=5000.0",
            "--param", "wheel_load_node:alarm.hysteresis:=100.0", "-r", "__ns:=/m7",
            "--params-file", "x.yaml"]
    assert command_line_parameters(argv) == {"alarm.min_wheel_load", "alarm.hysteresis"}


def test_p_alone_takes_the_rest_from_the_bundled_file(harness, params, monkeypatch):
    monkeypatch.setattr(parameters, "_command_line",
                        ["wheel_load_node", "--ros-args", "-p", "alarm.min_wheel_load:=5000.0"])
    node = harness.add(WheelLoadNode(context=harness.context, parameter_overrides=[
        Parameter("alarm.min_wheel_load", value=5000.0)]))
    assert node.params.min_wheel_load == 5000.0
    assert node.params.wheelbase == params.wheelbase
    assert node.params.boom == params.boom


def test_a_parameter_file_missing_a_parameter_is_still_refused(harness, flat_params,
                                                               monkeypatch):
    # A file for another machine that forgets one must not take the 17 t value.
    monkeypatch.setattr(parameters, "_command_line", ["wheel_load_node"])
    flat = {k: v for k, v in flat_params.items() if k != "boom.mass"}
    with pytest.raises(ParameterError, match=r"boom\.mass"):
        WheelLoadNode(context=harness.context,
                      parameter_overrides=machine_parameter_overrides(flat))


@pytest.mark.slow
def test_the_executable_runs_with_p_alone(processes, harness):
    process = processes.start("wheel_load_node", "--ros-args", "-p",
                              "alarm.min_wheel_load:=5000.0", "-r", "__ns:=/p_alone")
    assert processes.wait_for_line("wheel_load_node", "wheel_load_node ready"), \
        processes.summary()
    assert process.poll() is None
    assert "from the command line" in processes.log("wheel_load_node")


# ----------------------------------------------------------------------------- suite-wide
@pytest.mark.parametrize("node_class", [IngestNode, DynamicsNode, WheelLoadNode])
def test_suite_wide_parameters_are_read_only_at_run_time(harness, node_class):
    node = harness.add(node_class(context=harness.context))
    for name in sorted(SUITE_WIDE):
        before = node.get_parameter(name).value
        (result,) = node.set_parameters([Parameter(name, value=before * 2)])
        assert not result.successful, name
        assert node.get_parameter(name).value == before
        assert "suite-wide" in node.describe_parameter(name).description
    # A parameter only one node uses stays tunable.
    if node_class is WheelLoadNode:
        (result,) = node.set_parameters([Parameter("alarm.min_wheel_load", value=4000.0)])
        assert result.successful


# ----------------------------------------------------------------------------- frames
@pytest.mark.parametrize("prefix, ok", [("", True), ("excavator_7/", True),
                                        ("site_a/m2_", True), ("/excavator_7/", False),
                                        ("exc avator", False)])
def test_frame_prefix_is_checked(prefix, ok):
    assert (frame_prefix_problem(prefix) == "") is ok


def test_a_bad_frame_prefix_stops_the_node(harness):
    with pytest.raises(ParameterError, match="frame_prefix"):
        WheelLoadNode(context=harness.context,
                      parameter_overrides=[Parameter("frame_prefix", value="/m7/")])


def test_every_published_frame_id_carries_the_prefix(harness, params):
    prefix = "excavator_7/"
    override = [Parameter("frame_prefix", value=prefix)]
    dynamics = harness.add(DynamicsNode(context=harness.context, parameter_overrides=override))
    harness.add(WheelLoadNode(context=harness.context, parameter_overrides=override))
    totals = harness.collect(WrenchStamped, "load/total")
    wheels = {w: harness.collect(WrenchStamped, f"wheel/{w}/load") for w in WHEELS}
    joints = harness.publisher(JointState, "joint_states")
    assert harness.spin_until(lambda: dynamics.total_publisher.get_subscription_count() >= 2)
    stamps, strokes, pressures = sensor_samples(params, duration=0.3)
    from railload_ros.core.stages import Ingest
    from railload_ros.core.math_namespace import SCALAR
    ingest = Ingest(params)
    for t, s, p in zip(stamps, strokes, pressures):
        theta, torque, _ = ingest.convert(tuple(s), tuple(p), SCALAR)
        msg = JointState(name=list(JOINT_NAMES), position=list(theta), effort=list(torque))
        msg.header.stamp = seconds_stamp(float(t))
        joints.publish(msg)
    assert harness.spin_until(lambda: all(wheels.values()) and totals, timeout=10.0)
    assert {m.header.frame_id for m in totals} == {prefix + "track_center"}
    for w, received in wheels.items():
        assert {m.header.frame_id for m in received} == {f"{prefix}wheel_{w}"}


# ----------------------------------------------------------------------------- joint_states
def test_joint_states_hold_the_last_valid_angles_and_never_carry_nan(harness, params):
    rig = Rig(harness)
    stamps, strokes, pressures = sensor_samples(params, duration=0.3)
    for i in range(3):
        rig.strokes.publish(strokes_msg(float(stamps[i]), strokes[i]))
        rig.pressures(float(stamps[i]), pressures[i])
    rig.wait(3)
    bad = strokes_msg(float(stamps[3]), strokes[3])
    bad.position = list(bad.position)[:3]   # a malformed sample
    rig.strokes.publish(bad)
    rig.pressures(float(stamps[3]), pressures[3])
    rig.wait(4)
    last_valid, unknown = rig.out[2], rig.out[3]
    for msg in rig.out:
        assert not any(math.isnan(v) for v in [*msg.position, *msg.velocity, *msg.effort])
    assert list(unknown.name) == list(JOINT_NAMES)
    assert list(unknown.position) == list(last_valid.position)
    assert list(unknown.effort) == [] and list(unknown.velocity) == []
    # ... which dynamics_node takes for an unknown sample.
    theta, effort, reason = joints_from_message(unknown)
    assert all(math.isnan(v) for v in (*theta, *effort)) and "unknown" in reason


# ----------------------------------------------------------------------------- Fast DDS
def test_the_fastdds_profile_is_written_and_can_be_turned_off(tmp_path, monkeypatch):
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    environ: dict[str, str] = {}
    path = use_fastdds_profile(environ)
    assert path and open(path).read() == FASTDDS_PROFILE
    assert environ == {"FASTRTPS_DEFAULT_PROFILES_FILE": path,
                       "RMW_FASTRTPS_USE_QOS_FROM_XML": "1"}
    for off in ("0", "false", "OFF"):
        environ = {PROFILE_SWITCH: off}
        assert use_fastdds_profile(environ) == ""
        assert environ == {PROFILE_SWITCH: off}
    mine = {"FASTRTPS_DEFAULT_PROFILES_FILE": "/etc/my_profile.xml"}
    assert use_fastdds_profile(dict(mine)) == ""

