# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""How fast the sensor read is: rosbags' raw message iteration against
``read_sensor_recording``.

:func:`measure` times (a) iterating all raw messages of a bag with rosbags, which any
reader must pay, and (b) ``read_sensor_recording`` (iteration plus decoding), so that
the cost of decoding can be reported as the ratio b / a.

Run ``python -m railload_ros.bench.read [BAG]``; without BAG a 1 kHz, 25 s bag
(225 000 messages, :func:`railload_ros.bench.bags.make_bench_bag`) is made in a
temporary folder.
"""

from __future__ import annotations

import json
from pathlib import Path
import sys
import tempfile
import time
from typing import TYPE_CHECKING

from railload_ros.bagio.reader import open_bag, read_sensor_recording

if TYPE_CHECKING:
    from collections.abc import Callable
    from os import PathLike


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
    from railload_ros.core.params import load_params

    from .bags import make_bench_bag

    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / 'bench_1khz'
        make_bench_bag(bag, load_params())
        print(json.dumps(measure(bag), indent=2))
    return 0


if __name__ == '__main__':
    sys.exit(main())
