# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Two machines side by side: two suites in their own namespaces and frame prefixes,
each fed by its own bag through bag_replay, all as separate processes on one domain.

Nothing of one may reach the other: each suite's outputs carry its own frame ids only,
one per input sample of its own bag (a stray input from the other machine would show as
a stamp twice or a stamp of the other bag), and every status on the shared absolute
/diagnostics topic names its machine and comes from that machine's node.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import WrenchStamped  # noqa: E402
from visualization_msgs.msg import MarkerArray  # noqa: E402

from support.bags import bundled_bag  # noqa: E402
from support.failsafe_rig import LOADED_SUITE  # noqa: E402
from railload_ros.bagio.reader import read_sensor_recording  # noqa: E402
from railload_ros.core.names import WHEELS  # noqa: E402
from railload_ros.nodes.messages import stamp_key  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.timing]

#: Machine -> (namespace, frame prefix, bag).  Different bags, so that the stamps of one
#: cannot be taken for the other's even where both bags start at the same time.
MACHINES = {"m1": ("/railload_m1", "m1/", "paper_cycle"),
            "m2": ("/railload_m2", "m2/", "safe_cycle")}
#: Seconds of each bag played (from START_OFFSET on): enough samples to show that none
#: is lost or doubled, short enough for a busy two-core machine.
START_OFFSET = 21.0
OUTPUTS = ("load/total", *(f"wheel/{w}/load" for w in WHEELS))
#: Least share of a bag's samples that must come through (test_suite_e2e checks that
#: none is lost; here the question is whether the two machines mix).
LEAST_SHARE = 0.5


def machine_id(machine: str) -> str:
    """The ``machine_id`` each suite is given (its diagnostics' hardware_id)."""
    return f"excavator_{machine}"


def expected_stamps(bag: Path) -> np.ndarray:
    recording = read_sensor_recording(bag)
    stamps = recording.stroke_stamp
    return stamps[stamps >= stamps[0] + START_OFFSET - 1e-6]


def chain_on_graph(node, namespace: str) -> bool:
    """Whether every stage of the machine's chain has its publishers and subscribers:
    ingest_node, dynamics_node, wheel_load_node and markers_node, and this test's readers
    of the outputs."""
    def publishers(topic):
        return node.count_publishers(f"{namespace}/{topic}")

    def subscribers(topic):
        return node.count_subscribers(f"{namespace}/{topic}")

    return (subscribers("strokes") >= 1 and publishers("joint_states") >= 1
            and subscribers("joint_states") >= 1 and publishers("load/total") >= 1
            and subscribers("load/total") >= 3          # wheel_load, markers and the test
            and all(publishers(topic) >= 1 and subscribers(topic) >= 1
                    for topic in OUTPUTS[1:])
            and publishers("markers") >= 1)


def test_two_suites_do_not_mix(processes, harness, params_file_with):
    params_file = params_file_with(**LOADED_SUITE)
    received = {m: {topic: [] for topic in OUTPUTS} for m in MACHINES}
    markers = {m: [] for m in MACHINES}
    statuses = []
    harness.driver.create_subscription(
        DiagnosticArray, "/diagnostics", lambda a: statuses.extend(a.status), 100)
    for machine, (namespace, prefix, bag) in MACHINES.items():
        for topic in OUTPUTS:
            received[machine][topic] = harness.collect(WrenchStamped, f"{namespace}/{topic}")
        markers[machine] = harness.collect(MarkerArray, f"{namespace}/markers")
        ros = ["--ros-args", "--params-file", str(params_file), "-r", f"__ns:={namespace}",
               "-p", f"frame_prefix:={prefix}", "-p", f"machine_id:={machine_id(machine)}"]
        for name in ("ingest_node", "dynamics_node", "wheel_load_node", "markers_node"):
            processes.start(name, *ros, label=f"{machine}_{name}")
    # bag_replay waits for ingest_node only; the rest of each chain (ten processes start
    # at once) must be on the graph too, or a bag's first seconds go before it is.
    assert harness.spin_until(lambda: all(chain_on_graph(harness.driver, namespace)
                                          for namespace, _, _ in MACHINES.values()),
                              timeout=120.0), processes.summary()
    players = []
    for machine, (namespace, _, bag) in MACHINES.items():
        players.append(processes.start(
            "bag_replay", "--ros-args", "-r", f"__ns:={namespace}",
            "-p", f"bag_path:={bundled_bag(bag)}", "-p", f"start_offset:={START_OFFSET}",
            "-p", "wait_for_subscribers:=30.0", label=f"{machine}_bag_replay"))

    for player in players:
        assert harness.spin_until(lambda player=player: player.poll() is not None,
                                  timeout=120.0), processes.summary()
        assert player.returncode == 0, processes.summary()
    harness.spin_for(3.0)   # the last samples through the chain; anything stray arrives

    for machine, (namespace, prefix, bag) in MACHINES.items():
        expected = expected_stamps(bundled_bag(bag))
        for topic in OUTPUTS:
            messages = received[machine][topic]
            frame = prefix + ("track_center" if topic == "load/total"
                              else f"wheel_{topic.split('/')[1]}")
            assert {m.header.frame_id for m in messages} == {frame}, (machine, topic)
            stamps = Counter(stamp_key(m.header.stamp) for m in messages)
            assert max(stamps.values()) == 1, f"{machine} {topic}: a sample twice"
            seconds = np.array(sorted(s + n * 1e-9 for s, n in stamps))
            # From the first sample through (the chain's first samples can go before a
            # subscription of the next stage matched), exactly the samples of this
            # machine's bag, each once.
            tail = expected[expected >= seconds[0] - 1e-6]
            np.testing.assert_allclose(seconds, tail, rtol=0, atol=1e-6,
                                       err_msg=f"{machine} {topic}")
            assert len(seconds) >= LEAST_SHARE * len(expected), (machine, topic)
        assert markers[machine]
        assert {mk.header.frame_id for array in markers[machine]
                for mk in array.markers} == {prefix + "track_center"}

    for machine, (namespace, _, _) in MACHINES.items():
        mine = [s for s in statuses if s.name.startswith(f"railload {namespace}: ")]
        assert {s.name.split(": ", 1)[1] for s in mine} >= {
            "ingest_node", "dynamics_node", "wheel_load_node", "bag_replay",
            *(f"wheel {w.upper()}" for w in WHEELS)}
        # the hardware id names the machine (its machine_id; bag_replay, which is no part
        # of the machine, its own node name), not the other one
        assert all(s.hardware_id == (namespace + "/bag_replay" if s.name.endswith(
            ": bag_replay") else machine_id(machine)) for s in mine), \
            (machine, sorted({s.hardware_id for s in mine}))
    ours = [s for s in statuses if s.name.startswith("railload")]
    assert all(any(s.name.startswith(f"railload {ns}: ") for ns, _, _ in MACHINES.values())
               for s in ours), "a status without its machine's namespace"
