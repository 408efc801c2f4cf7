"""The live suite's speed figures of ``railload bench``: rate, latency and CPU of the nodes.

:func:`figures` runs the three nodes (``ingest_node``, ``dynamics_node``,
``wheel_load_node``) from the colcon install space as separate processes, the way
``ros2 run`` starts them, feeds them with bag_replay and counts what comes out:

``pipeline_max_lossless_rate`` [Hz]
    The highest sample rate (one ``strokes`` + eight ``pressure/<line>`` messages per
    sample) the suite carries with no sample lost over ``duration`` (10 s): a counting
    subscriber process (:mod:`railload_ros.bench_relay` ``counter``) receives one
    ``wheel/a/load`` for every strokes message bag_replay sent, and the replay kept its
    schedule (it published the last sample no later than 5 % of the run behind time;
    a replay that cannot keep up does not offer the rate).  The rates come from
    :data:`RATES`: upwards from 1 kHz in doubling steps while the trials pass (down
    while they fail), then by bisection between the highest pass and the lowest
    failure (:class:`RateSearch`); a trial that fails narrowly (at most
    :data:`MARGINAL_LOSS` of the samples lost, the replay on schedule) is run once more
    (the machine is shared), the rate passes if either run does.  The note gives the
    CPU time per sample of the node processes and of the relays at 1 kHz (less
    sensitive to the load of the machine than the rates) and the CPU the rest of the
    machine used meanwhile.
``baseline_relay_max_lossless_rate`` [Hz]
    The same search for three bare rclpy relays (``bench_relay relay 1|2|3``) with the
    same executor (EventsExecutor through ``nodes.common.run_node``), the same QoS and
    the same nine input messages per sample: what rclpy and the DDS carry on this
    machine with no computation, the limit the pipeline is held against.  The two
    searches take turns, one trial each, so that both meet the same load of the
    machine.
``pipeline_p50_latency_1khz``, ``pipeline_p99_latency_1khz`` [ms]
    From bag_replay's publish of a sample's ``strokes`` message to the arrival of that
    sample's ``wheel/a/load`` in the counter, over the 1 kHz trial.  The synthesized
    stamps lie in the past, so both ends are read from ``time.monotonic_ns()`` (one
    clock for every process of the machine): the replay process (bench_relay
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

import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from railload_ros.core.params import MachineParams

#: Sample rates the search may try [Hz].
RATES: tuple[int, ...] = (250, 500, 750, 1000, 1250, 1500, 1750, 2000, 2500, 3000, 3500,
                          4000, 5000, 6000, 8000)
#: The rate the search starts at (and the latency figures are measured at) [Hz].
START_RATE = 1000
#: The rate of the CPU figure [Hz].
CPU_RATE = 100
#: How far behind its schedule the replay may end, as a fraction of the run.
REPLAY_SLACK = 0.05
#: A failing trial that lost at most this fraction of its samples is run once more.
MARGINAL_LOSS = 0.01
PACKAGE = "railload_ros"
NODES = ("ingest_node", "dynamics_node", "wheel_load_node")

Log = Callable[[str], None]


def _stderr(text: str) -> None:
    print(f"# {text}", file=sys.stderr, flush=True)


# ----------------------------------------------------------------------------- bags
def write_sensor_bag(params: MachineParams, path: Path, rate: float, duration: float) -> int:
    """The first ``duration`` s of the synthesized paper cycle at ``rate`` (strokes and
    pressures with the synthesizer's receive times; no truth topics); the sample count."""
    from railload_ros.bagio.batches import fluid_pressure_batch, joint_state_batch
    from railload_ros.bagio.messages import FLUID_PRESSURE, JOINT_STATE
    from railload_ros.bagio.writer import BagWriter
    from railload_ros.core.names import PRESSURE_LINES, STROKE_NAMES, pressure_topic
    from railload_ros.synth import synthesize

    run = synthesize(params, scenario="paper", rate=float(rate), cycles=1, seed=0)
    count = min(run.count, int(round(duration * rate)))
    variance = run.sensors.pressure_noise ** 2
    with BagWriter(path, storage="mcap") as bag:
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


# ----------------------------------------------------------------------------- processes
def find_install_space() -> Path:
    """The install prefix of railload_ros: on AMENT_PREFIX_PATH, else ``install/``
    beside the sources.

    Raises:
        FileNotFoundError: no install space with the node executables (``make build``).
    """
    candidates = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep)
                  if p]
    candidates.append(Path(__file__).resolve().parents[1] / "install" / PACKAGE)
    for prefix in candidates:
        if all((prefix / "lib" / PACKAGE / name).is_file() for name in NODES):
            return prefix
    raise FileNotFoundError("no install space with the railload_ros nodes (make build)")


def install_env(install_space: Path) -> dict[str, str]:
    """The environment of a process started from the install space."""
    env = dict(os.environ)
    site = next((install_space / "lib").glob("python3*/site-packages"), None)
    for name, entry in (("AMENT_PREFIX_PATH", install_space), ("PYTHONPATH", site),
                        ("PATH", Path(sys.executable).parent)):
        if entry is not None:
            parts = [p for p in env.get(name, "").split(os.pathsep) if p and p != str(entry)]
            env[name] = os.pathsep.join([str(entry), *parts])
    env["PYTHONUNBUFFERED"] = "1"
    return env


class Processes:
    """Processes in process groups of their own, output to log files, stopped by group."""

    def __init__(self, env: dict[str, str], logs: Path):
        self.env = env
        self.logs = logs
        self.started: list[tuple[str, subprocess.Popen]] = []

    def start(self, label: str, command: Sequence[str]) -> subprocess.Popen:
        """Start ``command``; its output goes to ``<logs>/<label>.log``."""
        with (self.logs / f"{label}.log").open("wb") as log:
            process = subprocess.Popen(list(command), env=self.env, cwd=self.logs,
                                       stdin=subprocess.DEVNULL, stdout=log,
                                       stderr=subprocess.STDOUT, start_new_session=True)
        self.started.append((label, process))
        return process

    def log(self, label: str) -> str:
        """The output of a process so far."""
        try:
            return (self.logs / f"{label}.log").read_text(errors="replace")
        except OSError:
            return ""

    def wait_for_line(self, label: str, text: str, timeout: float) -> bool:
        """Wait until ``text`` is in the output of ``label``."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if text in self.log(label):
                return True
            time.sleep(0.05)
        return False

    def stop_all(self, timeout: float = 5.0) -> None:
        """SIGTERM to every group, SIGKILL after ``timeout``."""
        for _, process in self.started:
            if process.poll() is None:
                try:
                    os.killpg(process.pid, signal.SIGTERM)
                except ProcessLookupError:
                    pass
        deadline = time.monotonic() + timeout
        for _, process in self.started:
            try:
                process.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(process.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                process.wait()
        self.started.clear()


def cpu_seconds(pid: int) -> float | None:
    """utime + stime of a process [s] (None once it is gone)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            fields = stat.read().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def machine_busy_seconds() -> float:
    """CPU seconds all cores spent busy since boot (``/proc/stat``)."""
    with open("/proc/stat") as stat:
        values = [int(v) for v in stat.readline().split()[1:]]
    idle = values[3] + (values[4] if len(values) > 4 else 0)
    return (sum(values[:8]) - idle) / os.sysconf("SC_CLK_TCK")


# ----------------------------------------------------------------------------- one trial
@dataclass
class Chain:
    """What a trial starts: the processes under test and what the counter counts."""

    name: str
    commands: dict[str, list[str]]   # label -> command
    output_topic: str
    output_type: str
    wait_topics: tuple[str, ...]


def pipeline_chain(install_space: Path, params_file: Path) -> Chain:
    """The three railload nodes from the install space."""
    ros = ["--ros-args", "--params-file", str(params_file)]
    return Chain("pipeline",
                 {name: [str(install_space / "lib" / PACKAGE / name), *ros] for name in NODES},
                 "wheel/a/load", "geometry_msgs/msg/WrenchStamped",
                 ("joint_states", "load/total", "load/static"))


def baseline_chain() -> Chain:
    """Three bare rclpy relays (railload_ros.bench_relay)."""
    from railload_ros.bench_relay import JOINT_STATE, RELAY_TOPICS
    module = [sys.executable, "-m", "railload_ros.bench_relay"]
    return Chain("baseline", {f"relay_{k}": [*module, "relay", str(k)] for k in (1, 2, 3)},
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


def run_trial(chain: Chain, bag: Path, rate: float, processes: Processes, work: Path, *,
              timeout: float = 60.0) -> Trial:
    """Start ``chain`` and a counter, play ``bag`` into it, count what arrives."""
    trial = Trial(chain.name, rate)
    module = [sys.executable, "-m", "railload_ros.bench_relay"]
    counter_out = work / f"{chain.name}_{rate:g}_counter.json"
    replay_out = work / f"{chain.name}_{rate:g}_replay.json"
    for path in (counter_out, replay_out):
        path.unlink(missing_ok=True)
    try:
        started = {label: processes.start(label, command)
                   for label, command in chain.commands.items()}
        waits = [arg for topic in chain.wait_topics for arg in ("--wait-topic", topic)]
        counter = processes.start("counter", [*module, "counter", chain.output_topic,
                                              chain.output_type, str(counter_out), *waits,
                                              "--idle", "1.5", "--timeout", str(timeout)])
        if not processes.wait_for_line("counter", "ready", timeout=30.0):
            trial.error = "the chain did not connect within 30 s"
            return trial
        replay = processes.start("replay", [*module, "replay", str(replay_out), "--ros-args",
                                            "-p", f"bag_path:={bag}",
                                            "-p", "wait_for_subscribers:=20.0"])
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
        processes.stop_all()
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


# ----------------------------------------------------------------------------- search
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


class Bench:
    """Bags, processes and the trials of one ``figures`` call."""

    def __init__(self, params: MachineParams, work: Path, *, duration: float,
                 install_space: Path | None, log: Log):
        self.params = params
        self.work = work
        self.duration = duration
        self.log = log
        self.install_space = install_space or find_install_space()
        self.processes = Processes(install_env(self.install_space), work)
        self.params_file = write_params_file(params, work / "params.yaml")
        self.bags: dict[float, Path] = {}
        self.trials: list[Trial] = []

    def bag(self, rate: float) -> Path:
        """The bag of ``rate`` (synthesized on first use)."""
        if rate not in self.bags:
            path = self.work / f"paper_{rate:g}hz"
            write_sensor_bag(self.params, path, rate, self.duration)
            self.bags[rate] = path
        return self.bags[rate]

    def trial(self, chain: Chain, rate: float, *, retries: int = 1) -> Trial:
        """Run ``chain`` at ``rate``; a failure is run again up to ``retries`` times
        (the machine is shared: the best of the runs counts)."""
        for _ in range(1 + retries):
            result = run_trial(chain, self.bag(rate), rate, self.processes, self.work)
            self.trials.append(result)
            self.log(result.summary())
            if result.lossless or not (result.marginal or result.error):
                break   # a clear failure (much lost, the replay behind) is not run again
        return result

    def max_lossless_rates(self, chains: Sequence[Chain], rates: Sequence[float] = RATES,
                           start: float = START_RATE) -> dict[str, tuple[float, Trial | None]]:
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


def _cpu_per_sample(trial: Trial | None, chain: Chain) -> float:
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
        bench = Bench(params, work, duration=duration, install_space=install_space, log=log)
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
    for label in NODES:
        if label in cpu_trial.cpu:
            relay = relay_cpu.cpu.get(f"relay_{NODES.index(label) + 1}", math.nan)
            rows.append(("cpu_per_node_100hz", cpu_trial.cpu[label], "%",
                         f"{label}, of one core; aim <= 5; bare relay "
                         f"{NODES.index(label) + 1} {relay:.1f} %"))
    return rows
