# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The topics of a recording as bag_replay plays them: which are sensors and which
truth, whether a bag can feed the suite, and the message class and QoS of each."""

from __future__ import annotations

import importlib
from typing import Any

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from railload_ros.bagio.errors import BagError
from railload_ros.cdr.typestore import FLUID_PRESSURE, JOINT_STATE
from railload_ros.bagio.qos import replay_qos, topic_qos
from railload_ros.bagio.topics import detect_namespace
from railload_ros.core.names import PRESSURE_LINES, pressure_topic


def is_sensor_topic(name: str) -> bool:
    """``strokes``, ``pressure/<line>`` and ``imu`` (under any namespace prefix)."""
    key = name.lstrip("/")
    return (key in ("strokes", "imu") or key.endswith(("/strokes", "/imu"))
            or key.startswith("pressure/") or "/pressure/" in key)


def is_truth_topic(name: str) -> bool:
    """The synthesizer's ground truth, ``truth/...`` (under any namespace prefix)."""
    key = name.lstrip("/")
    return key.startswith("truth/") or "/truth/" in key


#: The topics the suite needs (relative to the bag's namespace) and their types.
NEEDED_TOPICS: dict[str, str] = {
    "strokes": JOINT_STATE,
    **{pressure_topic(line): FLUID_PRESSURE for line in PRESSURE_LINES},
}


def sensor_problem(path: str, topics: dict[str, Any]) -> str:
    """Why a bag cannot feed the suite ('' if it can): missing sensor topics, or sensor
    topics of another or an unknown message type.

    Args:
        path: the bag, for the message.
        topics: ``BagInfo.topics`` (absolute name -> topic with ``msgtype``).
    """
    try:
        prefix = detect_namespace(list(topics), path=path)
    except BagError as error:
        return str(error)
    by_key = {name.lstrip("/"): topic for name, topic in topics.items()}
    missing = [key for key in NEEDED_TOPICS if prefix + key not in by_key]
    if missing:
        return f"bag '{path}' lacks the topics {', '.join(prefix + key for key in missing)}"
    for key, expected in NEEDED_TOPICS.items():
        topic = by_key[prefix + key]
        if topic.msgtype == expected:
            continue
        try:
            message_class(topic.msgtype)
        except (ImportError, AttributeError, ValueError):
            return f"bag '{path}': unknown message type {topic.msgtype} on {topic.name}"
        return f"bag '{path}': topic {topic.name} has type {topic.msgtype}, expected {expected}"
    return ""


def message_class(msgtype: str) -> Any:
    """The rclpy message class of ``pkg/msg/Type``."""
    package, kind, name = msgtype.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


def publisher_qos(name: str, connections) -> QoSProfile:
    """The QoS to play a recorded topic with (see the module docstring)."""
    profiles = [q for conn in connections for q in topic_qos(conn)]
    if profiles:
        choice = replay_qos(list(connections))
        reliability = (ReliabilityPolicy.BEST_EFFORT if choice.reliability == "best_effort"
                       else ReliabilityPolicy.RELIABLE)
        durability = (DurabilityPolicy.TRANSIENT_LOCAL
                      if choice.durability == "transient_local" else DurabilityPolicy.VOLATILE)
        depth = choice.depth
    else:
        reliability = (ReliabilityPolicy.BEST_EFFORT if is_sensor_topic(name)
                       else ReliabilityPolicy.RELIABLE)
        durability = DurabilityPolicy.VOLATILE
        depth = 10
    if durability == DurabilityPolicy.VOLATILE:
        depth = max(depth, 100)  # a local queue only: bursts must not drop messages
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth, reliability=reliability,
                      durability=durability)
