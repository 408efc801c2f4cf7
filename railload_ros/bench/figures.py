# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The figure table of ``railload bench``: which module measures which figures, in order.

Each group gives ``(name, value, unit, note)`` rows, measured in this run; where a limit
is set by another library (rosbags' read speed, rclpy's message handling) the note
holds the baseline measured in the same run:

    core_batch_throughput       the whole chain on arrays, one core   aim >= 1,000,000/s
    core_stream_latency         the live path, one sample at a time    aim <= 50 us
    analyze_vs_raw_read         railload analyze / rosbags raw read    aim <= 1.5
    calibrate_5min_100hz        railload calibrate on 5 min at 100 Hz  aim < 10 s
    archive_speedup_2_workers   40 bags on 2 Dask workers against 1     aim >= 1.7
    pipeline_max_lossless_rate  three node processes fed by bag_replay
    baseline_relay_max_lossless_rate   three bare rclpy relays, same messages
    pipeline_p50/p99_latency_1khz, cpu_per_node_100hz
    permit_drop_after_kill_ms_max/p50/p99   SIGKILL or SIGSTOP of a node -> the relay opens
                                            aim < 500 ms
    node_cold_start_ms_p50/max  a killed node's restart to its first output   aim <= 300 ms
    node_restarts_without_output   restarts with no output within 2 s   aim 0
    node_start_cpu_ms_p50/max   the CPU time of those starts to their first output

(:mod:`.core_speed`, :mod:`.analyze`, :mod:`.calibrate`, :mod:`.fleet`, :mod:`.pipeline`,
:mod:`.permit_drop`, :mod:`.restarts`).
"""

from __future__ import annotations

import os
import platform

from railload_ros.core.params import MachineParams

#: The groups of figures, in the order ``railload bench`` measures them.
GROUPS = ("core", "analyze", "calibrate", "fleet", "pipeline", "permit", "restarts")
Row = tuple[str, float, str, str]


def measure(group: str, params: MachineParams, *, samples: int = 1_000_000) -> list[Row]:
    """The rows of one group (``samples``: of the core's batch throughput run).

    Raises:
        ImportError: what the group needs is not installed.
        ValueError: no such group.
    """
    if group == "core":
        from .core_speed import figures
        return figures(params, samples)
    if group == "analyze":
        from .analyze import figures
        return figures(params)
    if group == "calibrate":
        from .calibrate import figures
        return figures(params)
    if group == "fleet":
        from .fleet import figures
        return figures()
    if group == "pipeline":
        from .pipeline import figures
        return figures(params)
    if group == "permit":
        from .permit_drop import figures
        return figures(params)
    if group == "restarts":
        from .restarts import figures
        return figures(params)
    raise ValueError(f"no figures {group!r}: one of {', '.join(GROUPS)}")


def machine() -> str:
    """The machine the figures are measured on, in one line."""
    import numpy as np

    cpu = "?"
    try:
        with open("/proc/cpuinfo") as info:
            cpu = next(line.split(":", 1)[1].strip() for line in info
                       if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return (f"{platform.node()} {platform.machine()}, {os.cpu_count()} cores ({cpu}), "
            f"Python {platform.python_version()}, numpy {np.__version__}")
