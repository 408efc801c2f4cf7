# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The suite on ``use_sim_time`` with bag_replay's ``/clock`` (as ``ros2 bag play
--clock``): ingest_node, dynamics_node and wheel_load_node as processes from the
install space with ``use_sim_time:=true``, bag_replay with ``publish_clock``, the
outputs recorded by ``railload record`` and held against the offline chain.

* Before the replay starts, each node says that it is on sim time with no clock (its
  log; the same words go to ``/diagnostics``, nodes.diagnostics.SimClockWatch) instead
  of waiting silently.
* The outputs are the batch's (support.live_vs_batch.assert_outputs_are_the_batch).
* Stopping the replay (the end of the bag: the clock stops with it) raises the watchdog:
  wheel_load_node's timers run on the steady clock, so ``ingest.input_timeout`` after the
  last sample the alarm is raised, as on ROS time.
"""

from __future__ import annotations

import pytest

pytest.importorskip("rclpy")

from support.bags import bundled_bag  # noqa: E402
from support.live_vs_batch import (  # noqa: E402
    assert_outputs_are_the_batch, batch_of, read_outputs)
from support.process_idle import wait_until_idle  # noqa: E402
from railload_ros.bagio.reader import read_sensor_recording  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.timing]

NODES = ("ingest_node", "dynamics_node", "wheel_load_node")


def test_the_suite_on_sim_time_gives_the_batch_and_a_stopped_clock_raises_the_watchdog(
        processes, tmp_path, loaded_params, loaded_params_file):
    bag = bundled_bag("safe_cycle")
    out = tmp_path / "out"
    ros = ["--ros-args", "--params-file", str(loaded_params_file)]
    nodes = [processes.start(name, *ros, "-p", "use_sim_time:=true") for name in NODES]
    recorder = processes.start("railload", "record", str(out), label="record")
    assert processes.wait_for_line("record", "every output topic has a publisher",
                                   timeout=60.0), processes.summary()
    for name in NODES:   # on sim time, no clock yet: said, not silent
        assert processes.wait_for_line(name, "no /clock has arrived", timeout=30.0), \
            processes.summary()
    player = processes.start("bag_replay", *ros, "-p", f"bag_path:={bag}",
                             "-p", "publish_clock:=100.0", "-p", "min_subscribers:=2",
                             "-p", "wait_for_subscribers:=30.0")
    player.wait(timeout=120.0)
    assert player.returncode == 0, processes.summary()
    # The replay, and with it the clock, has stopped: the watchdog raises the alarm.
    assert processes.wait_for_line("wheel_load_node", "no input for", timeout=10.0), \
        processes.summary()
    assert wait_until_idle(recorder.pid), processes.summary()
    assert processes.stop(recorder, timeout=60.0) == 0, processes.summary()
    for process in nodes:
        assert processes.stop(process) == 0, processes.summary()

    source = read_sensor_recording(bag)
    live = read_outputs(out, "")
    assert_outputs_are_the_batch(live, source.stroke_stamp, batch_of(bag, loaded_params))
    assert live.lift_off[0][1] is True and live.lift_off[-1][1] is True
    assert False in [value for _, value in live.lift_off]   # cleared while it played
    # The recorded /diagnostics hold each node's sim-time status, WARN before the clock
    # came and OK once it ran.
    levels: dict[str, list[int]] = {}
    for array in live.diagnostics:
        for status in array.status:
            if status.name.endswith(" clock"):
                levels.setdefault(status.name, []).append(status.level)
    assert levels and set(levels) <= {f"railload: {name} clock" for name in NODES}
    for name, seen in levels.items():
        assert 1 in seen and seen[-1] == 0, (name, seen)   # WARN, then OK once it ran
