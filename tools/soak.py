#!/usr/bin/env python3
# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Soak test of the live suite: hours-long behaviour in minutes, at the machine's rate.

    python tools/soak.py [--duration 600] [--rate 1000] [--cycles 4] [--json OUT]

What it does:

1. synthesizes a bag of the paper's task (``railload_ros.synth.synthesize`` +
   ``write_bag``: ``--cycles`` back-to-back cycles of 25 s at ``--rate`` Hz, MCAP);
2. starts ingest_node, dynamics_node and wheel_load_node as separate processes from the
   colcon install space (``--install``, default ``install/railload_ros``), each in a
   process group of its own, and bag_replay with ``loop:=true`` feeding them for
   ``--duration`` seconds (the bag loops when the duration is longer: each loop sends
   the stamps back to the start, which restarts the rate filters, case 7 of
   docs/what_happens_when.md, and the offline analysis below accounts for it);
3. watches ``/diagnostics`` only (1 Hz statuses, plus the statuses wheel_load_node
   publishes at once on every alarm change, stamped with the sample that changed it),
   so that the watcher itself costs next to nothing;
4. prints (and writes as JSON with ``--json``):

   * messages in / out: strokes published by bag_replay, received and published by
     ingest_node, processed by dynamics_node and by wheel_load_node (no loss: all equal);
   * how far bag_replay fell behind the recorded timing (it offers the rate only if it
     keeps up);
   * the alarm transitions against the offline analysis: ``Chain.batch(causal=True)``
     on the offline-joined recording (core.join.join_nearest), the same for every pass
     over the bag (each pass starts unprimed, alarm raised), compared transition by
     transition (value and sample stamp);
   * resident memory (VmRSS) of each node after a warm-up and at the end (growth < 5 MB);
   * CPU per node (utime + stime over the measured interval, % of one core).

Exit code 0 when there is no loss, every node's RSS grew less than 5 MB and the
transitions match; 1 otherwise; 2 on a setup error.  Not run in CI by default; a 20 s
version runs in ``make test`` (test/failsafe/test_soak.py, marked slow).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from railload_ros.bench.processes import COMPUTE_NODES as NODES
from railload_ros.bench.processes import cpu_seconds, install_env, Processes
from soak_report import (
    expected_transitions,
    first_difference,
    format_report,
    offline_chain,
    through,
    top_functions,
)

REPO = Path(__file__).resolve().parents[1]
#: Largest allowed growth of a node's resident memory [bytes].
RSS_LIMIT = 5 * 2**20
PAGE = os.sysconf("SC_PAGE_SIZE")


# ----------------------------------------------------------------------------- /proc
def rss_bytes(pid: int) -> int:
    """Resident set size of a process [bytes]."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) * 1024
    return -1


class SchedulingProbe:
    """How late a thread that sleeps 1 ms at a time wakes up on this machine: the stalls a
    node's process suffers too, to set against its queue (50 samples = 50 ms at 1 kHz)."""

    def __init__(self):
        import threading

        self.lateness: list[float] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            before = time.monotonic()
            time.sleep(0.001)
            self.lateness.append(time.monotonic() - before - 0.001)

    def stop(self) -> dict:
        self._stop.set()
        self._thread.join()
        late = sorted(self.lateness)
        if not late:
            return {}
        pick = lambda q: late[min(len(late) - 1, int(q * len(late)))]  # noqa: E731
        return {"wake-ups": len(late), "p99 [ms]": 1e3 * pick(0.99),
                "p99.9 [ms]": 1e3 * pick(0.999), "max [ms]": 1e3 * late[-1],
                "over 50 ms": sum(1 for x in late if x > 0.05)}


# ----------------------------------------------------------------------------- watching
class Watcher:
    """The latest status of every node, and wheel_load_node's alarm changes."""

    def __init__(self, namespace: str):
        import struct

        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import WrenchStamped

        from railload_ros.nodes.qos import output_qos

        self.rclpy = rclpy
        self.prefix = f"railload {namespace}: "
        rclpy.init()
        self.node = rclpy.create_node("railload_soak")
        self.latest: dict[str, dict[str, str]] = {}
        self.levels: dict[str, int] = {}
        #: wheel_load_node's alarm changes: (value, sample stamp [s], reason, arrival).
        self.alarm: list[tuple[bool, float, str, float]] = []
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_array,
                                      output_qos(1000))
        #: Header stamps of every wheel/a/load received (the samples through the suite),
        #: read from the raw bytes (sec, nanosec after the 4-byte CDR header).
        self.out_stamps: list[tuple[int, int]] = []
        unpack = struct.Struct("<iI").unpack_from
        append = self.out_stamps.append
        self.node.create_subscription(WrenchStamped, f"{namespace}/wheel/a/load",
                                      lambda raw: append(unpack(raw, 4)), output_qos(1000),
                                      raw=True)

    def _on_array(self, array) -> None:
        for status in array.status:
            if not status.name.startswith(self.prefix):
                continue   # another suite on the machine
            name = status.name[len(self.prefix):]
            if name in (*NODES, "bag_replay"):
                values = {kv.key: kv.value for kv in status.values}
                self.latest[name] = values
                self.levels[name] = status.level[0] if isinstance(status.level, bytes) \
                    else int(status.level)
                if name == "wheel_load_node":
                    value = values.get("alarm") == "true"
                    # The alarm starts raised: only changes from that are listed.
                    if value != (self.alarm[-1][0] if self.alarm else True):
                        stamp = array.header.stamp
                        self.alarm.append((value, stamp.sec + stamp.nanosec * 1e-9,
                                           values.get("reason", ""), time.monotonic()))

    def spin(self, seconds: float, until=None) -> bool:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if until is not None and until():
                return True
            self.rclpy.spin_once(self.node, timeout_sec=0.05)
        return until() if until is not None else True

    def count(self, node: str, key: str) -> int:
        try:
            return int(float(self.latest[node][key]))
        except (KeyError, ValueError):
            return -1

    def close(self) -> None:
        self.node.destroy_node()
        self.rclpy.try_shutdown()


# ----------------------------------------------------------------------------- main
def parse(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=600.0,
                        help="seconds of playback (default 600)")
    parser.add_argument("--rate", type=float, default=1000.0,
                        help="sampling rate of the synthesized bag [Hz] (default 1000)")
    parser.add_argument("--cycles", type=int, default=4,
                        help="cycles of 25 s in the bag (default 4; it loops if shorter "
                             "than --duration)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--install", type=Path, default=REPO / "install" / "railload_ros",
                        help="the colcon install prefix of railload_ros")
    parser.add_argument("--params", type=Path, default=None,
                        help="parameter file (default: the bundled one)")
    parser.add_argument("--warmup", type=float, default=5.0,
                        help="seconds of playback before the first RSS/CPU reading")
    parser.add_argument("--work", type=Path, default=None,
                        help="folder for the bag and the logs (default: a temporary one)")
    parser.add_argument("--json", type=Path, default=None, help="write the figures here")
    parser.add_argument("--profile", type=Path, default=None, metavar="DIR",
                        help="sample each node with py-spy (on PATH, or --py-spy) over the "
                             "measured interval; collapsed stacks in DIR/<node>.txt and the "
                             "functions taking the most time in the report")
    parser.add_argument("--py-spy", default="py-spy", help="the py-spy executable")
    parser.add_argument("--namespace", default=f"/soak_{os.getpid()}",
                        help="namespace of the suite's topics (default: one of this run "
                             "alone, since other suites on the machine may share the domain)")
    return parser.parse_args(argv)


def run(args: argparse.Namespace) -> dict:
    from railload_ros.core.params import default_params_path, load_params
    from railload_ros.synth import synthesize, write_bag

    params_path = args.params or default_params_path()
    params = load_params(params_path)
    work = args.work or Path(tempfile.mkdtemp(prefix="railload_soak_"))
    work.mkdir(parents=True, exist_ok=True)
    bag = work / "bag"
    if not (bag / "metadata.yaml").is_file():
        synthesis = synthesize(params, scenario="paper", rate=args.rate, cycles=args.cycles,
                               seed=args.seed)
        write_bag(synthesis, bag)
    if not (args.install / "lib" / "railload_ros" / "ingest_node").is_file():
        raise SystemExit(f"soak: no install space at {args.install} (run make build)")
    started = Processes(args.install, install_env(args.install), work)
    ros = ["--ros-args", "--params-file", str(params_path), "-r", f"__ns:={args.namespace}"]
    watcher = Watcher(args.namespace)
    report: dict = {"rate": args.rate, "duration": args.duration, "bag": str(bag),
                    "cycles": args.cycles, "work": str(work),
                    "load average at start": os.getloadavg()[0]}
    try:
        running = {node: started.start(node, *ros) for node in NODES}
        if not watcher.spin(60.0, lambda: all(n in watcher.latest for n in NODES)):
            raise SystemExit("soak: the nodes did not report within 60 s:\n"
                             + "\n".join(started.log(n)[-2000:] for n in NODES))
        player = started.start("bag_replay", *ros, "-p", f"bag_path:={bag}",
                               "-p", "loop:=true", "-p", "wait_for_subscribers:=30.0")
        if not watcher.spin(60.0, lambda: watcher.count("bag_replay",
                                                        "messages published") > 0):
            raise SystemExit("soak: bag_replay did not start:\n" + started.log("bag_replay"))
        began = time.monotonic()
        watcher.spin(min(args.warmup, args.duration / 4))
        running["bag_replay"] = player
        pids = {node: process.pid for node, process in running.items()}
        first = {node: (rss_bytes(pid), cpu_seconds(pid)) for node, pid in pids.items()}
        first_at = time.monotonic()
        probe = SchedulingProbe()
        spies = start_profilers(args, pids, args.duration - (first_at - began))
        watcher.spin(max(0.0, args.duration - (first_at - began)))
        last = {node: (rss_bytes(pid), cpu_seconds(pid)) for node, pid in pids.items()}
        last_at = time.monotonic()
        report["load average at end"] = os.getloadavg()[0]
        report["scheduling delay"] = probe.stop()
        for spy in spies:
            spy.wait(timeout=60)
        replay_status = dict(watcher.latest.get("bag_replay", {}))
        started.stop(player)
        # The last samples through the chain, then one more 1 Hz status of each node.
        mark = time.monotonic()
        watcher.spin(3.0)
        for node in NODES:
            if running[node].poll() is not None:
                report.setdefault("died", []).append(node)
        report["exit codes"] = started.stop_all()
        replay_log = started.log("bag_replay")
        del player
    finally:
        started.stop_all()
        watcher_alarm = list(watcher.alarm)
        watcher_out = list(watcher.out_stamps)
        latest = {node: dict(values) for node, values in watcher.latest.items()}
        watcher.close()

    # What bag_replay published in all: its last line (it was stopped mid-pass).
    summary = [line for line in replay_log.splitlines() if "stopped: " in line]
    if not summary:
        raise SystemExit("soak: bag_replay did not say what it published:\n" + replay_log)
    strokes_out = int(summary[-1].split(" of them strokes")[0].rsplit(", ", 1)[1])
    report["strokes published"] = strokes_out
    report["passes"] = int(summary[-1].split(" full passes")[0].rsplit(" ", 1)[1])
    counts = {
        "bag_replay strokes published": strokes_out,
        "ingest_node strokes received": int(float(latest["ingest_node"]["strokes received"])),
        "ingest_node samples published": int(float(
            latest["ingest_node"]["samples published"])),
        "dynamics_node samples": int(float(latest["dynamics_node"]["samples"])),
        "wheel_load_node load/total received": int(float(
            latest["wheel_load_node"]["load/total received"])),
        "wheel_load_node load/static received": int(float(
            latest["wheel_load_node"]["load/static received"])),
        "wheel_load_node samples": int(float(latest["wheel_load_node"]["samples"])),
    }
    report["unpaired inputs dropped"] = int(float(
        latest["wheel_load_node"]["unpaired inputs dropped"]))
    report["messages"] = counts
    report["lost"] = {name: strokes_out - value for name, value in counts.items()}
    stamps, lift_off = offline_chain(bag, params)
    came = through(watcher_out, stamps)
    pairs = came.pop("pairs", [])
    # The samples bag_replay sent before the suite heard it (discovery of a new process)
    # are not the suite's loss: counted apart; every sample after the first seen is.
    came["before the suite listened"] = came.get("first index", 0)
    came["sent after the last seen"] = strokes_out - came.get("first index", 0) - \
        came.get("expected", 0)
    report["through the suite"] = came
    report["no loss"] = came.get("missing", 1) == 0 and came.get("duplicates", 1) == 0
    report["replay behind [s]"] = {
        "at the end": float(replay_status.get("behind schedule [s]", "nan")),
        "worst": float(replay_status.get("max behind schedule [s]", "nan"))}
    interval = last_at - first_at
    report["nodes"] = {
        node: {"rss start [MiB]": first[node][0] / 2**20,
               "rss end [MiB]": last[node][0] / 2**20,
               "rss growth [MiB]": (last[node][0] - first[node][0]) / 2**20,
               "cpu [% of a core]": 100.0 * (last[node][1] - first[node][1]) / interval}
        for node in (*NODES, "bag_replay")}
    report["rss ok"] = all(last[n][0] - first[n][0] < RSS_LIMIT for n in NODES)
    report["ingest invalid samples"] = int(float(latest["ingest_node"].get(
        "invalid samples", -1)))
    report["ingest time resets"] = int(float(latest["ingest_node"].get("time resets", -1)))
    # Alarm transitions: the live ones (stamped) against the offline chain's; not the
    # watchdog's once the replay was stopped (no input, as it should).
    live = [(value, round(stamp, 6)) for value, stamp, reason, at in watcher_alarm
            if not (at > mark and "no input" in reason)]
    expected = expected_transitions(stamps, lift_off, came.get("first index", 0),
                                    came.get("expected", 0)) if pairs else []
    report["transitions"] = {"live": len(live), "offline": len(expected),
                             "first difference": first_difference(live, expected)}
    report["transitions match"] = live == expected
    report["ok"] = report["no loss"] and report["rss ok"] and report["transitions match"]
    if args.profile:
        report["profile"] = {node: top_functions(args.profile / f"{node}.txt")
                             for node in NODES}
    return report


def start_profilers(args: argparse.Namespace, pids: dict[str, int],
                    seconds: float) -> list[subprocess.Popen]:
    """py-spy record of every node over ``seconds`` (none without --profile)."""
    if not args.profile:
        return []
    args.profile.mkdir(parents=True, exist_ok=True)
    return [subprocess.Popen([args.py_spy, "record", "--pid", str(pids[node]), "--rate",
                              "250", "--format", "raw", "--duration", str(int(seconds)),
                              "--nonblocking", "-o", str(args.profile / f"{node}.txt")],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            for node in NODES]


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    try:
        report = run(args)
    except SystemExit as error:
        print(error, file=sys.stderr)
        return 2
    print(format_report(report))
    if args.json:
        args.json.write_text(json.dumps(report, indent=2, default=_jsonable))
    return 0 if report["ok"] else 1


def _jsonable(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return str(value)


if __name__ == "__main__":
    sys.exit(main())
