# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload record``'s default topics are every topic the suite's nodes publish.

The nodes are constructed and asked for their publishers (not a list typed here):
ingest_node, dynamics_node, wheel_load_node and permit_node.  markers_node's ``markers``
is left out on purpose: a display, drawn again from ``load/total`` by a replay.
"""

from __future__ import annotations

import pytest

pytest.importorskip("rclpy")

from railload_ros.nodes.dynamics import DynamicsNode  # noqa: E402
from railload_ros.nodes.ingest import IngestNode  # noqa: E402
from railload_ros.nodes.permit_node import PermitNode  # noqa: E402
from railload_ros.nodes.record import (  # noqa: E402
    default_topics, KNOWN_TOPICS, OPTIONAL_OUTPUTS, OUTPUT_TOPICS)
from railload_ros.nodes.wheel_load import WheelLoadNode  # noqa: E402

#: Published by the nodes but not the recorder's business: rclpy's own topics.
NOT_RECORDED = {"/parameter_events"}


def _type_name(msg_type) -> str:
    return f"{msg_type.__module__.split('.')[0]}/msg/{msg_type.__name__}"


def test_the_defaults_are_every_topic_the_suite_publishes(harness):
    published: dict[str, str] = {}
    for node_class in (IngestNode, DynamicsNode, WheelLoadNode, PermitNode):
        node = harness.add(node_class(context=harness.context))
        for publisher in node.publishers:
            published[publisher.topic_name] = _type_name(publisher.msg_type)
    recorded = {("/" + t.lstrip("/")): KNOWN_TOPICS[t] for t in default_topics()}
    for topic, kind in published.items():
        if topic in NOT_RECORDED:
            continue
        assert recorded.get(topic) == kind, f"{topic} ({kind}) not recorded as such"
    assert {"motion_permit", "payload", "wheel/loads", "alarm/state"} <= set(OUTPUT_TOPICS)
    # permit_node's output is recorded but not waited for (the chain runs without it).
    assert OPTIONAL_OUTPUTS <= set(OUTPUT_TOPICS)
