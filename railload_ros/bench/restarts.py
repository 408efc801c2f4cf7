# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A node killed and started again, over and over: does it get its input every time?

With :class:`railload_ros.bench.permit_drop.KillRig` (the suite from the install space,
bag_replay looping a bag, a watcher in this process), :func:`restart_run` kills each
node with SIGKILL and starts it again ``count`` times, one at a time and no other
process with it, and measures from the new process's start (``Popen``) to the arrival
of its first per-sample output at the watcher (``joint_states``, ``load/total``,
``alarm/state``; for permit_node its first ``motion_permit``): the whole cold start
of a restart, from the interpreter's start through the imports, the node, the DDS
discovery of its publishers and subscriptions to a message computed from input.
A restarted node that has not published within :data:`REQUIRED` s failed; the run
waits for it up to :data:`GIVE_UP` s more and then starts every process again
(counted).

``railload bench`` prints, from :func:`figures`,

``node_cold_start_ms`` p50 and max [ms]
    over the restarts of every node that published, however late (process start to
    first output, aim <= 300 ms);
``node_restarts_without_output``
    restarts whose node had published nothing within 2 s (requirement: 0), and the
    full restarts in the note;
``node_start_cpu_ms`` p50 and max [ms]
    the CPU time (user + system) the restarted process had used when its first output
    arrived: the work of a start, which a busy machine stretches into the wall-clock
    delay above (the note gives the load average before and after the run).
"""

from __future__ import annotations

import math
import os
import signal
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from railload_ros.core.params import MachineParams

from .bags import bundled_bag
from .permit_drop import NODES, KillRig, percentile_ms
from .processes import cpu_seconds

#: Restarts of each node measured by ``railload bench``.
RESTARTS = 200
#: A restarted node must publish within this of its start [s].
REQUIRED = 2.0
#: Seconds a failed restart is waited for before every process is started again.
GIVE_UP = 20.0
#: Seconds the suite runs on between two restarts (its outputs settle).
SETTLE = 0.3


@dataclass
class RestartRun:
    """What :func:`restart_run` measured: node -> delays [s] (NaN: nothing within
    :data:`REQUIRED`), and how often every process had to be started again."""

    delays: dict[str, list[float]] = field(default_factory=lambda: {n: [] for n in NODES})
    late: dict[str, list[float]] = field(default_factory=lambda: {n: [] for n in NODES})
    #: node -> the CPU seconds its process had used at its first output (NaN: none)
    cpu: dict[str, list[float]] = field(default_factory=lambda: {n: [] for n in NODES})
    full_restarts: int = 0

    def failures(self) -> int:
        """Restarts without an output within :data:`REQUIRED` s."""
        return sum(math.isnan(d) for delays in self.delays.values() for d in delays)


def restart_run(rig: KillRig, count: int, nodes: tuple[str, ...] = NODES, *,
                progress: Callable[[str, float], None] | None = None) -> RestartRun:
    """``count`` SIGKILL-and-start of each of ``nodes`` in turn on a started rig;
    ``progress(node, delay)`` after each restart (the delay to its first output [s],
    however late; NaN: none within :data:`GIVE_UP` s)."""
    run = RestartRun()
    if not rig.spin_until(lambda: all(rig.seen.outputs[n] for n in nodes), 90.0):
        raise RuntimeError("the suite never published\n" + rig.logs())
    for _ in range(count):
        for name in nodes:
            signal_group_kill(rig, name)
            delay = rig.recover(name, signal.SIGKILL, wait=REQUIRED)
            run.delays[name].append(delay)
            used = cpu_seconds(rig.running[name].pid) if math.isfinite(delay) else None
            late = math.nan
            if math.isnan(delay):
                arrivals = rig.seen.outputs[name]
                mark, since = len(arrivals), time.monotonic()
                if rig.spin_until(lambda: len(arrivals) > mark, GIVE_UP):
                    late = REQUIRED + arrivals[mark] - since
                    run.late[name].append(late)
                    used = cpu_seconds(rig.running[name].pid)
                else:
                    run.full_restarts += 1
                    rig.restart_all()
                    rig.spin_until(lambda: all(rig.seen.outputs[n][-1:] and
                                               rig.seen.outputs[n][-1] > rig.started_at
                                               for n in nodes), 90.0)
            run.cpu[name].append(math.nan if used is None else used)
            if progress is not None:
                progress(name, delay if math.isfinite(delay) else late)
            rig.spin_until(lambda: False, SETTLE)
    return run


def signal_group_kill(rig: KillRig, name: str) -> None:
    """SIGKILL to node ``name`` of the rig (its process group)."""
    from .processes import signal_group
    signal_group(rig.running[name], signal.SIGKILL)


def figures(params: MachineParams, *, count: int = RESTARTS, bag: str = "safe_cycle"
            ) -> list[tuple[str, float, str, str]]:
    """``node_cold_start_ms`` and ``node_restarts_without_output`` (module docstring):
    (name, value, unit, note) rows for railload bench."""
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="railload_bench_restarts_") as work:
        rig = KillRig(params, bundled_bag(bag), f"/bench_restarts_{int(time.time())}",
                      Path(work))
        try:
            rig.start()
            run = restart_run(rig, count)
        finally:
            rig.close()
    load_after = os.getloadavg()[0]
    # every restart that published, however late (the late ones' delays from the wait
    # after REQUIRED)
    delays = [d for ds in run.delays.values() for d in ds if math.isfinite(d)]
    delays += [d for ds in run.late.values() for d in ds]
    used = [c for cs in run.cpu.values() for c in cs if math.isfinite(c)]
    per_node = ", ".join(
        f"{name} {1e3 * max([*filter(math.isfinite, ds), *run.late[name]], default=math.nan):.0f}"
        for name, ds in run.delays.items())
    note = (f"{count} SIGKILL + start of each of {', '.join(NODES)} while {bag} plays, "
            f"process start to its first output at a watcher; max per node [ms]: "
            f"{per_node}; aim <= 300 ms; load average {load_before:.1f} before, "
            f"{load_after:.1f} after")
    failures = run.failures()
    late = {n: [f"{d:.1f}" for d in ds] for n, ds in run.late.items() if ds}
    return [("node_cold_start_ms_p50", percentile_ms(delays, 50) if delays else math.nan,
             "ms", note),
            ("node_cold_start_ms_max", 1e3 * max(delays, default=math.nan), "ms", ""),
            ("node_restarts_without_output", float(failures), "restarts",
             f"of {count * len(NODES)}: no output within {REQUIRED:.0f} s of the start "
             f"(later: {late or 'none'} s); every process started again "
             f"{run.full_restarts} time(s); requirement 0"),
            ("node_start_cpu_ms_p50", percentile_ms(used, 50) if used else math.nan, "ms",
             "CPU time of the restarted process at its first output (clock ticks of "
             "/proc; per node max [ms]: " + ", ".join(
                 f"{name} {1e3 * max((c for c in cs if math.isfinite(c)), default=math.nan):.0f}"
                 for name, cs in run.cpu.items()) + ")"),
            ("node_start_cpu_ms_max", 1e3 * max(used, default=math.nan), "ms", "")]
