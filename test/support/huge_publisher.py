# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Helper process of test/failsafe/test_bad_messages: publishes huge strokes messages.

    PYTHONPATH=test python -m support.huge_publisher COUNT START NAMESPACE

With FASTRTPS_DEFAULT_PROFILES_FILE naming a file of :data:`BIG_SHM_PROFILE`, publishes
on NAMESPACE/strokes COUNT strokes messages of 10^6 names and 10^6 positions (16 MB,
stamped START, START + 1, ...), each followed by three normal ones, 0.1 s apart; then
normal messages stamped START + COUNT (a marker, repeated: best effort may drop one)
until ingest_node's status carries a stamp of the marker or later, and prints
``rejected N``: the "rejected strokes messages" of that status.  The node takes the
strokes topic in order, so when it has processed the marker it has taken (and let go
of) every huge message before it: the caller measures the node after that, however
late a busy machine lets it catch up.

A message of 16 MB reaches another process over Fast DDS' shared memory only if the
publisher's segment holds it (the default of 512 kB does not: best effort drops every
fragment that does not fit), hence a process of its own with :data:`BIG_SHM_PROFILE`.
"""

from __future__ import annotations

import struct
import sys
import time

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import JointState

from railload_ros.core.names import STROKE_NAMES
from railload_ros.nodes.messages import seconds_stamp
from railload_ros.nodes.qos import output_qos, sensor_qos

#: A Fast DDS profile with a 128 MB shared-memory segment for this process's writers.
BIG_SHM_PROFILE = """\
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>big_shm</transport_id>
        <type>SHM</type>
        <segment_size>134217728</segment_size>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="big shm participant" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>big_shm</transport_id></userTransports>
        <useBuiltinTransports>true</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
"""


def joint_state_cdr(stamp: float, name_count: int, position_count: int) -> bytes:
    """A serialized JointState (CDR, little endian) with ``name_count`` names ("x") and
    ``position_count`` positions, built without per-element Python work."""
    time_ = seconds_stamp(stamp)
    parts = [b"\x00\x01\x00\x00", struct.pack("<iI", time_.sec, time_.nanosec),
             struct.pack("<I", 1), b"\x00\x00\x00\x00",          # frame_id "" (+ pad)
             struct.pack("<I", name_count),
             (struct.pack("<I", 2) + b"x\x00\x00\x00") * name_count,
             struct.pack("<I", position_count)]
    offset = sum(len(p) for p in parts) - 4
    if position_count:
        parts.append(b"\x00" * (-offset % 8))
        parts.append(np.arange(position_count, dtype="<f8").tobytes())
    parts.append(struct.pack("<II", 0, 0))                         # velocity, effort
    return b"".join(parts)


def main(argv: list[str]) -> int:
    count, start, namespace = int(argv[1]), float(argv[2]), argv[3]
    rclpy.init()
    node = rclpy.create_node("huge_publisher")
    latest: dict[str, str] = {}
    marker = start + count
    caught_up = []

    def on_diagnostics(array):
        for status in array.status:
            if status.name == f"railload {namespace}: ingest_node":
                latest.update({kv.key: kv.value for kv in status.values})
                stamp = array.header.stamp
                if stamp.sec + stamp.nanosec * 1e-9 >= marker:
                    caught_up.append(True)

    node.create_subscription(DiagnosticArray, "/diagnostics", on_diagnostics, output_qos(10))
    huge = node.create_publisher(JointState, f"{namespace}/strokes", sensor_qos(1))

    def spin(seconds):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.02)

    deadline = time.monotonic() + 30.0
    while huge.get_subscription_count() < 1 and time.monotonic() < deadline:
        spin(0.05)
    spin(1.0)  # the subscriber's side of the discovery too
    for k in range(count):
        huge.publish(joint_state_cdr(start + k, 10**6, 10**6))
        for j in range(3):
            msg = JointState(name=list(STROKE_NAMES), position=[0.0, 2.0, 2.0, 1.8])
            msg.header.stamp = seconds_stamp(start + k + 0.1 * (j + 1))
            huge.publish(msg)
        spin(0.1)
    deadline = time.monotonic() + 120.0
    while not caught_up and time.monotonic() < deadline:
        msg = JointState(name=list(STROKE_NAMES), position=[0.0, 2.0, 2.0, 1.8])
        msg.header.stamp = seconds_stamp(marker)
        huge.publish(msg)
        spin(0.2)
    if not caught_up:
        print("ingest_node never reported the marker", file=sys.stderr)
        return 1
    print(f"rejected {latest.get('rejected strokes messages', -1)}", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
