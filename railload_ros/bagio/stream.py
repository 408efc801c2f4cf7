# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The sensor topics of a bag in batches, for an analysis whose memory must not grow
with the bag's length.

:func:`iter_sensor_batches` makes one pass over the bag (as
:func:`railload_ros.bagio.reader.read_sensor_recording` does) but decodes and hands on
the payloads every ``batch`` ``strokes`` messages, so only one batch of raw payloads is
held at a time.  The ground-truth topics are not read.
"""

from __future__ import annotations

from typing import NamedTuple, TYPE_CHECKING

import numpy as np

from .errors import BagError
from .reader import bag_messages, open_bag
from .topics import sensor_connections, STROKES_TOPIC
from ..cdr.columns import decode_fluid_pressures, decode_joint_states, MessageDecodeError
from ..core.names import PRESSURE_LINES, pressure_topic, STROKE_NAMES

if TYPE_CHECKING:
    from collections.abc import Iterator

    from numpy.typing import NDArray

    from .reader import BagPath


class SensorBatch(NamedTuple):
    """The sensor messages of one stretch of the bag, in bag order."""

    stroke_stamp: NDArray[np.float64]
    """Header stamps of ``strokes`` (s), shape (K,)."""
    strokes: NDArray[np.float64]
    """Shape (K, 4) in ``STROKE_NAMES`` order; NaN rows where the message was bad."""
    pressure_stamp: tuple[NDArray[np.float64], ...]
    """Per line (``PRESSURE_LINES`` order), the header stamps of its readings (s)."""
    pressure: tuple[NDArray[np.float64], ...]
    """Per line, the readings (Pa)."""


def _decoded(path: BagPath, prefix: str, strokes: list[bytes],
             lines: list[list[bytes]]) -> SensorBatch:
    try:
        decoded = decode_joint_states(strokes, STROKE_NAMES)
        positions = np.array(decoded.position, dtype=float)
        positions[~np.asarray(decoded.valid, dtype=bool)] = np.nan
        pressures = [decode_fluid_pressures(payloads) for payloads in lines]
    except MessageDecodeError as exc:
        raise BagError.corrupt(path, f'/{prefix}: {exc}') from None
    return SensorBatch(np.asarray(decoded.stamp, dtype=float), positions,
                       tuple(np.asarray(p.stamp, dtype=float) for p in pressures),
                       tuple(np.asarray(p.fluid_pressure, dtype=float) for p in pressures))


def iter_sensor_batches(path: BagPath, *, namespace: str | None = None,
                        batch: int = 8192) -> Iterator[SensorBatch]:
    """Stream the ``strokes`` and pressure messages of a bag, ``batch`` strokes at a time.

    Args:
        path: A rosbag2 folder (MCAP or sqlite3).
        namespace: As for :func:`railload_ros.bagio.reader.read_sensor_recording`.
        batch: ``strokes`` messages per batch (the pressure messages read meanwhile
            come with them).

    Yields:
        :class:`SensorBatch` in bag order; the last one may be shorter (or hold only
        pressure readings).

    Raises:
        BagError: As ``read_sensor_recording``, also in the middle of the iteration if
            the file is damaged there.
    """
    with open_bag(path) as reader:
        prefix, wanted = sensor_connections(reader, path, namespace, truth=False)
        strokes: list[bytes] = []
        lines: list[list[bytes]] = [[] for _ in PRESSURE_LINES]
        target = {conn.id: strokes for conn in wanted[STROKES_TOPIC]}
        for line, payloads in zip(PRESSURE_LINES, lines):
            target.update({conn.id: payloads for conn in wanted[pressure_topic(line)]})
        conns = [c for group in wanted.values() for c in group]
        for conn, _, raw in bag_messages(reader, path, conns):
            target[conn.id].append(raw)
            if len(strokes) >= batch:
                out = _decoded(path, prefix, strokes, lines)
                strokes.clear()
                for payloads in lines:
                    payloads.clear()
                yield out
        if strokes or any(lines):
            yield _decoded(path, prefix, strokes, lines)
