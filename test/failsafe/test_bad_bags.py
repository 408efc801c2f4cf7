# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Case 12: corrupt, truncated or incomplete bags, unknown message types.

bag_replay, ``railload analyze``, ``railload plot`` and ``railload monitor`` exit
non-zero with one line saying what is wrong, and no traceback.

The bags: test/cli's ``broken_bags`` (missing, truncated, corrupt, not_a_bag,
missing_topics, unknown_type) and two more made here: ``wrong_type`` (strokes recorded
as FluidPressure) and ``damaged_inside`` (a chunk in the middle overwritten, the index
intact: found only while reading, after bag_replay has started to play).

Already covered, not repeated: analyze and plot on test/cli's six bags
(test/cli/test_analyze_plot.py::test_analyze_refuses_bad_bags_in_one_line,
::test_plot_refuses_bad_bags_in_one_line), monitor on them
(test/cli/test_monitor.py::test_a_bad_bag_is_one_line_and_a_non_zero_exit), bag_replay
on a missing folder, a folder without a bag, a bag cut short and no bag_path
(test/nodes/test_bag_replay.py::test_a_bad_bag_is_one_line_and_a_non_zero_exit).
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

pytestmark = pytest.mark.ros

#: What the line must say, per bag.
EXPECTED = {
    "truncated": "corrupt or truncated",
    "corrupt": "corrupt or truncated",
    "missing_topics": "lacks the topics",
    "unknown_type": "unknown message type foo_msgs/msg/Bar on /strokes",
    "wrong_type": "topic /strokes has type sensor_msgs/msg/FluidPressure",
    "damaged_inside": "corrupt or truncated",
}


@pytest.fixture(scope="session")
def bad_bags(broken_bags, cycle_bag, tmp_path_factory) -> dict[str, Path]:
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    from railload_ros.cdr.typestore import FLUID_PRESSURE
    from railload_ros.core.names import PRESSURE_LINES, pressure_topic

    base = tmp_path_factory.mktemp("failsafe_bags")
    bags = {name: broken_bags[name] for name in ("truncated", "corrupt", "missing_topics",
                                                  "unknown_type")}
    wrong = base / "wrong_type"
    store = get_typestore(Stores.ROS2_JAZZY)
    with Writer(wrong, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        for topic in ["strokes", *(pressure_topic(line) for line in PRESSURE_LINES)]:
            conn = writer.add_connection("/" + topic, FLUID_PRESSURE, typestore=store)
            writer.write(conn, 1, b"\x00\x01\x00\x00" + bytes(32))
    bags["wrong_type"] = wrong

    damaged = base / "damaged_inside"
    shutil.copytree(cycle_bag, damaged)
    data = next(p for p in damaged.iterdir() if p.suffix == ".mcap")
    raw = bytearray(data.read_bytes())
    middle = len(raw) // 2
    raw[middle:middle + 4000] = b"\xff" * 4000
    data.write_bytes(bytes(raw))
    bags["damaged_inside"] = damaged
    return bags


def output_lines(output: str, code: int) -> list[str]:
    """The non-empty lines of a failed run (which must not show a traceback)."""
    assert code not in (0, None), output
    assert "Traceback" not in output, output
    lines = [line for line in output.splitlines() if line.strip()]
    return lines


@pytest.mark.slow
@pytest.mark.parametrize("kind", list(EXPECTED))
def test_case12_bag_replay(processes, bad_bags, kind):
    from support.failsafe_rig import unique_namespace

    process = processes.start("bag_replay", "--ros-args", "-p",
                              f"bag_path:={bad_bags[kind]}", "-p", "wait_for_subscribers:=0.0",
                              "-p", "rate:=20.0", "-r", f"__ns:={unique_namespace()}")
    try:
        process.wait(timeout=60)
    except subprocess.TimeoutExpired:
        pytest.fail(f"bag_replay did not end:\n{processes.summary()}")
    output = processes.log("bag_replay")
    lines = output_lines(output, process.returncode)
    assert process.returncode == 2, output
    if kind == "damaged_inside":
        # Found while playing: the start-up lines, then the error as the last line.
        errors = [line for line in lines if "[ERROR]" in line or "[FATAL]" in line]
        assert len(errors) == 1 and errors[0] == lines[-1], output
        assert EXPECTED[kind] in errors[0], output
        assert "starting playback" in output
    else:
        assert len(lines) == 1, output
        assert EXPECTED[kind] in lines[0], output


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["wrong_type", "damaged_inside"])
@pytest.mark.parametrize("command", ["analyze", "plot", "monitor"])
def test_case12_railload_commands(railload, bad_bags, tmp_path, command, kind):
    from support.failsafe_rig import unique_namespace

    args = {"analyze": [], "plot": ["--out", tmp_path / "figures"],
            "monitor": ["--no-view", "--namespace", unique_namespace()]}[command]
    done = railload(command, bad_bags[kind], *args)
    lines = output_lines(done.stderr, done.returncode)
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith(f"railload {command}: error: "), lines[0]
    assert EXPECTED[kind] in lines[0], lines[0]
