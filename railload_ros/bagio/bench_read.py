"""Micro-benchmark: rosbags' raw message iteration versus ``read_sensor_recording``.

``measure(path)`` times (a) iterating all raw messages of a bag with rosbags, which any
reader must pay, and (b) ``read_sensor_recording`` (iteration plus decoding), so that the
cost of decoding can be reported as the ratio b / a.  ``make_bench_bag`` writes a
synthetic sensor bag (strokes + eight pressures per sample) with the bulk writer.

Run ``python -m railload_ros.bagio.bench_read [BAG]``; without BAG a 1 kHz, 25 s bag
(225 000 messages) is made in a temporary folder.
"""

from __future__ import annotations

import json
from pathlib import Path
import sys
import tempfile
import time
from typing import TYPE_CHECKING

import numpy as np

from .messages import FLUID_PRESSURE, JOINT_STATE
from .batches import fluid_pressure_batch, joint_state_batch
from .reader import open_bag, read_sensor_recording
from .topics import STROKES_TOPIC
from .writer import BagWriter
from ..core.names import PRESSURE_LINES, pressure_topic, STROKE_NAMES

if TYPE_CHECKING:
    from collections.abc import Callable
    from os import PathLike


def make_bench_bag(
    path: str | PathLike[str],
    *,
    rate_hz: float = 1000.0,
    duration_s: float = 25.0,
    storage: str = 'mcap',
    start_s: float = 1_700_000_000.0,
) -> int:
    """Write a synthetic sensor bag: per sample one ``strokes`` and eight pressures.

    Args:
        path: New rosbag2 folder.
        rate_hz: Sample rate.
        duration_s: Length.
        storage: ``mcap`` or ``sqlite3``.
        start_s: Stamp of the first sample.

    Returns:
        Number of messages written.

    """
    count = int(round(rate_hz * duration_s))
    t = start_s + np.arange(count) / rate_hz
    phase = 2 * np.pi * 0.2 * (t - start_s)
    strokes = np.column_stack([0.5 * np.sin(phase), 2.0 + 0.3 * np.sin(phase + 1),
                               2.2 + 0.4 * np.sin(phase + 2), 1.6 + 0.3 * np.sin(phase + 3)])
    recv = np.round((t - start_s) * 1e9).astype(np.int64) + int(start_s) * 1_000_000_000
    batches = [joint_state_batch(STROKES_TOPIC, t, STROKE_NAMES, strokes,
                                 frame_id='excavator', recv_ns=recv + 200_000)]
    for i, line in enumerate(PRESSURE_LINES):
        pressure = 5e6 + 2e6 * np.sin(phase + 0.3 * i)
        batches.append(fluid_pressure_batch(pressure_topic(line), t, pressure,
                                            frame_id=line, recv_ns=recv + 300_000 + i))
    with BagWriter(path, storage=storage) as bag:  # type: ignore[arg-type]
        bag.add_topic(STROKES_TOPIC, JOINT_STATE, 'sensor')
        for line in PRESSURE_LINES:
            bag.add_topic(pressure_topic(line), FLUID_PRESSURE, 'sensor')
        return bag.write_batches(*batches)


def _best_of(repeat: int, func: Callable[[], object]) -> float:
    best = float('inf')
    for _ in range(repeat):
        start = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - start)
    return best


def iterate_raw(path: str | PathLike[str]) -> int:
    """Iterate every raw message of a bag with rosbags (the baseline); return the count."""
    count = 0
    with open_bag(path) as reader:
        for _ in reader.messages():
            count += 1
    return count


def measure(path: str | PathLike[str], *, repeat: int = 3) -> dict[str, float]:
    """Time raw iteration and ``read_sensor_recording`` on a bag (best of ``repeat``).

    Args:
        path: A rosbag2 folder with the sensor topics.
        repeat: Runs of each; the fastest counts.

    Returns:
        ``messages``, ``raw_iteration_s``, ``read_sensor_recording_s``, ``ratio``
        (read / raw) and ``messages_per_s`` of ``read_sensor_recording``.

    """
    messages = iterate_raw(path)
    raw = _best_of(repeat, lambda: iterate_raw(path))
    read = _best_of(repeat, lambda: read_sensor_recording(path))
    return {
        'messages': float(messages),
        'raw_iteration_s': raw,
        'read_sensor_recording_s': read,
        'ratio': read / raw,
        'messages_per_s': messages / read,
    }


def main(argv: list[str] | None = None) -> int:
    """Print ``measure`` of a bag (or of a generated 1 kHz, 25 s bag) as JSON."""
    args = sys.argv[1:] if argv is None else argv
    if args:
        print(json.dumps(measure(args[0]), indent=2))
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / 'bench_1khz'
        make_bench_bag(bag)
        print(json.dumps(measure(bag), indent=2))
    return 0


if __name__ == '__main__':
    sys.exit(main())
