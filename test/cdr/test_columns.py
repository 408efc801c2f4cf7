# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Bulk (numpy) CDR decoding and encoding agree with rosbags' per-message serde."""

from __future__ import annotations

from dataclasses import astuple

import numpy as np
import pytest

from railload_ros.cdr.typestore import (
    FLUID_PRESSURE,
    fluid_pressure_msg,
    JOINT_STATE,
    joint_state_msg,
    split_stamps,
    stamp_seconds,
    typestore,
    WRENCH_STAMPED,
    wrench_stamped_msg,
)
from railload_ros.bagio.reader import iter_raw, read_sensor_recording
from railload_ros.bagio.writer import BagWriter
from railload_ros.cdr import columns, encode
from railload_ros.cdr.groups import plan
from railload_ros.core.names import PRESSURE_LINES, pressure_topic, STROKE_NAMES

FRAMES = ['', 'a', 'ab', 'abc', 'abcd', 'base_link', 'excavator_7/base']


def _serialize(msg, msgtype, *, little_endian=True) -> bytes:
    return bytes(typestore().serialize_cdr(msg, msgtype, little_endian=little_endian))


def _stamp(msg) -> float:
    return float(stamp_seconds(msg.header.stamp.sec, msg.header.stamp.nanosec))


def _reference_joint_states(payloads, wanted):
    """Per-message reference: deserialize_cdr, then map entries by name in plain Python."""
    n, width = len(payloads), len(wanted)
    stamp = np.empty(n)
    out = [np.full((n, width), np.nan) for _ in range(3)]
    valid = np.zeros(n, dtype=bool)
    for i, raw in enumerate(payloads):
        msg = typestore().deserialize_cdr(raw, JOINT_STATE)
        stamp[i] = _stamp(msg)
        names = list(msg.name)
        arrays = (msg.position, msg.velocity, msg.effort)
        if sorted(names) != sorted(wanted) or len(msg.position) != width \
                or any(len(a) not in (0, width) for a in arrays[1:]):
            continue
        valid[i] = True
        for values, target in zip(arrays, out):
            for name, value in zip(names, values):
                target[i, wanted.index(name)] = value
    return stamp, out[0], out[1], out[2], valid


def _varied_joint_states(count: int, rng: np.random.Generator) -> list[bytes]:
    """JointStates with varied frame ids, name orders, empty/full arrays, some invalid."""
    payloads = []
    for i in range(count):
        order = rng.permutation(4) if i % 3 else np.arange(4)
        names = [STROKE_NAMES[k] for k in order]
        values = rng.normal(size=(3, 4))
        velocity = values[1] if i % 4 == 0 else ()
        effort = values[2] if i % 5 == 0 else ()
        position = values[0]
        if i % 17 == 5:
            names[0] = names[1]  # duplicate
        if i % 19 == 7:
            position = position[:3]  # unequal lengths
        if i % 23 == 11:
            velocity = values[1][:2]  # unequal lengths
        msg = joint_state_msg(1_700_000_000.0 + i * 1e-3 + rng.uniform(0, 1e-3), names,
                              position, velocity=velocity, effort=effort,
                              frame_id=FRAMES[i % len(FRAMES)])
        payloads.append(_serialize(msg, JOINT_STATE))
    return payloads


def test_bulk_joint_states_equal_per_message_decoding():
    rng = np.random.default_rng(1)
    payloads = _varied_joint_states(600, rng)
    # Odd layouts for the fallback: big endian, and three bytes of trailing padding.
    payloads[10] = _serialize(typestore().deserialize_cdr(payloads[10], JOINT_STATE),
                              JOINT_STATE, little_endian=False)
    payloads[20] = payloads[20] + b'\x00\x00\x00'
    groups, single = plan(payloads, JOINT_STATE)
    assert 10 in single
    assert sum(g.index.size for g in groups) > 550  # the bulk path does the work
    bulk = columns.decode_joint_states(payloads, STROKE_NAMES)
    reference = _reference_joint_states(payloads, list(STROKE_NAMES))
    for got, want in zip(astuple(bulk), reference):
        np.testing.assert_array_equal(got, want)
    assert 0 < bulk.valid.sum() < len(payloads)


def test_bulk_with_too_many_layouts_still_decodes_everything():
    rng = np.random.default_rng(2)
    payloads = _varied_joint_states(200, rng)
    groups, single = plan(payloads, JOINT_STATE, max_layouts=2)
    assert len(single) > 0
    bulk = columns.decode_joint_states(payloads, STROKE_NAMES)
    for got, want in zip(astuple(bulk), _reference_joint_states(payloads, list(STROKE_NAMES))):
        np.testing.assert_array_equal(got, want)


def test_bulk_fluid_pressures_and_wrenches_equal_per_message_decoding():
    rng = np.random.default_rng(3)
    pressures, wrenches = [], []
    for i in range(300):
        t = 1_000.0 + i * 0.01
        frame = FRAMES[i % len(FRAMES)]
        pressures.append(_serialize(
            fluid_pressure_msg(t, rng.uniform(0, 3e7), rng.uniform(0, 1), frame_id=frame),
            FLUID_PRESSURE))
        wrenches.append(_serialize(
            wrench_stamped_msg(t, frame, rng.normal(size=3), rng.normal(size=3)),
            WRENCH_STAMPED))
    pressures[7] = _serialize(typestore().deserialize_cdr(pressures[7], FLUID_PRESSURE),
                              FLUID_PRESSURE, little_endian=False)
    got = columns.decode_fluid_pressures(pressures)
    msgs = columns.decode_one_by_one(pressures, FLUID_PRESSURE)
    np.testing.assert_array_equal(got.stamp, [_stamp(m) for m in msgs])
    np.testing.assert_array_equal(got.fluid_pressure, [m.fluid_pressure for m in msgs])
    np.testing.assert_array_equal(got.variance, [m.variance for m in msgs])

    got_w = columns.decode_wrenches(wrenches)
    msgs = columns.decode_one_by_one(wrenches, WRENCH_STAMPED)
    np.testing.assert_array_equal(got_w.stamp, [_stamp(m) for m in msgs])
    np.testing.assert_array_equal(
        got_w.force, [(m.wrench.force.x, m.wrench.force.y, m.wrench.force.z) for m in msgs])
    np.testing.assert_array_equal(
        got_w.torque,
        [(m.wrench.torque.x, m.wrench.torque.y, m.wrench.torque.z) for m in msgs])


def test_read_sensor_recording_equals_per_message_decoding_of_the_bag(tmp_path):
    """The whole reader on a bag with varied frame ids and name orders."""
    rng = np.random.default_rng(4)
    strokes = _varied_joint_states(400, rng)
    path = tmp_path / 'varied'
    with BagWriter(path) as bag:
        bag.add_topic('strokes', JOINT_STATE, 'sensor')
        for line in PRESSURE_LINES:
            bag.add_topic(pressure_topic(line), FLUID_PRESSURE, 'sensor')
        for i, raw in enumerate(strokes):
            t = 1_700_000_000.0 + i * 1e-3
            bag.write_raw('strokes', int(t * 1e9), raw)
            for k, line in enumerate(PRESSURE_LINES):
                bag.write(pressure_topic(line), int(t * 1e9) + k + 1, fluid_pressure_msg(
                    t, rng.uniform(0, 3e7), frame_id=FRAMES[(i + k) % len(FRAMES)]))
    rec = read_sensor_recording(path)

    by_topic: dict[str, list[bytes]] = {}
    for msg in iter_raw(path):
        by_topic.setdefault(msg.topic, []).append(msg.raw)
    stamp, position, _vel, _eff, valid = _reference_joint_states(
        by_topic['/strokes'], list(STROKE_NAMES))
    np.testing.assert_array_equal(rec.stroke_stamp, stamp)
    np.testing.assert_array_equal(rec.strokes, position)
    np.testing.assert_array_equal(rec.stroke_valid, valid)
    for line in PRESSURE_LINES:
        msgs = [typestore().deserialize_cdr(raw, FLUID_PRESSURE)
                for raw in by_topic['/' + pressure_topic(line)]]
        np.testing.assert_array_equal(rec.pressures[line].fluid_pressure,
                                      [m.fluid_pressure for m in msgs])
        np.testing.assert_array_equal(rec.pressures[line].stamp, [_stamp(m) for m in msgs])


def test_corrupt_payload_raises_decode_error():
    good = _serialize(fluid_pressure_msg(1.0, 2.0), FLUID_PRESSURE)
    with pytest.raises(columns.MessageDecodeError, match='message 1'):
        columns.decode_fluid_pressures([good, b'\x00\x01\x00\x00\xff\xff'])


# --------------------------------------------------------------------------- encoders


@pytest.mark.parametrize('frame_id', ['', 'a', 'abc', 'abcd', 'base_link'])
@pytest.mark.parametrize('arrays', ['position', 'position+velocity', 'all'])
def test_bulk_joint_state_encoding_is_byte_identical(frame_id, arrays):
    rng = np.random.default_rng(5)
    count = 50
    stamps = 1_700_000_000.0 + np.arange(count) * 1e-3 + rng.uniform(0, 1e-3, count)
    stamps[3] = 12.9999999999  # rounds up to the next second
    values = rng.normal(size=(3, count, 4))
    velocity = values[1] if arrays != 'position' else None
    effort = values[2] if arrays == 'all' else None
    got = encode.encode_joint_states(stamps, STROKE_NAMES, values[0], velocity=velocity,
                                  effort=effort, frame_id=frame_id)
    for i, raw in enumerate(got):
        msg = joint_state_msg(
            stamps[i], STROKE_NAMES, values[0, i],
            velocity=values[1, i] if velocity is not None else (),
            effort=values[2, i] if effort is not None else (), frame_id=frame_id)
        assert raw == _serialize(msg, JOINT_STATE), i


@pytest.mark.parametrize('frame_id', ['', 'ab', 'boom_head', 'wheel_a'])
def test_bulk_fluid_pressure_and_wrench_encoding_is_byte_identical(frame_id):
    rng = np.random.default_rng(6)
    stamps = 1_000.0 + np.arange(40) * 0.5e-3
    pa = rng.uniform(0, 3e7, 40)
    variance = rng.uniform(0, 1, 40)
    got = encode.encode_fluid_pressures(stamps, pa, variance=variance, frame_id=frame_id)
    for i, raw in enumerate(got):
        assert raw == _serialize(
            fluid_pressure_msg(stamps[i], pa[i], variance[i], frame_id=frame_id),
            FLUID_PRESSURE)
    force, torque = rng.normal(size=(2, 40, 3))
    got = encode.encode_wrenches(stamps, frame_id, force, torque)
    for i, raw in enumerate(got):
        assert raw == _serialize(wrench_stamped_msg(stamps[i], frame_id, force[i], torque[i]),
                                 WRENCH_STAMPED)
    got = encode.encode_wrenches(stamps, frame_id, force)
    assert got[5] == _serialize(wrench_stamped_msg(stamps[5], frame_id, force[5]),
                                WRENCH_STAMPED)


def test_stamps_round_to_the_nanosecond():
    sec, nsec = split_stamps([0.0, 1.5, 12.9999999999, -0.25, 1_700_000_000.123456789])
    assert sec.tolist() == [0, 1, 13, -1, 1_700_000_000]
    assert nsec.tolist()[:4] == [0, 500_000_000, 0, 750_000_000]
    # The float nearest 1_700_000_000.123456789 is 1_700_000_000.1234567165...
    assert nsec[4] == 123456717
    with pytest.raises(ValueError):
        split_stamps([float('nan')])
    with pytest.raises(ValueError):
        split_stamps([2.0**31])
