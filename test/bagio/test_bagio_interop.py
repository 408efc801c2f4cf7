# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""What other tools see in our bags: the mcap reader, metadata.yaml QoS, raw replay."""

from __future__ import annotations

from mcap.reader import make_reader
import numpy as np
import pytest
import yaml

from railload_ros.cdr.typestore import (
    BOOL,
    bool_msg,
    FLUID_PRESSURE,
    JOINT_STATE,
    typestore,
    WRENCH_STAMPED,
    wrench_stamped_msg,
)
from railload_ros.bagio.errors import BagError
from railload_ros.bagio.info import bag_duration, bag_info, topic_names
from railload_ros.bagio.qos import replay_qos, topic_qos
from railload_ros.bagio.reader import iter_raw
from railload_ros.bagio.writer import BagWriter
from railload_ros.core.names import PRESSURE_LINES, pressure_topic, STROKE_NAMES

SENSOR = ['/strokes'] + ['/' + pressure_topic(line) for line in PRESSURE_LINES]


def _suite_bag(path, storage='mcap'):
    """A bag with sensor inputs, an output and the latched alarm."""
    with BagWriter(path, storage=storage) as bag:
        bag.write_joint_states_bulk('strokes', 10.0 + np.arange(5) * 0.01, STROKE_NAMES,
                                    np.ones((5, 4)))
        for line in PRESSURE_LINES:
            bag.write_fluid_pressures_bulk(pressure_topic(line), 10.0 + np.arange(5) * 0.01,
                                           np.full(5, 2e6), frame_id=line)
        bag.add_topic('load/total', WRENCH_STAMPED, 'reliable')
        bag.write('load/total', 10_045_000_000,
                  wrench_stamped_msg(10.04, 'track_center', (0, 0, -1.7e5)))
        bag.add_topic('lift_off', BOOL, 'latched')
        bag.write('lift_off', 10_050_000_000, bool_msg(True))
    return path


def test_mcap_reader_sees_topics_schemas_and_messages(tmp_path):
    bag = _suite_bag(tmp_path / 'suite')
    (mcap_file,) = bag.glob('*.mcap')
    with mcap_file.open('rb') as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        assert summary is not None
        channels = {c.topic: c for c in summary.channels.values()}
        assert set(channels) == set(SENSOR) | {'/load/total', '/lift_off'}
        schema_of = {t: summary.schemas[c.schema_id] for t, c in channels.items()}
        assert schema_of['/strokes'].name == JOINT_STATE
        assert schema_of['/pressure/boom_head'].name == FLUID_PRESSURE
        assert schema_of['/lift_off'].name == BOOL
        assert all(s.encoding == 'ros2msg' for s in schema_of.values())
        assert b'float64 fluid_pressure' in schema_of['/pressure/swing_a'].data
        assert all(c.message_encoding == 'cdr' for c in channels.values())
        assert 'best_effort' in channels['/strokes'].metadata['offered_qos_profiles']
        counts: dict[str, int] = {}
        for _schema, channel, message in reader.iter_messages(log_time_order=True):
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            if channel.topic == '/lift_off':
                assert typestore().deserialize_cdr(message.data, BOOL).data is True
    assert counts['/strokes'] == 5 and counts['/pressure/bucket_rod'] == 5
    assert counts['/lift_off'] == 1


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_topic_names_from_the_metadata_are_the_readers_topics(tmp_path, storage):
    bag = _suite_bag(tmp_path / 'suite', storage)
    names = topic_names(bag)
    assert names == frozenset(bag_info(bag).topics) and '/strokes' in names
    (storage_file,) = [p for p in bag.iterdir() if p.suffix in ('.mcap', '.db3')]
    if storage == 'mcap':   # a single file: no metadata.yaml, the reader's answer
        assert topic_names(storage_file) == names
    (bag / 'metadata.yaml').write_text('rosbag2_bagfile_information: [not, a, bag]\n')
    with pytest.raises(BagError):   # not as rosbag2 writes it: the reader's error
        topic_names(bag)


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_qos_in_metadata_yaml(tmp_path, storage):
    bag = _suite_bag(tmp_path / 'suite', storage)
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['version'] == 9
    assert meta['storage_identifier'] == storage
    profiles = {t['topic_metadata']['name']: t['topic_metadata']['offered_qos_profiles']
                for t in meta['topics_with_message_count']}
    assert len(profiles) == 11
    for topic, listed in profiles.items():
        assert isinstance(listed, list) and len(listed) == 1, topic
        (qos,) = listed
        assert qos['history'] == 'keep_last'
        assert qos['liveliness'] == 'automatic'
        if topic in SENSOR:
            assert (qos['reliability'], qos['durability']) == ('best_effort', 'volatile')
        elif topic == '/lift_off':
            assert (qos['reliability'], qos['durability'], qos['depth']) == \
                ('reliable', 'transient_local', 1)
        else:
            assert (qos['reliability'], qos['durability']) == ('reliable', 'volatile')

    info = bag_info(bag)
    assert info.storage == storage
    assert replay_qos(info.topics['/strokes'].connections) == ('best_effort', 'volatile', 5)
    assert replay_qos(info.topics['/load/total'].connections[0]) == \
        ('reliable', 'volatile', 10)
    assert replay_qos(list(info.topics['/lift_off'].connections)) == \
        ('reliable', 'transient_local', 1)
    assert topic_qos(info.topics['/lift_off'].connections[0])[0].depth == 1


def test_iter_raw_replays_everything_in_time_order(tmp_path):
    bag = _suite_bag(tmp_path / 'suite')
    messages = list(iter_raw(bag))
    assert len(messages) == 9 * 5 + 2
    times = [m.timestamp_ns for m in messages]
    assert times == sorted(times)
    assert {m.topic for m in messages} == set(SENSOR) | {'/load/total', '/lift_off'}
    for m in messages:
        assert isinstance(m.raw, bytes)
        assert m.connection.topic == m.topic and m.connection.msgtype == m.msgtype
        typestore().deserialize_cdr(m.raw, m.msgtype)
    only = list(iter_raw(bag, ['lift_off', '/strokes']))
    assert [m.topic for m in only] == ['/strokes'] * 5 + ['/lift_off']
    later = list(iter_raw(bag, start_ns=10_045_000_000))
    assert {m.topic for m in later} == {'/load/total', '/lift_off'}
    assert bag_duration(bag) == pytest.approx(0.05, abs=1e-9)
    assert bag_info(bag).start_ns == 10_000_000_000
