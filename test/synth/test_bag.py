# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Synthesized bags: what is written is what the readers (bagio, mcap, rosbags) get back,
with the contract's topics, types and QoS; and the ``railload synth`` command."""

from __future__ import annotations


import numpy as np
import pytest
import yaml
from rosbags.interfaces import QosDurability, QosReliability

from railload_ros.cdr.typestore import ns_seconds, split_stamps, stamp_seconds
from railload_ros.bagio.info import bag_info
from railload_ros.bagio.reader import iter_raw, read_sensor_recording
from railload_ros.cli.main import main as railload
from railload_ros.core.names import JOINT_NAMES, PRESSURE_LINES, pressure_topic
from railload_ros.synth import message_count, TOPICS, write_bag

from support.cli import run_in_process
from support.same_bag import bag_differences, decode_bag, unquantised_readings


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_bag_round_trip(tmp_path, paper_noisy, storage):
    path = tmp_path / f'cycle_{storage}'
    written = write_bag(paper_noisy, path, storage=storage)
    assert written == message_count(paper_noisy) == 12 * paper_noisy.count
    recording = read_sensor_recording(path)
    assert recording.namespace == ''
    stamps = stamp_seconds(*split_stamps(paper_noisy.stamps))
    np.testing.assert_array_equal(recording.stroke_stamp, stamps)
    np.testing.assert_array_equal(recording.strokes, paper_noisy.strokes)
    np.testing.assert_array_equal(recording.stroke_recv, ns_seconds(paper_noisy.stroke_recv_ns))
    for column, line in enumerate(PRESSURE_LINES):
        series = recording.pressures[line]
        np.testing.assert_array_equal(series.stamp, stamps)  # the strokes' stamp
        np.testing.assert_array_equal(series.fluid_pressure, paper_noisy.pressures[:, column])
        np.testing.assert_array_equal(series.recv,
                                      ns_seconds(paper_noisy.pressure_recv_ns[:, column]))
    truth = paper_noisy.truth
    joints = recording.truth_joint_states
    np.testing.assert_array_equal(joints.position, truth.theta)
    np.testing.assert_array_equal(joints.velocity, truth.rate)
    np.testing.assert_array_equal(joints.effort, truth.torque)
    np.testing.assert_array_equal(recording.truth_digging_force.force, truth.digging_force)
    np.testing.assert_array_equal(recording.truth_digging_force.torque, 0.0)
    np.testing.assert_array_equal(recording.truth_load_total.force, truth.force)
    np.testing.assert_array_equal(recording.truth_load_total.torque, truth.moment)


def test_topics_types_qos_and_metadata(tmp_path, paper_noisy):
    path = tmp_path / 'cycle'
    write_bag(paper_noisy, path)
    info = bag_info(path)
    expected = {'/' + name: (msgtype, qos) for name, msgtype, qos in TOPICS}
    assert set(info.topics) == set(expected)
    assert '/strokes' in expected and '/truth/load/total' in expected
    assert {'/' + pressure_topic(line) for line in PRESSURE_LINES} <= set(expected)
    for name, topic in info.topics.items():
        msgtype, kind = expected[name]
        assert topic.msgtype == msgtype and topic.count == paper_noisy.count
        (qos,) = topic.qos
        assert qos.durability == QosDurability.VOLATILE
        assert qos.reliability == (QosReliability.BEST_EFFORT if kind == 'sensor'
                                   else QosReliability.RELIABLE)
    assert info.storage == 'mcap'
    metadata = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert metadata['version'] == 9
    for entry in metadata['topics_with_message_count']:
        profiles = entry['topic_metadata']['offered_qos_profiles']
        assert isinstance(profiles, list) and profiles[0]['history'] == 'keep_last'
        assert entry['topic_metadata']['type_description_hash'].startswith('RIHS01_')
    # The frames and names of the truth messages.
    first = {}
    for message in iter_raw(path, ['truth/joint_states', 'truth/digging_force']):
        first.setdefault(message.topic, message)
    from railload_ros.cdr.typestore import typestore
    joints = typestore().deserialize_cdr(first['/truth/joint_states'].raw,
                                         'sensor_msgs/msg/JointState')
    assert tuple(joints.name) == JOINT_NAMES
    wrench = typestore().deserialize_cdr(first['/truth/digging_force'].raw,
                                         'geometry_msgs/msg/WrenchStamped')
    assert wrench.header.frame_id == 'track_center'


@pytest.mark.parametrize('namespace', ['excavator_7', '/excavator_7/'])
def test_namespace_and_no_truth(tmp_path, paper_noisy, namespace):
    """namespace= puts every topic under the machine's namespace, truth=False leaves the
    truth topics out; the sensors are the same messages as in the root-namespace bag."""
    path = tmp_path / 'ns'
    written = write_bag(paper_noisy, path, namespace=namespace, truth=False)
    assert written == message_count(paper_noisy, truth=False) == 9 * paper_noisy.count
    info = bag_info(path)
    expected = {'/excavator_7/' + name: (msgtype, qos) for name, msgtype, qos in TOPICS
                if not name.startswith('truth/')}
    assert set(info.topics) == set(expected) and len(expected) == 9
    for name, topic in info.topics.items():
        assert topic.msgtype == expected[name][0] and topic.count == paper_noisy.count
    recording = read_sensor_recording(path)
    assert recording.namespace == 'excavator_7/'
    assert recording.truth_joint_states is None and recording.truth_load_total is None
    np.testing.assert_array_equal(recording.strokes, paper_noisy.strokes)
    for column, line in enumerate(PRESSURE_LINES):
        np.testing.assert_array_equal(recording.pressures[line].fluid_pressure,
                                      paper_noisy.pressures[:, column])
    # The same payloads and bag times as the root bag's sensor topics.
    root = tmp_path / 'root'
    write_bag(paper_noisy, root)
    def sensors(bag, prefix):
        return [(m.topic.removeprefix(prefix), m.timestamp_ns, bytes(m.raw))
                for m in iter_raw(bag) if not m.topic.startswith(prefix + 'truth/')]
    assert sensors(path, '/excavator_7/') == sensors(root, '/')


def test_namespace_with_truth(tmp_path, paper_noisy):
    path = tmp_path / 'ns_truth'
    assert write_bag(paper_noisy, path, namespace='excavator_7') == message_count(paper_noisy)
    assert set(bag_info(path).topics) == {'/excavator_7/' + name for name, _, _ in TOPICS}
    recording = read_sensor_recording(path, namespace='excavator_7')
    np.testing.assert_array_equal(recording.truth_load_total.force, paper_noisy.truth.force)


def test_mcap_reader_reads_the_bag(tmp_path, paper_noisy):
    from mcap.reader import make_reader

    path = tmp_path / 'cycle'
    write_bag(paper_noisy, path)
    (mcap_file,) = path.glob('*.mcap')
    with mcap_file.open('rb') as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        topics = {channel.topic: summary.schemas[channel.schema_id].name
                  for channel in summary.channels.values()}
        times = [message.log_time for _, _, message in reader.iter_messages()]
    assert topics['/strokes'] == 'sensor_msgs/msg/JointState'
    assert topics['/truth/digging_force'] == 'geometry_msgs/msg/WrenchStamped'
    assert len(times) == message_count(paper_noisy)
    assert times == sorted(times)


def test_cli_writes_and_refuses_to_overwrite(tmp_path, capsys):
    out = tmp_path / 'bag'
    assert railload(['synth', '--out', str(out), '--scenario', 'safe', '--seed', '4']) == 0
    assert 'wrote' in capsys.readouterr().out
    assert (out / 'metadata.yaml').is_file()
    assert railload(['synth', '--out', str(out)]) == 2
    error = capsys.readouterr().err.strip()
    assert error.count('\n') == 0 and 'exists already' in error
    assert railload(['synth', '--out', str(tmp_path / 'x'), '--rate', '-5']) == 2
    assert 'rate' in capsys.readouterr().err
    assert not (tmp_path / 'x').exists()
    same = tmp_path / 'same'
    words = ['synth', '--out', str(same), '--scenario', 'safe', '--seed', '4']
    railload(words)
    assert bag_differences(decode_bag(same), decode_bag(out),
                           lambda: unquantised_readings(words)) == []


def test_cli_reports_progress_of_big_bags(tmp_path, capsys):
    """As a user runs it (``main(argv)``; the executable: test_installed_commands.py); a
    1 kHz cycle reports every 10 % on stderr."""
    result = run_in_process(capsys, 'synth', '--out', tmp_path / 'fast', '--rate', '1000',
                            '--scenario', 'safe')
    assert result.returncode == 0, result.stderr
    progress = [line for line in result.stderr.splitlines() if line.endswith('samples)')]
    assert [line.split()[2] for line in progress] == [str(p) for p in range(10, 101, 10)]
    help_text = run_in_process(capsys, 'synth', '--help').stdout
    assert 'examples:' in help_text and '--scenario' in help_text
