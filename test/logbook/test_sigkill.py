# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""SIGKILL of logbook_node at random moments while alarm events stream into it, 50
times: the logbook opens every time (the next node and this test open it), every record
the node acknowledged (its log line ``logbook #<seq> <kind> <hash>``, written only once
the record is on the disk) is there with that hash, and the chain verifies.

The 50 nodes run in waves of :data:`WAVE` at once, each machine (namespace) with its
logbook, so that every logbook is opened again after a kill ROUNDS / WAVE times: a new
node takes a few seconds to discover the stream on this machine, which would make 50
nodes one after another a matter of minutes.
"""

from __future__ import annotations

import json
import math
import os
import random
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("rclpy")

from railload_msgs.msg import AlarmState  # noqa: E402

from railload_ros.logbook.store import read_records, verify  # noqa: E402
from railload_ros.nodes.alarm_state import STATE_NAMES, state_message  # noqa: E402
from railload_ros.nodes.qos import output_qos  # noqa: E402
from support.failsafe_rig import unique_namespace  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.cpu_heavy]

ROUNDS = 50
#: Nodes at once (machines, each with its logbook).
WAVE = 5
#: A fifth of the kills strike the node while it starts (the logbook being opened), this
#: long after the fork [s], uniformly; the others this long after its first alarm record
#: (the stream is on: a record every 10 ms).
START_KILLS = 0.2
START_WINDOW = (0.0, 0.4)
STREAM_WINDOW = (0.0, 0.3)
#: Longest wait for a node's first alarm record [s] (discovery on a busy machine).
FIRST_RECORD_WAIT = 20.0
#: Alarm states a second to each machine, the alarm toggled with each: a record each.
EVENT_RATE = 100.0
ACK = re.compile(r"logbook #(\d+) (\w+) ([0-9a-f]{64})")
FORK_SERVER = Path(__file__).resolve().parents[1] / "support" / "fork_server.py"


def _text(path: Path) -> str:
    """The node's log so far ('' before the child made it)."""
    try:
        return path.read_text()
    except FileNotFoundError:
        return ""


def _gone(pid: int, timeout: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.005)
    return False


def _state(k: int) -> AlarmState:
    """Sample k of the stream: the alarm raised on odd k."""
    raised = k % 2 == 1
    stamp_ns = 1_800_000_000 * 10**9 + k * 10**7
    values = dict.fromkeys(STATE_NAMES, 0.0)
    values.update(reason=2.0 if raised else 0.0, wheel_at_risk=float(k % 4),
                  min_q=1e3 if raised else 30e3, time_to_lift_off=math.inf,
                  lift_off=1.0 if raised else 0.0)
    msg = state_message(values)
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 10**9)
    return msg


def _check(folder: Path, log: Path, label: str) -> int:
    """Every acknowledged record of ``log`` is in ``folder``, the chain holds; the count
    of acknowledged alarm records."""
    acked = [m for m in map(ACK.search, _text(log).splitlines()) if m]
    if not folder.exists():     # killed before it made the folder: it wrote nothing
        assert not acked, label
        return 0
    stored = {record.seq: record for record in read_records([folder])}
    for match in acked:
        seq, kind, digest = int(match.group(1)), match.group(2), match.group(3)
        assert seq in stored, f"{label}: acknowledged record {seq} is lost"
        assert (stored[seq].kind, stored[seq].hash) == (kind, digest), label
    result = verify(folder)
    assert result.ok, f"{label}: {result.broken}"
    return sum(m.group(2).startswith("alarm_") for m in acked)


def test_sigkill_at_random_moments_keeps_every_acknowledged_record(harness, tmp_path):
    repo = Path(__file__).resolve().parents[2]
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(repo), env.get("PYTHONPATH", "")])
    # UDP only: the ports of SIGKILLed processes in Fast DDS' shared-memory transport
    # keep their participant ids, which run past the localhost discovery range (32)
    # within a few waves.
    env["FASTDDS_BUILTIN_TRANSPORTS"] = "UDPv4"
    server = subprocess.Popen([sys.executable, str(FORK_SERVER),
                               "railload_ros.nodes.logbook_node"],
                              stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True, env=env)
    children: list[int] = []
    try:
        assert server.stdout.readline().strip() == "ready"
        machines = [(unique_namespace(), tmp_path / f"logbook_{m}") for m in range(WAVE)]
        publishers = [harness.driver.create_publisher(AlarmState, f"{ns}/alarm/state",
                                                      output_qos())
                      for ns, _ in machines]
        sent = [0]

        def send():
            msg = _state(sent[0])
            sent[0] += 1
            for publisher in publishers:
                publisher.publish(msg)

        harness.driver.create_timer(1.0 / EVENT_RATE, send)
        rng = random.Random(24)
        acked_alarm_records = stream_kills = 0
        stuck: list[tuple[int, str]] = []
        for wave in range(ROUNDS // WAVE):
            nodes = []
            for m, (namespace, folder) in enumerate(machines):
                log = tmp_path / f"wave_{wave:02d}_machine_{m}.log"
                args = ["logbook_node", "--ros-args", "-r", f"__ns:={namespace}",
                        "-p", f"folder:={folder}"]
                server.stdin.write(json.dumps({"log": str(log), "args": args}) + "\n")
                server.stdin.flush()
                pid = int(server.stdout.readline())
                children.append(pid)
                at_start = rng.random() < START_KILLS
                delay = rng.uniform(*(START_WINDOW if at_start else STREAM_WINDOW))
                # kill at: fork + delay (at start), or first alarm record + delay
                nodes.append({"pid": pid, "log": log, "folder": folder, "delay": delay,
                              "kill_at": time.monotonic() + delay if at_start else None,
                              "killed": False})
            deadline = time.monotonic() + FIRST_RECORD_WAIT
            while not all(node["killed"] for node in nodes):
                harness.spin_for(0.01)
                now = time.monotonic()
                for node in nodes:
                    if node["killed"]:
                        continue
                    if node["kill_at"] is None and "alarm_" in _text(node["log"]):
                        node["kill_at"] = now + node["delay"]
                        stream_kills += 1
                    if node["kill_at"] is None and now > deadline:
                        # Never got going (seen: a forked child that hangs in Fast DDS
                        # before its first log line): killed too, counted, bounded below.
                        node["kill_at"] = now
                        stuck.append((wave, _text(node["log"])[-300:]))
                    if node["kill_at"] is not None and now >= node["kill_at"]:
                        os.kill(node["pid"], signal.SIGKILL)
                        node["killed"] = True
            for m, node in enumerate(nodes):
                assert _gone(node["pid"]), f"wave {wave}: node {m} did not die"
                acked_alarm_records += _check(node["folder"], node["log"],
                                              f"wave {wave}, machine {m}")
        # Most kills struck while events streamed (the rest while the node started);
        # the nodes that never started are few.
        assert len(stuck) <= ROUNDS // 10, stuck
        assert stream_kills >= ROUNDS // 2, stream_kills
        assert acked_alarm_records >= stream_kills, acked_alarm_records
    finally:
        for pid in children:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        server.stdin.close()
        server.wait(timeout=10.0)
