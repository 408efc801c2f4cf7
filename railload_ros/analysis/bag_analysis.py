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

from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.bagio.sensor_series import SensorRecording
from railload_ros.core.chain import BatchResult, Chain
from railload_ros.core.params import MachineParams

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
                   chain: Chain | None = None, ground_height: float = 0.0) -> Analysis:
    """Analyse joined input arrays (see :func:`analyze`)."""
    chain = chain or Chain(params)
    valid = chain.ingest.check_batch(inputs.strokes, inputs.pressures)
    if not valid.any():
        first = chain.ingest.check(tuple(inputs.strokes[0]), tuple(inputs.pressures[0]))
        where = f"bag '{path}': " if path else ""
        raise AnalysisError(f"{where}none of the {len(valid)} strokes samples is valid "
                            f"(the first: {first or 'invalid'})")
    result = chain.batch(inputs.stamps, inputs.strokes, inputs.pressures, causal=causal)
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
    return analyze_arrays(inputs, params, causal=causal, recording=recording, path=str(path),
                          ground_height=ground_height)
