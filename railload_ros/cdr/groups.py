# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Payloads of one message type sorted into groups that share one byte layout.

Messages of one topic almost always share one layout (same ``frame_id`` length, same
joint names, same array lengths), so the payloads of one group can be viewed as a
``(K, length)`` ``uint8`` array and each field sliced out at its offset for all K at once
(:mod:`railload_ros.cdr.columns`).  A layout is derived from one template payload and
checked once against ``typestore.deserialize_cdr`` of that template; every payload whose
layout-defining bytes equal the template's is decoded with it.  Anything else (big-endian
payloads, odd layouts, more distinct layouts than ``MAX_LAYOUTS``) is left to
``deserialize_cdr``, one by one.
"""

from __future__ import annotations

from operator import itemgetter
import struct
from typing import NamedTuple, TYPE_CHECKING

import numpy as np
from rosbags.serde import SerdeError

from railload_ros.cdr.typestore import typestore
from railload_ros.cdr.layout import (
    FLUID_PRESSURE,
    HDR,
    Layout,
    layout_of,
    STAMP,
    WRENCH_STAMPED,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    from numpy.typing import NDArray

#: Most distinct layouts decoded in bulk per payload length; the rest are decoded singly.
MAX_LAYOUTS = 64


def _f64_bytes(values: object) -> bytes:
    return np.asarray(values, dtype='<f8').tobytes()


def _agrees(msgtype: str, raw: bytes, layout: Layout) -> bool:
    """Whether the layout reads the template exactly as ``deserialize_cdr`` does."""
    try:
        msg = typestore().deserialize_cdr(raw, msgtype)
    except (SerdeError, ValueError, IndexError, struct.error):
        return False
    stamp = msg.header.stamp  # type: ignore[attr-defined]
    if STAMP.unpack_from(raw, HDR) != (stamp.sec, stamp.nanosec):
        return False

    def same(name: str, values: object) -> bool:
        field = layout.fields[name]
        return raw[field.offset:field.offset + 8 * field.count] == _f64_bytes(values)

    if msgtype == FLUID_PRESSURE:
        return (same('fluid_pressure', msg.fluid_pressure)  # type: ignore[attr-defined]
                and same('variance', msg.variance))  # type: ignore[attr-defined]
    if msgtype == WRENCH_STAMPED:
        wrench = msg.wrench  # type: ignore[attr-defined]
        return (same('force', [wrench.force.x, wrench.force.y, wrench.force.z])
                and same('torque', [wrench.torque.x, wrench.torque.y, wrench.torque.z]))
    return (tuple(msg.name) == layout.names  # type: ignore[attr-defined]
            and all(same(k, getattr(msg, k)) for k in ('position', 'velocity', 'effort')))


class Group(NamedTuple):
    """Payloads of one layout: their indices, their bytes as rows, the layout."""

    index: NDArray[np.intp]  # type: ignore[assignment]
    rows: NDArray[np.uint8]
    layout: Layout


def _subset(payloads: Sequence[bytes], index: NDArray[np.intp]) -> list[bytes]:
    if index.size == 1:
        return [payloads[int(index[0])]]
    return list(itemgetter(*index.tolist())(payloads))


def _same_key(
    rows: NDArray[np.uint8],
    pending: NDArray[np.intp],
    first: int,
    spans: tuple[tuple[int, int], ...],
) -> NDArray[np.bool_]:
    """Which pending rows have the template row's bytes in every key span."""
    candidates = rows if pending.size == rows.shape[0] else rows[pending]
    match = np.ones(pending.size, dtype=bool)
    for start, end in spans:
        match &= (candidates[:, start:end] == rows[first, start:end]).all(axis=1)
    return match


def plan(
    payloads: Sequence[bytes],
    msgtype: str,
    *,
    max_layouts: int = MAX_LAYOUTS,
) -> tuple[list[Group], list[int]]:
    """Sort payloads into groups of one layout each and the rest.

    Args:
        payloads: Raw CDR payloads of one message type.
        msgtype: Their type.
        max_layouts: Most layouts per payload length decoded in bulk.

    Returns:
        The groups (payload indices, ``(K, length)`` byte rows, layout) and the indices of
        the payloads to decode one by one.

    """
    count = len(payloads)
    groups: list[Group] = []
    single: list[int] = []
    if not count:
        return groups, single
    lengths = np.fromiter(map(len, payloads), dtype=np.int64, count=count)
    distinct = np.unique(lengths)
    for length in distinct.tolist():
        if distinct.size == 1:
            index = np.arange(count, dtype=np.intp)
            buf = b''.join(payloads)
        else:
            index = np.flatnonzero(lengths == length)
            buf = b''.join(_subset(payloads, index))
        if length < HDR + 12:
            single.extend(index.tolist())
            continue
        rows = np.frombuffer(buf, dtype=np.uint8).reshape(index.size, length)
        little = (rows[:, 0] == 0) & (rows[:, 1] == 1)
        single.extend(index[~little].tolist())
        pending = np.flatnonzero(little)
        layouts = 0
        while pending.size:
            first = int(pending[0])
            template = rows[first].tobytes()
            layout = layout_of(msgtype, template)
            if layout is None:
                single.append(int(index[first]))
                pending = pending[1:]
                continue
            if layouts >= max_layouts:
                single.extend(index[pending].tolist())
                break
            layouts += 1
            match = _same_key(rows, pending, first, layout.key)
            members = pending[match]
            pending = pending[~match]
            if not _agrees(msgtype, template, layout):
                single.extend(index[members].tolist())
            elif members.size == rows.shape[0]:
                groups.append(Group(index, rows, layout))
            else:
                groups.append(Group(index[members], rows[members], layout))
    single.sort()
    return groups, single
