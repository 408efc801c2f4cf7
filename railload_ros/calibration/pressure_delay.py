# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""How much the pressure readings lag the strokes, from the free-air calibration recordings.

A transducer's own lag, its sampling instant's skew and the bus frames that carry it
make a pressure reading describe the machine a little before its stamp.  Joined by
stamp with the strokes, the torques then belong to an earlier motion than the rates and
accelerations, and in free air (no soil, no test load) the digging resistance W the
model leaves over is no longer zero.  For each recording with no test load, the chain
runs offline (the centred filter: no lag of its own) with each line's readings
interpolated (linearly) at the strokes' stamps plus a delay d, for d on a grid of
:data:`COARSE` from 0 to :data:`MAX_DELAY`, then of :data:`STEP` around the best.  The
delay is the one with the smallest RMS of |W| (each component a centred mean over
``rates.offline_window``: the pressures' noise averaged out, which interpolation between
two readings would otherwise lower at fractional delays) over the samples with the
cutting edge above ``ground_height``, refined by the parabola through its neighbours.

Interpolated, the delay is found finer than the sampling period; the live join then
takes the nearest reading, so what the monitor compensates is the delay to within half
the pressures' period.  One delay for every line: the lines' own skews (a few ms apart)
are not told apart.  The monitor joins each strokes sample with the readings stamped
nearest its stamp plus ``ingest.pressure_delay`` (:mod:`railload_ros.core.join`), which
delays its output by as much.
"""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike

import numpy as np

from railload_ros.analysis import arrays_from_recording
from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.core.chain import Chain
from railload_ros.core.names import PRESSURE_LINES
from railload_ros.core.params import MachineParams

#: The longest delay tried [s] (the ingest.pressure_delay's upper bound).
MAX_DELAY = 0.1
#: The steps of the coarse and the fine grid [s].
COARSE, STEP = 0.01, 0.0025


@dataclass
class DelayResult:
    """:func:`identify_pressure_delay`'s result."""

    delay: float
    """The identified delay [s] (0 if there was no recording to identify it from)."""
    grid: np.ndarray
    """The delays tried [s]."""
    rms: np.ndarray
    """RMS of |W| in free air at each, summed in quadrature over the recordings [N]."""
    recordings: int
    """How many recordings (with no test load) it came from."""


def _interpolated(recording, delay: float) -> np.ndarray:
    """(N, 8) each line's readings interpolated at the strokes' stamps plus ``delay``
    (NaN outside a line's readings)."""
    stamps = np.asarray(recording.stroke_stamp, dtype=float) + delay
    out = np.full((len(stamps), len(PRESSURE_LINES)), np.nan)
    for column, line in enumerate(PRESSURE_LINES):
        series = recording.pressures[line]
        order = np.argsort(series.stamp, kind="stable")
        times = np.asarray(series.stamp, dtype=float)[order]
        if times.size:
            out[:, column] = np.interp(stamps, times,
                                       np.asarray(series.fluid_pressure, dtype=float)[order],
                                       left=np.nan, right=np.nan)
    return out


def _smoothed(values: np.ndarray, stamps: np.ndarray, window: float) -> np.ndarray:
    """(N, k) centred moving mean over ``window`` [s] (NaN within half of it of the ends):
    the pressures' noise averaged out of W, the slow error of a misalignment kept."""
    steps = np.diff(stamps)
    count = max(1, int(round(window / float(np.median(steps[steps > 0]))))) | 1
    kernel = np.ones(count) / count
    out = np.full(values.shape, np.nan)
    half = count // 2
    for column in range(values.shape[1]):
        out[half:len(values) - half, column] = np.convolve(values[:, column], kernel, "valid")
    return out


def free_air_rms(params: MachineParams, recordings: list, delays: np.ndarray,
                 ground_height: float) -> np.ndarray:
    """RMS of |W| [N] over the free-air samples of ``recordings`` (SensorRecording) with
    the pressures taken ``delay`` later, for each of ``delays``."""
    chain = Chain(params)
    inputs = [arrays_from_recording(recording, params) for recording in recordings]
    out = np.zeros(len(delays))
    for index, delay in enumerate(delays):
        squares, count = 0.0, 0
        for recording, arrays in zip(recordings, inputs):
            result = chain.batch(arrays.stamps, arrays.strokes,
                                 _interpolated(recording, float(delay)))
            w = np.linalg.norm(_smoothed(result.digging_force, arrays.stamps,
                                         params.offline_window), axis=1)
            keep = result.valid & np.isfinite(w) & (result.edge[:, 2] > ground_height)
            squares += float(np.sum(w[keep] ** 2))
            count += int(keep.sum())
        out[index] = np.sqrt(squares / count) if count else np.nan
    return out


def identify_pressure_delay(params: MachineParams,
                            recordings: list[tuple[str | PathLike[str], float]], *,
                            ground_height: float = 0.0,
                            namespace: str | None = None) -> DelayResult:
    """The pressures' delay against the strokes (module docstring) from the recordings
    (path, test load [kg]) with no test load, analysed with ``params`` (the calibrated
    machine)."""
    empty = [read_sensor_recording(str(path), namespace=namespace)
             for path, load in recordings if load == 0.0]
    if not empty:
        return DelayResult(0.0, np.zeros(0), np.zeros(0), 0)
    coarse = np.arange(0.0, MAX_DELAY + 0.5 * COARSE, COARSE)
    first = free_air_rms(params, empty, coarse, ground_height)
    centre = float(coarse[int(np.nanargmin(first))])
    fine = centre + STEP * np.arange(-3, 4)
    fine = fine[(fine >= 0.0) & (fine <= MAX_DELAY + 1e-12)]
    rms = free_air_rms(params, empty, fine, ground_height)
    best = int(np.nanargmin(rms))
    delay = float(fine[best])
    if 0 < best < len(fine) - 1:
        left, middle, right = rms[best - 1:best + 2]
        curvature = left - 2.0 * middle + right
        if curvature > 0:
            delay += 0.5 * STEP * (left - right) / curvature
    grid = np.concatenate([coarse, fine])
    order = np.argsort(grid, kind="stable")
    return DelayResult(min(max(delay, 0.0), MAX_DELAY), grid[order],
                       np.concatenate([first, rms])[order], len(empty))
