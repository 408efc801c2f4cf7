"""What :func:`railload_ros.bagio.reader.read_sensor_recording` gives: the sensor series
of one bag as numpy arrays."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple, TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import NDArray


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
