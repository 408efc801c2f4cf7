# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The live suite's speed figures of ``railload bench``: rate, latency and CPU of the nodes.

:func:`figures` runs the three nodes (``ingest_node``, ``dynamics_node``,
``wheel_load_node``) from the colcon install space as separate processes, the way
``ros2 run`` starts them, feeds them with bag_replay and counts what comes out:

``pipeline_max_lossless_rate`` [Hz]
    The highest sample rate (one ``strokes`` + eight ``pressure/<line>`` messages per
    sample) the suite carries with no sample lost over ``duration`` (10 s): a counting
    subscriber process (:mod:`railload_ros.bench.relay` ``counter``) receives one
    ``wheel/a/load`` for every strokes message bag_replay sent, and the replay kept its
    schedule (it published the last sample no later than 5 % of the run behind time;
    a replay that cannot keep up does not offer the rate).  The rates come from
    :data:`RATES`: upwards from 1 kHz in doubling steps while the trials pass (down
    while they fail), then by bisection between the highest pass and the lowest
    failure (:class:`RateSearch`); a trial that fails narrowly (at most
    :data:`.trial.MARGINAL_LOSS` of the samples lost, the replay on schedule) is run
    once more (the machine is shared), the rate passes if either run does.  The note gives the
    CPU time per sample of the node processes and of the relays at 1 kHz (less
    sensitive to the load of the machine than the rates) and the CPU the rest of the
    machine used meanwhile.
``baseline_relay_max_lossless_rate`` [Hz]
    The same search for three bare rclpy relays (``bench.relay relay 1|2|3``) with the
    same executor (EventsExecutor through ``nodes.runtime.run_node``), the same QoS and
    the same nine input messages per sample: what rclpy and the DDS carry on this
    machine with no computation, the limit the pipeline is held against.  The two
    searches take turns, one trial each, so that both meet the same load of the
    machine.
``pipeline_p50_latency_1khz``, ``pipeline_p99_latency_1khz`` [ms]
    From bag_replay's publish of a sample's ``strokes`` message to the arrival of that
    sample's ``wheel/a/load`` in the counter, over the 1 kHz trial.  The synthesized
    stamps lie in the past, so both ends are read from ``time.monotonic_ns()`` (one
    clock for every process of the machine): the replay process (bench.relay
    ``replay``: the bag_replay node class, its strokes publisher noting the time just
    before each publish) and the counter (on entering its callback) write the times by
    header stamp; each received sample's difference is one latency.  It contains the
    wait of ingest_node for the eight pressures of the sample (they arrive 0.03-0.15
    periods after their stamp, the strokes 0.02-0.08: the sensor model of synth).
    Samples lost are left out (the note counts them); the relays' figures at 1 kHz
    are in the note of p99.
``cpu_per_node_100hz`` [%]
    CPU time (utime + stime of ``/proc/<pid>/stat``) of each node process over the
    playback of the 100 Hz trial, in per cent of one core; one line per node, with
    the relay of the same stage at 100 Hz in the note.

The bags (the first ``duration`` s of the synthesized paper cycle, strokes and
pressures only) are synthesized once per rate into a temporary folder.  Every trial
starts its processes afresh on the caller's ROS_DOMAIN_ID (``.ci/env.sh`` gives a
private one) and stops them by process group.
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from railload_ros.core.params import MachineParams

from .bags import make_bench_bag
from .processes import COMPUTE_NODES, find_install_space, install_env, Processes
from .trial import (
    baseline_chain,
    pipeline_chain,
    ProcessChain,
    run_trial,
    Trial,
    write_params_file,
)

#: Sample rates the search may try [Hz].
RATES: tuple[int, ...] = (250, 500, 750, 1000, 1250, 1500, 1750, 2000, 2500, 3000, 3500,
                          4000, 5000, 6000, 8000)
#: The rate the search starts at (and the latency figures are measured at) [Hz].
START_RATE = 1000
#: The rate of the CPU figure [Hz].
CPU_RATE = 100

Log = Callable[[str], None]


def _stderr(text: str) -> None:
    print(f"# {text}", file=sys.stderr, flush=True)


class RateSearch:
    """The search for the highest rate of ``rates`` a chain carries, one trial at a time.

    Upwards from ``start`` in doubling steps while the trials pass (downwards while they
    fail), then bisection between the highest pass and the lowest failure.
    """

    def __init__(self, rates: Sequence[float], start: float):
        self.rates = sorted(rates)
        self.results: dict[int, bool] = {}
        self._steps = self._plan(self.rates.index(start))
        self._next = next(self._steps)

    def _plan(self, at: int):
        """Yields the index to try next; reads the outcome from ``self.results``."""
        count = len(self.rates)
        yield at
        if self.results[at]:
            low, step = at, 1
            while low + step < count:
                yield low + step
                if not self.results[low + step]:
                    break
                low, step = low + step, step * 2
            high = min(low + step, count)
        else:
            high = at
            while high > 0:
                yield high - 1
                if self.results[high - 1]:
                    break
                high -= 1
            low = high - 1
        while high - low > 1:
            middle = (low + high) // 2
            yield middle
            if self.results[middle]:
                low = middle
            else:
                high = middle
        self.best = float(self.rates[low]) if low >= 0 else 0.0

    @property
    def done(self) -> bool:
        """Whether the search is over (``best`` is then the answer)."""
        return self._next is None

    @property
    def rate(self) -> float:
        """The rate to try next."""
        return self.rates[self._next]

    def record(self, passed: bool) -> None:
        """The outcome of the trial at :attr:`rate`."""
        self.results[self._next] = passed
        self._next = next(self._steps, None)


class PipelineBench:
    """Bags, processes and the trials of one ``figures`` call."""

    def __init__(self, params: MachineParams, work: Path, *, duration: float,
                 install_space: Path | None, log: Log):
        self.params = params
        self.work = work
        self.duration = duration
        self.log = log
        self.install_space = install_space or find_install_space()
        self.processes = Processes(self.install_space, install_env(self.install_space), work,
                                   cwd=work)
        self.params_file = write_params_file(params, work / "params.yaml")
        self.bags: dict[float, Path] = {}
        self.trials: list[Trial] = []

    def bag(self, rate: float) -> Path:
        """The bag of ``rate`` (synthesized on first use)."""
        if rate not in self.bags:
            path = self.work / f"paper_{rate:g}hz"
            make_bench_bag(path, self.params, rate_hz=rate, duration_s=self.duration)
            self.bags[rate] = path
        return self.bags[rate]

    def trial(self, chain: ProcessChain, rate: float, *, retries: int = 1) -> Trial:
        """Run ``chain`` at ``rate``; a failure is run again up to ``retries`` times
        (the machine is shared: the best of the runs counts)."""
        for _ in range(1 + retries):
            result = run_trial(chain, self.bag(rate), rate, self.processes, self.work)
            self.trials.append(result)
            self.log(result.summary())
            if result.lossless or not (result.marginal or result.error):
                break   # a clear failure (much lost, the replay behind) is not run again
        return result

    def max_lossless_rates(self, chains: Sequence[ProcessChain],
                           rates: Sequence[float] = RATES, start: float = START_RATE
                           ) -> dict[str, tuple[float, Trial | None]]:
        """The highest rate of ``rates`` each chain carries, and its trial at ``start``.

        The searches take turns, one trial each, so that the chains meet the same load
        of the (shared) machine.
        """
        searches = {chain.name: RateSearch(rates, start) for chain in chains}
        at_start: dict[str, Trial | None] = {chain.name: None for chain in chains}
        while not all(search.done for search in searches.values()):
            for chain in chains:
                search = searches[chain.name]
                if search.done:
                    continue
                rate = search.rate
                result = self.trial(chain, rate)
                if rate == start:
                    at_start[chain.name] = result
                search.record(result.lossless)
        return {name: (search.best, at_start[name]) for name, search in searches.items()}


def _cpu_per_sample(trial: Trial | None, chain: ProcessChain) -> float:
    """CPU time of the chain's processes per sample [ms] (NaN without a trial)."""
    if trial is None or not trial.cpu:
        return math.nan
    return sum(trial.cpu.get(label, math.nan) for label in chain.commands) / 100.0 \
        / trial.rate * 1e3


def _others(trials: Sequence[Trial]) -> float:
    """Median CPU of everything else on the machine during the trials [% of one core]."""
    loads = [t.machine_busy * (os.cpu_count() or 1) - sum(t.cpu.values())
             for t in trials if t.cpu]
    return float(np.median(loads)) if loads else math.nan


def figures(params: MachineParams, *, duration: float = 10.0,
            rates: Sequence[float] = RATES, start_rate: float = START_RATE,
            cpu_rate: float = CPU_RATE, install_space: Path | None = None,
            log: Log = _stderr, keep: Path | None = None
            ) -> list[tuple[str, float, str, str]]:
    """Measure the node figures (module docstring): ``(name, value, unit, note)`` rows.

    Args:
        params: the machine (bags and nodes).
        duration: length of every trial [s].
        rates: the rates the searches may try [Hz]; must contain ``start_rate``.
        start_rate: where the searches start, and the rate of the latency figures [Hz].
        cpu_rate: the rate of the CPU figures [Hz].
        install_space: the colcon install prefix (default: found, see
            :func:`find_install_space`).
        log: gets one line per trial.
        keep: a folder for the bags, logs and results (default: a temporary one).
    """
    with tempfile.TemporaryDirectory(prefix="railload_bench_") as scratch:
        work = Path(keep) if keep is not None else Path(scratch)
        work.mkdir(parents=True, exist_ok=True)
        bench = PipelineBench(params, work, duration=duration, install_space=install_space,
                              log=log)
        pipeline = pipeline_chain(bench.install_space, bench.params_file)
        baseline = baseline_chain()
        found = bench.max_lossless_rates([pipeline, baseline], rates, start_rate)
        cpu_trial = bench.trial(pipeline, cpu_rate, retries=0)
        relay_cpu = bench.trial(baseline, cpu_rate, retries=0)
    pipeline_rate, at_start = found[pipeline.name]
    baseline_rate, baseline_at_start = found[baseline.name]
    others = _others(bench.trials)

    ratio = pipeline_rate / baseline_rate if baseline_rate else math.nan
    cost = (f"CPU per sample at {start_rate:g} Hz: nodes "
            f"{_cpu_per_sample(at_start, pipeline):.2f} ms, relays "
            f"{_cpu_per_sample(baseline_at_start, baseline):.2f} ms")
    rows = [
        ("pipeline_max_lossless_rate", pipeline_rate, "Hz",
         f"aim >= 1000 and >= 0.8 x baseline: {ratio:.2f} x baseline; {cost}; other load on "
         f"the machine during the trials {others:.0f} % of a core (median)"),
        ("baseline_relay_max_lossless_rate", baseline_rate, "Hz",
         "three bare rclpy relays, same executor, QoS and inputs"),
    ]
    latency = at_start.latency_ms if at_start is not None else np.empty(0)
    if latency.size:
        lost = f"{at_start.lost} of {at_start.sent} samples lost"
        relays = (baseline_at_start.latency_ms if baseline_at_start is not None
                  else np.empty(0))
        relay_text = (f"; the relays p50 {np.percentile(relays, 50):.2f}, p99 "
                      f"{np.percentile(relays, 99):.2f} ms" if relays.size else "")
        rows += [("pipeline_p50_latency_1khz", float(np.percentile(latency, 50)), "ms",
                  f"bag_replay's publish of strokes -> wheel/a/load in the counter; {lost}"),
                 ("pipeline_p99_latency_1khz", float(np.percentile(latency, 99)), "ms",
                  f"aim <= 5{relay_text}")]
    for label in COMPUTE_NODES:
        if label in cpu_trial.cpu:
            relay = relay_cpu.cpu.get(f"relay_{COMPUTE_NODES.index(label) + 1}", math.nan)
            rows.append(("cpu_per_node_100hz", cpu_trial.cpu[label], "%",
                         f"{label}, of one core; aim <= 5; bare relay "
                         f"{COMPUTE_NODES.index(label) + 1} {relay:.1f} %"))
    return rows
