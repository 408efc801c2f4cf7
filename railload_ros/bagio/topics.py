# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The topics of a recording: names relative and absolute, the machine's namespace, and
the sensor connections of an open bag (checked for presence and type)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .errors import BagError
from railload_ros.cdr.typestore import FLUID_PRESSURE, JOINT_STATE, typestore, WRENCH_STAMPED
from ..core.names import PRESSURE_LINES, pressure_topic

if TYPE_CHECKING:
    from collections.abc import Collection, Iterable, Sequence

    from rosbags.interfaces import Connection
    from rosbags.rosbag2 import Reader

    from .reader import BagPath

#: Relative topic of the stroke sensors (sensor_msgs/JointState).
STROKES_TOPIC = 'strokes'
#: Relative ground-truth topics written by the cycle synthesizer.
TRUTH_JOINT_STATES_TOPIC = 'truth/joint_states'
TRUTH_DIGGING_FORCE_TOPIC = 'truth/digging_force'
TRUTH_LOAD_TOTAL_TOPIC = 'truth/load/total'


def relative_topic(topic: str) -> str:
    """Topic name without leading ``/`` (bags store absolute names)."""
    return topic.lstrip('/')


def absolute_topic(topic: str) -> str:
    """The topic name with exactly one leading ``/``."""
    return '/' + topic.lstrip('/')


def _namespace_prefix(namespace: str | None) -> str | None:
    if namespace is None:
        return None
    stripped = namespace.strip('/')
    return f'{stripped}/' if stripped else ''


def _by_topic(connections: Iterable[Connection]) -> dict[str, list[Connection]]:
    topics: dict[str, list[Connection]] = {}
    for conn in connections:
        topics.setdefault(relative_topic(conn.topic), []).append(conn)
    return topics


def detect_namespace(topics: Collection[str], *, path: BagPath = '?') -> str:
    """The single namespace prefix under which ``strokes`` appears.

    Args:
        topics: Topic names of a bag.
        path: The bag, for messages.

    Returns:
        The prefix without leading ``/`` and with a trailing ``/`` (``excavator_7/``), or
        ``''`` for the root namespace.  ``''`` too when no ``strokes`` topic exists (so
        that the missing topics are reported relative to the root).

    Raises:
        BagError: ``strokes`` appears under several namespaces.

    """
    prefixes = sorted({
        key[:-len(STROKES_TOPIC)] for key in map(relative_topic, topics)
        if key == STROKES_TOPIC or key.endswith('/' + STROKES_TOPIC)
    })
    if len(prefixes) > 1:
        shown = ', '.join('/' + p.rstrip('/') for p in prefixes)
        raise BagError.about(
            path, f'strokes under several namespaces ({shown}); choose one with namespace')
    return prefixes[0] if prefixes else ''


def _check_type(path: BagPath, conns: Sequence[Connection], expected: str) -> None:
    for conn in conns:
        if conn.msgtype == expected:
            continue
        if conn.msgtype not in typestore().fielddefs:
            raise BagError.about(path, f'unknown message type {conn.msgtype} on {conn.topic}')
        raise BagError.about(
            path, f'topic {conn.topic} has type {conn.msgtype}, expected {expected}')


def sensor_connections(reader: Reader, path: BagPath, namespace: str | None, *,
                       truth: bool = True) -> tuple[str, dict[str, list[Connection]]]:
    """The namespace prefix and the connections of the sensor topics of an open bag.

    Args:
        reader: The open bag.
        path: The bag, for messages.
        namespace: As for :func:`railload_ros.bagio.reader.read_sensor_recording`.
        truth: Include the ground-truth topics the bag has.

    Returns:
        (prefix, connections by relative topic name: ``strokes``, ``pressure/<line>``
        and the truth topics).

    Raises:
        BagError: A sensor topic is missing or has another or an unknown type.

    """
    topics = _by_topic(reader.connections)
    prefix = _namespace_prefix(namespace)
    if prefix is None:
        prefix = detect_namespace(list(topics), path=path)
    required = [STROKES_TOPIC] + [pressure_topic(line) for line in PRESSURE_LINES]
    missing = [name for name in required if prefix + name not in topics]
    if missing:
        where = f' under /{prefix.rstrip("/")}' if prefix else ''
        raise BagError(f"bag '{path}' lacks the topics {', '.join(missing)}{where}")
    expected = {STROKES_TOPIC: JOINT_STATE}
    expected.update({pressure_topic(line): FLUID_PRESSURE for line in PRESSURE_LINES})
    for name, msgtype in ((TRUTH_JOINT_STATES_TOPIC, JOINT_STATE),
                          (TRUTH_DIGGING_FORCE_TOPIC, WRENCH_STAMPED),
                          (TRUTH_LOAD_TOTAL_TOPIC, WRENCH_STAMPED)):
        if truth and prefix + name in topics:
            expected[name] = msgtype
    wanted = {}
    for name, msgtype in expected.items():
        _check_type(path, topics[prefix + name], msgtype)
        wanted[name] = topics[prefix + name]
    return prefix, wanted
