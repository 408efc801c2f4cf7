# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload monitor``: the whole suite in one process, as a user runs it.

The required runs use a pseudo-terminal (python's pty module), so they need nothing
beyond the repository's venv: ``railload monitor bags/paper_cycle`` draws its view on the
terminal while ``railload record`` (another process) records what it publishes.  The
screen must show the four wheels and the lift-off alarm where the offline chain has it,
and end with the summary; the recording must hold, for every strokes sample of the bag,
one output of each kind with the sample's stamp and the values of
``Chain.batch(..., causal=True)`` (which test/nodes/test_suite_e2e.py shows the
separate-process suite publishes), and the alarm must change at the batch's samples.
The same in the namespace /excavator_7.  Further: the suite on live topics fed by a
bag_replay process (--until-end), one-line errors, SIGTERM/SIGINT, the refusal of a
second suite in one namespace, and a tmux test (skipped without tmux) of the view as a
terminal emulator shows it, and Ctrl-C.

The replays run at the recorded speed (RATE says why not faster): the alarm works on
header stamps, so its timing in samples does not depend on the speed.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from support.monitor_harness import (
    Recorder,
    frame_time,
    railload_command,
    run_in_pty,
    source_env,
    stop_group,
    strip_ansi,
)
from support.bags import bundled_bag
from support.live_vs_batch import WRENCH_TOPICS, assert_outputs_are_the_batch, read_outputs
from support.process_idle import wait_until_idle

NAMESPACE = "/excavator_7"
#: The recorded speed: the one process holds replay, the three stages and the view, about
#: 0.7 of a core at twice the speed (9 s of CPU for the 12.5 s run), and lost samples
#: (86 of 2,501) when other work left it less than that.
RATE = 1.0
RTOL = 1e-6
#: What the recorder records: the strokes the suite was fed and every output of it.
RECORDED = ["strokes", "joint_states", *WRENCH_TOPICS, "lift_off", "/diagnostics"]
BAD_BAGS = ("missing", "truncated", "corrupt", "not_a_bag", "missing_topics", "unknown_type")
RED = "\x1b[1;37;41m"


#: "No sample lost" of a live process (the monitor fails when one is): the tests that
#: replay a bag are in the timing group of test/conftest.py, never beside a test that
#: keeps the cores busy; the others (no samples: errors, signals, the view of no input)
#: are plain ``ros`` tests.
TIMING = pytest.mark.timing


# ----------------------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def paper_bag() -> Path:
    return bundled_bag("paper_cycle")


@pytest.fixture(scope="module")
def batch(paper_bag, loaded_params):
    """The offline chain on the bag, with the live (causal) filter and join rule."""
    from support.live_vs_batch import batch_of
    return batch_of(paper_bag, loaded_params)


def monitor_run(base: Path, bag: Path, params_file: Path, namespace: str = ""):
    """``railload monitor BAG`` on a pseudo-terminal, recorded by ``railload record``."""
    out = base / "out"
    recorder = Recorder(out, RECORDED, base / "record.log", namespace=namespace)
    try:
        args = ["monitor", bag, "--rate", RATE, "--params", params_file,
                "--wait-for-subscribers", 60]
        args += ["--namespace", namespace] if namespace else []
        run = run_in_pty(args, stderr_path=base / "monitor.stderr", timeout=150.0)
        # The recorder takes what it has not yet (seconds of it on a loaded machine).
        assert wait_until_idle(recorder.process.pid), recorder.output()
    finally:
        code = recorder.stop()
    assert code == 0, recorder.output()
    assert run.returncode == 0, f"{run.stderr.strip()}\n{run.text[-3000:]}"
    return run, out


@pytest.fixture(scope="module")
def root_run(tmp_path_factory, paper_bag, loaded_params_file):
    return monitor_run(tmp_path_factory.mktemp("monitor"), paper_bag, loaded_params_file)


@pytest.fixture(scope="module")
def namespace_run(tmp_path_factory, paper_bag, loaded_params_file):
    return monitor_run(tmp_path_factory.mktemp("monitor_ns"), paper_bag, loaded_params_file,
                       NAMESPACE)


# ----------------------------------------------------------------------------- the batch
def first_stamp(bag: Path) -> float:
    from railload_ros.bagio.reader import read_sensor_recording
    return float(read_sensor_recording(bag).stroke_stamp[0])


def alarm_changes(batch) -> list[tuple[int, bool]]:
    """(sample, new value) of every change of the batch's alarm."""
    lift = batch.lift_off
    return [(i, bool(lift[i])) for i in range(1, len(lift)) if lift[i] != lift[i - 1]]


def first_alarm(batch) -> tuple[int, int]:
    """The samples where the batch's first lift-off alarm after priming rises and ends."""
    changes = alarm_changes(batch)
    assert changes[0][1] is False, "the alarm starts raised and clears once primed"
    raise_at = next(i for i, value in changes if value)
    clear_at = next(i for i, value in changes if i > raise_at and not value)
    return raise_at, clear_at


# ----------------------------------------------------------------------------- (1) the view


@TIMING
@pytest.mark.ros
@pytest.mark.slow
def test_the_view_shows_the_wheels_the_alarm_and_the_summary(root_run, batch, paper_bag):
    run, _ = root_run
    assert "Traceback" not in run.stderr and not run.stderr.strip(), run.stderr
    text = run.text
    for row in ("A rear left", "B rear right", "C front left", "D front right"):
        assert row in text, row
    assert RED in run.raw  # on a terminal the alarm line is coloured

    stamps = batch.stamps - batch.stamps[0]
    raise_at, clear_at = first_alarm(batch)
    frames = [f for f in run.frames() if len(f) >= 8]
    lifting = [f for f in frames if f[1].startswith("LIFT-OFF ALARM: lift-off: wheel")]
    assert lifting, "no frame showed the lift-off alarm"
    shown = 0.006  # the header shows t to 0.01 s
    for frame in lifting:  # shown only while the batch holds that alarm
        assert stamps[raise_at] - shown <= frame_time(frame) <= stamps[clear_at] + shown, \
            frame[0]
        assert "wheel A" in frame[1] or "wheel C" in frame[1]
    clear = [frame_time(f) for f in frames if f[1].startswith("ok: all wheels loaded")]
    assert any(t < stamps[raise_at] for t in clear) and any(t > stamps[clear_at]
                                                             for t in clear)
    # The frames follow the replay: their times rise, to the last sample.
    times = [frame_time(f) for f in frames if math.isfinite(frame_time(f))]
    assert times == sorted(times) and times[-1] == pytest.approx(stamps[-1], abs=1e-3)

    final = frames[-1]
    assert "replay finished" in final
    summary = [line for line in text.splitlines() if line.startswith("railload monitor: ")]
    assert len(summary) == 1, summary
    count = len(batch.stamps)
    match = re.match(rf"railload monitor: {count}/{count} samples \((\d+) with known loads\), "
                     r"1 lift-off alarm \(at (\d+\.\d+) s\), min Q: (.*)$", summary[0])
    assert match, summary[0]
    assert int(match.group(1)) == int(np.count_nonzero(batch.valid & batch.primed))
    assert abs(float(match.group(2)) - stamps[raise_at]) <= 2.5 * np.median(np.diff(stamps))
    known = batch.valid & batch.primed
    for k, wheel in enumerate("ABCD"):
        shown = re.search(rf"{wheel} (-?\d+\.\d+) kN at (\d+\.\d+) s", match.group(3))
        assert shown, (wheel, match.group(3))
        assert float(shown.group(1)) == pytest.approx(np.min(batch.q[known, k]) / 1e3,
                                                      abs=0.006)
    print(f"\nmonitor run at {RATE:g}x: {run.seconds:.1f} s for {stamps[-1]:.1f} s of bag")


# ----------------------------------------------------------------------------- (2), (3)
def check_outputs(bag: Path, out: Path, batch, namespace: str) -> None:
    """The recording of the monitor's outputs against the batch."""
    from railload_ros.bagio.reader import read_sensor_recording

    prefix = f"{namespace.strip('/')}/" if namespace else ""
    source = read_sensor_recording(bag)
    live = read_outputs(out, prefix, alarm_state=False)
    assert_outputs_are_the_batch(live, source.stroke_stamp, batch)

    # The alarm changes at the samples where the batch's does: wheel_load_node publishes
    # /diagnostics at once on each change, stamped with the sample that made it, and at
    # 1 Hz; every one of them holds the batch's alarm at its sample.
    expected = alarm_changes(batch)
    name = f"railload {namespace}: wheel_load_node" if namespace \
        else "railload: wheel_load_node"
    index_of = {float(s): i for i, s in enumerate(source.stroke_stamp)}
    alarm_at: dict[int, bool] = {}
    for array in live.diagnostics:
        status = next((s for s in array.status if s.name == name), None)
        stamp = array.header.stamp.sec + array.header.stamp.nanosec * 1e-9
        if status is None or stamp not in index_of:
            continue  # another node's, or before the first sample
        values = {kv.key: kv.value for kv in status.values}
        if "no input" in values["reason"]:
            continue  # the watchdog after the end of the input
        i = index_of[stamp]
        assert values["alarm"] == ("true" if batch.lift_off[i] else "false"), (i, values)
        alarm_at[i] = values["alarm"] == "true"
    for i, value in expected:
        near = [j for j in alarm_at if abs(j - i) <= 2 and alarm_at[j] == value]
        assert near, f"no alarm change to {value} published near sample {i}"
    raise_at, _ = first_alarm(batch)
    assert alarm_at.get(raise_at) is True

    # lift_off: latched True at the start, then the batch's changes within two samples,
    # counted in the monitor's own output stream as the recorder received it (the suite
    # publishes a sample's wheel loads, then the change: a stall of either process does
    # not move it).  How soon after its sample is a benchmark figure (make bench).
    assert live.lift_off and live.lift_off[0][1] is True
    # After the batch's changes at most the watchdog's raise (1 s after the last sample,
    # if the monitor, which ends once every sample is through, is still running then).
    changes = live.lift_off[1:1 + len(expected)]
    after = [value for _, value in live.lift_off[1 + len(expected):]]
    assert after in ([], [True]), after
    assert [value for _, value in changes] == [value for _, value in expected], changes
    for (t, value), (i, _) in zip(changes, expected):
        index = int(np.searchsorted(live.load_recv, t, side="right")) - 1
        assert abs(index - i) <= 2, f"lift_off -> {value} at sample {index}, batch {i}"


@TIMING
@pytest.mark.ros
@pytest.mark.slow
def test_the_outputs_are_the_batch_chain_for_every_sample(root_run, paper_bag, batch):
    _, out = root_run
    check_outputs(paper_bag, out, batch, "")


@TIMING
@pytest.mark.ros
@pytest.mark.slow
def test_in_a_namespace(namespace_run, paper_bag, batch):
    run, out = namespace_run
    assert f"-> {NAMESPACE}]" in run.frames()[-1][0]
    assert f"railload monitor: {len(batch.stamps)}/{len(batch.stamps)} samples" in run.text
    check_outputs(paper_bag, out, batch, NAMESPACE)


# ----------------------------------------------------------------------------- live topics
@TIMING
@pytest.mark.ros
@pytest.mark.slow
def test_on_live_topics_until_the_input_ends(tmp_path, paper_bag, loaded_params_file):
    """Without BAG: the suite on the topics a bag_replay process publishes in the
    namespace; --until-end ends it once they stop, every sample processed."""
    from railload_ros.bagio.info import bag_info
    from railload_ros.bagio.reader import iter_raw

    namespace, offset = "/railload_live_test", 20.0
    start_ns = bag_info(paper_bag).start_ns + int(round(offset * 1e9))
    expected = sum(1 for m in iter_raw(paper_bag, ["/strokes"]) if m.timestamp_ns >= start_ns)
    with open(tmp_path / "replay.log", "wb") as log:
        player = subprocess.Popen(
            [sys.executable, "-m", "railload_ros.nodes.replay", "--ros-args",
             "-p", f"bag_path:={paper_bag}", "-p", f"rate:={RATE}",
             "-p", f"start_offset:={offset}", "-p", "wait_for_subscribers:=60.0",
             "-r", f"__ns:={namespace}"],
            env=source_env(), stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
            start_new_session=True)
    try:
        run = run_in_pty(["monitor", "--namespace", namespace, "--until-end",
                          "--params", loaded_params_file], stderr_path=tmp_path / "stderr",
                         timeout=90.0)
        assert player.wait(timeout=30.0) == 0, (tmp_path / "replay.log").read_text()
    finally:
        stop_group(player)
    assert run.returncode == 0, run.stderr.strip() + "\n" + run.text[-2000:]
    final = run.frames()[-1]
    assert final[0].startswith(f"railload monitor  [live topics {namespace}]")
    assert "input ended" in final
    assert f"railload monitor: {expected} samples" in run.text


@pytest.mark.ros
def test_a_suite_already_running_in_the_namespace_is_refused(tmp_path):
    """A second ingest/dynamics/wheel_load in one namespace would double every output:
    refused at the start, or as soon as discovery shows the other one."""
    pytest.importorskip("rclpy")
    namespace = "/railload_guard_test"
    with open(tmp_path / "node.log", "wb") as log:
        node = subprocess.Popen([sys.executable, "-m", "railload_ros.nodes.wheel_load",
                                 "--ros-args", "-r", f"__ns:={namespace}"],
                                env=source_env(), stdin=subprocess.DEVNULL, stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)
    try:
        deadline = time.monotonic() + 30.0
        while "ready" not in (tmp_path / "node.log").read_text() and \
                time.monotonic() < deadline:
            time.sleep(0.1)
        run = run_in_pty(["monitor", "--namespace", namespace],
                         stderr_path=tmp_path / "stderr", timeout=60.0)
    finally:
        stop_group(node)
    assert run.returncode == 2, run.text[-2000:]
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in run.stderr, run.stderr
    assert lines[0] == (f"railload monitor: error: wheel_load_node already runs in "
                        f"{namespace}: a second suite there would publish every output "
                        f"twice (stop it, or use another --namespace)")


# ----------------------------------------------------------------------------- (4) errors
def _one_line_error(done: subprocess.CompletedProcess) -> str:
    assert done.returncode != 0
    assert "Traceback" not in done.stderr, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith("railload monitor: error: "), lines[0]
    return lines[0]


@pytest.mark.parametrize("name", BAD_BAGS)
def test_a_bad_bag_is_one_line_and_a_non_zero_exit(railload, broken_bags, name):
    line = _one_line_error(railload("monitor", broken_bags[name], "--no-view"))
    assert "bag" in line


def test_bad_parameters_and_options_are_one_line(railload, tmp_path, paper_bag):
    incomplete = tmp_path / "incomplete.yaml"
    incomplete.write_text("/**:\n  ros__parameters:\n    boom:\n      mass: 1270.0\n")
    line = _one_line_error(railload("monitor", paper_bag, "--params", incomplete))
    assert "parameter" in line
    assert "does not exist" in _one_line_error(
        railload("monitor", paper_bag, "--params", tmp_path / "none.yaml"))
    assert "--rate" in _one_line_error(railload("monitor", paper_bag, "--rate", "0"))
    assert "namespace" in _one_line_error(railload("monitor", "--namespace", "7/x"))


# ----------------------------------------------------------------------------- signals
@pytest.mark.ros
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_a_signal_ends_the_live_monitor_cleanly(tmp_path, sig):
    sent = []

    def stop_once_drawn(output: str, process: subprocess.Popen) -> None:
        if not sent and "D front right" in strip_ansi(output):
            os.killpg(process.pid, sig)
            sent.append(time.monotonic())

    run = run_in_pty(["monitor", "--namespace", "/railload_signal_test"],
                     stderr_path=tmp_path / "stderr", timeout=60.0, on_output=stop_once_drawn)
    assert sent, run.text
    assert run.returncode == 0, run.stderr.strip() + "\n" + run.text[-2000:]
    assert "Traceback" not in run.stderr and not run.stderr.strip(), run.stderr
    frames = run.frames()
    assert frames[-1][1].startswith("LIFT-OFF ALARM: waiting for /railload_signal_test/strokes")
    assert "stopped" in frames[-1]
    assert "railload monitor: 0 samples" in run.text


# ----------------------------------------------------------------------------- tmux
@pytest.mark.ros
def test_tmux_shows_one_frame_in_place_and_ctrl_c_ends_it(tmp_path):
    """The view as a terminal emulator renders it (tmux capture-pane): one frame at the
    top of the screen however many were drawn, then Ctrl-C, the summary, exit code 0."""
    tmux = shutil.which("tmux")
    if tmux is None:
        pytest.skip("tmux is not installed (the pseudo-terminal tests cover the view)")
    socket = str(tmp_path / "tmux.sock")

    def tmux_run(*args: str) -> str:
        return subprocess.run([tmux, "-S", socket, *args], env=source_env(), check=True,
                              capture_output=True, text=True, timeout=10).stdout

    def pane() -> str:
        return tmux_run("capture-pane", "-p", "-t", "monitor")

    def wait_for(predicate, timeout: float = 30.0) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return True
            time.sleep(0.2)
        return predicate()

    status = tmp_path / "status"
    # The shell waits through Ctrl-C (a no-op trap; the monitor gets the default
    # disposition) and keeps the monitor's exit code.
    command = " ".join(railload_command("monitor", "--namespace", "/railload_tmux_test"))
    script = f"trap : INT; {command}; echo $? > {status}"
    try:
        tmux_run("-f", "/dev/null", "new-session", "-d", "-s", "monitor", "-x", "100",
                 "-y", "30", "sh", "-c", script, ";", "set-option", "-t", "monitor",
                 "remain-on-exit", "on")
        assert wait_for(lambda: "D front right" in pane()), pane()
        time.sleep(1.0)  # a few more frames, drawn over the first
        screen = pane().splitlines()
        assert screen[0].startswith("railload monitor  [live topics /railload_tmux_test]")
        assert screen[1].startswith("LIFT-OFF ALARM: waiting for")
        assert [line[:13] for line in screen[3:7]] == [
            "A rear left  ", "B rear right ", "C front left ", "D front right"]
        assert sum(line.startswith("A rear left") for line in screen) == 1
        tmux_run("send-keys", "-t", "monitor", "C-c")
        assert wait_for(lambda: status.is_file() and status.read_text().strip()), pane()
        assert status.read_text().strip() == "0", pane()
        screen = pane()
        assert "stopped" in screen and "railload monitor: 0 samples" in screen
        assert "Traceback" not in screen
    finally:
        subprocess.run([tmux, "-S", socket, "kill-server"], env=source_env(),
                       capture_output=True, timeout=10)
