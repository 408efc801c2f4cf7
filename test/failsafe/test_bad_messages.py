# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Cases 4 and 9: malformed strokes messages, and huge ones.

Case 4: a strokes message with missing, duplicated or unknown names, or arrays of
unequal lengths, is one unknown sample: the alarm is raised, ingest_node's status is
ERROR and says what is wrong with the message, the next good samples clear the alarm.

Case 9: a strokes message with 10^6-element arrays is rejected from its length alone
(ingest_node takes strokes as serialized bytes; nothing of a message above
ingest.MAX_STROKES_BYTES is converted), and many of them do not make the process grow.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from support.failsafe_rig import fault_then_recover, rss_bytes  # noqa: E402
from support.huge_publisher import joint_state_cdr  # noqa: E402
from railload_ros.core.names import STROKE_NAMES  # noqa: E402
from railload_ros.nodes.ingest import MAX_STROKES_BYTES, strokes_from_cdr  # noqa: E402
from railload_ros.nodes.qos import sensor_qos  # noqa: E402

pytestmark = pytest.mark.ros

HERE = Path(__file__).resolve().parent

ERROR = DiagnosticStatus.ERROR


def malformed(names, positions=None, velocity=(), effort=()):
    """Inject a strokes message with these names and arrays (positions default: one per
    name, from the motion)."""
    def inject(suite):
        stamp, strokes, pressures = suite.next_sample()
        msg = suite.strokes_msg(stamp, strokes, names)
        if positions is not None:
            msg.position = [float(v) for v in positions]
        msg.velocity = [float(v) for v in velocity]
        msg.effort = [float(v) for v in effort]
        return suite.send(stamp, strokes, pressures, msg=msg)
    return inject


@pytest.mark.parametrize("names, positions, velocity, effort, named", [
    (STROKE_NAMES[:3], None, (), (), "strokes: missing bucket_cylinder"),
    ((), None, (), (), "strokes: missing swing, boom_cylinder, stick_cylinder, "
                       "bucket_cylinder"),
    (("swing", "boom_cylinder", "swing", "bucket_cylinder"), None, (), (),
     "strokes: duplicate names swing"),
    ((*STROKE_NAMES, "boom_cylinder"), None, (), (), "strokes: duplicate names boom_cylinder"),
    (STROKE_NAMES, (0.1, 2.0, 2.0), (), (), "strokes: 4 names but 3 positions"),
    (STROKE_NAMES, None, (0.0, 0.0), (), "strokes: 4 names but 2 velocity values"),
    (STROKE_NAMES, None, (), (1.0,) * 5, "strokes: 4 names but 5 effort values"),
    (("swing", "boom_cylinder", "stick_cylinder", "arm"), None, (), (),
     "strokes: unknown names arm"),
    ((*STROKE_NAMES, "track_motor"), None, (), (), "strokes: unknown names track_motor"),
], ids=["missing", "empty", "duplicate", "duplicate-extra", "positions", "velocity",
        "effort", "unknown", "unknown-extra"])
def test_case4_a_malformed_strokes_message(suite, names, positions, velocity, effort,
                                           named):
    status = fault_then_recover(suite, malformed(names, positions, velocity, effort),
                                names=named, ingest_level=ERROR)
    assert status.message == f"invalid input: {named}"
    assert suite.ingest.rejected_count == 1


def test_case4_undecodable_bytes(suite):
    def inject(suite):
        stamp, strokes, pressures = suite.next_sample()
        raw = serialize_message(suite.strokes_msg(stamp, strokes))
        return suite.send(stamp, strokes, pressures, msg=raw[:30])   # cut short
    fault_then_recover(suite, inject, names="strokes: undecodable message",
                       ingest_level=ERROR)


# ----------------------------------------------------------------------------- case 9
def test_the_test_message_builder_is_valid_cdr():
    for names, positions in ((0, 0), (1, 1), (3, 5), (4, 4), (7, 2)):
        msg = deserialize_message(joint_state_cdr(12.5, names, positions), JointState)
        assert list(msg.name) == ["x"] * names
        assert list(msg.position) == list(range(positions))
        assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (12, 500_000_000)


@pytest.mark.parametrize("names, positions", [(10**6, 10**6), (4, 10**6), (10**6, 4)],
                         ids=["names+positions", "positions", "names"])
def test_case9_a_huge_message_is_rejected_from_its_length(names, positions):
    import tracemalloc

    raw = joint_state_cdr(1000.0, names, positions)
    assert len(raw) > MAX_STROKES_BYTES
    tracemalloc.start()
    try:
        stamp, _, strokes, reason = strokes_from_cdr(raw)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert strokes is None
    assert reason.startswith(f"strokes: message of {len(raw)} bytes, {names} names "
                             "rejected unread")
    assert (stamp.sec, stamp.nanosec) == (1000, 0)
    # No per-element work: what it allocates does not grow with the message (reading
    # its 10^6 names or positions would make 10^6 objects, tens of MB; the figure
    # counts allocations, not time, so it holds on a busy machine too).
    assert peak < 64 * 1024, peak


def test_case9_a_huge_message_through_the_suite(suite, harness):
    """In the running suite: one unknown sample, named, then business as usual."""
    huge = harness.publisher(JointState, suite.topic("strokes"), sensor_qos(depth=1))

    def inject(suite):
        stamp, strokes, pressures = suite.next_sample()
        return suite.send(stamp, strokes, pressures,
                          msg=joint_state_cdr(stamp, 10**6, 10**6), publisher=huge,
                          timeout=10.0)

    status = fault_then_recover(suite, inject, names="rejected unread", ingest_level=ERROR)
    assert "1000000 names" in status.message
    assert suite.ingest.rejected_count == 1


@pytest.mark.slow
@pytest.mark.timing
def test_case9_many_huge_messages_do_not_grow_the_node(processes, install_env, tmp_path):
    """ingest_node as a process of its own: after ten huge messages (the allocator
    settles), fifty more leave its own memory (RssAnon: heap and anonymous maps) where it
    was.  Without the Fast DDS profile of nodes/runtime.py the subscription's history
    would keep a buffer as large as the largest message per slot (up to 50 x 16 MB).

    The bound: once the node has taken a message, nothing of it stays; while it lags, it
    holds the messages queued for it (at most ``SENSOR_DEPTH`` of them, each freed when
    taken).  The measurement is made after the node has reported processing a marker
    sent after the last huge message (support/huge_publisher.py), so it does not depend on how
    fast a busy machine lets the node catch up.  VmRSS is not the measure: it also counts
    the publisher's shared-memory segment while it is mapped into the node (the pages a
    16 MB message touched there, RssShmem), which Fast DDS unmaps a few seconds after the
    publisher has gone; that memory is the publisher's, shared, and printed here."""
    import subprocess
    import sys
    import threading

    from support.failsafe_rig import unique_namespace
    from support.huge_publisher import BIG_SHM_PROFILE

    namespace = unique_namespace()   # other suites on the machine may share the domain
    # The node on shared memory, as the publisher (BIG_SHM_PROFILE): the case is the
    # node's memory under huge messages, and over the suite's default UDP transport a
    # third of these best-effort 16 MB messages never arrive whole (two clean-clone runs).
    processes.env = dict(processes.env, RAILLOAD_TRANSPORT="shm")
    node = processes.start("ingest_node", "--ros-args", "-r", f"__ns:={namespace}")
    profile = tmp_path / "big_shm.xml"
    profile.write_text(BIG_SHM_PROFILE)
    env = dict(install_env, FASTRTPS_DEFAULT_PROFILES_FILE=str(profile))
    env["PYTHONPATH"] = os.pathsep.join([str(HERE.parent), env.get("PYTHONPATH", "")])

    def publish(count, start):
        done = subprocess.run([sys.executable, "-m", "support.huge_publisher", str(count),
                               str(start), namespace], env=env, capture_output=True,
                              text=True, timeout=300)
        assert done.returncode == 0, done.stderr[-2000:] + processes.summary()
        return int(done.stdout.split()[-1])

    def own_memory():
        return rss_bytes(node.pid, "RssAnon")

    # The first messages may go before the node has discovered the publisher.
    warm = publish(10, 1000.0)
    assert warm >= 5, processes.summary()
    before = own_memory()
    peak = [before]
    publishing = threading.Event()

    def watch():   # what the node holds while messages are queued for it (printed)
        while not publishing.wait(0.02):
            peak[0] = max(peak[0], own_memory())

    watcher = threading.Thread(target=watch, daemon=True)
    watcher.start()
    count = 50
    try:
        rejected = publish(count, 2000.0)
    finally:
        publishing.set()
        watcher.join()
    after = own_memory()
    assert node.poll() is None, processes.summary()
    # Best effort: on a busy machine a few of them may not arrive; most must.
    assert rejected >= warm + 0.8 * count, processes.summary()
    growth = after - before
    size = len(joint_state_cdr(0.0, 10**6, 10**6))
    print(f"ingest_node RssAnon {before / 2**20:.1f} MiB -> {after / 2**20:.1f} MiB after "
          f"{rejected - warm} more messages of {size / 2**20:.1f} MiB (peak while they came "
          f"{peak[0] / 2**20:.1f} MiB; VmRSS {rss_bytes(node.pid) / 2**20:.1f} MiB, of it "
          f"shared memory {rss_bytes(node.pid, 'RssShmem') / 2**20:.1f} MiB)")
    assert growth < 5 * 2**20, f"ingest_node grew by {growth / 2**20:.1f} MiB"
