# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Writing rosbag2 bags (version 9, MCAP or sqlite3) with rosbags.

Example::

    with BagWriter('bags/demo', storage='mcap') as bag:
        bag.add_topic('strokes', JOINT_STATE, qos='sensor')
        bag.write('strokes', t_ns, joint_state_msg(t, STROKE_NAMES, lengths))
        bag.write_fluid_pressures_bulk('pressure/boom_head', stamps, pressures)

Topic names are stored absolute: a relative name gets a leading ``/`` (the root
namespace), as ``ros2 bag record`` stores it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal, TYPE_CHECKING

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer

from .batches import fluid_pressure_batch, joint_state_batch, wrench_batch
from .errors import BagError, one_line
from railload_ros.cdr.typestore import FLUID_PRESSURE, JOINT_STATE, typestore, WRENCH_STAMPED
from .qos import qos_profile, QosName
from .topics import absolute_topic

if TYPE_CHECKING:
    from collections.abc import Sequence
    from os import PathLike
    import sys
    from types import TracebackType

    from rosbags.interfaces import Connection, Qos

    from .batches import Batch

    if sys.version_info >= (3, 11):
        from typing import Self
    else:
        from typing_extensions import Self

    #: A kind of profile (``qos_profile``) or the profiles themselves.
    QosSetting = QosName | Sequence[Qos]


class BagWriter:
    """A rosbag2 bag (version 9) being written; use it as a context manager.

    On leaving the ``with`` block normally the bag is closed and ``metadata.yaml`` is
    written; after an exception the bag is aborted (left without metadata).

    Raises:
        BagError: The bag cannot be created or written (the path exists, unknown storage,
            a topic added twice or not added, a message that does not serialize, ...).

    """

    def __init__(
        self,
        path: str | PathLike[str],
        *,
        storage: Literal['mcap', 'sqlite3'] = 'mcap',
    ) -> None:
        """Prepare a new bag folder at ``path`` (which must not exist yet).

        Args:
            path: The rosbag2 folder to create.
            storage: ``mcap`` or ``sqlite3``.

        """
        self.path = Path(path)
        plugins = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}
        if storage not in plugins:
            raise BagError.about(path, f'unknown storage {storage!r}; use mcap or sqlite3')
        if self.path.exists():
            raise BagError.about(path, 'exists already, not overwriting')
        self.storage = storage
        self._writer = Writer(self.path, version=9, storage_plugin=plugins[storage])
        self._connections: dict[str, Connection] = {}
        self._is_open = False

    # ------------------------------------------------------------------ lifecycle

    def open(self) -> None:
        """Create the bag (called by ``__enter__``)."""
        try:
            self._writer.open()
        except Exception as exc:  # rosbags WriterError, OSError, ...
            raise BagError.about(self.path, f'cannot create: {one_line(exc)}') from None
        self._is_open = True

    def close(self) -> None:
        """Close the bag and write ``metadata.yaml`` (called by ``__exit__``)."""
        if not self._is_open:
            return
        self._is_open = False
        try:
            self._writer.close()
        except Exception as exc:
            raise BagError.about(self.path, f'cannot close: {one_line(exc)}') from None

    def abort(self) -> None:
        """Stop writing without metadata (the bag is then unusable)."""
        self._is_open = False
        self._writer.abort()

    def __enter__(self) -> Self:
        """Open the bag."""
        self.open()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc_val: BaseException | None,
        exc_tb: TracebackType | None,
    ) -> Literal[False]:
        """Close the bag, or abort it if the block raised."""
        if exc_type is None:
            self.close()
        else:
            self.abort()
        return False

    # ------------------------------------------------------------------ topics

    @property
    def topics(self) -> dict[str, str]:
        """Message type of every added topic, by absolute topic name."""
        return {name: conn.msgtype for name, conn in self._connections.items()}

    def add_topic(
        self,
        topic: str,
        msgtype: str,
        qos: QosSetting = 'reliable',
    ) -> str:
        """Add a topic with its offered QoS.

        Args:
            topic: Topic name; relative names are stored with a leading ``/``.
            msgtype: Message type, e.g. ``sensor_msgs/msg/JointState`` (must be known to
                the Jazzy typestore).
            qos: ``sensor`` (inputs), ``reliable`` (outputs), ``latched`` (``lift_off``), or
                a list of ``rosbags.interfaces.Qos``.

        Returns:
            The absolute topic name.

        Raises:
            BagError: The topic exists already or the message type is unknown.

        """
        self._check_open()
        name = absolute_topic(topic)
        if name in self._connections:
            raise BagError.about(self.path, f'topic {name} added twice')
        if msgtype not in typestore().fielddefs:
            raise BagError.about(self.path, f'unknown message type {msgtype} on {name}')
        profiles = [qos_profile(qos)] if isinstance(qos, str) else list(qos)
        try:
            conn = self._writer.add_connection(
                name, msgtype, typestore=typestore(), offered_qos_profiles=profiles)
        except Exception as exc:
            raise BagError.about(self.path, f'cannot add {name}: {one_line(exc)}') from None
        self._connections[name] = conn
        return name

    def _check_open(self) -> None:
        if not self._is_open:
            raise BagError.about(self.path, 'writer is not open (use it in a with block)')

    def _connection(self, topic: str) -> Connection:
        self._check_open()
        try:
            return self._connections[absolute_topic(topic)]
        except KeyError:
            raise BagError.about(
                self.path, f'topic {absolute_topic(topic)} was not added') from None

    def _ensure(self, topic: str, msgtype: str, qos: QosSetting) -> None:
        name = absolute_topic(topic)
        if name not in self._connections:
            self.add_topic(name, msgtype, qos)
        elif self._connections[name].msgtype != msgtype:
            raise BagError.about(
                self.path, f'topic {name} has type {self._connections[name].msgtype}, '
                f'not {msgtype}')

    # ------------------------------------------------------------------ writing

    def write(self, topic: str, timestamp_ns: int, msg: object) -> None:
        """Serialize a message with the Jazzy typestore and write it.

        Args:
            topic: An added topic.
            timestamp_ns: Bag (receive) time in ns.
            msg: A message object of the topic's type (e.g. from ``joint_state_msg``).

        Raises:
            BagError: Topic not added, or the message does not serialize as its type.

        """
        conn = self._connection(topic)
        msgtype = getattr(msg, '__msgtype__', conn.msgtype)
        if msgtype != conn.msgtype:
            raise BagError.about(
                self.path, f'a {msgtype} written to {conn.topic}, which has {conn.msgtype}')
        try:
            raw = typestore().serialize_cdr(msg, conn.msgtype, little_endian=True)
        except Exception as exc:
            raise BagError.about(
                self.path, f'cannot serialize a {conn.msgtype} for {conn.topic}: '
                f'{one_line(exc)}') from None
        self._writer.write(conn, int(timestamp_ns), raw)

    def write_raw(self, topic: str, timestamp_ns: int, raw: bytes | memoryview) -> None:
        """Write an already serialized CDR payload.

        Args:
            topic: An added topic.
            timestamp_ns: Bag (receive) time in ns.
            raw: The payload (with its 4-byte encapsulation header).

        """
        self._writer.write(self._connection(topic), int(timestamp_ns), raw)

    def write_batches(self, *batches: Batch) -> int:
        """Write batches of serialized messages, interleaved in bag-time order.

        Messages with equal times keep the order of the batches (stable merge), so a
        sample's ``strokes`` can precede its pressures.  The topics must have been added.

        Args:
            batches: The batches.

        Returns:
            Number of messages written.

        """
        conns = [self._connection(batch.topic) for batch in batches]
        for batch in batches:
            if len(batch.payloads) != len(batch.timestamps_ns):
                raise BagError.about(
                    self.path, f'batch for {batch.topic}: {len(batch.payloads)} payloads, '
                    f'{len(batch.timestamps_ns)} times')
        if not batches:
            return 0
        times = np.concatenate(
            [np.asarray(b.timestamps_ns, dtype=np.int64).reshape(-1) for b in batches])
        source = np.concatenate(
            [np.full(len(b.payloads), i, dtype=np.intp) for i, b in enumerate(batches)])
        within = np.concatenate([np.arange(len(b.payloads), dtype=np.intp) for b in batches])
        order = np.argsort(times, kind='stable')
        write = self._writer.write
        payloads = [b.payloads for b in batches]
        for t, s, k in zip(times[order].tolist(), source[order].tolist(),
                           within[order].tolist()):
            write(conns[s], t, payloads[s][k])
        return int(times.size)

    # The bulk writers encode with numpy and write many messages of one topic, adding
    # the topic with ``qos`` if it was not added before; the other arguments are those of
    # the batch builders (railload_ros.bagio.batches).  They return the number written.
    # To interleave several topics in time order, build batches and use write_batches.

    def write_joint_states_bulk(self, topic: str, *args: Any, qos: QosSetting = 'sensor',
                                **kwargs: Any) -> int:
        """Write JointState messages with the same names (see ``joint_state_batch``)."""
        self._ensure(topic, JOINT_STATE, qos)
        return self.write_batches(joint_state_batch(topic, *args, **kwargs))

    def write_fluid_pressures_bulk(self, topic: str, *args: Any, qos: QosSetting = 'sensor',
                                   **kwargs: Any) -> int:
        """Write FluidPressure messages (see ``fluid_pressure_batch``)."""
        self._ensure(topic, FLUID_PRESSURE, qos)
        return self.write_batches(fluid_pressure_batch(topic, *args, **kwargs))

    def write_wrenches_bulk(self, topic: str, *args: Any, qos: QosSetting = 'reliable',
                            **kwargs: Any) -> int:
        """Write WrenchStamped messages of one frame (see ``wrench_batch``)."""
        self._ensure(topic, WRENCH_STAMPED, qos)
        return self.write_batches(wrench_batch(topic, *args, **kwargs))
