# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The bags the benchmarks play: the sensor bag of the read and pipeline benchmarks
(strokes and eight pressures), and the bundled recordings."""

from __future__ import annotations

from os import PathLike
from pathlib import Path

from railload_ros.core.params import MachineParams


def make_bench_bag(path: str | PathLike[str], params: MachineParams, *,
                   rate_hz: float = 1000.0, duration_s: float = 25.0,
                   storage: str = "mcap") -> int:
    """The first ``duration_s`` (at most one cycle, 25 s) of the synthesized paper cycle
    at ``rate_hz``: per sample one ``strokes`` and eight ``pressure/<line>`` messages,
    with the synthesizer's receive times; no truth topics.

    Args:
        path: new rosbag2 folder.
        params: the machine.
        rate_hz: sample rate [Hz].
        duration_s: length [s].
        storage: ``mcap`` or ``sqlite3``.

    Returns:
        The number of samples written.
    """
    from railload_ros.bagio.batches import fluid_pressure_batch, joint_state_batch
    from railload_ros.cdr.typestore import FLUID_PRESSURE, JOINT_STATE
    from railload_ros.bagio.writer import BagWriter
    from railload_ros.core.names import PRESSURE_LINES, STROKE_NAMES, pressure_topic
    from railload_ros.synth import synthesize

    run = synthesize(params, scenario="paper", rate=float(rate_hz), cycles=1, seed=0)
    count = min(run.count, int(round(duration_s * rate_hz)))
    variance = run.sensors.pressure_noise ** 2
    with BagWriter(path, storage=storage) as bag:  # type: ignore[arg-type]
        bag.add_topic("strokes", JOINT_STATE, "sensor")
        for line in PRESSURE_LINES:
            bag.add_topic(pressure_topic(line), FLUID_PRESSURE, "sensor")
        step = 10_000
        for begin in range(0, count, step):
            rows = slice(begin, min(begin + step, count))
            stamps = run.stamps[rows]
            batches = [joint_state_batch("strokes", stamps, STROKE_NAMES, run.strokes[rows],
                                         recv_ns=run.stroke_recv_ns[rows])]
            for column, line in enumerate(PRESSURE_LINES):
                batches.append(fluid_pressure_batch(
                    pressure_topic(line), stamps, run.pressures[rows, column],
                    variance=variance, recv_ns=run.pressure_recv_ns[rows, column]))
            bag.write_batches(*batches)
    return count


def bundled_bag(name: str) -> Path:
    """A bundled bag: beside the sources, else in the install space's share folder."""
    bag = Path(__file__).resolve().parents[2] / "bags" / name
    if not (bag / "metadata.yaml").is_file():
        from ament_index_python.packages import get_package_share_directory
        bag = Path(get_package_share_directory("railload_ros")) / "bags" / name
    return bag
