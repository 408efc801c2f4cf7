# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Cases 7 and 8: stamps that go back, repeat or jump; pressures late or out of order.

Case 7: a duplicated stamp, a stamp a little back, a looping bag (stamps and values go
back to the start) or a jump ahead: the causal rate filters of ingest_node and
dynamics_node restart (core.rates: a stamp that does not increase or jumps by more than
rates.max_gap), so no rate is differenced across the discontinuity: the inertial load
|F_I - F_Is| stays at its normal size, and the load is unknown, with the alarm raised,
until the filter is primed again (a window of rates.causal_window).  ingest_node keeps
joining pressures after stamps went back (a new epoch of its join).

Case 8: pressures arriving late (up to three samples after their strokes) or early and
in any order among the lines: every sample is joined as the offline join
(core.join.join_nearest) joins it, no sample is lost, and the loads and the alarm are
those of Chain.batch(causal=True) on the offline-joined recording.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from support.alarm_margins import assert_decisions_clear  # noqa: E402
from support.failsafe_rig import FAST_CLEAR_DELAY, Suite, flat_with  # noqa: E402
from railload_ros.core.chain import Chain  # noqa: E402
from railload_ros.core.join import join_nearest  # noqa: E402
from railload_ros.core.names import PRESSURE_LINES  # noqa: E402
from railload_ros.core.rates import window_samples  # noqa: E402
from railload_ros.nodes.messages import stamp_seconds  # noqa: E402

pytestmark = pytest.mark.ros


def inertial(suite, start: int = 0) -> np.ndarray:
    """|F_I - F_Is| of the loads received from index ``start`` (NaN where unknown)."""
    return suite.inertial_force()[start:]


@pytest.mark.parametrize("kind", ["duplicate", "back_a_little", "loop", "jump_ahead"])
def test_case7_stamps_back_repeated_or_jumping_restart_the_filter(suite, params, kind):
    suite.until_clear()
    suite.feed(150)                       # 1.5 s of the motion: the normal size
    assert not suite.samples[-1].lift_off
    normal = np.nanmax(inertial(suite))
    assert normal > 100.0                 # the motion has inertia to speak of
    window = window_samples(suite.stamps[:5], params.causal_window)
    before = len(suite.samples)
    loads_before = len(suite.total)
    since = len(suite.diagnostics)
    last_stamp = suite.sent_stamps[-1]
    if kind == "duplicate":               # the last sample once more
        i = suite.index - 1
        suite.send(last_stamp, suite.stroke_values[i], suite.pressure_values[i])
    elif kind == "back_a_little":         # the clock steps back: the next stamp 5 ms
        suite.offset -= 0.015             # before the last (less than max_pressure_age)
    elif kind == "loop":                  # a looping bag: stamps and values from the start
        suite.index, suite.offset = 0, 0.0
    else:                                 # 10 s ahead (a pause of the clock)
        suite.offset += 10.0
    suite.feed(60)

    after = suite.samples[before:]
    known = [sample.known for sample in after]
    # Unknown until the filter has a full window again (the restarting sample is the
    # first of it), then known.
    assert known[:window - 1] == [False] * (window - 1), known[:window + 2]
    assert all(known[window - 1:]), known
    assert all(sample.lift_off for sample in after[:window])
    assert all("load unknown" in sample.reason for sample in after[:window - 1])
    assert not after[-1].lift_off, "the alarm did not clear once primed again"
    # No inertial spike: the rates were not differenced across the discontinuity.
    spike = np.nanmax(inertial(suite, loads_before))
    assert spike < 1.5 * normal, (spike, normal)
    # The cause, named: dynamics_node's status at once, ingest_node's log for a loop.
    status = suite.wait_status("dynamics_node",
                               lambda s: "rate filter not primed" in s.message, since=since)
    assert status.level == DiagnosticStatus.WARN
    if kind == "loop":
        assert suite.ingest.time_resets == 1
        assert suite.harness.spin_until(lambda: any(
            "strokes stamps went back" in text for text in suite.log_lines("ingest_node")))
    assert suite.ingest.invalid_count == 0   # every sample joined its pressures


def test_case7_a_looping_bag_twice_through_the_whole_suite(suite, params):
    """Two passes over the same stamps, as bag_replay with loop:=true plays them: the
    second pass computes what the first did, once primed."""
    suite.until_clear()
    suite.feed(200)
    first = len(suite.total)
    suite.index, suite.offset = 0, 0.0
    suite.until_clear()
    suite.feed(200)
    totals = suite.total
    stamps = [stamp_seconds(m.header.stamp) for m in totals]
    first_pass = {s: m for s, m in zip(stamps[:first], totals[:first])}
    window = window_samples(suite.stamps[:5], params.causal_window)
    compared = 0
    for stamp, msg in zip(stamps[first + window:], totals[first + window:]):
        then = first_pass.get(stamp)
        if then is not None and np.isfinite(then.wrench.force.z):
            assert msg.wrench.force.z == pytest.approx(then.wrench.force.z, rel=1e-9)
            compared += 1
    assert compared > 150


def test_case8_late_and_out_of_order_pressures_join_as_offline(harness, flat_params):
    # ingest.max_pressure_age 1 s instead of 0.05 s and ingest.input_timeout 3 s: the
    # join picks the same readings (the offsets are milliseconds, the nearest stays the
    # nearest), but its wall-time limit (a sample waits for its pressures at most that
    # long) and the watchdog then leave room for a stall of this busy test process on a
    # loaded machine (CI once saw one sample of 150 go out after 0.2 s of waiting with
    # the reading before its late pressure).  Both wall-time limits have tests of their own.
    suite = Suite(harness, flat_with(flat_params, alarm__clear_delay=FAST_CLEAR_DELAY,
                                     ingest__max_pressure_age=1.0,
                                     ingest__input_timeout=3.0))
    rng = np.random.default_rng(8)
    count = 150
    offsets = np.array([0.0, 0.001, -0.002, 0.0, 0.003, -0.001, 0.002, -0.003])
    stamps = suite.stamps[:count]
    strokes = suite.stroke_values[:count]
    readings = suite.pressure_values[:count]
    # Slots: strokes k in slot k; its pressure of each line from one slot early to
    # three late, in random order within a slot; each line in its own order (one
    # transducer, one writer: DDS delivers a writer's samples in order).  A slot takes
    # ~11 ms here (everything in one thread).
    delay = rng.integers(-1, 4, size=(count, len(PRESSURE_LINES)))
    events: dict[int, list] = {}
    line_slot = [0] * len(PRESSURE_LINES)
    for k in range(count):
        events.setdefault(k, []).append(("strokes", k, None))
        for line in range(len(PRESSURE_LINES)):
            line_slot[line] = max(line_slot[line], k + int(delay[k, line]))
            events.setdefault(line_slot[line], []).append(("p", k, line))
    for slot in range(count + 4):
        todo = [events.get(slot, [])[j] for j in rng.permutation(len(events.get(slot, [])))]
        for line in range(len(PRESSURE_LINES)):   # shuffled, but each line in order
            places = [j for j, event in enumerate(todo) if event[2] == line]
            for j, event in zip(places, sorted(todo[j] for j in places)):
                todo[j] = event
        for kind, k, line in todo:
            if kind == "strokes":
                suite.strokes.publish(suite.strokes_msg(float(stamps[k]), strokes[k]))
                suite.sent += 1
            else:
                suite.lines[line].publish(suite.pressure_msg(
                    float(stamps[k] + offsets[line]), readings[k, line]))
        harness.spin_for(0.003)
    suite.wait_processed()
    harness.spin_for(0.2)

    # Nothing lost, in order, each sample once.
    assert len(suite.samples) == count
    got = [stamp_seconds(m.header.stamp) for m in suite.joint_states]
    assert got == [float(s) for s in stamps]
    # The offline join and chain on the same readings.
    joined = np.stack([join_nearest(stamps, stamps + offsets[line], readings[:, line],
                                    suite.params.max_pressure_age)
                       for line in range(len(PRESSURE_LINES))], axis=1)
    batch = Chain(suite.params).batch(stamps, strokes, joined, causal=True)
    assert batch.valid.all() and suite.ingest.invalid_count == 0
    position = np.array([list(m.position) for m in suite.joint_states])
    effort = np.array([list(m.effort) for m in suite.joint_states])
    np.testing.assert_allclose(position, batch.theta, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(effort, batch.torque, rtol=1e-9, atol=1e-6)
    known = np.array([s.known for s in suite.samples])
    np.testing.assert_array_equal(known, batch.primed)
    q = np.array([s.wheels.q if s.known else (np.nan,) * 4 for s in suite.samples])
    np.testing.assert_allclose(q[known], batch.q[known], rtol=1e-6)
    lift_off = np.array([s.lift_off for s in suite.samples])
    assert_decisions_clear(batch, Chain(suite.params).wheel_model.limits)
    np.testing.assert_array_equal(lift_off, batch.lift_off)
    assert not lift_off[-1]
