# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Reading rosbag2 bags (MCAP or sqlite3) with rosbags; the sensor recording in bulk.

``read_sensor_recording`` collects the raw CDR payloads of the sensor topics in one pass
over the bag and decodes them with numpy (:mod:`railload_ros.cdr.columns`), which costs a
fraction of the iteration itself.  ``iter_raw`` streams raw messages for replay.  Every
failure surfaces as ``BagError`` with a one-line message.
"""

from __future__ import annotations

from contextlib import contextmanager, suppress
import gc
from pathlib import Path
import sqlite3
import struct
from typing import NamedTuple, TYPE_CHECKING, TypeVar

import numpy as np
from rosbags.rosbag2 import Reader, ReaderError
from rosbags.serde import SerdeError

from .errors import BagError, one_line
from railload_ros.cdr.typestore import ns_seconds
from .sensor_series import JointStateSeries, PressureSeries, SensorRecording, WrenchSeries
from .topics import (
    relative_topic,
    sensor_connections,
    STROKES_TOPIC,
    TRUTH_DIGGING_FORCE_TOPIC,
    TRUTH_JOINT_STATES_TOPIC,
    TRUTH_LOAD_TOTAL_TOPIC,
)
from ..cdr.columns import (
    decode_fluid_pressures,
    decode_joint_states,
    decode_wrenches,
    MessageDecodeError,
)
from ..core.names import JOINT_NAMES, PRESSURE_LINES, pressure_topic, STROKE_NAMES

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable, Iterator, Sequence
    from os import PathLike

    from numpy.typing import NDArray
    from rosbags.interfaces import Connection

    BagPath = str | PathLike[str]

try:  # rosbags' sqlite3 storage reads through apsw
    import apsw
    _APSW_ERRORS: tuple[type[BaseException], ...] = (apsw.Error,)
except ImportError:  # pragma: no cover
    _APSW_ERRORS = ()

T = TypeVar('T')

#: Errors of rosbags' storage back ends (and of damaged files) while a bag is read.
READ_ERRORS: tuple[type[BaseException], ...] = (
    ReaderError, SerdeError, MessageDecodeError, sqlite3.Error, *_APSW_ERRORS, OSError,
    EOFError, struct.error, LookupError, ValueError, TypeError, AssertionError,
    ArithmeticError, MemoryError,
)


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


def bag_messages(
    reader: Reader,
    path: BagPath,
    connections: Sequence[Connection],
    start_ns: int | None = None,
    stop_ns: int | None = None,
) -> Iterator[tuple[Connection, int, bytes]]:
    """``reader.messages`` of an open bag, whatever rosbags raises on damaged data turned
    into ``BagError`` (in the middle of the iteration, where the file is damaged).

    Yields:
        (connection, bag time in ns, raw CDR payload as stored).

    """
    messages = reader.messages(connections, start_ns, stop_ns)
    while True:
        try:
            message = next(messages)
        except StopIteration:
            return
        except Exception as exc:  # whatever rosbags raises on damaged data
            raise BagError.corrupt(path, exc) from None
        yield message


# --------------------------------------------------------------------------- recording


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
        pressures[line] = PressureSeries(**vars(decoded), recv=ns_seconds(line_times))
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
        recording.truth_joint_states = JointStateSeries(**vars(joints),
                                                        recv=ns_seconds(truth_times))
    for name, attr in ((TRUTH_DIGGING_FORCE_TOPIC, 'truth_digging_force'),
                       (TRUTH_LOAD_TOTAL_TOPIC, 'truth_load_total')):
        if name in raw:
            wrench_payloads, wrench_times = raw[name]
            wrenches = _decode(path, '/' + prefix + name, decode_wrenches, wrench_payloads)
            setattr(recording, attr, WrenchSeries(**vars(wrenches),
                                                  recv=ns_seconds(wrench_times)))
    return recording


# --------------------------------------------------------------------------- replay


class RawMessage(NamedTuple):
    """One message as stored in a bag."""

    topic: str
    msgtype: str
    timestamp_ns: int
    raw: bytes
    connection: Connection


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
            keys = {relative_topic(t) for t in topics}
            known = {relative_topic(c.topic) for c in conns}
            if unknown := sorted(keys - known):
                raise BagError(f"bag '{path}' lacks the topics {', '.join(unknown)}")
            conns = [c for c in conns if relative_topic(c.topic) in keys]
        if not conns:
            return
        for conn, timestamp, raw in bag_messages(reader, path, conns, start_ns, stop_ns):
            yield RawMessage(conn.topic, conn.msgtype, timestamp,
                             raw if isinstance(raw, bytes) else bytes(raw), conn)
