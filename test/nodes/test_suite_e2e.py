# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The live suite end to end: ingest_node, dynamics_node and wheel_load_node as separate
processes from the install space, a bundled bag played by bag_replay, the outputs
recorded by ``railload record``, and the recording held against the offline chain
(``Chain.batch(..., causal=True)``) on the same bag.

What it shows, per run: a wheel load for every input sample (none lost at 100 Hz) with
the input's stamp; the four wheel forces sum to load/total; every live value equals the
batch value to 1e-6 relative; lift_off changes within two samples of where the batch
changes it; the diagnostics levels are those the batch implies.  Runs: bags/paper_cycle
(the alarm fires), bags/safe_cycle (it must not, once primed), and bags/paper_cycle
under the namespace /excavator_7.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rclpy")

from support.bags import bundled_bag  # noqa: E402
from support.live_vs_batch import (  # noqa: E402
    assert_outputs_are_the_batch, assert_rows_close, batch_of, read_outputs)
from support.process_idle import wait_until_idle  # noqa: E402
from railload_ros.bagio.reader import read_sensor_recording  # noqa: E402
from railload_ros.core.chain import BatchResult  # noqa: E402
from railload_ros.core.names import WHEELS  # noqa: E402
from railload_ros.core.params import MachineParams  # noqa: E402
from railload_ros.core.risk import LiftOffForecast  # noqa: E402
from railload_ros.nodes.alarm_state import INDEX  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.timing]

NAMESPACE = "/excavator_7"
#: DiagnosticStatus levels as rosbags decodes them (uint8 as int).
OK, WARN, ERROR, STALE = 0, 1, 2, 3


# ----------------------------------------------------------------------------- running
def run_suite(processes, bag: Path, out: Path, params_file: Path, *,
              namespace: str | None = None) -> None:
    """The three nodes and the recorder, then the replay of ``bag`` to its end."""
    ros = ["--ros-args", "--params-file", str(params_file)]
    ros += ["-r", f"__ns:={namespace}"] if namespace else []
    nodes = [processes.start(name, *ros)
             for name in ("ingest_node", "dynamics_node", "wheel_load_node")]
    recorder = processes.start("railload", "record", str(out),
                               *(["--namespace", namespace] if namespace else []),
                               label="record")
    assert processes.wait_for_line("record", "every output topic has a publisher",
                                   timeout=60.0), processes.summary()
    # Each sensor topic has two subscribers: ingest_node and the recorder.
    player = processes.start("bag_replay", *ros, "-p", f"bag_path:={bag}",
                             "-p", "min_subscribers:=2", "-p", "wait_for_subscribers:=30.0")
    player.wait(timeout=120.0)
    assert player.returncode == 0, processes.summary()
    assert "fewer than" not in processes.log("bag_replay"), processes.summary()
    # The last samples through the chain, then the watchdog (input_timeout) fires.
    assert processes.wait_for_line("wheel_load_node", "no input for", timeout=10.0)
    # The recorder takes what it has not yet (seconds of it on a loaded machine), and on
    # SIGTERM what is still queued for it, while the nodes still run (a reliable writer
    # gone cannot resend what the recorder has not acknowledged yet).
    assert wait_until_idle(recorder.pid), processes.summary()
    assert processes.stop(recorder, timeout=60.0) == 0, processes.summary()
    for process in nodes:
        assert processes.stop(process) == 0, processes.summary()  # SIGTERM: a clean exit


def forecasts_of(params: MachineParams, batch: BatchResult, known: np.ndarray):
    """Per sample, core.risk's forecast, fed as wheel_load_node feeds it."""
    forecast = LiftOffForecast(params)
    return [forecast.update(float(t), tuple(q) if ok else (np.nan,) * 4)
            for t, q, ok in zip(batch.stamps, batch.q.tolist(), known)]


def expected_levels(params: MachineParams, batch: BatchResult, i: int, known: np.ndarray,
                    warned: list[bool]):
    """Wheel levels and the node level that the batch implies at sample i (the node
    WARN while a lift-off is forecast and the alarm is clear)."""
    if not known[i]:
        return [STALE] * 4, STALE
    levels = []
    for k in range(4):
        q = batch.q[i, k]
        if not q > params.min_wheel_load or batch.tipping[i]:
            levels.append(ERROR)
        elif q < params.warn_fraction * params.nominal_wheel_load:
            levels.append(WARN)
        else:
            levels.append(OK)
    if not batch.lift_off[i]:
        return levels, WARN if warned[i] else OK
    recovering = bool(np.all(batch.q[i] > params.min_wheel_load) and not batch.tipping[i])
    return levels, WARN if recovering else ERROR


# ----------------------------------------------------------------------------- checks
def check_run(bag: Path, out: Path, params: MachineParams, namespace: str | None) -> dict:
    prefix = f"{namespace.strip('/')}/" if namespace else ""
    source = read_sensor_recording(bag)
    live = read_outputs(out, prefix)
    batch = batch_of(bag, params)
    count = source.n_strokes
    known = batch.valid & batch.primed
    assert_outputs_are_the_batch(live, source.stroke_stamp, batch)

    # lift_off: latched True at the start, then the batch's changes within two samples.
    # The sample a change belongs to is counted in wheel_load_node's own output stream
    # (it publishes the sample's wheel loads, then the change), so a stall of the busy
    # test machine upstream does not move it (the latency figures are benchmarks:
    # make bench).
    assert live.lift_off[0][1] is True
    batch_changes = [(i, bool(batch.lift_off[i])) for i in range(1, count)
                     if batch.lift_off[i] != batch.lift_off[i - 1]]
    # The watchdog raises the alarm input_timeout (1 s) after the last sample: one more
    # change to True unless the batch ends raised.
    changes = live.lift_off[1:1 + len(batch_changes)]
    after = [value for _, value in live.lift_off[1 + len(batch_changes):]]
    assert after == ([] if batch.lift_off[-1] else [True]), after
    assert [value for _, value in changes] == [value for _, value in batch_changes]
    for (t, value), (i, _) in zip(changes, batch_changes):
        index = int(np.searchsorted(live.load_recv, t, side="right")) - 1
        assert abs(index - i) <= 2, f"lift_off -> {value} at sample {index}, batch {i}"
    # After the end of the input the watchdog raises the alarm (load unknown).
    assert live.lift_off[-1][1] is True

    # alarm/state: one per sample with its stamp (then the watchdog's "no input"), the
    # batch's alarm at every sample, the smallest Q and the forecast where known.
    state = live.state.position
    np.testing.assert_array_equal(live.state.stamp[:count], source.stroke_stamp)
    assert np.array_equal(state[:count, INDEX["lift_off"]] == 1.0, batch.lift_off)
    assert_rows_close(state[:count, INDEX["min_q"]], batch.q.min(axis=1), known, "min_q")
    forecasts = forecasts_of(params, batch, known & np.isfinite(batch.q).all(axis=1))
    warned = [f.warn for f in forecasts]
    live_warn = state[:count, INDEX["time_to_lift_off"]] <= params.forecast_horizon
    # The same forecast, but for a sample whose batch time to lift-off lies within
    # rounding of the horizon (the live loads equal the batch's to 1e-6).
    differ = [i for i in np.flatnonzero(live_warn != np.array(warned))
              if not abs(forecasts[i].time_to_lift_off - params.forecast_horizon) < 1e-3]
    assert differ == [], f"forecast WARN differs at samples {differ[:10]}"

    # /diagnostics: the levels the batch implies, at the stamp each array carries.
    name = f"railload {namespace}" if namespace else "railload"
    index_of = {float(s): i for i, s in enumerate(source.stroke_stamp)}
    checked = 0
    for array in live.diagnostics:
        statuses = {s.name: s for s in array.status}
        node = statuses.get(f"{name}: wheel_load_node")
        if node is None:
            continue
        stamp = array.header.stamp.sec + array.header.stamp.nanosec * 1e-9
        values = {kv.key: kv.value for kv in node.values}
        if stamp not in index_of or "no input" in values["reason"]:
            continue  # before the first sample, or after the last (watchdog)
        i = index_of[stamp]
        wheel_levels, node_level = expected_levels(params, batch, i, known, warned)
        got = [statuses[f"{name}: wheel {w.upper()}"].level for w in WHEELS]
        assert got == wheel_levels, f"sample {i}: wheel levels {got}, batch {wheel_levels}"
        assert node.level == node_level, f"sample {i}: node level {node.level!r}"
        assert values["alarm"] == ("true" if batch.lift_off[i] else "false")
        checked += 1
    assert checked >= len(batch_changes) + int(count / 100) - 3  # 1 Hz + every change
    return {"count": count, "changes": batch_changes, "diagnostics": checked}


# ----------------------------------------------------------------------------- runs
def test_paper_cycle(processes, tmp_path, loaded_params, loaded_params_file):
    bag = bundled_bag("paper_cycle")
    run_suite(processes, bag, tmp_path / "out", loaded_params_file)
    result = check_run(bag, tmp_path / "out", loaded_params, None)
    raised = [i for i, value in result["changes"] if value]
    assert raised, "the paper cycle must raise the lift-off alarm"


def test_safe_cycle(processes, tmp_path, loaded_params, loaded_params_file):
    bag = bundled_bag("safe_cycle")
    run_suite(processes, bag, tmp_path / "out", loaded_params_file)
    result = check_run(bag, tmp_path / "out", loaded_params, None)
    # Once primed the alarm clears, and it stays clear to the end of the bag.
    assert [value for _, value in result["changes"]] == [False]


def test_paper_cycle_in_a_namespace(processes, tmp_path, loaded_params, loaded_params_file):
    bag = bundled_bag("paper_cycle")
    run_suite(processes, bag, tmp_path / "out", loaded_params_file, namespace=NAMESPACE)
    check_run(bag, tmp_path / "out", loaded_params, NAMESPACE)


@pytest.mark.parametrize("node", ["ingest_node", "dynamics_node", "wheel_load_node"])
def test_a_bad_parameter_file_stops_the_node_with_one_line(processes, tmp_path, node,
                                                           flat_params):
    import yaml

    tree: dict = {}
    for key, value in flat_params.items():
        if key == "boom.mass":
            continue  # missing
        parts = key.split(".")
        branch = tree
        for part in parts[:-1]:
            branch = branch.setdefault(part, {})
        branch[parts[-1]] = value
    path = tmp_path / "incomplete.yaml"
    path.write_text(yaml.safe_dump({"/**": {"ros__parameters": tree}}))
    process = processes.start(node, "--ros-args", "--params-file", str(path))
    process.wait(timeout=30.0)
    assert process.returncode == 2
    lines = processes.log(node).strip().splitlines()
    assert len(lines) == 1 and "boom.mass" in lines[0], lines
