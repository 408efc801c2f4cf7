# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The core's speed figures: the whole chain on arrays, and the live path per sample.

``core_batch_throughput`` [samples/s]
    :meth:`railload_ros.core.chain.Chain.batch` on a synthesized paper cycle at 100 Hz
    repeated back to back to ``samples`` samples, best of 3, one core.
``core_stream_latency`` [us/sample]
    :class:`railload_ros.core.chain.LiveChain` stepped one sample at a time over one
    cycle, median of 5 passes.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from railload_ros.core.chain import Chain
from railload_ros.core.params import MachineParams


def recorded_cycle(params: MachineParams, *, samples: int):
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


def core_figures(params: MachineParams, samples: int) -> dict[str, float]:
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


def figures(params: MachineParams, samples: int = 1_000_000
            ) -> list[tuple[str, float, str, str]]:
    """(name, value, unit, note) rows of ``railload bench``."""
    measured = core_figures(params, samples)
    return [("core_batch_throughput", measured["core_batch_throughput"], "samples/s",
             "aim >= 1,000,000 (one core)"),
            ("core_stream_latency", measured["core_stream_latency"], "us/sample",
             "aim <= 50")]
