# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""QoS in bags: the offered profile stored for a topic written, and the one to offer when
a recorded topic is played (as ``ros2 bag play`` chooses it)."""

from __future__ import annotations

from typing import Literal, NamedTuple, TYPE_CHECKING

from rosbags.interfaces import (
    Connection,
    ConnectionExtRosbag2,
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

QosName = Literal['sensor', 'reliable', 'latched']

#: RMW_DURATION_INFINITE, the value ``ros2 bag record`` stores for unset durations.
_INFINITE = QosTime(9223372036, 854775807)


def qos_profile(kind: QosName) -> Qos:
    """The offered QoS profile stored for a topic of one kind.

    ``sensor``: best effort, volatile, keep last 5 (``qos_profile_sensor_data``);
    ``reliable``: reliable, volatile, keep last 10 (the default for outputs);
    ``latched``: reliable, transient local, keep last 1 (``lift_off``).

    rosbags 0.11 takes ``offered_qos_profiles`` as a list of ``rosbags.interfaces.Qos``
    and writes it, for bag version 9, as a YAML list with the enum names in lower case
    (``reliability: best_effort``), which is what ``ros2 bag play`` on Jazzy reads.

    Args:
        kind: ``sensor``, ``reliable`` or ``latched``.

    Returns:
        The profile.

    Raises:
        ValueError: Unknown kind.

    """
    table = {
        'sensor': (5, QosReliability.BEST_EFFORT, QosDurability.VOLATILE),
        'reliable': (10, QosReliability.RELIABLE, QosDurability.VOLATILE),
        'latched': (1, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL),
    }
    if kind not in table:
        msg = f'unknown QoS kind {kind!r}; expected one of {", ".join(table)}'
        raise ValueError(msg)
    depth, reliability, durability = table[kind]
    return Qos(
        history=QosHistory.KEEP_LAST,
        depth=depth,
        reliability=reliability,
        durability=durability,
        deadline=_INFINITE,
        lifespan=_INFINITE,
        liveliness=QosLiveliness.AUTOMATIC,
        liveliness_lease_duration=_INFINITE,
        avoid_ros_namespace_conventions=False,
    )


def topic_qos(connection: Connection) -> list[Qos]:
    """The offered QoS profiles recorded for a connection (``rosbags.interfaces.Qos``).

    rosbags parses the ``offered_qos_profiles`` of ``metadata.yaml`` (a YAML list in bag
    version 9, a YAML string in older versions) into these records.

    Returns:
        The profiles; empty if the bag recorded none.

    """
    ext = connection.ext
    if isinstance(ext, ConnectionExtRosbag2):
        return list(ext.offered_qos_profiles)
    return []


class QosChoice(NamedTuple):
    """QoS to publish a recorded topic with, in rclpy's policy names (lower case)."""

    reliability: str
    """``reliable`` or ``best_effort``."""
    durability: str
    """``volatile`` or ``transient_local``."""
    depth: int
    """Keep-last depth."""


def replay_qos(connections: Connection | Sequence[Connection]) -> QosChoice:
    """The QoS ``ros2 bag play`` would offer for a recorded topic.

    Like rosbag2's ``adapt_offer_to_recorded_offers``: when all recorded profiles agree on
    reliability and durability, use them; otherwise, or without recorded profiles, the
    rosbag2 default (reliable, volatile).  The depth is the largest recorded keep-last
    depth, at least 1 (10 if none was recorded).

    Args:
        connections: The connection(s) of one topic.

    Returns:
        The choice.

    """
    conns = [connections] if isinstance(connections, Connection) else list(connections)
    profiles = [q for conn in conns for q in topic_qos(conn)]
    reliable = {q.reliability for q in profiles}
    durable = {q.durability for q in profiles}
    depth = max((q.depth for q in profiles), default=0) or 10
    if len(reliable) == 1 and len(durable) == 1:
        reliability = ('best_effort' if reliable == {QosReliability.BEST_EFFORT}
                       else 'reliable')
        durability = ('transient_local' if durable == {QosDurability.TRANSIENT_LOCAL}
                      else 'volatile')
        return QosChoice(reliability, durability, max(depth, 1))
    return QosChoice('reliable', 'volatile', max(depth, 1))
