# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Every failure to open or read a bag is a BagError with a one-line message.

``pytest.raises(BagError)`` lets any other exception type through, so these tests also
show that nothing else escapes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_types_from_msg, get_typestore, Stores

from railload_ros.bagio.errors import BagError
from railload_ros.cdr.typestore import bool_msg, FLUID_PRESSURE, JOINT_STATE
from railload_ros.bagio.info import bag_duration, bag_info
from railload_ros.bagio.reader import iter_raw, open_bag
from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.bagio.writer import BagWriter
from railload_ros.core.names import PRESSURE_LINES, pressure_topic, STROKE_NAMES


def _all_readers(path):
    """Every public way of reading a bag, each run to the end."""
    return [
        lambda: read_sensor_recording(path),
        lambda: list(iter_raw(path)),
        lambda: bag_info(path),
        lambda: bag_duration(path),
    ]


def _assert_one_line(err: pytest.ExceptionInfo[BagError], *parts: str) -> None:
    text = str(err.value)
    assert '\n' not in text and text.strip() == text and len(text) < 400
    for part in parts:
        assert part in text, text


def _storage_file(bag: Path) -> Path:
    (found,) = [p for p in bag.iterdir() if p.suffix in ('.mcap', '.db3')]
    return found


def test_missing_path(tmp_path):
    for read in _all_readers(tmp_path / 'nope'):
        with pytest.raises(BagError) as err:
            read()
        _assert_one_line(err, f"bag '{tmp_path / 'nope'}': no such rosbag2 folder")


def test_folder_without_metadata(tmp_path):
    for read in _all_readers(tmp_path):
        with pytest.raises(BagError) as err:
            read()
        _assert_one_line(err, 'not a rosbag2 folder')


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_truncated_storage_file(small_bag, storage):
    written = small_bag(storage=storage)
    data_file = _storage_file(written.path)
    data = data_file.read_bytes()
    data_file.write_bytes(data[:len(data) // 2])
    for read in _all_readers(written.path):
        with pytest.raises(BagError) as err:
            read()
        _assert_one_line(err, f"bag '{written.path}' is corrupt or truncated: ")


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_garbage_storage_file(small_bag, storage):
    written = small_bag(storage=storage)
    data_file = _storage_file(written.path)
    size = data_file.stat().st_size
    data_file.write_bytes(np.random.default_rng(0).bytes(size))
    for read in _all_readers(written.path):
        with pytest.raises(BagError) as err:
            read()
        _assert_one_line(err, 'is corrupt or truncated')


def test_garbage_metadata_and_garbage_file(small_bag, tmp_path):
    written = small_bag()
    (written.path / 'metadata.yaml').write_text('rosbag2_bagfile_information: [1, {2\n: :')
    for read in _all_readers(written.path):
        with pytest.raises(BagError) as err:
            read()
        _assert_one_line(err, 'is corrupt or truncated')
    lone = tmp_path / 'lone.mcap'
    lone.write_bytes(b'this is not an mcap file at all' * 10)
    with pytest.raises(BagError) as err:
        read_sensor_recording(lone)
    _assert_one_line(err, 'is corrupt or truncated')
    other = tmp_path / 'notes.txt'
    other.write_text('hello')
    with pytest.raises(BagError):
        read_sensor_recording(other)


def test_damage_inside_the_data_surfaces_while_iterating(small_bag):
    """A chunk damaged in the middle (index intact) fails during iteration, as BagError."""
    written = small_bag()
    data_file = _storage_file(written.path)
    data = bytearray(data_file.read_bytes())
    middle = len(data) // 3
    data[middle:middle + 4000] = b'\xff' * 4000
    data_file.write_bytes(bytes(data))
    for read in _all_readers(written.path)[:2]:
        with pytest.raises(BagError):
            read()


def test_missing_topics_are_all_named(tmp_path):
    path = tmp_path / 'partial'
    with BagWriter(path) as bag:
        bag.write_joint_states_bulk('strokes', [1.0, 2.0], STROKE_NAMES, np.zeros((2, 4)))
        for line in PRESSURE_LINES:
            if line not in ('boom_head', 'stick_rod'):
                bag.write_fluid_pressures_bulk(pressure_topic(line), [1.0], [1e5])
    with pytest.raises(BagError) as err:
        read_sensor_recording(path)
    _assert_one_line(err, f"bag '{path}' lacks the topics pressure/boom_head, "
                          'pressure/stick_rod')

    empty = tmp_path / 'empty'
    with BagWriter(empty) as bag:
        bag.add_topic('chatter', 'std_msgs/msg/String')
    with pytest.raises(BagError) as err:
        read_sensor_recording(empty)
    _assert_one_line(err, 'lacks the topics strokes, pressure/swing_a, pressure/swing_b, ',
                     'pressure/bucket_rod')


def _bag_with_strokes_of_type(path: Path, msgtype: str, typestore) -> None:
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conn = writer.add_connection('/strokes', msgtype, typestore=typestore)
        writer.write(conn, 1, b'\x00\x01\x00\x00' + bytes(8))
        for line in PRESSURE_LINES:
            pconn = writer.add_connection('/' + pressure_topic(line), FLUID_PRESSURE,
                                          typestore=typestore)
            writer.write(pconn, 2, b'\x00\x01\x00\x00' + bytes(32))


def test_unknown_message_type(tmp_path):
    store = get_typestore(Stores.ROS2_JAZZY)
    store.register(get_types_from_msg('float64 x\n', 'foo/msg/Bar'))
    path = tmp_path / 'foo'
    _bag_with_strokes_of_type(path, 'foo/msg/Bar', store)
    with pytest.raises(BagError) as err:
        read_sensor_recording(path)
    _assert_one_line(err, f"bag '{path}': unknown message type foo/msg/Bar on /strokes")


def test_wrong_message_type(tmp_path):
    path = tmp_path / 'wrong'
    _bag_with_strokes_of_type(path, FLUID_PRESSURE, get_typestore(Stores.ROS2_JAZZY))
    with pytest.raises(BagError) as err:
        read_sensor_recording(path)
    _assert_one_line(err, 'topic /strokes has type sensor_msgs/msg/FluidPressure, '
                          f'expected {JOINT_STATE}')


def test_undecodable_message(tmp_path):
    path = tmp_path / 'bad_payload'
    with BagWriter(path) as bag:
        bag.write_joint_states_bulk('strokes', [1.0, 2.0], STROKE_NAMES, np.zeros((2, 4)))
        bag.write_raw('strokes', 3_000_000_000, b'\x00\x01\x00\x00\x07')
        for line in PRESSURE_LINES:
            bag.write_fluid_pressures_bulk(pressure_topic(line), [1.0], [1e5])
    with pytest.raises(BagError) as err:
        read_sensor_recording(path)
    _assert_one_line(err, 'is corrupt or truncated: /strokes, message 2: ')


def test_open_bag_turns_read_errors_into_bag_errors(small_bag):
    written = small_bag()
    with pytest.raises(BagError, match="is corrupt or truncated: 'boom'"):
        with open_bag(written.path):
            raise KeyError('boom')


def test_iter_raw_unknown_topic(small_bag):
    written = small_bag()
    with pytest.raises(BagError, match='lacks the topics no_such_topic'):
        list(iter_raw(written.path, ['strokes', '/no_such_topic']))


def test_writer_errors(tmp_path):
    path = tmp_path / 'w'
    with BagWriter(path) as bag:
        bag.add_topic('strokes', JOINT_STATE, 'sensor')
        with pytest.raises(BagError, match='added twice'):
            bag.add_topic('/strokes', JOINT_STATE)
        with pytest.raises(BagError, match='unknown message type foo/msg/Bar on /x'):
            bag.add_topic('x', 'foo/msg/Bar')
        with pytest.raises(BagError, match='was not added'):
            bag.write_raw('y', 1, b'\x00\x01\x00\x00')
        with pytest.raises(BagError, match='cannot serialize'):
            bag.write('strokes', 1, object())
        with pytest.raises(BagError, match='a std_msgs/msg/Bool written to /strokes'):
            bag.write('strokes', 1, bool_msg(True))
        with pytest.raises(ValueError, match='unknown QoS kind'):
            bag.add_topic('z', JOINT_STATE, 'fast')  # type: ignore[arg-type]
    with pytest.raises(BagError, match='exists already'):
        BagWriter(path)
    with pytest.raises(BagError, match='unknown storage'):
        BagWriter(tmp_path / 'v', storage='rosbag1')  # type: ignore[arg-type]
