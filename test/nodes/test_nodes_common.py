"""nodes/common.py: parameters on a node, QoS, stamps."""

from __future__ import annotations

import argparse
import math

import numpy as np
import pytest

pytest.importorskip("rclpy")

from rclpy.parameter import Parameter  # noqa: E402
from rclpy.qos import DurabilityPolicy, ReliabilityPolicy  # noqa: E402

from railload_ros.bagio.messages import split_stamps, stamp_seconds as bag_stamp_seconds  # noqa
from railload_ros.core.param_schema import ParameterError  # noqa: E402
from railload_ros.core.params import SCHEMA, SUITE_WIDE, default_params_path  # noqa: E402
from railload_ros.nodes.common import (  # noqa: E402
    latched_qos,
    machine_parameter_overrides,
    output_qos,
    parameter_descriptor,
    seconds_stamp,
    sensor_qos,
    stamp_key,
    stamp_seconds,
)
from railload_ros.nodes.dynamics import DynamicsNode  # noqa: E402
from railload_ros.nodes.ingest import IngestNode  # noqa: E402
from railload_ros.nodes.wheel_load import WheelLoadNode  # noqa: E402

pytestmark = pytest.mark.ros


def overrides(flat, **changes):
    """Parameter overrides of the bundled file with some values changed (None: left out)."""
    values = dict(flat)
    for key, value in changes.items():
        name = key.replace("__", ".")
        if value is None:
            values.pop(name)
        else:
            values[name] = value
    return machine_parameter_overrides(values)


def test_descriptors_state_unit_read_only_and_range():
    for spec in SCHEMA:
        descriptor = parameter_descriptor(spec)
        assert descriptor.read_only == (spec.read_only or spec.name in SUITE_WIDE), spec.name
        assert f"[{spec.unit}]" in descriptor.description, spec.name
        if spec.kind == "float" and (spec.low is not None or spec.high is not None):
            (span,) = descriptor.floating_point_range
            if spec.low is not None:
                assert span.from_value == spec.low
            if spec.high is not None:
                assert span.to_value == spec.high
        if spec.kind == "int" and spec.low is not None:
            (span,) = descriptor.integer_range
            assert (span.from_value, span.to_value) == (spec.low, spec.high)
    geometry = {s.name for s in SCHEMA if s.read_only}
    assert {"support.wheelbase", "support.gauge", "boom.length"} <= geometry
    assert not {"alarm.min_wheel_load", "ingest.max_pressure_age",
                "rates.causal_window"} & geometry


@pytest.mark.parametrize("node_class", [IngestNode, DynamicsNode, WheelLoadNode])
def test_without_parameters_the_bundled_file_is_the_default(harness, node_class, params):
    node = harness.add(node_class(context=harness.context))
    assert node.machine.source == str(default_params_path())
    assert node.params == params
    declared = {name for name in node._parameters}
    assert {spec.name for spec in SCHEMA} <= declared
    assert node.get_parameter("support.wheelbase").value == pytest.approx(params.wheelbase)
    assert node.describe_parameter("boom.mass").read_only


def test_explicit_overrides_are_used(harness, flat_params):
    node = harness.add(WheelLoadNode(context=harness.context, parameter_overrides=overrides(
        flat_params, alarm__min_wheel_load=3500.0, undercarriage__mass=7040)))
    assert node.machine.source == "parameter overrides"
    assert node.params.min_wheel_load == 3500.0
    # An integer for a double parameter is taken as that number, declared as a double.
    assert node.get_parameter("undercarriage.mass").type_ == Parameter.Type.DOUBLE
    assert node.get_parameter("undercarriage.mass").value == 7040.0


@pytest.mark.parametrize("change, named", [
    ({"boom__mass": None}, "boom.mass"),
    ({"support__gauge": "wide"}, "support.gauge"),
    ({"rates__causal_window": "fast"}, "rates.causal_window"),
    ({"stick__length": -1.8}, "stick.length"),
    ({"alarm__split": "sideways"}, "alarm.split"),
    ({"platform__com": [0.1, 0.2]}, "platform.com"),
])
def test_a_bad_parameter_file_is_refused_naming_the_parameter(harness, flat_params, change,
                                                              named):
    with pytest.raises(ParameterError, match=named.replace(".", r"\.")) as caught:
        IngestNode(context=harness.context, parameter_overrides=overrides(flat_params,
                                                                          **change))
    assert caught.value.railload_logged


def test_tunable_parameters_change_at_run_time_and_are_validated(harness):
    node = harness.add(WheelLoadNode(context=harness.context))
    result = node.set_parameters([Parameter("alarm.min_wheel_load", value=3000.0),
                                  Parameter("alarm.clear_delay", value=1.5)])
    assert all(r.successful for r in result)
    assert node.params.min_wheel_load == 3000.0
    assert node.alarm.limits.min_wheel_load == 3000.0
    assert node.alarm.limits.clear_delay == 1.5

    # Outside the descriptor's range, refused by rclpy.
    (refused,) = node.set_parameters([Parameter("alarm.warn_fraction", value=1.5)])
    assert not refused.successful
    # Valid type and range, but not a valid machine: refused by params_from_flat.
    (refused,) = node.set_parameters([Parameter("alarm.split", value="sideways")])
    assert not refused.successful and "alarm.split" in refused.reason
    assert node.params.split == "rigid"
    # Geometry is read-only.
    (refused,) = node.set_parameters([Parameter("support.wheelbase", value=5.0)])
    assert not refused.successful
    assert node.params.wheelbase != 5.0
    # Wrong type.
    (refused,) = node.set_parameters([Parameter("alarm.hysteresis", value="high")])
    assert not refused.successful
    assert node.params.hysteresis == 2000.0


def test_rate_filter_and_join_follow_their_parameters(harness, flat_params):
    for node_class in (IngestNode, DynamicsNode):
        node = harness.add(node_class(context=harness.context, parameter_overrides=overrides(
            flat_params, rates__causal_window=0.15)))
        assert node.rates.window == 0.15
        # Suite-wide: the parameter file is its one source, so no node's copy drifts.
        (refused,) = node.set_parameters([Parameter("rates.causal_window", value=0.1)])
        assert not refused.successful and node.rates.window == 0.15
    ingest = harness.add(IngestNode(context=harness.context))
    (ok,) = ingest.set_parameters([Parameter("ingest.max_pressure_age", value=0.02)])
    assert ok.successful and ingest.join.max_age == 0.02


def test_stamps_are_converted_as_bagio_converts_them():
    rng = np.random.default_rng(3)
    seconds = 1.7e9 + rng.uniform(0.0, 1e5, 200)
    sec, nanosec = split_stamps(seconds)
    expected = bag_stamp_seconds(sec, nanosec)
    for s, n, value in zip(sec.tolist(), nanosec.tolist(), expected.tolist()):
        stamp = seconds_stamp(value)
        assert (stamp.sec, stamp.nanosec) == (s, n)
        assert stamp_seconds(stamp) == value  # bit for bit, the same formula
        assert stamp_key(stamp) == (s, n)
    assert stamp_seconds(seconds_stamp(0.999999999999)) == 1.0
    assert math.isclose(stamp_seconds(seconds_stamp(12.25)), 12.25)


def test_qos_profiles():
    assert sensor_qos().reliability == ReliabilityPolicy.BEST_EFFORT
    assert sensor_qos().durability == DurabilityPolicy.VOLATILE
    assert sensor_qos().depth == 500          # 0.5 s of samples at 1 kHz
    out = output_qos()
    assert (out.reliability, out.durability, out.depth) == (
        ReliabilityPolicy.RELIABLE, DurabilityPolicy.VOLATILE, 1000)   # 1 s at 1 kHz
    latched = latched_qos()
    assert (latched.reliability, latched.durability, latched.depth) == (
        ReliabilityPolicy.RELIABLE, DurabilityPolicy.TRANSIENT_LOCAL, 1)



def _memory_policies(xml: str) -> dict[str, str]:
    """{'subscriber' | 'publisher': historyMemoryPolicy} of a profile's default profiles."""
    import xml.etree.ElementTree as ElementTree
    namespace = "{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}"
    profiles = ElementTree.fromstring(xml).find(f"{namespace}profiles")
    return {element.tag.removeprefix(namespace):
            element.find(f"{namespace}historyMemoryPolicy").text
            for element in profiles if element.get("is_default_profile") == "true"}


def test_the_nodes_run_under_the_profile_and_the_recorder_under_rmw_defaults(
        tmp_path, monkeypatch):
    """Nodes: FASTDDS_PROFILE (DYNAMIC readers: bounded memory under oversized
    messages; a 0.1 s heartbeat).  railload record: no profile, with which its reader
    of lift_off gets the latched state at matching (common.LATCHED_READER_PROFILE)."""
    from railload_ros.cli import record as record_cli
    from railload_ros.nodes import common

    assert _memory_policies(common.FASTDDS_PROFILE) == {
        "subscriber": "DYNAMIC", "publisher": "PREALLOCATED_WITH_REALLOC"}
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    environ: dict = {}
    path = common.use_fastdds_profile(environ)
    assert environ["FASTRTPS_DEFAULT_PROFILES_FILE"] == path
    assert environ["RMW_FASTRTPS_USE_QOS_FROM_XML"] == "1"
    assert open(path).read() == common.FASTDDS_PROFILE
    assert common.use_fastdds_profile(environ) == ""   # the environment's choice stays
    other: dict = {}
    assert open(common.use_fastdds_profile(other, profile="<dds/>")).read() == "<dds/>"

    # railload record runs through record.run_recorder, which sets no profile: neither
    # run_node (with its FASTDDS_PROFILE default) nor use_fastdds_profile is called.
    from railload_ros.nodes import record as record_node

    calls = []
    monkeypatch.setattr(common, "run_node", lambda *a, **kw: calls.append("run_node") or 0)
    monkeypatch.setattr(common, "use_fastdds_profile",
                        lambda *a, **kw: calls.append("use_fastdds_profile") or "")
    monkeypatch.setattr(record_node, "run_recorder",
                        lambda factory: calls.append("run_recorder") or 0)
    args = argparse.Namespace(out=str(tmp_path / "bag"), topics=None, storage="mcap",
                              duration=None, namespace=None)
    assert record_cli.run(args) == 0
    assert calls == ["run_recorder"] and common.LATCHED_READER_PROFILE is None
    assert "use_fastdds_profile" not in record_node.__dict__

def _udp_sockets() -> int:
    """UDP sockets this process holds (a Fast DDS participant opens several)."""
    import os
    inodes = set()
    for name in os.listdir("/proc/self/fd"):
        try:
            target = os.readlink(f"/proc/self/fd/{name}")
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    udp = set()
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            with open(table) as handle:
                udp |= {line.split()[9] for line in handle.readlines()[1:]}
        except OSError:
            continue
    return len(inodes & udp)


def test_an_ended_in_process_test_leaves_no_dds_participant_behind(harness):
    """The harness frees its context's participant when it closes: the in-process tests
    of a whole session must not pile participants up in the pytest process (beyond 32
    on the domain, processes started later stop discovering each other)."""
    Harness = type(harness)
    before = _udp_sockets()
    for _ in range(3):
        world = Harness()
        world.add(IngestNode(context=world.context))
        world.spin_for(0.05)
        assert _udp_sockets() > before      # the participant is there while it runs
        world.close()
        assert _udp_sockets() == before


def test_throttle_lets_one_action_through_per_period():
    from railload_ros.nodes.common import Throttle
    throttle = Throttle(2.0)
    passed = [t for t in np.arange(0.0, 10.0, 0.001) if throttle.ready(float(t))]
    assert passed == pytest.approx([0.0, 2.0, 4.0, 6.0, 8.0], abs=2e-3)
