# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""nodes/parameters.py: the machine parameters on a node (descriptors, sources,
validation, run-time changes)."""

from __future__ import annotations

import pytest

pytest.importorskip("rclpy")

from rclpy.parameter import Parameter  # noqa: E402

from railload_ros.core.params import ParameterError  # noqa: E402
from railload_ros.core.params import SCHEMA, SUITE_WIDE, default_params_path  # noqa: E402
from railload_ros.nodes.dynamics import DynamicsNode  # noqa: E402
from railload_ros.nodes.ingest import IngestNode  # noqa: E402
from railload_ros.nodes.parameters import (  # noqa: E402
    machine_parameter_overrides,
    parameter_descriptor,
)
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
