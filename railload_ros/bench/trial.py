# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""One trial of the pipeline benchmark: a chain of processes fed by a replay at one rate.

:func:`run_trial` starts the processes of a :class:`ProcessChain` (the three nodes, or
the three bare relays of the baseline) and the counter at its end, plays the bag with
the timed replay (:mod:`railload_ros.bench.relay`), and reads what came through: the
samples lost, the latency of each sample from the publish of its ``strokes`` message
to its arrival in the counter, how far the replay fell behind its schedule, and the
CPU of every process over the playback.  :mod:`railload_ros.bench.pipeline` searches
the rates with it.
"""

from __future__ import annotations

import json
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from railload_ros.core.params import MachineParams

from .processes import COMPUTE_NODES, cpu_seconds, machine_busy_seconds, PACKAGE, Processes

#: How far behind its schedule the replay may end, as a fraction of the run.
REPLAY_SLACK = 0.05
#: A failing trial that lost at most this fraction of its samples is run once more.
MARGINAL_LOSS = 0.01
#: ``python -m`` of the relays, the counter and the timed replay.
RELAY_MODULE = "railload_ros.bench.relay"


@dataclass
class ProcessChain:
    """What a trial starts: the processes under test and what the counter counts."""

    name: str
    commands: dict[str, list[str]]   # label -> command
    output_topic: str
    output_type: str
    wait_topics: tuple[str, ...]


def write_params_file(params: MachineParams, path: Path) -> Path:
    """``params`` as a ROS 2 parameter file for every node (``/**``)."""
    import yaml

    tree: dict = {}
    for name, value in params.flat.items():
        *parents, leaf = name.split(".")
        branch = tree
        for part in parents:
            branch = branch.setdefault(part, {})
        branch[leaf] = list(value) if isinstance(value, (tuple, list)) else value
    path.write_text(yaml.safe_dump({"/**": {"ros__parameters": tree}}))
    return path


def pipeline_chain(install_space: Path, params_file: Path) -> ProcessChain:
    """The three railload nodes from the install space."""
    ros = ["--ros-args", "--params-file", str(params_file)]
    return ProcessChain(
        "pipeline",
        {name: [str(install_space / "lib" / PACKAGE / name), *ros] for name in COMPUTE_NODES},
        "wheel/a/load", "geometry_msgs/msg/WrenchStamped",
        ("joint_states", "load/total", "load/static"))


def baseline_chain() -> ProcessChain:
    """Three bare rclpy relays (railload_ros.bench.relay)."""
    from .relay import JOINT_STATE, RELAY_TOPICS
    module = [sys.executable, "-m", RELAY_MODULE]
    return ProcessChain("baseline",
                        {f"relay_{k}": [*module, "relay", str(k)] for k in (1, 2, 3)},
                        RELAY_TOPICS[-1], JOINT_STATE, RELAY_TOPICS[:-1])


@dataclass
class Trial:
    """The outcome of one run of a chain at one rate."""

    chain: str
    rate: float
    sent: int = 0
    received: int = 0
    behind: float = 0.0          # how far the replay ended behind its schedule [s]
    span: float = 0.0            # playback time [s]
    latency_ms: np.ndarray = field(default_factory=lambda: np.empty(0))
    cpu: dict[str, float] = field(default_factory=dict)   # label -> % of one core
    machine_busy: float = 0.0    # % of all cores busy during playback
    lost_span: tuple[int, int] = (0, 0)   # first and last lost sample (index in the bag)
    error: str = ""

    @property
    def lost(self) -> int:
        """Samples sent and not received."""
        return self.sent - self.received

    @property
    def lossless(self) -> bool:
        """No sample lost, and the replay kept its schedule."""
        return (not self.error and self.sent > 0 and self.lost == 0
                and self.behind <= REPLAY_SLACK * max(self.span, 1.0))

    @property
    def marginal(self) -> bool:
        """A failure a stall of the shared machine may explain (worth a second run): at
        most :data:`MARGINAL_LOSS` of the samples lost and the replay on schedule."""
        return (not self.error and self.sent > 0 and self.lost <= MARGINAL_LOSS * self.sent
                and self.behind <= REPLAY_SLACK * max(self.span, 1.0))

    def summary(self) -> str:
        """One line for the log."""
        if self.error:
            return f"{self.chain} {self.rate:g} Hz: {self.error}"
        text = (f"{self.chain} {self.rate:g} Hz: {self.received}/{self.sent} samples, "
                f"replay {self.behind * 1e3:.0f} ms behind, "
                f"{'lossless' if self.lossless else 'LOST'}")
        if self.lost:
            text += f" (samples {self.lost_span[0]}..{self.lost_span[1]})"
        if self.latency_ms.size:
            text += (f", latency p50 {np.percentile(self.latency_ms, 50):.2f} "
                     f"p99 {np.percentile(self.latency_ms, 99):.2f} ms")
        if self.cpu:
            text += ", cpu " + " ".join(f"{k} {v:.0f}%" for k, v in self.cpu.items())
        return text + f", machine {self.machine_busy:.0f}% busy"


def run_trial(chain: ProcessChain, bag: Path, rate: float, processes: Processes,
              work: Path, *, timeout: float = 60.0) -> Trial:
    """Start ``chain`` and a counter, play ``bag`` into it, count what arrives."""
    trial = Trial(chain.name, rate)
    module = [sys.executable, "-m", RELAY_MODULE]
    counter_out = work / f"{chain.name}_{rate:g}_counter.json"
    replay_out = work / f"{chain.name}_{rate:g}_replay.json"
    for path in (counter_out, replay_out):
        path.unlink(missing_ok=True)
    try:
        started = {label: processes.start_command(label, command)
                   for label, command in chain.commands.items()}
        waits = [arg for topic in chain.wait_topics for arg in ("--wait-topic", topic)]
        counter = processes.start_command(
            "counter", [*module, "counter", chain.output_topic, chain.output_type,
                        str(counter_out), *waits, "--idle", "1.5", "--timeout", str(timeout)])
        if not processes.wait_for_line("counter", "ready", timeout=30.0):
            trial.error = "the chain did not connect within 30 s"
            return trial
        replay = processes.start_command(
            "replay", [*module, "replay", str(replay_out), "--ros-args",
                       "-p", f"bag_path:={bag}", "-p", "wait_for_subscribers:=20.0"])
        pids = {label: p.pid for label, p in started.items()}
        pids["replay"] = replay.pid
        pids["counter"] = counter.pid
        samples = []     # (monotonic ns, machine busy s, {label: cpu s})
        deadline = time.monotonic() + timeout
        while replay.poll() is None and time.monotonic() < deadline:
            samples.append((time.monotonic_ns(), machine_busy_seconds(),
                            {label: cpu_seconds(pid) for label, pid in pids.items()}))
            time.sleep(0.2)
        if replay.poll() is None:
            trial.error = "the replay did not end"
            return trial
        counter.wait(timeout=timeout)
        if replay.returncode != 0 or not replay_out.is_file() or not counter_out.is_file():
            trial.error = (f"replay exit {replay.returncode}, counter exit "
                           f"{counter.returncode}: {processes.log('replay')[-500:]}")
            return trial
        sent = json.loads(replay_out.read_text())
        got = json.loads(counter_out.read_text())
    finally:
        processes.stop_all(timeout=5.0)
    stamp = np.asarray(sent["stamp_ns"], dtype=np.int64)
    publish = np.asarray(sent["publish_ns"], dtype=np.int64)
    trial.sent = int(stamp.size)
    if not trial.sent:
        trial.error = "the replay sent nothing"
        return trial
    received = np.asarray(got["stamp_ns"], dtype=np.int64)
    arrival = np.asarray(got["arrival_ns"], dtype=np.int64)
    _, first = np.unique(received, return_index=True)
    received, arrival = received[first], arrival[first]
    found = np.isin(received, stamp)
    trial.received = int(found.sum())
    missing = np.flatnonzero(~np.isin(stamp, received))
    if missing.size:
        trial.lost_span = (int(missing[0]), int(missing[-1]))
    order = np.argsort(stamp)
    index = order[np.searchsorted(stamp[order], received[found])]
    trial.latency_ms = (arrival[found] - publish[index]) * 1e-6
    schedule = _schedule_ns(bag)
    trial.span = (publish[-1] - publish[0]) * 1e-9
    trial.behind = max(0.0, trial.span - (schedule[-1] - schedule[0]) * 1e-9)
    _cpu_over(trial, samples, int(publish[0]), int(publish[-1]))
    return trial


def _schedule_ns(bag: Path) -> np.ndarray:
    """Bag times of the strokes messages (the replay's schedule) [ns]."""
    from railload_ros.bagio.reader import iter_raw
    return np.array([m.timestamp_ns for m in iter_raw(bag, ["/strokes"])], dtype=np.int64)


def _cpu_over(trial: Trial, samples: list, begin_ns: int, end_ns: int) -> None:
    """CPU per process and of the machine between the samples nearest the playback."""
    inside = [s for s in samples if begin_ns <= s[0] <= end_ns]
    if len(inside) < 2:
        return
    (t0, busy0, cpu0), (t1, busy1, cpu1) = inside[0], inside[-1]
    wall = (t1 - t0) * 1e-9
    trial.machine_busy = 100.0 * (busy1 - busy0) / wall / (os.cpu_count() or 1)
    for label, start in cpu0.items():
        stop = cpu1.get(label)
        if start is not None and stop is not None:
            trial.cpu[label] = 100.0 * (stop - start) / wall
