# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A recorded bag -> the chain's input arrays (the join rule of the live ingest).

Every ``strokes`` message is one sample, stamped with its header stamp, in bag order.
Each pressure line is joined to it by :func:`railload_ros.core.join.join_nearest`: the
reading nearest to the strokes stamp, if no further than ``ingest.max_pressure_age``
from it, else NaN (stale).  That is the rule the live ingest applies, so the offline
analysis sees the samples the nodes see.  Rows that cannot be used are kept: a
``strokes`` message with wrong names is a row of NaN strokes, a stale line a NaN
pressure; the chain marks them invalid (load unknown) and the alarm counts them as
raised.
"""

from __future__ import annotations

from os import PathLike
from typing import NamedTuple

import numpy as np

from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.bagio.sensor_series import SensorRecording
from railload_ros.core.join import join_nearest
from railload_ros.core.names import PRESSURE_LINES
from railload_ros.core.params import MachineParams


class AnalysisError(ValueError):
    """A recording that can be read but not analysed (no samples, say); one line."""


class SensorArrays(NamedTuple):
    """The chain's input: one row per ``strokes`` message."""

    stamps: np.ndarray
    """(N,) header stamps of ``strokes`` [s]."""
    strokes: np.ndarray
    """(N, 4) in ``STROKE_NAMES`` order [rad, m]; NaN rows where the message was bad."""
    pressures: np.ndarray
    """(N, 8) in ``PRESSURE_LINES`` order [Pa]; NaN where the line is stale."""


def arrays_from_recording(recording: SensorRecording, params: MachineParams) -> SensorArrays:
    """Join the pressure lines of a recording to its strokes samples.

    Args:
        recording: from :func:`railload_ros.bagio.reader.read_sensor_recording`.
        params: for ``ingest.max_pressure_age`` and ``ingest.pressure_delay``.

    Returns:
        The arrays (copies; the recording is not changed).

    Raises:
        AnalysisError: the recording has no ``strokes`` message.
    """
    stamps = np.asarray(recording.stroke_stamp, dtype=float)
    if stamps.size == 0:
        raise AnalysisError(f"bag '{recording.path}' has no strokes messages")
    strokes = np.array(recording.strokes, dtype=float)
    strokes[~np.asarray(recording.stroke_valid, dtype=bool)] = np.nan
    pressures = np.empty((stamps.size, len(PRESSURE_LINES)))
    for column, line in enumerate(PRESSURE_LINES):
        series = recording.pressures[line]
        pressures[:, column] = join_nearest(
            stamps, np.asarray(series.stamp, dtype=float) - params.pressure_delay,
            series.fluid_pressure, params.max_pressure_age)
    return SensorArrays(stamps, strokes, pressures)


def load_recording(path: str | PathLike[str], params: MachineParams, *,
                   namespace: str | None = None) -> SensorArrays:
    """Read a bag's sensors and join them into the chain's input arrays.

    Args:
        path: a rosbag2 folder (MCAP or sqlite3).
        params: the machine (``ingest.max_pressure_age``).
        namespace: of the machine's topics; None: the one under which ``strokes`` is.

    Returns:
        ``SensorArrays(stamps, strokes, pressures)``.

    Raises:
        BagError: the bag cannot be read or lacks the sensor topics.
        AnalysisError: the bag has no ``strokes`` message.
    """
    return arrays_from_recording(read_sensor_recording(path, namespace=namespace), params)
