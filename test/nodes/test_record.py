"""``railload record``: raw messages into a bag that survives SIGTERM / SIGINT."""

from __future__ import annotations

import os
import signal
import subprocess
import time

import pytest

pytest.importorskip("rclpy")

from railload_ros.bagio.reader import bag_info, iter_raw, read_sensor_recording  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def replay(processes, bag, *ros_args, label="bag_replay"):
    return processes.start("bag_replay", "--ros-args", "-p", f"bag_path:={bag}",
                           "-p", "wait_for_subscribers:=20.0", *ros_args, label=label)


def wait_started(processes, label="record"):
    assert processes.wait_for_line(label, "recording"), processes.summary()


@pytest.mark.parametrize("stop", [signal.SIGTERM, signal.SIGINT])
def test_a_stop_mid_recording_leaves_a_readable_bag_of_everything_received(
        processes, tmp_path, synthetic_bag, stop):
    out = tmp_path / "recorded"
    recorder = processes.start("railload", "record", str(out), label="record")
    wait_started(processes)
    player = replay(processes, synthetic_bag)
    # Let about three of the six seconds play, then stop the recorder.
    assert processes.wait_for_line("bag_replay", "starting playback"), processes.summary()
    time.sleep(3.0)
    if stop == signal.SIGINT:
        # Started in a session of its own, SIGINT is not ignored: as a Ctrl-C.
        os.killpg(recorder.pid, signal.SIGINT)
    else:
        os.killpg(recorder.pid, signal.SIGTERM)
    recorder.wait(timeout=20)
    assert recorder.returncode == 0, processes.summary()
    processes.stop(player)
    info = bag_info(out)
    recorded = [m.raw for m in iter_raw(out, ["strokes"])]
    source = [m.raw for m in iter_raw(synthetic_bag, ["strokes"])]
    assert 50 < len(recorded) < len(source)
    assert recorded == source[:len(recorded)]  # every message up to the stop, as sent
    assert info.topics["/strokes"].count == len(recorded)
    assert "recorded" in processes.log("record")


def test_duration_storage_and_namespace(processes, tmp_path, synthetic_bag):
    out = tmp_path / "ns"
    recorder = processes.start("railload", "record", str(out), "--storage", "sqlite3",
                               "--namespace", "/excavator_7", "--duration", "12",
                               label="record")
    wait_started(processes)
    player = replay(processes, synthetic_bag, "-r", "__ns:=/excavator_7")
    player.wait(timeout=30)
    assert player.returncode == 0, processes.summary()
    try:
        recorder.wait(timeout=30)
    except subprocess.TimeoutExpired:
        pytest.fail("record did not stop after --duration:\n" + processes.summary())
    assert recorder.returncode == 0, processes.summary()
    info = bag_info(out)
    assert info.storage == "sqlite3"
    assert "/excavator_7/strokes" in info.topics
    recording = read_sensor_recording(out)
    source = read_sensor_recording(synthetic_bag)
    assert recording.namespace == "excavator_7/"
    assert (recording.stroke_stamp == source.stroke_stamp).all()
    assert (recording.strokes == source.strokes).all()


def test_an_existing_output_is_refused_in_one_line(processes, tmp_path):
    out = tmp_path / "there"
    out.mkdir()
    process = processes.start("railload", "record", str(out), label="record")
    process.wait(timeout=20)
    assert process.returncode == 2
    lines = processes.log("record").strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("railload record: error:"), lines
