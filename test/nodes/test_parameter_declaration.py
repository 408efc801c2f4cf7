# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""One declaration per parameter: a field declared with ``param`` is, with nothing else
written, a field of the record, a validated parameter, a ROS descriptor and a row of
docs/parameters.md's table."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

pytest.importorskip("rclpy")

from railload_ros.core.params import ParameterError, param, schema_of  # noqa: E402
from railload_ros.core.params import (  # noqa: E402
    SCHEMA,
    MachineParams,
    default_params_path,
    params_from_flat,
    read_yaml_parameters,
)
from railload_ros.nodes.parameters import parameter_descriptor  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
import readme_tables  # noqa: E402

pytestmark = pytest.mark.ros

FLAT = read_yaml_parameters(default_params_path())


@dataclass(frozen=True, kw_only=True)
class WithBrake(MachineParams):
    """The machine with one parameter more, declared and nothing else."""

    brake_delay: float = param("brake.delay", "float", "s", "time the swing brake takes "
                               "to hold", read_only=False, low=0.0, high=2.0)


def test_one_declaration_is_field_validation_descriptor_and_table_row():
    schema = schema_of(WithBrake)
    assert schema[:-1] == SCHEMA
    (spec,) = [s for s in schema if s.name == "brake.delay"]

    params = params_from_flat({**FLAT, "brake.delay": 0.25}, WithBrake)
    assert params.brake_delay == pytest.approx(0.25)
    assert params.flat["brake.delay"] == pytest.approx(0.25)
    assert params.boom.length == pytest.approx(load_nominal().boom.length)

    for value, words in ((3.0, "must be <= 2.0"), ("slow", "expected a number"),
                         (KeyError, "missing")):
        flat = {**FLAT, "brake.delay": value}
        if value is KeyError:
            del flat["brake.delay"]
        with pytest.raises(ParameterError, match=r"'brake\.delay'") as error:
            params_from_flat(flat, WithBrake)
        assert words in str(error.value)

    descriptor = parameter_descriptor(spec)
    assert descriptor.name == "brake.delay" and not descriptor.read_only
    assert descriptor.description.startswith("time the swing brake takes to hold [s]")
    (span,) = descriptor.floating_point_range
    assert (span.from_value, span.to_value) == (0.0, 2.0)

    table = readme_tables.parameter_table(schema, {**FLAT, "brake.delay": 0.25})
    assert ("| `brake.delay` | double | 0.25 | s |  | time the swing brake takes to hold "
            "(tunable at run time) |") in table.splitlines()


def load_nominal() -> MachineParams:
    return params_from_flat(FLAT)
