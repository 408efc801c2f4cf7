# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""One recorded cycle through the core chain: :func:`analyze`.

bag -> :func:`~railload_ros.analysis.sensor_arrays.load_recording` (the live join) ->
:meth:`railload_ros.core.chain.Chain.batch` (the same chain the nodes run; ``causal``
selects the live causal rate filter, so that the result equals what the nodes
publish) -> phases and summary.
"""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike

import numpy as np

from railload_ros.bagio.info import bag_info
from railload_ros.bagio.reader import iter_raw, read_sensor_recording
from railload_ros.bagio.sensor_series import SensorRecording
from railload_ros.cdr.typestore import IMU, typestore
from railload_ros.core.chain import BatchResult, Chain
from railload_ros.core.params import MachineParams
from railload_ros.core.track_tilt import tilt_series, TiltSettings

from .phases import detect_phases, Phases
from .sensor_arrays import AnalysisError, arrays_from_recording, SensorArrays
from .summary import summarize, Summary


@dataclass
class Analysis:
    """A recording analysed: the inputs, the chain's output per sample and the summary."""

    path: str
    params: MachineParams
    causal: bool
    recording: SensorRecording | None
    """As read (with the ground truth, if the bag has it); None for arrays."""
    inputs: SensorArrays
    result: BatchResult
    t: np.ndarray
    """(N,) [s] from the first sample."""
    phases: Phases
    summary: Summary


def analyze_arrays(inputs: SensorArrays, params: MachineParams, *, causal: bool = False,
                   recording: SensorRecording | None = None, path: str = "",
                   chain: Chain | None = None, ground_height: float = 0.0,
                   gravity: np.ndarray | None = None) -> Analysis:
    """Analyse joined input arrays (see :func:`analyze`); ``gravity``: (N, 3) in
    track_center at each sample (:func:`imu_gravity`), None: the parameters'."""
    chain = chain or Chain(params)
    valid = chain.ingest.check_batch(inputs.strokes, inputs.pressures)
    if not valid.any():
        first = chain.ingest.check(tuple(inputs.strokes[0]), tuple(inputs.pressures[0]))
        where = f"bag '{path}': " if path else ""
        raise AnalysisError(f"{where}none of the {len(valid)} strokes samples is valid "
                            f"(the first: {first or 'invalid'})")
    result = chain.batch(inputs.stamps, inputs.strokes, inputs.pressures, causal=causal,
                         gravity=gravity)
    t = inputs.stamps - inputs.stamps[0]
    phases = detect_phases(t, result.theta, result.edge, ground_height=ground_height)
    summary = summarize(result, t, phases, params, causal=causal, ground_height=ground_height)
    return Analysis(path=path, params=params, causal=causal, recording=recording,
                    inputs=inputs, result=result, t=t, phases=phases, summary=summary)


def analyze(path: str | PathLike[str], params: MachineParams, causal: bool = False, *,
            namespace: str | None = None, ground_height: float = 0.0) -> Analysis:
    """Read a bag and run it through the chain.

    Args:
        path: a rosbag2 folder with ``strokes`` and the eight ``pressure/<line>`` topics.
        params: the machine.
        causal: rates by the live causal filter (``Chain.batch(causal=True)``), so the
            result equals the nodes' output; else the centred offline filter.
        namespace: of the machine's topics (None: where ``strokes`` is).
        ground_height: the cutting edge below this [m] counts as digging (phases).

    Returns:
        :class:`Analysis`.

    Raises:
        BagError: unreadable bag, missing topics, wrong or unknown message types.
        AnalysisError: no samples, or not one valid sample.
        KinematicsError: strokes the linkage cannot reach.
    """
    recording = read_sensor_recording(path, namespace=namespace)
    inputs = arrays_from_recording(recording, params)
    gravity = imu_gravity(path, recording.namespace, params, inputs.stamps)
    return analyze_arrays(inputs, params, causal=causal, recording=recording, path=str(path),
                          ground_height=ground_height, gravity=gravity)


def imu_gravity(path: str | PathLike[str], namespace: str, params: MachineParams,
                stamps: np.ndarray) -> np.ndarray | None:
    """(N, 3) gravity in track_center at ``stamps`` from the bag's undercarriage IMU
    (``<namespace>imu``), by the live rule (core.track_tilt: each sample sees the IMU
    samples stamped up to its own; NaN where that makes the load unknown); None when the
    file reads no IMU (``imu.input: none``: the file's cant and gradient).

    Raises:
        AnalysisError: the file reads an IMU, the bag has none and ``imu.fallback`` is
            ``unknown`` (with ``parameter`` the file's cant and gradient are taken).
    """
    if params.imu_input == "none":
        return None
    topic = f"/{namespace}imu"
    if topic not in bag_info(path).topics:
        if params.imu_fallback == "parameter":
            return None
        raise AnalysisError(f"bag '{path}': imu.input is '{params.imu_input}' but the bag "
                            f"has no {topic} (imu.fallback: parameter takes the file's cant "
                            "and gradient)")
    store = typestore()
    messages = [store.deserialize_cdr(m.raw, IMU) for m in iter_raw(path, [topic])]
    imu_stamps = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
                           for m in messages])
    accel = [(m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z)
             for m in messages]
    rate = [(m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z)
            for m in messages]
    order = np.argsort(imu_stamps, kind="stable")
    gravity, _ = tilt_series(TiltSettings.from_params(params), imu_stamps[order],
                             [accel[i] for i in order], [rate[i] for i in order], stamps)
    return np.asarray(gravity, dtype=float)
