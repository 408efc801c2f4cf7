"""``railload bench`` (``make bench``): the suite measured against its speed limits.

Prints one line per figure, ``name: value unit``, each measured in this run; the
limits are ratios against baselines measured in the same run where the limit is set
by another library (rosbags' read speed, rclpy's message handling):

    core_batch_throughput       the whole chain on arrays, one core   aim >= 1,000,000/s
    core_stream_latency         the live path, one sample at a time    aim <= 50 us
    analyze_vs_raw_read         railload analyze / rosbags raw read    aim <= 1.5
    calibrate_5min_100hz        railload calibrate on 5 min at 100 Hz  aim < 10 s
    pipeline_max_lossless_rate  three node processes fed by bag_replay
    baseline_relay_max_lossless_rate   three bare rclpy relays, same messages
    pipeline_p50/p99_latency_1khz, cpu_per_node_100hz
    archive_speedup_2_workers   40 bags on 2 Dask workers against 1     aim >= 1.7
    permit_drop_after_kill_ms_p50/p99   SIGKILL of a node -> motion_permit False

The node figures come from :mod:`railload_ros.bench_pipeline`, the archive figure from
:mod:`railload_ros.fleet.bench`, the permit's from :mod:`railload_ros.bench_permit`.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

from railload_ros.core.chain import Chain
from railload_ros.core.params import load_params

EXAMPLES = """examples:
  railload bench                    # every figure (a few minutes)
  railload bench --only core        # the core figures only (seconds)
  railload bench --samples 200000   # a smaller batch for a quick look
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``railload bench``."""
    parser.add_argument("--only", choices=("core", "analyze", "calibrate", "pipeline", "fleet",
                                            "permit"),
                        default=None,
                        help="measure one group of figures")
    parser.add_argument("--samples", type=int, default=1_000_000,
                        help="samples of the batch throughput run (default 1,000,000)")
    parser.add_argument("--params", default=None, help="parameter file (default: bundled)")


def _line(name: str, value: float, unit: str, note: str = "") -> None:
    text = f"{value:,.3f}" if abs(value) < 100 else f"{value:,.0f}"
    print(f"{name}: {text} {unit}".rstrip() + (f"    # {note}" if note else ""), flush=True)


def recorded_cycle(params, *, samples: int):
    """A synthesized paper cycle at 100 Hz (with sensor noise), repeated back to back
    until it has ``samples`` samples (stamps continue; the chain sees one recording)."""
    from railload_ros.synth import synthesize
    cycle = synthesize(params, scenario="paper", rate=100.0, cycles=1, seed=0)
    period = float(np.median(np.diff(cycle.stamps)))
    span = cycle.stamps[-1] - cycle.stamps[0] + period
    repeats = -(-samples // cycle.count)
    stamps = (cycle.stamps[None, :] + span * np.arange(repeats)[:, None]).ravel()[:samples]
    strokes = np.tile(cycle.strokes, (repeats, 1))[:samples]
    pressures = np.tile(cycle.pressures, (repeats, 1))[:samples]
    return cycle, stamps, strokes, pressures


def core_figures(params, samples: int) -> dict[str, float]:
    """Batch throughput [samples/s] (best of 3) and live time per sample [us] (median of
    5 passes over one cycle)."""
    chain = Chain(params)
    cycle, stamps, strokes, pressures = recorded_cycle(params, samples=samples)
    chain.batch(stamps[:10_000], strokes[:10_000], pressures[:10_000])     # warm up
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        result = chain.batch(stamps, strokes, pressures)
        best = min(best, time.perf_counter() - start)
    assert result.lift_off.any()          # the alarm really ran on the recording
    rows = [(float(t), tuple(s.tolist()), tuple(p.tolist()))
            for t, s, p in zip(cycle.stamps, cycle.strokes, cycle.pressures)]
    passes = []
    for _ in range(5):
        live = chain.live()
        start = time.perf_counter()
        for row in rows:
            live.step(*row)
        passes.append((time.perf_counter() - start) / len(rows))
    return {"core_batch_throughput": samples / best,
            "core_stream_latency": statistics.median(passes) * 1e6}


def run(args: argparse.Namespace) -> int:
    """Measure and print."""
    params = load_params(args.params)
    print(f"# railload bench on {_machine()}", flush=True)
    if args.only in (None, "core"):
        figures = core_figures(params, args.samples)
        _line("core_batch_throughput", figures["core_batch_throughput"], "samples/s",
              "aim >= 1,000,000 (one core)")
        _line("core_stream_latency", figures["core_stream_latency"], "us/sample",
              "aim <= 50")
    if args.only in (None, "analyze"):
        from railload_ros.analysis.bench import measure
        result = measure(None, repeat=3, params=params)
        _line("analyze_vs_raw_read", result["ratio"], "",
              f"aim <= 1.5; analyze {result['analyze_s']:.2f} s, rosbags raw "
              f"{result['raw_iteration_s']:.2f} s, {result['messages']} messages")
    if args.only in (None, "calibrate"):
        from railload_ros.calibration.bench import figures as calibration_figures
        for name, value, unit, note in calibration_figures(params):
            _line(name, value, unit, note)
    if args.only in (None, "fleet"):
        from railload_ros.fleet.bench import measure as measure_fleet, SPEEDUP_AIM
        fleet = measure_fleet()
        _line("archive_speedup_2_workers", fleet["speedup"], "",
              f"aim >= {SPEEDUP_AIM}; {fleet['bags']} bags (25 s at 100 Hz): 1 worker "
              f"{fleet['one_worker_s']:.2f} s, 2 workers {fleet['two_workers_s']:.2f} s")
    if args.only in (None, "pipeline"):
        try:
            from railload_ros import bench_pipeline
        except ImportError as error:
            print(f"# pipeline figures not measured: {error}", file=sys.stderr)
            return 1
        for name, value, unit, note in bench_pipeline.figures(params):
            _line(name, value, unit, note)
    if args.only in (None, "permit"):
        from railload_ros import bench_permit
        for name, value, unit, note in bench_permit.figures(params):
            _line(name, value, unit, note)
    return 0


def _machine() -> str:
    import os
    import platform
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as info:
            cpu = next(line.split(":", 1)[1].strip() for line in info
                       if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return (f"{platform.node()} {platform.machine()}, {os.cpu_count()} cores ({cpu}), "
            f"Python {platform.python_version()}, numpy {np.__version__}")
