# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The live suite's outputs against the offline chain: what a recorder got of the
suite, the batch the live nodes must equal (causal filter, live join rule) and the row
comparisons.  Used by test/nodes/test_suite_e2e.py (separate processes),
test/cli/test_monitor.py (the in-process suite) and test/nodes/test_record.py.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from railload_ros.analysis.sensor_arrays import load_recording
from railload_ros.core.chain import BatchResult, Chain
from railload_ros.core.params import MachineParams
from support.alarm_margins import assert_decisions_clear

#: Live against batch: relative tolerance of each row.
RTOL = 1e-6
#: The suite's WrenchStamped outputs.
WRENCH_TOPICS = ["load/total", "load/static", "digging_force",
                 *[f"wheel/{w}/load" for w in "abcd"],
                 *[f"wheel/{w}/static_load" for w in "abcd"]]


@dataclass
class Recorded:
    """What a recorder got of the suite: its outputs, and the strokes it was fed."""

    stroke_stamp: np.ndarray
    stroke_recv: np.ndarray
    load_recv: np.ndarray      # receive times of wheel/a/load, one per sample
    joints: object
    wrenches: dict[str, object]
    lift_off: list[tuple[float, bool]]
    diagnostics: list[object]
    state: object | None       # alarm/state: .stamp [s], .position rows (state_rows)


def read_outputs(out: Path, prefix: str, *, alarm_state: bool = True) -> Recorded:
    """Read a recording of ``strokes``, ``joint_states``, :data:`WRENCH_TOPICS`,
    ``lift_off``, ``alarm/state`` if ``alarm_state`` (under the topic prefix ``prefix``:
    ``''`` or ``excavator_7/``) and ``/diagnostics``."""
    from railload_ros.cdr.typestore import ns_seconds, typestore
    from railload_ros.bagio.reader import iter_raw
    from railload_ros.cdr.columns import decode_joint_states, decode_wrenches
    from railload_ros.core.names import JOINT_NAMES, STROKE_NAMES

    # One pass over the recording for every topic (a pass per topic read the file and
    # parsed its metadata once per topic: 10 s of test_suite_e2e's 47 s here).
    names = ["strokes", "joint_states", *WRENCH_TOPICS, "lift_off",
             *(["alarm/state"] if alarm_state else [])]
    messages: dict[str, list] = {f"{prefix}{name}": [] for name in names}
    messages["diagnostics"] = []
    for message in iter_raw(out, [f"/{topic}" for topic in messages]):
        messages[message.topic.lstrip("/")].append(message)

    def payloads(topic: str) -> tuple[list[bytes], np.ndarray]:
        taken = messages[f"{prefix}{topic}"]
        return [m.raw for m in taken], ns_seconds([m.timestamp_ns for m in taken])

    raw, recv = payloads("strokes")
    assert raw, f"no /{prefix}strokes recorded"
    strokes = decode_joint_states(raw, STROKE_NAMES)
    joints = decode_joint_states(payloads("joint_states")[0], JOINT_NAMES)
    wrenches = {topic: decode_wrenches(payloads(topic)[0]) for topic in WRENCH_TOPICS}
    store = typestore()
    raw_alarm, recv_alarm = payloads("lift_off")
    values = [(float(t), bool(store.deserialize_cdr(r, "std_msgs/msg/Bool").data))
              for r, t in zip(raw_alarm, recv_alarm)]
    # Each change once: lift_off repeats its value with every sample and at the
    # heartbeat rate (nodes.heartbeat).
    lift_off = [item for k, item in enumerate(values) if k == 0 or item[1] != values[k - 1][1]]
    diagnostics = [store.deserialize_cdr(m.raw, "diagnostic_msgs/msg/DiagnosticArray")
                   for m in messages["diagnostics"]]
    load_recv = payloads("wheel/a/load")[1]
    state = None
    if alarm_state:
        from railload_ros.cdr.own_messages import ALARM_STATE
        from railload_ros.nodes.alarm_state import state_rows
        from railload_ros.cdr.typestore import stamp_seconds
        states = [store.deserialize_cdr(raw, ALARM_STATE)
                  for raw in payloads("alarm/state")[0]]
        # As decode_joint_states gives a series: stamps [s] and the rows (STATE_NAMES).
        state = SimpleNamespace(
            stamp=stamp_seconds([m.header.stamp.sec for m in states],
                                [m.header.stamp.nanosec for m in states]),
            position=state_rows(states))
    return Recorded(strokes.stamp, recv, load_recv, joints, wrenches, lift_off, diagnostics,
                    state)


def batch_of(bag: Path, params: MachineParams) -> BatchResult:
    """The offline chain with the live (causal) filter and the live join rule."""
    stamps, strokes, pressures = load_recording(bag, params)
    chain = Chain(params)
    batch = chain.batch(stamps, strokes, pressures, causal=True)
    assert_decisions_clear(batch, chain.wheel_model.limits)   # lift_off is compared exactly
    return batch


def assert_rows_close(live: np.ndarray, batch: np.ndarray, rows: np.ndarray, what: str):
    """Row by row (a vector per sample): |live - batch| <= 1e-6 |batch| (+ 1e-9)."""
    live = live.reshape(len(live), -1)[rows]
    batch = batch.reshape(len(batch), -1)[rows]
    error = np.linalg.norm(live - batch, axis=1)
    scale = np.linalg.norm(batch, axis=1)
    worst = int(np.argmax(error - RTOL * scale))
    assert np.all(error <= RTOL * scale + 1e-9), (
        f"{what}: row {np.flatnonzero(rows)[worst]} live {live[worst]} batch {batch[worst]}")


def assert_sensor_subset(recorded: np.ndarray, source: np.ndarray, what: str) -> None:
    """Stamps a recorder heard on a best-effort sensor topic: each one of ``source``'s,
    each once, in order (a starved recorder may miss samples, never invent or repeat
    them; the suite's reliable outputs show that the suite itself got every one)."""
    assert len(recorded), f"no {what} recorded"
    assert np.all(np.diff(recorded) > 0), f"{what}: stamps repeated or out of order"
    missing = recorded[~np.isin(recorded, source)]
    assert not len(missing), f"{what}: {len(missing)} stamps not in the bag"


def assert_outputs_are_the_batch(live: Recorded, stamps: np.ndarray,
                                 batch: BatchResult) -> None:
    """A recording of the suite against the batch of its input (``stamps``: the bag's
    strokes stamps): one output of each kind per sample with the sample's stamp, unknown
    exactly where the batch does not know, and every value the batch's."""
    known = batch.valid & batch.primed
    count = len(stamps)

    # The recorder's strokes are best effort (see assert_sensor_subset).
    assert_sensor_subset(live.stroke_stamp, stamps, "strokes")

    # One output of each kind per input sample, with the input's stamp: the outputs are
    # reliable, so the recorder has every one however busy the machine.
    assert len(live.joints.stamp) == count
    np.testing.assert_array_equal(live.joints.stamp, stamps)
    for topic, wrench in live.wrenches.items():
        assert len(wrench.stamp) == count, topic
        np.testing.assert_array_equal(wrench.stamp, stamps, err_msg=topic)

    # Unknown travels as NaN in the loads, exactly where the batch does not know; in
    # joint_states as left-out efforts (decoded as NaN), never as a NaN sent.
    total = live.wrenches["load/total"]
    assert np.array_equal(np.isfinite(total.force).all(axis=1), known)
    assert np.array_equal(np.isfinite(live.joints.effort).all(axis=1), batch.valid)

    # Equilibrium: the four wheel forces sum to the total load.
    wheel_sum = sum(live.wrenches[f"wheel/{w}/load"].force for w in "abcd")
    assert_rows_close(wheel_sum, total.force, known, "sum of the wheel forces")

    # The live values are the batch values.
    close = assert_rows_close
    close(live.joints.position, batch.theta, batch.valid, "joint positions")
    close(live.joints.effort, batch.torque, batch.valid, "joint torques")
    close(live.joints.velocity, batch.rate, known, "joint rates")
    assert np.isnan(live.joints.velocity[~known]).all()
    close(total.force, batch.force, known, "load/total force")
    close(total.torque, batch.moment, known, "load/total moment")
    static = live.wrenches["load/static"]
    close(static.force, batch.static_force, known, "load/static force")
    close(static.torque, batch.static_moment, known, "load/static moment")
    digging = live.wrenches["digging_force"]
    close(digging.force, batch.digging_force, known, "digging_force")
    assert not digging.torque.any()
    for k, w in enumerate("abcd"):
        load = live.wrenches[f"wheel/{w}/load"]
        close(load.force, batch.wheel_force[:, k], known, f"wheel/{w}/load")
        close(live.wrenches[f"wheel/{w}/static_load"].force, batch.wheel_static_force[:, k],
              known, f"wheel/{w}/static_load")
        assert np.isnan(load.force[~known]).all()
        assert not load.torque[known].any()
