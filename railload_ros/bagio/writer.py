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
from typing import Literal, NamedTuple, TYPE_CHECKING

import numpy as np
from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag2 import StoragePlugin, Writer

from .cdr import encode_fluid_pressures, encode_joint_states, encode_wrenches
from .errors import BagError, one_line
from .messages import (
    BOOL,
    bool_msg,
    FLUID_PRESSURE,
    fluid_pressure_msg,
    JOINT_STATE,
    joint_state_msg,
    stamp_ns,
    typestore,
    WRENCH_STAMPED,
    wrench_stamped_msg,
)

if TYPE_CHECKING:
    from collections.abc import Sequence
    from os import PathLike
    import sys
    from types import TracebackType

    from numpy.typing import ArrayLike
    from rosbags.interfaces import Connection

    if sys.version_info >= (3, 11):
        from typing import Self
    else:
        from typing_extensions import Self

__all__ = [
    'BOOL', 'FLUID_PRESSURE', 'JOINT_STATE', 'WRENCH_STAMPED',
    'BagWriter', 'Batch', 'QosName', 'absolute_topic', 'bool_msg', 'fluid_pressure_batch',
    'fluid_pressure_msg', 'joint_state_batch', 'joint_state_msg', 'qos_profile', 'wrench_batch',
    'wrench_stamped_msg',
]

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


def absolute_topic(topic: str) -> str:
    """The topic name with exactly one leading ``/``."""
    return '/' + topic.lstrip('/')


class Batch(NamedTuple):
    """Serialized messages of one topic, ready for ``BagWriter.write_batches``."""

    topic: str
    timestamps_ns: np.ndarray
    """Bag (receive) times, int64 ns, shape (K,)."""
    payloads: Sequence[bytes]
    """CDR payloads, K of them."""


def _receive_times(stamps_s: ArrayLike, recv_ns: ArrayLike | None) -> np.ndarray:
    if recv_ns is None:
        return stamp_ns(np.asarray(stamps_s, dtype=np.float64).reshape(-1))
    return np.asarray(recv_ns, dtype=np.int64).reshape(-1)


def fluid_pressure_batch(
    topic: str,
    stamps_s: ArrayLike,
    pressures_pa: ArrayLike,
    *,
    variance: ArrayLike = 0.0,
    frame_id: str = '',
    recv_ns: ArrayLike | None = None,
) -> Batch:
    """A batch of FluidPressure messages (see ``cdr.encode_fluid_pressures``).

    Args:
        topic: Topic name.
        stamps_s: Header stamps (s), shape (K,).
        pressures_pa: Pressures (Pa), shape (K,).
        variance: Variances, scalar or (K,).
        frame_id: Header frame.
        recv_ns: Bag times (ns), shape (K,); the header stamps if None.

    Returns:
        The batch.

    """
    payloads = encode_fluid_pressures(stamps_s, pressures_pa, variance=variance,
                                      frame_id=frame_id)
    return Batch(topic, _receive_times(stamps_s, recv_ns), payloads)


def joint_state_batch(
    topic: str,
    stamps_s: ArrayLike,
    names: Sequence[str],
    position: ArrayLike,
    *,
    velocity: ArrayLike | None = None,
    effort: ArrayLike | None = None,
    frame_id: str = '',
    recv_ns: ArrayLike | None = None,
) -> Batch:
    """A batch of JointState messages with the same names (see ``cdr.encode_joint_states``).

    Args:
        topic: Topic name.
        stamps_s: Header stamps (s), shape (K,).
        names: Joint names.
        position: Shape (K, len(names)).
        velocity: Shape (K, len(names)), or None for empty velocity arrays.
        effort: Shape (K, len(names)), or None for empty effort arrays.
        frame_id: Header frame.
        recv_ns: Bag times (ns), shape (K,); the header stamps if None.

    Returns:
        The batch.

    """
    payloads = encode_joint_states(stamps_s, names, position, velocity=velocity,
                                   effort=effort, frame_id=frame_id)
    return Batch(topic, _receive_times(stamps_s, recv_ns), payloads)


def wrench_batch(
    topic: str,
    stamps_s: ArrayLike,
    frame_id: str,
    force: ArrayLike,
    torque: ArrayLike | None = None,
    *,
    recv_ns: ArrayLike | None = None,
) -> Batch:
    """A batch of WrenchStamped messages of one frame (see ``cdr.encode_wrenches``).

    Args:
        topic: Topic name.
        stamps_s: Header stamps (s), shape (K,).
        frame_id: Header frame.
        force: Shape (K, 3).
        torque: Shape (K, 3); zero if None.
        recv_ns: Bag times (ns), shape (K,); the header stamps if None.

    Returns:
        The batch.

    """
    payloads = encode_wrenches(stamps_s, frame_id, force, torque)
    return Batch(topic, _receive_times(stamps_s, recv_ns), payloads)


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
        qos: QosName | Sequence[Qos] = 'reliable',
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

    def _ensure(self, topic: str, msgtype: str, qos: QosName | Sequence[Qos]) -> None:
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

    def write_joint_states_bulk(
        self,
        topic: str,
        stamps_s: ArrayLike,
        names: Sequence[str],
        position: ArrayLike,
        *,
        velocity: ArrayLike | None = None,
        effort: ArrayLike | None = None,
        frame_id: str = '',
        recv_ns: ArrayLike | None = None,
        qos: QosName | Sequence[Qos] = 'sensor',
    ) -> int:
        """Encode with numpy and write many JointState messages with the same names.

        The topic is added with ``qos`` if it was not added before.  See
        ``joint_state_batch`` for the arguments; to interleave several topics in time
        order, build batches and use ``write_batches``.

        Returns:
            Number of messages written.

        """
        self._ensure(topic, JOINT_STATE, qos)
        return self.write_batches(joint_state_batch(
            topic, stamps_s, names, position, velocity=velocity, effort=effort,
            frame_id=frame_id, recv_ns=recv_ns))

    def write_fluid_pressures_bulk(
        self,
        topic: str,
        stamps_s: ArrayLike,
        pressures_pa: ArrayLike,
        *,
        variance: ArrayLike = 0.0,
        frame_id: str = '',
        recv_ns: ArrayLike | None = None,
        qos: QosName | Sequence[Qos] = 'sensor',
    ) -> int:
        """Encode with numpy and write many FluidPressure messages.

        The topic is added with ``qos`` if it was not added before.  See
        ``fluid_pressure_batch`` for the arguments.

        Returns:
            Number of messages written.

        """
        self._ensure(topic, FLUID_PRESSURE, qos)
        return self.write_batches(fluid_pressure_batch(
            topic, stamps_s, pressures_pa, variance=variance, frame_id=frame_id,
            recv_ns=recv_ns))

    def write_wrenches_bulk(
        self,
        topic: str,
        stamps_s: ArrayLike,
        frame_id: str,
        force: ArrayLike,
        torque: ArrayLike | None = None,
        *,
        recv_ns: ArrayLike | None = None,
        qos: QosName | Sequence[Qos] = 'reliable',
    ) -> int:
        """Encode with numpy and write many WrenchStamped messages of one frame.

        The topic is added with ``qos`` if it was not added before.  See ``wrench_batch``
        for the arguments.

        Returns:
            Number of messages written.

        """
        self._ensure(topic, WRENCH_STAMPED, qos)
        return self.write_batches(
            wrench_batch(topic, stamps_s, frame_id, force, torque, recv_ns=recv_ns))
