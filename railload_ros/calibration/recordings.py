# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Free-air recordings -> the samples the fit uses, with what was dropped and why.

A calibration recording is the machine moving in free air, the bucket empty or
holding a known test load.  Each bag goes through the core's ingest (strokes and
pressures -> joint angles and actuator torques, the same code as the nodes) and the
centred Savitzky-Golay filter for the rates and accelerations.  Dropped, each with a
message: invalid samples (NaN, out of range, stale pressures) and the filter's half
window around them; the half window at each end of a stretch between gaps (longer
than ``rates.max_gap``); and samples with the cutting edge below ``ground_height``
(possible soil contact, where W is not the test load alone).  A bag with fewer than
:data:`MIN_USABLE_FRACTION` of its samples left is refused.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from os import PathLike

import numpy as np

from railload_ros.analysis.sensor_arrays import load_recording, SensorArrays
from railload_ros.core.chain import Chain
from railload_ros.core.params import MachineParams
from railload_ros.core.rates import offline_derivatives, segment_starts
from railload_ros.core.math_namespace import NUMPY


class CalibrationError(ValueError):
    """A recording or weighbridge file the calibration cannot use; one line."""


#: A bag keeping less than this share of its samples is refused.
MIN_USABLE_FRACTION = 0.5


@dataclass
class Samples:
    """The usable samples of one or more recordings (arrays with N rows)."""

    theta: np.ndarray       # (N, 4) [rad]
    rate: np.ndarray        # (N, 4) [rad/s]
    accel: np.ndarray       # (N, 4) [rad/s^2]
    torque: np.ndarray      # (N, 4) measured actuator torques [N*m]
    test_load: np.ndarray   # (N,) the known test load in the bucket [kg]
    rate_wide: np.ndarray   # (N, 4) the rates by a filter twice as wide (noise check)
    accel_wide: np.ndarray  # (N, 4)
    source: np.ndarray      # (N,) index of the recording
    stamps: np.ndarray      # (N,) header stamps [s]
    names: list[str] = field(default_factory=list)
    messages: list[str] = field(default_factory=list)

    @property
    def count(self) -> int:
        """Number of samples."""
        return len(self.theta)

    @staticmethod
    def join(parts: list[Samples]) -> Samples:
        """One set of samples from several recordings (source indices renumbered)."""
        names, messages = [], []
        sources = []
        for part in parts:
            sources.append(part.source + len(names))
            names += part.names
            messages += part.messages
        stack = lambda name: np.concatenate([getattr(p, name) for p in parts])  # noqa: E731
        return Samples(stack("theta"), stack("rate"), stack("accel"), stack("torque"),
                       stack("test_load"), stack("rate_wide"), stack("accel_wide"),
                       np.concatenate(sources), stack("stamps"), names, messages)

    def subset(self, keep: np.ndarray) -> Samples:
        """The samples where ``keep`` is True."""
        return Samples(self.theta[keep], self.rate[keep], self.accel[keep], self.torque[keep],
                       self.test_load[keep], self.rate_wide[keep], self.accel_wide[keep],
                       self.source[keep], self.stamps[keep], list(self.names),
                       list(self.messages))

    def pose_at(self, stamp: float, half_width: float = 0.1) -> tuple:
        """Mean joint angles over +-half_width s around a stamp (a rest pose).

        Raises:
            CalibrationError: no usable sample that close to the stamp.
        """
        near = np.abs(self.stamps - stamp) <= half_width
        if not near.any():
            raise CalibrationError(f"stamp {stamp:.3f} s: no usable sample of the "
                                   f"recordings within {half_width:g} s")
        return tuple(float(v) for v in self.theta[near].mean(axis=0))


def samples_from_arrays(inputs: SensorArrays, params: MachineParams, *, name: str,
                        test_load: float = 0.0, ground_height: float = 0.0) -> Samples:
    """The usable samples of one recording's joined inputs (module docstring).

    Args:
        inputs: stamps, strokes, pressures (``analysis.sensor_arrays``).
        params: the machine (geometry, hydraulics, filter settings).
        name: the recording's name in the messages.
        test_load: mass of the known load in the bucket [kg] (0: empty).
        ground_height: the edge below this [m] may touch the soil: dropped.

    Raises:
        CalibrationError: fewer than MIN_USABLE_FRACTION of the samples are usable.
    """
    chain = Chain(params)
    stamps = np.asarray(inputs.stamps, dtype=float)
    total = len(stamps)
    valid = chain.ingest.check_batch(inputs.strokes, inputs.pressures)
    messages = []
    if not valid.all():
        messages.append(f"{name}: {int((~valid).sum())} of {total} samples invalid (NaN, "
                        "out of range or stale pressure): dropped with the filter's window")
    rows = np.flatnonzero(valid)
    if rows.size < 10:
        raise CalibrationError(f"{name}: only {rows.size} of {total} samples are valid")
    theta, torque, _ = chain.ingest.convert(tuple(inputs.strokes[rows].T),
                                            tuple(inputs.pressures[rows].T), NUMPY)
    theta = np.stack(theta, axis=1)
    torque = np.stack(torque, axis=1)
    t = stamps[rows]
    rate, accel = offline_derivatives(t, theta, window=params.offline_window,
                                      max_gap=params.max_gap)
    rate_wide, accel_wide = offline_derivatives(t, theta, window=2.0 * params.offline_window,
                                                max_gap=params.max_gap)
    keep = np.ones(rows.size, dtype=bool)
    steps = np.diff(t)
    period = float(np.median(steps)) if steps.size else 0.01
    half = int(round(2.0 * params.offline_window / period)) // 2 + 1
    starts = list(segment_starts(t, params.max_gap))
    gaps = len(starts) - 1
    for begin, end in zip(starts, starts[1:] + [rows.size]):
        keep[begin:min(end, begin + half)] = False
        keep[max(begin, end - half):end] = False
    # A dropped invalid sample inside a stretch: its neighbours' derivatives saw it.
    holes = np.flatnonzero(np.diff(rows) > 1)
    for hole in holes:
        keep[max(0, hole - half + 1):hole + half + 1] = False
    if gaps:
        messages.append(f"{name}: {gaps} gap(s) longer than {params.max_gap:g} s: the filter's "
                        "half window dropped on each side")
    geometry = chain.geometry
    edge = geometry.edge_position(theta[:, 1], theta[:, 2], theta[:, 3], NUMPY)
    height = edge.imag + params.swing_axis[2]
    low = keep & (height < ground_height)
    if low.any():
        messages.append(f"{name}: {int(low.sum())} samples with the cutting edge below "
                        f"{ground_height:g} m (possible soil contact, not free air): dropped")
        keep &= ~low
    if keep.sum() < MIN_USABLE_FRACTION * total:
        raise CalibrationError(f"{name}: only {int(keep.sum())} of {total} samples usable "
                               "(digging, gaps or invalid input); record it again in free air")
    theta, rate, accel, torque, t = theta[keep], rate[keep], accel[keep], torque[keep], t[keep]
    rate_wide, accel_wide = rate_wide[keep], accel_wide[keep]
    load = np.full(len(theta), float(test_load))
    return Samples(theta, rate, accel, torque, load, rate_wide, accel_wide,
                   np.zeros(len(theta), dtype=int), t, [name], messages)


def samples_from_bag(path: str | PathLike[str], params: MachineParams, *,
                     test_load: float = 0.0, ground_height: float = 0.0,
                     namespace: str | None = None) -> Samples:
    """:func:`samples_from_arrays` of a rosbag2 folder."""
    inputs = load_recording(path, params, namespace=namespace)
    return samples_from_arrays(inputs, params, name=str(path), test_load=test_load,
                               ground_height=ground_height)
