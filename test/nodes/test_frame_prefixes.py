# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Two machines with different frame prefixes: every frame of each carries its own
prefix.

A machine's TF frames are those robot_state_publisher publishes from the description
``railload urdf --frame-prefix`` writes (robot_state_publisher gets no prefix of its own,
as in the launch file): every joint's parent and child link.  The frames that machine's
RViz config (``railload rviz --frame-prefix``) refers to must be among them.  The frames
a running suite stamps its messages with: test_railload_msgs (one prefixed suite).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest
import yaml

pytest.importorskip("rclpy")

from railload_ros.core.names import TRACK_FRAME, WHEELS  # noqa: E402
from railload_ros.core.params import load_params  # noqa: E402
from railload_ros.rviz_config import (  # noqa: E402
    bundled_rviz_path, referenced_frames, rviz_config)
from railload_ros.urdf import urdf_from_params  # noqa: E402

PREFIXES = ("excavator_7/", "site_b/excavator_12/")


def tf_frames(urdf: str) -> set[str]:
    """The frames robot_state_publisher (no frame_prefix) publishes from ``urdf``: every
    joint's parent and child link, as /tf or /tf_static transforms."""
    root = ET.fromstring(urdf)
    frames = set()
    for joint in root.findall("joint"):
        frames |= {joint.find("parent").get("link"), joint.find("child").get("link")}
    return frames


@pytest.mark.parametrize("prefix", PREFIXES)
def test_every_urdf_frame_carries_the_prefix(prefix):
    urdf = urdf_from_params(load_params(), frame_prefix=prefix)
    frames = tf_frames(urdf)
    assert frames == {link.get("name") for link in ET.fromstring(urdf).findall("link")}
    assert all(frame.startswith(prefix) for frame in frames)
    assert {f"{prefix}{TRACK_FRAME}", *(f"{prefix}wheel_{w}" for w in WHEELS)} <= frames
    # Unprefixed, the same tree: the prefix is the only change.
    plain = tf_frames(urdf_from_params(load_params()))
    assert {frame[len(prefix):] for frame in frames} == plain


def test_a_parent_frame_hangs_the_tree_under_base_link():
    prefix = PREFIXES[0]
    root = ET.fromstring(urdf_from_params(load_params(), frame_prefix=prefix,
                                          parent_frame=f"{prefix}base_link",
                                          mount_xyz=(0.0, 0.0, 0.25)))
    children = {j.find("child").get("link") for j in root.findall("joint")}
    links = {link.get("name") for link in root.findall("link")}
    assert links - children == {f"{prefix}base_link"}   # the one root
    (mount,) = [j for j in root.findall("joint")
                if j.find("child").get("link") == prefix + TRACK_FRAME]
    assert mount.get("type") == "fixed" and mount.find("origin").get("xyz") == "0 0 0.25"


@pytest.mark.parametrize("prefix", PREFIXES)
def test_the_rviz_config_refers_to_the_machines_frames_only(prefix):
    config = yaml.safe_load(rviz_config(bundled_rviz_path().read_text(encoding="utf-8"),
                                        prefix))
    frames = referenced_frames(config)
    assert frames == {prefix + TRACK_FRAME}
    assert frames <= tf_frames(urdf_from_params(load_params(), frame_prefix=prefix))
    models = [d for d in config["Visualization Manager"]["Displays"]
              if d["Class"] == "rviz_default_plugins/RobotModel"]
    # The links carry the prefix already: a TF prefix here would double it.
    assert models and all(d["TF Prefix"] == "" for d in models)
