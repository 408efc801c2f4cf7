# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""plotjuggler/railload_alarm.xml plots fields that exist: every curve's name is a topic
the layout subscribes to and a numeric field path of that topic's message type, in
PlotJuggler's naming (``/topic/field``, ``[i]`` for an array element), checked against
the message definitions of railload_msgs (the bags' typestore), no ROS needed."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

from railload_ros.cdr.typestore import typestore
from railload_ros.cdr.own_messages import ALARM_STATE, WHEEL_LOADS

LAYOUT = Path(__file__).resolve().parent.parent / "plotjuggler" / "railload_alarm.xml"
TOPICS = {"/alarm/state": ALARM_STATE, "/wheel/loads": WHEEL_LOADS}
NUMERIC = {"bool", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
           "uint64", "float32", "float64"}


def field_type(msgtype: str, path: list[str]) -> str:
    """The base type at ``path`` (``['force[2]', 'z']``) in ``msgtype``; '' if none."""
    fields = dict(typestore().fielddefs[msgtype][1])
    name, index = re.fullmatch(r"([a-z_0-9]+)(?:\[(\d+)\])?", path[0]).groups()
    if name not in fields:
        return ""
    kind, detail = fields[name]
    if index is not None:            # an array element: (element type, length)
        if kind.name != "ARRAY" or int(index) >= detail[1]:
            return ""
        kind, detail = detail[0]
    if kind.name == "NAME":
        return field_type(detail, path[1:]) if len(path) > 1 else ""
    return detail[0] if kind.name == "BASE" and len(path) == 1 else ""


def test_every_curve_is_a_numeric_field_of_a_subscribed_topic():
    root = ET.parse(LAYOUT).getroot()
    curves = [c.get("name") for c in root.iter("curve")]
    assert len(curves) >= 10
    for plugin in root.iter("plugin"):
        selected = plugin.find("selected_topics").get("value").split(";")
        assert set(selected) == set(TOPICS)
    for curve in curves:
        topic = next(t for t in TOPICS if curve.startswith(t + "/"))
        path = curve[len(topic) + 1:].split("/")
        assert field_type(TOPICS[topic], path) in NUMERIC, curve


def test_the_four_wheels_and_the_alarm_are_plotted():
    names = {c.get("name") for c in ET.parse(LAYOUT).getroot().iter("curve")}
    assert {f"/wheel/loads/q[{k}]" for k in range(4)} <= names
    assert {"/alarm/state/lift_off", "/alarm/state/reason",
            "/alarm/state/time_to_lift_off"} <= names
