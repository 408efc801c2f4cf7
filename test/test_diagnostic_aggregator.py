# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""config/diagnostic_aggregator.yaml groups every status the suite publishes.

The regular expressions are applied to the names the nodes build (with the same
``status_prefix`` rule, in the root namespace and under one), not to a list typed here.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from railload_ros.core.names import WHEELS

CONFIG = Path(__file__).resolve().parent.parent / "config" / "diagnostic_aggregator.yaml"
NODES = ("ingest_node", "dynamics_node", "wheel_load_node", "permit_node", "bag_replay")
#: The groups: the machine in the root namespace, and the machines in namespaces.
GROUPS = ("railload", "railload_machines")


@pytest.fixture(scope="module")
def groups() -> dict[str, dict]:
    document = yaml.safe_load(CONFIG.read_text(encoding="utf-8"))
    parameters = document["analyzers"]["ros__parameters"]
    assert set(parameters) - {"path"} == set(GROUPS)
    for name in GROUPS:
        assert parameters[name]["type"] == "diagnostic_aggregator/AnalyzerGroup"
    return {name: parameters[name]["analyzers"] for name in GROUPS}


@pytest.fixture(scope="module")
def group(groups) -> dict:
    """The root namespace's group."""
    return groups["railload"]


def status_names(namespace: str) -> dict[str, list[str]]:
    """The names the suite gives its statuses (nodes.diagnostics.status_prefix)."""
    prefix = "railload" if namespace in ("", "/") else f"railload {namespace}"
    return {"wheels": [f"{prefix}: wheel {w.upper()}" for w in WHEELS],
            "nodes": [f"{prefix}: {node}" for node in NODES]}


def _matches(analyzer: dict, name: str) -> bool:
    return any(re.search(pattern, name) for pattern in analyzer["regex"])


@pytest.mark.parametrize("namespace", ["", "/excavator_7", "/site_a/excavator_2"])
def test_every_status_lands_in_exactly_one_analyzer(groups, namespace):
    # The root namespace's statuses in its group, every other machine's in the other.
    home = "railload" if namespace == "" else "railload_machines"
    for kind, names in status_names(namespace).items():
        for name in names:
            matched = [(group_name, key) for group_name, group in groups.items()
                       for key, analyzer in group.items() if _matches(analyzer, name)]
            assert matched == [(home, kind)], name


def test_the_expected_names_are_those_of_the_root_namespace(group):
    names = status_names("")
    assert group["wheels"]["expected"] == names["wheels"]
    assert set(group["nodes"]["expected"]) == set(names["nodes"]) - {"railload: bag_replay"}
    for analyzer in group.values():
        assert analyzer["type"] == "diagnostic_aggregator/GenericAnalyzer"
        assert analyzer["timeout"] > 1.0   # the statuses come at 1 Hz


def test_the_names_follow_the_nodes_rule():
    from types import SimpleNamespace

    pytest.importorskip("rclpy")
    from railload_ros.nodes.diagnostics import status_prefix

    for namespace in ("/", "/excavator_7"):
        node = SimpleNamespace(get_namespace=lambda namespace=namespace: namespace)
        assert status_names(namespace)["wheels"][0].startswith(status_prefix(node) + ": ")
