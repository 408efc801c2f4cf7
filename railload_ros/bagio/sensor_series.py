# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""What :func:`railload_ros.bagio.reader.read_sensor_recording` gives: the sensor series
of one bag as numpy arrays."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from railload_ros.cdr.columns import FluidPressures, JointStates, Wrenches

if TYPE_CHECKING:
    from numpy.typing import NDArray


# A topic as recorded: its messages decoded (railload_ros.cdr.columns) and the time the
# bag received each.

@dataclass(frozen=True)
class PressureSeries(FluidPressures):
    """One pressure line as recorded."""

    recv: NDArray[np.float64]
    """Bag receive times (s), shape (M,)."""


@dataclass(frozen=True)
class JointStateSeries(JointStates):
    """A JointState topic as recorded, its entries in a fixed column order."""

    recv: NDArray[np.float64]
    """Bag receive times (s), shape (K,)."""


@dataclass(frozen=True)
class WrenchSeries(Wrenches):
    """A WrenchStamped topic as recorded."""

    recv: NDArray[np.float64]
    """Bag receive times (s), shape (K,)."""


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
