# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Summary of a bag: storage, times, and its topics with types, counts and QoS."""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple, TYPE_CHECKING

from .qos import topic_qos
from .reader import open_bag

if TYPE_CHECKING:
    from rosbags.interfaces import Connection, Qos
    from rosbags.rosbag2 import Reader

    from .reader import BagPath


class BagTopic(NamedTuple):
    """One topic of a bag."""

    name: str
    msgtype: str
    count: int
    qos: tuple[Qos, ...]
    """Offered QoS profiles of all its connections (see ``topic_qos``)."""
    connections: tuple[Connection, ...]


class BagInfo(NamedTuple):
    """Summary of a bag."""

    path: str
    storage: str
    """``mcap`` or ``sqlite3``."""
    start_ns: int
    """Bag time of the first message (ns); 0 for an empty bag."""
    end_ns: int
    """Bag time of the last message (ns); 0 for an empty bag."""
    message_count: int
    topics: dict[str, BagTopic]
    """By absolute topic name."""

    @property
    def duration(self) -> float:
        """Seconds from the first to the last message."""
        return (self.end_ns - self.start_ns) * 1e-9


def _storage_of(reader: Reader) -> str:
    paths = getattr(reader.storage, 'storages', None) or [reader.storage]
    suffix = Path(getattr(paths[0], 'path', '')).suffix
    return {'.mcap': 'mcap', '.db3': 'sqlite3'}.get(suffix, suffix.lstrip('.'))


def bag_info(path: BagPath) -> BagInfo:
    """Times, storage and topics (with types, counts and QoS) of a bag.

    Raises:
        BagError: The bag cannot be opened.

    """
    with open_bag(path) as reader:
        count = reader.message_count
        start = int(reader.start_time) if count else 0
        end = int(reader.end_time) - 1 if count else 0
        topics = {}
        for name, info in reader.topics.items():
            conns = tuple(info.connections)
            topics[name] = BagTopic(
                name=name,
                msgtype=info.msgtype or conns[0].msgtype,
                count=info.msgcount,
                qos=tuple(q for conn in conns for q in topic_qos(conn)),
                connections=conns,
            )
        return BagInfo(str(path), _storage_of(reader), start, end, count, topics)


def bag_duration(path: BagPath) -> float:
    """Seconds from the first to the last message of a bag (0 for an empty bag).

    Raises:
        BagError: The bag cannot be opened.

    """
    return bag_info(path).duration


def topic_names(path: BagPath) -> frozenset[str]:
    """The absolute names of a bag's topics, from a rosbag2 folder's metadata.yaml alone
    (libyaml where PyYAML has it: rosbags' reader parses the file and every topic's QoS
    in pure Python, 0.2 s a bag, for a question that needs only the names); any other
    path, or a metadata file that is not as rosbag2 writes it, through :func:`bag_info`.

    Raises:
        BagError: The bag cannot be opened.

    """
    metadata = Path(path) / 'metadata.yaml'
    if metadata.is_file():
        import yaml
        loader = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)
        try:
            with metadata.open(encoding='utf-8') as stream:
                info = yaml.load(stream, Loader=loader)['rosbag2_bagfile_information']
            return frozenset(str(entry['topic_metadata']['name'])
                             for entry in info['topics_with_message_count'])
        except (OSError, yaml.YAMLError, KeyError, TypeError):
            pass
    return frozenset(bag_info(path).topics)

