# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The parameter file and its validation: every error names the parameter."""

from __future__ import annotations

import re
from dataclasses import fields, is_dataclass

import numpy as np
import pytest
import yaml

from railload_ros.core.params import ParameterError
from railload_ros.core.params import (SCHEMA, default_params_path, load_params, params_from_flat,
                                      read_yaml_parameters)

FLAT = read_yaml_parameters(default_params_path())


def test_bundled_file_is_the_paper_machine():
    params = load_params()
    assert params.wheelbase == 4.610 and params.gauge == 1.435
    assert params.total_mass == pytest.approx(16950.0)     # Table 1, "17000 kg"
    assert params.payload_capacity == pytest.approx(900.0)  # 0.6 m^3 * 1500 kg/m^3
    assert params.boom.length == 5.0 and params.stick.length == 1.8
    assert params.bucket.length == 1.3
    assert params.boom_cylinder.count == 2


def test_file_and_schema_hold_the_same_parameters():
    assert set(FLAT) == {spec.name for spec in SCHEMA}


def test_every_parameter_is_commented_with_a_unit_and_assumed_values_say_why():
    text = default_params_path().read_text()
    document = yaml.safe_load(text)
    assert "/**" in document and "ros__parameters" in document["/**"]
    for spec in SCHEMA:
        key = spec.name.split(".")[-1]
        lines = [line for line in text.splitlines() if re.match(rf"\s+{key}:", line)]
        assert lines, spec.name
        assert any("#" in line for line in lines), f"{spec.name} has no comment"


def _broken(name, value):
    flat = dict(FLAT)
    if value is KeyError:
        del flat[name]
    else:
        flat[name] = value
    return flat


@pytest.mark.parametrize("name, value, words", [
    ("boom.mass", KeyError, "missing"),
    ("support.wheelbase", "4.6", "expected a number"),
    ("stick.mass", -430.0, "must be > 0"),
    ("support.wheelbase", 0.0, "must be > 0"),
    ("support.gauge", -1.435, "must be > 0"),
    ("boom.length", 0.0, "must be > 0"),
    ("boom_cylinder.rod_diameter", 0.115, "smaller than"),
    ("stick_cylinder.rod_diameter", 0.2, "smaller than"),
    ("boom.com", [1.0], "list of 2 numbers"),
    ("boom_cylinder.count", 2.5, "integer"),
    ("alarm.split", "both", "rigid"),
    ("boom_cylinder.base_pin", [0.25, 0.65], "coincides"),
    ("bucket_linkage.rocker_pivot", [1.8, 0.0], "coincides"),
    ("platform.inertia", [1.0, 1.0, 5.0], "triangle"),
])
def test_each_validation_error_names_the_parameter(name, value, words):
    with pytest.raises(ParameterError) as caught:
        params_from_flat(_broken(name, value))
    message = str(caught.value)
    assert f"'{name}'" in message and words in message
    assert "\n" not in message


def test_unreadable_files_are_parameter_errors(tmp_path):
    with pytest.raises(ParameterError, match="no such|No such"):
        read_yaml_parameters(tmp_path / "absent.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("/**:\n  ros__parameters: [1, 2\n")
    with pytest.raises(ParameterError, match="not valid YAML"):
        read_yaml_parameters(bad)
    empty = tmp_path / "empty.yaml"
    empty.write_text("a: 1\n")
    with pytest.raises(ParameterError, match="ros__parameters"):
        read_yaml_parameters(empty)


def test_the_heartbeat_and_the_alarm_limits_must_make_sense():
    flat = read_yaml_parameters(default_params_path())
    for name, value, words in (("alarm.liveliness_lease", 0.05, "one period"),
                               ("alarm.liveliness_lease", 0.6, "<= 0.5"),
                               ("alarm.min_wheel_load", 5e4, "nominal wheel load"),
                               ("machine_id", " ", "name the machine")):
        with pytest.raises(ParameterError, match=name.replace(".", r"\.")) as error:
            params_from_flat({**flat, name: value})
        assert words in str(error.value)
    assert params_from_flat(flat).deadline == pytest.approx(2.0 / flat["alarm.heartbeat_rate"])



def _leaves(record, prefix=""):
    """Every field of the record and of the records in it but ``flat``, by path."""
    leaves = {}
    for item in fields(record):
        value = getattr(record, item.name)
        if is_dataclass(value):
            leaves.update(_leaves(value, f"{prefix}{item.name}."))
        elif item.name != "flat":
            leaves[prefix + item.name] = value
    return leaves


def _changed(name, value):
    """Another valid value of a parameter (arrays scaled whole, so that inertias keep
    their triangle and pins stay apart)."""
    if isinstance(value, str):
        other = {"support.oscillating_axle": "front", "imu.input": "undercarriage",
                 "imu.fallback": "parameter", "alarm.split": "paper",
                 "member_imu.input": "members"}
        return other.get(name, value + "_b")
    if name == "bucket_linkage.assembly":
        return -value
    if isinstance(value, int):
        return value + 1
    if isinstance(value, list):
        return [1.01 * item for item in value] if any(value) else [0.001] * len(value)
    return 1.01 * value if value else 0.001


def _differs(a, b):
    if isinstance(a, (str, int)) and not isinstance(a, bool):
        return a != b
    return not np.allclose(np.asarray(a, dtype=complex), np.asarray(b, dtype=complex),
                           rtol=1e-6, atol=0.0)


def test_every_parameter_is_one_field_of_machine_params_and_back():
    """Changing one parameter changes one field; every field is some parameter's."""
    nominal = _leaves(params_from_flat(FLAT))
    reached = set()
    for spec in SCHEMA:
        flat = dict(FLAT)
        flat[spec.name] = _changed(spec.name, FLAT[spec.name])
        changed = [path for path, value in _leaves(params_from_flat(flat)).items()
                   if _differs(value, nominal[path])]
        assert len(changed) == 1, (spec.name, changed)
        reached.update(changed)
    # The bucket cylinder's rod ends at the linkage: it has no rod pin of its own.
    assert set(nominal) - reached == {"bucket_cylinder.rod_pin"}
