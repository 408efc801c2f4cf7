# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Round trip: what BagWriter writes, read_sensor_recording reads back (MCAP and sqlite3)."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.bagio.errors import BagError
from railload_ros.cdr.typestore import ns_seconds, split_stamps, stamp_seconds
from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.bagio.topics import detect_namespace
from railload_ros.core.names import PRESSURE_LINES, pressure_topic


def _ns_rounded(stamps: np.ndarray) -> np.ndarray:
    """Float stamps as a reader must return them: rounded to the nanosecond."""
    return stamp_seconds(*split_stamps(stamps))


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_round_trip_of_a_small_recording(small_bag, storage):
    written = small_bag(storage=storage)
    rec = read_sensor_recording(written.path)

    assert rec.namespace == ''
    assert rec.n_strokes == 300
    # The stamps are the written ones to the nanosecond, the receive times exactly.
    np.testing.assert_array_equal(rec.stroke_stamp, _ns_rounded(written.stamps))
    np.testing.assert_allclose(rec.stroke_stamp, written.stamps, rtol=0, atol=1e-6)
    np.testing.assert_array_equal(rec.stroke_recv, ns_seconds(written.stroke_recv_ns))
    # Values by name whatever the order in the message; bad messages give NaN rows.
    assert written.shuffled.size > 20
    np.testing.assert_array_equal(rec.strokes, written.strokes)
    np.testing.assert_array_equal(rec.stroke_valid, written.stroke_valid)
    assert np.isnan(rec.strokes[~rec.stroke_valid]).all()
    assert np.isfinite(rec.strokes[rec.stroke_valid]).all()

    assert list(rec.pressures) == list(PRESSURE_LINES)
    for line in PRESSURE_LINES:
        stamps, recv_ns, pa = written.pressures[line]
        series = rec.pressures[line]
        np.testing.assert_array_equal(series.fluid_pressure, pa)
        np.testing.assert_array_equal(series.stamp, _ns_rounded(stamps))
        np.testing.assert_array_equal(series.recv, ns_seconds(recv_ns))
    assert rec.pressures['boom_rod'].fluid_pressure.size == 150

    truth = rec.truth_joint_states
    assert truth is not None and truth.valid.all()
    np.testing.assert_array_equal(truth.position, written.truth_position)
    np.testing.assert_array_equal(truth.velocity, written.truth_velocity)
    np.testing.assert_array_equal(truth.effort, written.truth_effort)
    assert rec.truth_digging_force is not None and rec.truth_load_total is not None
    np.testing.assert_array_equal(rec.truth_digging_force.force, written.digging_force)
    np.testing.assert_array_equal(rec.truth_digging_force.torque, 0.0)
    np.testing.assert_array_equal(rec.truth_load_total.force, written.load_force)
    np.testing.assert_array_equal(rec.truth_load_total.torque, written.load_torque)
    np.testing.assert_array_equal(rec.truth_load_total.stamp, _ns_rounded(written.stamps))

    expected_topics = {'/strokes', '/truth/joint_states', '/truth/digging_force',
                       '/truth/load/total'}
    expected_topics |= {'/' + pressure_topic(line) for line in PRESSURE_LINES}
    assert set(rec.topics_found) == expected_topics


def test_ground_truth_is_optional(small_bag):
    rec = read_sensor_recording(small_bag(truth=False).path)
    assert rec.truth_joint_states is None
    assert rec.truth_digging_force is None
    assert rec.truth_load_total is None
    assert len(rec.topics_found) == 9


def test_namespace_is_detected_and_can_be_given(small_bag):
    written = small_bag(namespace='excavator_7')
    rec = read_sensor_recording(written.path)
    assert rec.namespace == 'excavator_7/'
    assert '/excavator_7/strokes' in rec.topics_found
    np.testing.assert_array_equal(rec.strokes, written.strokes)
    for spelling in ('excavator_7', '/excavator_7', '/excavator_7/'):
        assert read_sensor_recording(written.path, namespace=spelling).namespace == \
            'excavator_7/'
    with pytest.raises(BagError, match='lacks the topics strokes, pressure/swing_a'):
        read_sensor_recording(written.path, namespace='')


def test_two_namespaces_need_a_choice():
    with pytest.raises(BagError, match='several namespaces'):
        detect_namespace(['/a/strokes', '/b/strokes'], path='x')
    assert detect_namespace(['/a/strokes', '/a/pressure/swing_a']) == 'a/'
    assert detect_namespace(['/strokes']) == ''
    assert detect_namespace(['/x/y/strokes']) == 'x/y/'
