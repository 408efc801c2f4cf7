# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""rviz/railload.rviz reads what the suite publishes.

The config is parsed as YAML (as rviz2 reads it); every display's topic must be one a
node of the suite publishes, with the message type the display takes, found by
constructing the nodes and asking them (not from a list in this test).  The robot model
comes from robot_state_publisher (started by the launch file), its fixed frame is the
root link of the URDF that ``railload urdf`` writes.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml

pytest.importorskip("rclpy")

from railload_ros.core.names import WHEELS  # noqa: E402
from railload_ros.nodes.dynamics import DynamicsNode  # noqa: E402
from railload_ros.nodes.ingest import IngestNode  # noqa: E402
from railload_ros.nodes.markers import MarkersNode  # noqa: E402
from railload_ros.nodes.wheel_load import WheelLoadNode  # noqa: E402
from railload_ros.urdf import urdf_from_params  # noqa: E402

pytestmark = pytest.mark.ros

RVIZ = Path(__file__).resolve().parents[2] / "rviz" / "railload.rviz"
#: The message type each rviz_default_plugins display subscribes to.
DISPLAY_TYPES = {
    "rviz_default_plugins/Wrench": "geometry_msgs/msg/WrenchStamped",
    "rviz_default_plugins/MarkerArray": "visualization_msgs/msg/MarkerArray",
    "rviz_default_plugins/Marker": "visualization_msgs/msg/Marker",
    "rviz_default_plugins/JointState": "sensor_msgs/msg/JointState",
}
#: Displays that read what robot_state_publisher makes of joint_states.
FROM_ROBOT_STATE_PUBLISHER = {"rviz_default_plugins/RobotModel": "robot_description",
                              "rviz_default_plugins/TF": None}


@pytest.fixture(scope="module")
def config() -> dict:
    return yaml.safe_load(RVIZ.read_text(encoding="utf-8"))


def _type_name(msg_type) -> str:
    module = msg_type.__module__.split(".")[0]
    return f"{module}/msg/{msg_type.__name__}"


@pytest.fixture
def published(harness) -> dict[str, str]:
    """Topic (as RViz in the root namespace resolves a relative name) -> message type."""
    topics = {}
    for node_class in (IngestNode, DynamicsNode, WheelLoadNode, MarkersNode):
        node = harness.add(node_class(context=harness.context))
        for publisher in node.publishers:
            topics[publisher.topic_name] = _type_name(publisher.msg_type)
    return topics


def test_every_display_reads_a_topic_the_suite_publishes(config, published):
    displays = config["Visualization Manager"]["Displays"]
    read = set()
    for display in displays:
        kind = display["Class"]
        if kind in FROM_ROBOT_STATE_PUBLISHER:
            topic = FROM_ROBOT_STATE_PUBLISHER[kind]
            if topic is not None:
                assert display["Description Source"] == "Topic"
                assert display["Description Topic"]["Value"] == topic
                assert display["Description Topic"]["Durability Policy"] == \
                    "Transient Local"   # robot_state_publisher latches it
            continue
        if "Topic" not in display:
            continue
        topic = display["Topic"]["Value"]
        assert not topic.startswith("/"), f"{topic}: relative, to follow the namespace"
        resolved = "/" + topic
        assert resolved in published, f"{display['Name']}: nothing publishes {resolved}"
        assert published[resolved] == DISPLAY_TYPES[kind], display["Name"]
        assert display["Topic"]["Reliability Policy"] == "Reliable"
        read.add(topic)
    assert {f"wheel/{w}/load" for w in WHEELS} | {"markers"} <= read


def test_the_fixed_frame_is_the_root_of_the_urdf(config, params):
    root = ET.fromstring(urdf_from_params(params))
    links = {link.get("name") for link in root.iter("link")}
    children = {joint.find("child").get("link") for joint in root.iter("joint")}
    (base,) = links - children
    assert config["Visualization Manager"]["Global Options"]["Fixed Frame"] == base
    assert base == "track_center"
    assert {f"wheel_{w}" for w in WHEELS} <= links   # where the wrenches are drawn
