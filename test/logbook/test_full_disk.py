# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A full disk under the logbook (SQLite's max_page_count: SQLITE_FULL): logbook_node's
status turns ERROR and says why, and the alarm path goes on untouched: the suite, in the
same process and executor as the logbook, takes every sample, raises the lift-off alarm
when the wheels unload and clears it when they are loaded again, as it does alone."""

from __future__ import annotations

import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402

from support.failsafe_rig import Suite  # noqa: E402
from railload_ros.logbook.store import read_records, verify  # noqa: E402
from railload_ros.nodes.parameters import machine_parameter_overrides  # noqa: E402

pytestmark = pytest.mark.ros


def _alarm_edges(suite: Suite) -> list[bool]:
    values = [sample.lift_off for sample in suite.samples]
    return [b for a, b in zip(values, values[1:]) if a != b]


def _run(harness, tmp_path, with_logbook: bool):
    from railload_ros.nodes.logbook_node import LogbookNode

    suite = Suite(harness, lift_force=40e3)
    node = None
    if with_logbook:
        overrides = [*machine_parameter_overrides(suite.flat),
                     Parameter("folder", value=str(tmp_path / "logbook")),
                     Parameter("max_page_count", value=2)]
        node = harness.add(LogbookNode(context=harness.context, namespace=suite.namespace,
                                       parameter_overrides=overrides))
    suite.until_clear()
    suite.feed(400)                 # the lifting force comes and goes
    return suite, node


def test_a_full_logbook_is_an_error_and_the_alarm_goes_on(harness, tmp_path):
    suite, node = _run(harness, tmp_path, with_logbook=True)
    assert suite.sent == len(suite.samples)   # every sample through wheel_load_node
    edges = _alarm_edges(suite)
    assert True in edges and edges[-1] is False, edges   # raised, then cleared
    assert suite.harness.spin_until(lambda: not suite.alarm())

    assert node.lost > 0
    status = suite.wait_status("logbook_node", lambda s: s.level == DiagnosticStatus.ERROR,
                               timeout=5.0)
    assert status.message.startswith("cannot write the logbook: ")
    assert "database or disk is full" in status.message
    assert verify(tmp_path / "logbook").ok     # what it could write is intact
    assert len(list(read_records([tmp_path / "logbook"]))) == node.written


def test_without_the_logbook_the_suite_alarms_alike(harness, tmp_path):
    suite, _ = _run(harness, tmp_path, with_logbook=False)
    assert suite.sent == len(suite.samples)
    edges = _alarm_edges(suite)
    assert True in edges and edges[-1] is False, edges
