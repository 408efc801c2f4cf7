"""Reading rosbag2 bags (MCAP or sqlite3) with rosbags; the sensor recording in bulk.

``read_sensor_recording`` collects the raw CDR payloads of the sensor topics in one pass
over the bag and decodes them with numpy (``cdr``), which costs a fraction of the
iteration itself.  ``iter_raw`` streams raw messages for replay.  Every failure surfaces
as ``BagError`` with a one-line message.
"""

from __future__ import annotations

from contextlib import contextmanager, suppress
from dataclasses import dataclass, field
import gc
from pathlib import Path
import sqlite3
import struct
from typing import NamedTuple, TYPE_CHECKING, TypeVar

import numpy as np
from rosbags.interfaces import (
    Connection,
    ConnectionExtRosbag2,
    QosDurability,
    QosReliability,
)
from rosbags.rosbag2 import Reader, ReaderError
from rosbags.serde import SerdeError

from .cdr import (
    decode_fluid_pressures,
    decode_joint_states,
    decode_wrenches,
    MessageDecodeError,
)
from .errors import BagError, one_line
from .messages import FLUID_PRESSURE, JOINT_STATE, ns_seconds, typestore, WRENCH_STAMPED
from ..core.names import JOINT_NAMES, PRESSURE_LINES, pressure_topic, STROKE_NAMES

if TYPE_CHECKING:
    from collections.abc import Callable, Collection, Iterable, Iterator, Sequence
    from os import PathLike

    from numpy.typing import NDArray
    from rosbags.interfaces import Qos

    BagPath = str | PathLike[str]

try:  # rosbags' sqlite3 storage reads through apsw
    import apsw
    _APSW_ERRORS: tuple[type[BaseException], ...] = (apsw.Error,)
except ImportError:  # pragma: no cover
    _APSW_ERRORS = ()

T = TypeVar('T')

#: Relative topic of the stroke sensors (sensor_msgs/JointState).
STROKES_TOPIC = 'strokes'
#: Relative ground-truth topics written by the cycle synthesizer.
TRUTH_JOINT_STATES_TOPIC = 'truth/joint_states'
TRUTH_DIGGING_FORCE_TOPIC = 'truth/digging_force'
TRUTH_LOAD_TOTAL_TOPIC = 'truth/load/total'

#: Errors of rosbags' storage back ends (and of damaged files) while a bag is read.
READ_ERRORS: tuple[type[BaseException], ...] = (
    ReaderError, SerdeError, MessageDecodeError, sqlite3.Error, *_APSW_ERRORS, OSError,
    EOFError, struct.error, LookupError, ValueError, TypeError, AssertionError,
    ArithmeticError, MemoryError,
)


# --------------------------------------------------------------------------- opening


@contextmanager
def open_bag(path: BagPath) -> Iterator[Reader]:
    """Open a bag with rosbags.

    Args:
        path: A rosbag2 folder (MCAP or sqlite3), or a single ``.mcap`` / ``.db3`` file.

    Yields:
        The open ``rosbags.rosbag2.Reader``.

    Raises:
        BagError: The bag does not exist, is not a bag, or is damaged.  Errors of the
            kinds in ``READ_ERRORS`` raised inside the ``with`` block (by iterating
            messages of a damaged file, say) are turned into ``BagError`` too.

    """
    bag = Path(path)
    if not bag.exists():
        raise BagError.about(path, 'no such rosbag2 folder')
    if bag.is_dir() and not (bag / 'metadata.yaml').is_file():
        raise BagError.about(path, 'not a rosbag2 folder (no metadata.yaml)')
    try:
        reader = Reader(bag)
        reader.open()
    except PermissionError as exc:
        raise BagError.about(path, f'permission denied: {one_line(exc)}') from None
    except Exception as exc:  # anything rosbags raises on a damaged bag
        raise BagError.corrupt(path, exc) from None
    try:
        yield reader
    except BagError:
        raise
    except READ_ERRORS as exc:
        raise BagError.corrupt(path, exc) from None
    finally:
        with suppress(Exception):  # closing a damaged bag may fail; nothing to keep
            reader.close()


def _key(topic: str) -> str:
    """Topic name without leading ``/`` (bags store absolute names)."""
    return topic.lstrip('/')


def _namespace_prefix(namespace: str | None) -> str | None:
    if namespace is None:
        return None
    stripped = namespace.strip('/')
    return f'{stripped}/' if stripped else ''


def _by_topic(connections: Iterable[Connection]) -> dict[str, list[Connection]]:
    topics: dict[str, list[Connection]] = {}
    for conn in connections:
        topics.setdefault(_key(conn.topic), []).append(conn)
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
        key[:-len(STROKES_TOPIC)] for key in map(_key, topics)
        if key == STROKES_TOPIC or key.endswith('/' + STROKES_TOPIC)
    })
    if len(prefixes) > 1:
        shown = ', '.join('/' + p.rstrip('/') for p in prefixes)
        raise BagError.about(
            path, f'strokes under several namespaces ({shown}); choose one with namespace')
    return prefixes[0] if prefixes else ''


# --------------------------------------------------------------------------- records


class PressureSeries(NamedTuple):
    """One pressure line as recorded."""

    stamp: NDArray[np.float64]
    """Header stamps (s), shape (M,)."""
    recv: NDArray[np.float64]
    """Bag receive times (s), shape (M,)."""
    value: NDArray[np.float64]
    """Pressure (Pa), shape (M,)."""


class JointStateSeries(NamedTuple):
    """A JointState topic with its entries in a fixed column order."""

    stamp: NDArray[np.float64]
    """Header stamps (s), shape (K,)."""
    recv: NDArray[np.float64]
    """Bag receive times (s), shape (K,)."""
    position: NDArray[np.float64]
    """Shape (K, 4), NaN in invalid rows."""
    velocity: NDArray[np.float64]
    """Shape (K, 4), NaN in invalid rows or where the message had no velocities."""
    effort: NDArray[np.float64]
    """Shape (K, 4), NaN in invalid rows or where the message had no efforts."""
    valid: NDArray[np.bool_]
    """Shape (K,): names exactly the expected ones and array lengths consistent."""


class WrenchSeries(NamedTuple):
    """A WrenchStamped topic."""

    stamp: NDArray[np.float64]
    """Header stamps (s), shape (K,)."""
    recv: NDArray[np.float64]
    """Bag receive times (s), shape (K,)."""
    force: NDArray[np.float64]
    """Shape (K, 3), N."""
    torque: NDArray[np.float64]
    """Shape (K, 3), N m."""


@dataclass
class SensorRecording:
    """The sensor inputs of one bag (and the synthesizer's ground truth, if recorded).

    Rows are in bag order (receive time).  ``strokes`` columns follow ``STROKE_NAMES``,
    mapped by name whatever the order in the message.  A ``strokes`` message whose names
    are not exactly ``STROKE_NAMES`` (missing, duplicated or unknown names), whose
    ``position`` has not one value per name, or whose ``velocity`` / ``effort`` is neither
    empty nor one value per name, gives a row of NaN and ``stroke_valid[i] = False``; its
    stamps are still filled in.  Values of valid rows are as recorded (they may be
    non-finite if the sensor sent that).
    """

    path: str
    namespace: str
    """Prefix of the topics in the bag, e.g. ``excavator_7/``; ``''`` for the root."""
    stroke_stamp: NDArray[np.float64]
    """Header stamps of ``strokes`` (s), shape (N,)."""
    stroke_recv: NDArray[np.float64]
    """Bag receive times of ``strokes`` (s), shape (N,)."""
    strokes: NDArray[np.float64]
    """Shape (N, 4): swing angle (rad), boom, stick, bucket cylinder lengths (m)."""
    stroke_valid: NDArray[np.bool_]
    """Shape (N,)."""
    pressures: dict[str, PressureSeries]
    """One series per line, keyed and ordered as ``PRESSURE_LINES``."""
    topics_found: tuple[str, ...]
    """Absolute names of the topics read, as in the bag."""
    truth_joint_states: JointStateSeries | None = None
    """``truth/joint_states`` in ``JOINT_NAMES`` order, if recorded."""
    truth_digging_force: WrenchSeries | None = None
    """``truth/digging_force``, if recorded."""
    truth_load_total: WrenchSeries | None = None
    """``truth/load/total``, if recorded."""
    start_ns: int = field(default=0)
    """Bag time of the first message of the bag (ns)."""

    @property
    def n_strokes(self) -> int:
        """Number of ``strokes`` messages."""
        return int(self.stroke_stamp.size)


# --------------------------------------------------------------------------- reading


def _check_type(path: BagPath, conns: Sequence[Connection], expected: str) -> None:
    for conn in conns:
        if conn.msgtype == expected:
            continue
        if conn.msgtype not in typestore().fielddefs:
            raise BagError.about(path, f'unknown message type {conn.msgtype} on {conn.topic}')
        raise BagError.about(
            path, f'topic {conn.topic} has type {conn.msgtype}, expected {expected}')


def _collect(
    reader: Reader,
    wanted: dict[str, list[Connection]],
) -> dict[str, tuple[list[bytes], NDArray[np.int64]]]:
    """Raw payloads and bag times of the wanted topics, in one pass over the bag.

    The cyclic garbage collector is paused meanwhile: the hundreds of thousands of
    payloads kept alive would otherwise make it rescan them again and again, which costs
    more than the decoding.
    """
    lists: dict[str, tuple[list[bytes], list[int]]] = {key: ([], []) for key in wanted}
    appenders = {}
    for key, group in wanted.items():
        payloads, times = lists[key]
        for conn in group:
            appenders[conn.id] = (payloads.append, times.append)
    conns = [conn for group in wanted.values() for conn in group]
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        for conn, timestamp, raw in reader.messages(connections=conns):
            add_payload, add_time = appenders[conn.id]
            add_payload(raw)
            add_time(timestamp)
    finally:
        if was_enabled:
            gc.enable()
    return {key: (payloads, np.asarray(times, dtype=np.int64))
            for key, (payloads, times) in lists.items()}


def _decode(path: BagPath, topic: str, func: Callable[..., T], *args: object) -> T:
    try:
        return func(*args)
    except MessageDecodeError as exc:
        raise BagError.corrupt(path, f'{topic}, {exc}') from None


def sensor_connections(reader: Reader, path: BagPath, namespace: str | None, *,
                       truth: bool = True) -> tuple[str, dict[str, list[Connection]]]:
    """The namespace prefix and the connections of the sensor topics of an open bag.

    Args:
        reader: The open bag.
        path: The bag, for messages.
        namespace: As for :func:`read_sensor_recording`.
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


def read_sensor_recording(path: BagPath, *, namespace: str | None = None) -> SensorRecording:
    """Read the stroke and pressure sensors (and any ground truth) of a bag.

    Args:
        path: A rosbag2 folder (MCAP or sqlite3).
        namespace: Namespace of the machine's topics (``excavator_7``, ``/excavator_7/``;
            ``''`` or ``/`` for the root).  None: the single prefix under which
            ``strokes`` appears.

    Returns:
        The recording.

    Raises:
        BagError: The bag cannot be read, lacks ``strokes`` or a pressure topic (all
            missing ones are named), a topic has another type than expected or an
            unknown one, or a message cannot be decoded.

    """
    with open_bag(path) as reader:
        prefix, wanted = sensor_connections(reader, path, namespace)
        try:
            raw = _collect(reader, wanted)
        except Exception as exc:  # whatever rosbags raises on damaged data
            raise BagError.corrupt(path, exc) from None
        start_ns = int(reader.start_time) if reader.message_count else 0

    payloads, times = raw[STROKES_TOPIC]
    strokes = _decode(path, '/' + prefix + STROKES_TOPIC, decode_joint_states, payloads,
                      STROKE_NAMES)
    pressures = {}
    for line in PRESSURE_LINES:
        name = pressure_topic(line)
        line_payloads, line_times = raw[name]
        decoded = _decode(path, '/' + prefix + name, decode_fluid_pressures, line_payloads)
        pressures[line] = PressureSeries(decoded.stamp, ns_seconds(line_times),
                                         decoded.fluid_pressure)
    recording = SensorRecording(
        path=str(path),
        namespace=prefix,
        stroke_stamp=strokes.stamp,
        stroke_recv=ns_seconds(times),
        strokes=strokes.position,
        stroke_valid=strokes.valid,
        pressures=pressures,
        topics_found=tuple(sorted({c.topic for group in wanted.values() for c in group})),
        start_ns=start_ns,
    )
    if TRUTH_JOINT_STATES_TOPIC in raw:
        truth_payloads, truth_times = raw[TRUTH_JOINT_STATES_TOPIC]
        joints = _decode(path, '/' + prefix + TRUTH_JOINT_STATES_TOPIC, decode_joint_states,
                         truth_payloads, JOINT_NAMES)
        recording.truth_joint_states = JointStateSeries(
            joints.stamp, ns_seconds(truth_times), joints.position, joints.velocity,
            joints.effort, joints.valid)
    for name, attr in ((TRUTH_DIGGING_FORCE_TOPIC, 'truth_digging_force'),
                       (TRUTH_LOAD_TOTAL_TOPIC, 'truth_load_total')):
        if name in raw:
            wrench_payloads, wrench_times = raw[name]
            wrenches = _decode(path, '/' + prefix + name, decode_wrenches, wrench_payloads)
            setattr(recording, attr, WrenchSeries(
                wrenches.stamp, ns_seconds(wrench_times), wrenches.force, wrenches.torque))
    return recording


# --------------------------------------------------------------------------- replay


class RawMessage(NamedTuple):
    """One message as stored in a bag."""

    topic: str
    msgtype: str
    timestamp_ns: int
    raw: bytes
    connection: Connection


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


def iter_raw(
    path: BagPath,
    topics: Iterable[str] | None = None,
    *,
    start_ns: int | None = None,
    stop_ns: int | None = None,
) -> Iterator[RawMessage]:
    """Stream the raw messages of a bag in bag-time order, for replay.

    Args:
        path: A rosbag2 folder.
        topics: Topic names to play (with or without leading ``/``); all if None.
        start_ns: Only messages at or after this bag time (ns).
        stop_ns: Only messages before this bag time (ns).

    Yields:
        ``RawMessage(topic, msgtype, timestamp_ns, raw, connection)``; ``raw`` is the CDR
        payload as stored (publish it as serialized bytes).

    Raises:
        BagError: The bag cannot be read (also raised in the middle of the iteration if
            the file is damaged there), or a requested topic does not exist.

    """
    with open_bag(path) as reader:
        conns = list(reader.connections)
        if topics is not None:
            keys = {_key(t) for t in topics}
            known = {_key(c.topic) for c in conns}
            if unknown := sorted(keys - known):
                raise BagError(f"bag '{path}' lacks the topics {', '.join(unknown)}")
            conns = [c for c in conns if _key(c.topic) in keys]
        if not conns:
            return
        messages = reader.messages(conns, start_ns, stop_ns)
        while True:
            try:
                conn, timestamp, raw = next(messages)
            except StopIteration:
                return
            except Exception as exc:  # whatever rosbags raises on damaged data
                raise BagError.corrupt(path, exc) from None
            yield RawMessage(conn.topic, conn.msgtype, timestamp,
                             raw if isinstance(raw, bytes) else bytes(raw), conn)


# --------------------------------------------------------------------------- QoS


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
