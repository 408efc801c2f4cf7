# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A :class:`~railload_ros.synth.synthesis.Synthesis` as a rosbag2 bag.

Topics (stored with absolute names, as ``ros2 bag record`` stores them in the root
namespace; the bagio reader accepts them with or without a namespace):

======================  ===============================  ===========  ======================
topic                   type                             QoS          content
======================  ===============================  ===========  ======================
/strokes                sensor_msgs/msg/JointState       sensor data  STROKE_NAMES, position
/pressure/<line>        sensor_msgs/msg/FluidPressure    sensor data  Pa, 8 lines
/truth/joint_states     sensor_msgs/msg/JointState       reliable     theta, rate, torque
/truth/digging_force    geometry_msgs/msg/WrenchStamped  reliable     W (track_center)
/truth/load/total       geometry_msgs/msg/WrenchStamped  reliable     F_I, M_I about O
======================  ===============================  ===========  ======================

``namespace`` puts every topic under a machine's namespace (``/excavator_7/strokes``,
...); ``truth=False`` leaves the ``truth/*`` topics out (a bag like a real recording).
With member IMUs (synth/member_imu.py) the bag also holds ``/imu/<member>``
(sensor_msgs/Imu, sensor data) and the swing encoder ``/swing`` (JointState, the one
name ``swing``), and ``strokes=False`` leaves ``/strokes`` out (a machine without stroke
sensors).

Every message of a sample carries the sample's header stamp; the bag time of a
message is its receive time (stamp plus transport delay; the truth arrives with the
strokes).  The messages are encoded in bulk (``cdr.encode``) and written in chunks in
bag-time order.
"""

from __future__ import annotations

from os import PathLike
from typing import Callable, Literal

from railload_ros.bagio.batches import (fluid_pressure_batch, imu_batch, joint_state_batch,
                                       wrench_batch)
from railload_ros.cdr.typestore import FLUID_PRESSURE, IMU, JOINT_STATE, WRENCH_STAMPED
from railload_ros.bagio.writer import BagWriter
from railload_ros.core.names import (
    JOINT_NAMES,
    MEMBER_IMUS,
    SWING_NAME,
    SWING_TOPIC,
    member_imu_topic,
    PRESSURE_LINES,
    pressure_topic,
    STROKE_NAMES,
    TRACK_FRAME,
)
from railload_ros.synth.imu import ImuRecording
from railload_ros.synth.member_imu import MemberImuRecording
from railload_ros.synth.synthesis import Synthesis

STROKES_TOPIC = "strokes"
TRUTH_JOINT_STATES_TOPIC = "truth/joint_states"
TRUTH_DIGGING_FORCE_TOPIC = "truth/digging_force"
TRUTH_LOAD_TOTAL_TOPIC = "truth/load/total"
#: The undercarriage IMU's topic (written when the synthesis has one).
IMU_TOPIC = "imu"

#: Every topic of a synthesized bag: (relative name, message type, QoS kind).
TOPICS: tuple[tuple[str, str, str], ...] = (
    (STROKES_TOPIC, JOINT_STATE, "sensor"),
    *((pressure_topic(line), FLUID_PRESSURE, "sensor") for line in PRESSURE_LINES),
    (TRUTH_JOINT_STATES_TOPIC, JOINT_STATE, "reliable"),
    (TRUTH_DIGGING_FORCE_TOPIC, WRENCH_STAMPED, "reliable"),
    (TRUTH_LOAD_TOTAL_TOPIC, WRENCH_STAMPED, "reliable"),
)

#: The ground-truth topics (left out with ``truth=False``).
TRUTH_TOPICS = frozenset((TRUTH_JOINT_STATES_TOPIC, TRUTH_DIGGING_FORCE_TOPIC,
                          TRUTH_LOAD_TOTAL_TOPIC))

#: Most samples encoded and written at a time (a twentieth of the bag if that is less).
CHUNK_SAMPLES = 10_000

Progress = Callable[[int, int], None]


def write_bag(synthesis: Synthesis, path: str | PathLike[str], *,
              storage: Literal["mcap", "sqlite3"] = "mcap",
              progress: Progress | None = None, namespace: str = "",
              truth: bool = True, imu: ImuRecording | None = None,
              members: MemberImuRecording | None = None, strokes: bool = True) -> int:
    """Write a synthesized recording to a new rosbag2 folder.

    Args:
        synthesis: the recording.
        path: the bag folder to create (must not exist).
        storage: ``mcap`` or ``sqlite3``.
        progress: called as ``progress(samples_done, samples_total)`` after each chunk.
        namespace: prefix of every topic (``excavator_7`` or ``/excavator_7/`` gives
            ``/excavator_7/strokes``, ...); ``""``: the root namespace.
        truth: also write the ``truth/*`` topics.
        imu: the undercarriage IMU's readings (synth/imu.py) for the topic ``imu``
            (received at their stamps); None: no IMU.
        members: the member IMUs' readings (synth/member_imu.py) for ``imu/<member>``,
            with the swing encoder on ``swing``; None: none.
        strokes: write ``strokes`` (False: a machine without stroke sensors).

    Returns:
        The number of messages written.

    Raises:
        BagError: the bag cannot be created or written (e.g. ``path`` exists).
    """
    s = synthesis
    exact = s.truth
    count = s.count
    written = 0
    variance = s.sensors.pressure_noise ** 2 if s.noise else 0.0
    stripped = namespace.strip("/")
    prefix = f"/{stripped}/" if stripped else ""

    def name(topic: str) -> str:
        return prefix + topic

    with BagWriter(path, storage=storage) as bag:
        for topic, msgtype, qos in TOPICS:
            if (truth or topic not in TRUTH_TOPICS) and (strokes or topic != STROKES_TOPIC):
                bag.add_topic(name(topic), msgtype, qos)
        if imu is not None:
            bag.add_topic(name(IMU_TOPIC), IMU, "sensor")
        if members is not None:
            for member in MEMBER_IMUS:
                bag.add_topic(name(member_imu_topic(member)), IMU, "sensor")
            bag.add_topic(name(SWING_TOPIC), JOINT_STATE, "sensor")
        step = max(1, min(CHUNK_SAMPLES, -(-count // 20)))
        for begin in range(0, count, step):
            rows = slice(begin, min(begin + step, count))
            stamps = s.stamps[rows]
            recv = s.stroke_recv_ns[rows]
            batches = []
            if strokes:
                batches.append(joint_state_batch(name(STROKES_TOPIC), stamps, STROKE_NAMES,
                                                 s.strokes[rows], recv_ns=recv))
            if members is not None:
                # The encoder is the strokes' swing; the IMUs read at the same stamps.
                batches.append(joint_state_batch(name(SWING_TOPIC), stamps, (SWING_NAME,),
                                                 s.strokes[rows, :1], recv_ns=recv))
                for column, member in enumerate(MEMBER_IMUS):
                    batches.append(imu_batch(name(member_imu_topic(member)),
                                             members.stamps[rows], members.accel[column][rows],
                                             members.rate[column][rows], recv_ns=recv))
            for column, line in enumerate(PRESSURE_LINES):
                batches.append(fluid_pressure_batch(
                    name(pressure_topic(line)), stamps, s.pressures[rows, column],
                    variance=variance, recv_ns=s.pressure_recv_ns[rows, column]))
            if truth:
                batches.append(joint_state_batch(
                    name(TRUTH_JOINT_STATES_TOPIC), stamps, JOINT_NAMES, exact.theta[rows],
                    velocity=exact.rate[rows], effort=exact.torque[rows], recv_ns=recv))
                batches.append(wrench_batch(name(TRUTH_DIGGING_FORCE_TOPIC), stamps,
                                            TRACK_FRAME, exact.digging_force[rows],
                                            recv_ns=recv))
                batches.append(wrench_batch(name(TRUTH_LOAD_TOTAL_TOPIC), stamps, TRACK_FRAME,
                                            exact.force[rows], exact.moment[rows],
                                            recv_ns=recv))
            if imu is not None:
                # The IMU's readings from this chunk's first sample to the next chunk's
                # (the first and the last chunk open-ended: every reading once).
                low = s.stamps[begin] if begin else -float("inf")
                high = s.stamps[rows.stop] if rows.stop < count else float("inf")
                mine = (imu.stamps >= low) & (imu.stamps < high)
                batches.append(imu_batch(name(IMU_TOPIC), imu.stamps[mine], imu.accel[mine],
                                         imu.rate[mine]))
            written += bag.write_batches(*batches)
            if progress is not None:
                progress(rows.stop, count)
    return written


def message_count(synthesis: Synthesis, *, truth: bool = True,
                  imu: ImuRecording | None = None, members: MemberImuRecording | None = None,
                  strokes: bool = True) -> int:
    """Messages :func:`write_bag` writes for a recording (the arguments as there)."""
    topics = len(TOPICS) if truth else len(TOPICS) - len(TRUTH_TOPICS)
    topics += (0 if strokes else -1) + (0 if members is None else len(MEMBER_IMUS) + 1)
    return synthesis.count * topics + (0 if imu is None else len(imu.stamps))
