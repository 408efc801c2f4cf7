# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Cases 5 and 6: a silent pressure transducer, silent strokes.

Case 5: one line without a reading for longer than ingest.max_pressure_age: the samples
that have no reading of it within that age are unknown, ingest_node's status is STALE
and names the line; the alarm is raised.  Readings within the age still join (the join
rule of core.join), so the alarm rises exactly when the age is exceeded.

Case 6: no strokes at all: no message arrives to raise the alarm, so a timer does:
wheel_load_node's watchdog raises it ingest.input_timeout after the last sample (and
ingest_node reports STALE at the same time), without any new input.
"""

from __future__ import annotations

import time

import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from support.failsafe_rig import RATE  # noqa: E402
from railload_ros.core.names import PRESSURE_LINES  # noqa: E402

pytestmark = pytest.mark.ros

STALE = DiagnosticStatus.STALE
#: Timeout of one spin of the executor in case 6 [s].
SPIN = 0.01


@pytest.mark.parametrize("line", ["boom_rod", "swing_a"])
def test_case5_a_silent_pressure_transducer(suite, params, line):
    suite.until_clear()
    silent = PRESSURE_LINES.index(line)
    others = [i for i in range(len(PRESSURE_LINES)) if i != silent]
    last_reading = suite.sent_stamps[-1]
    since = len(suite.diagnostics)
    raised_at = None
    for _ in range(round(params.max_pressure_age * RATE) + 4):
        stamp = suite.send(*suite.next_sample(), lines=others)
        if raised_at is None and suite.samples[-1].lift_off:
            raised_at = stamp
            assert not suite.samples[-1].known
    assert raised_at is not None, "the alarm did not rise"
    # Not before the age is exceeded, and at the first sample that exceeds it.
    age = raised_at - last_reading
    assert params.max_pressure_age - 0.5 / RATE < age <= params.max_pressure_age + 1.5 / RATE
    assert suite.wait_alarm(True)
    status = suite.wait_status("ingest_node", lambda s: s.level == STALE, since=since)
    assert status.message.startswith(f"stale input: pressure/{line} stale: nearest reading")
    assert "ingest.max_pressure_age 0.05 s" in status.message
    alarm = suite.wait_status("wheel_load_node", lambda s: "LIFT-OFF" in s.message,
                              since=since)
    assert alarm.level == STALE
    assert any(f"pressure/{line} stale" in text for text in suite.log_lines("ingest_node"))
    # The transducer comes back: every node carries on.
    suite.until_clear()
    ok = suite.wait_status("ingest_node", lambda s: s.level == DiagnosticStatus.OK,
                           since=since)
    assert ok.message == "joining strokes and pressures"


def test_case5_a_transducer_never_heard_of(harness, params):
    from support.failsafe_rig import Suite

    suite = Suite(harness)
    since = len(suite.diagnostics)
    for _ in range(5):
        suite.send(*suite.next_sample(), lines=range(1, len(PRESSURE_LINES)))
        assert suite.samples[-1].lift_off and not suite.samples[-1].known
    status = suite.wait_status("ingest_node", lambda s: s.level == STALE, since=since)
    assert "pressure/swing_a stale: no reading received" in status.message
    suite.until_clear()


def test_case6_silent_strokes_a_watchdog_raises_the_alarm(suite):
    timeout = suite.params.input_timeout
    suite.until_clear()
    since = len(suite.diagnostics)
    sent = suite.sent
    last = suite.wheels.meter.last       # monotonic time of the last sample processed
    # Spin by hand to measure how long this process was held up between two spins
    # (the watchdog's timer cannot fire meanwhile): a busy machine stalls it.
    stalled, before = 0.0, last
    deadline = time.monotonic() + timeout + 5.0
    while suite.alarm() is not True and before < deadline:
        suite.harness.executor.spin_once(timeout_sec=SPIN)
        now = time.monotonic()
        stalled += max(0.0, now - before - 2 * SPIN)
        before = now
    assert suite.alarm() is True, "the watchdog did not raise the alarm"
    raised = suite.lift_off[-1][0]
    assert suite.sent == sent, "no message may be needed to raise the alarm"
    delay = raised - last
    # Never before the timeout; at the latest one check (timeout / 4) after it, plus
    # however long this process was held up.
    assert timeout <= delay <= timeout * 1.25 + stalled + 0.05, (delay, stalled)
    alarm = suite.wait_status("wheel_load_node", lambda s: "LIFT-OFF" in s.message,
                              since=since)
    assert alarm.level == STALE
    assert "no input for" in alarm.message
    assert {s.level for s in alarm_array(suite, alarm)} == {STALE}
    ingest = suite.wait_status("ingest_node", lambda s: s.level == STALE, since=since)
    assert ingest.message.startswith("no strokes for")
    dynamics = suite.wait_status("dynamics_node", lambda s: s.level == STALE, since=since,
                                 timeout=1.5)
    assert dynamics.message.startswith("no joint_states for")
    # As diagnostic_updater names the device: every status by the machine's id.
    assert {s.hardware_id for s in (alarm, ingest, dynamics)} == {suite.params.machine_id}
    assert suite.harness.spin_until(lambda: any(
        "LIFT-OFF ALARM raised: load unknown: no input for" in text
        for text in suite.log_lines("wheel_load_node")))
    # The strokes come back: the alarm clears again.
    time.sleep(0.05)
    suite.until_clear()


def alarm_array(suite, status):
    """The statuses published together with ``status``."""
    for array in suite.diagnostics:
        if any(s is status for s in array.status):
            return array.status
    raise AssertionError("status not found")
