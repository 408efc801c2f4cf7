# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Names shared by the core, the nodes, the bags and the CSV (see docs/interfaces.md)."""

from __future__ import annotations

#: Names in the ``strokes`` JointState, in the column order used by the core.
STROKE_NAMES: tuple[str, ...] = ("swing", "boom_cylinder", "stick_cylinder", "bucket_cylinder")

#: Hydraulic lines, one ``pressure/<line>`` FluidPressure topic each (paper eq. 17:
#: p21, p22, p31, p32, p41, p42, p51, p52), in the column order used by the core.
PRESSURE_LINES: tuple[str, ...] = (
    "swing_a", "swing_b",
    "boom_head", "boom_rod",
    "stick_head", "stick_rod",
    "bucket_head", "bucket_rod",
)

#: Names in the published ``joint_states``: theta2 ... theta5.
JOINT_NAMES: tuple[str, ...] = ("swing_joint", "boom_joint", "stick_joint", "bucket_joint")

#: Member IMUs (sensor_msgs/Imu, one ``imu/<member>`` topic each) that may stand in for the
#: stroke sensors: boom, stick and the bucket linkage's rocker (core.member_angles).
MEMBER_IMUS: tuple[str, ...] = ("boom", "stick", "bucket_link")

#: The swing encoder's topic when member IMUs stand in for the strokes (sensor_msgs/
#: JointState with the one name :data:`SWING_NAME`, position theta2 [rad]).
SWING_TOPIC = "swing"
#: The swing encoder's name: the strokes' first, as the strokes message carries it.
SWING_NAME = STROKE_NAMES[0]

#: Wheels in the order A, B, C, D.
WHEELS: tuple[str, ...] = ("a", "b", "c", "d")

#: Frame of every load output.
TRACK_FRAME = "track_center"


def wheel_frame(wheel: str, prefix: str = "") -> str:
    """Frame id of one wheel's contact point, e.g. ``wheel_a`` (``excavator_7/wheel_a``
    with the prefix ``excavator_7/``)."""
    return f"{prefix}wheel_{wheel}"


#: Characters of a frame prefix (a TF frame id without a leading slash).
_PREFIX_CHARACTERS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                               "0123456789_/")


def frame_prefix_problem(prefix: str) -> str:
    """Why ``prefix`` cannot start the suite's frame ids ('' if it can).

    The prefix is put in front of every frame id as it is (as robot_state_publisher does
    with its parameter of the same name), so ``excavator_7/`` gives
    ``excavator_7/track_center``; tf2 refuses frame ids that start with a slash.
    """
    if prefix.startswith("/"):
        return f"frame_prefix '{prefix}' starts with '/': tf2 frame ids do not"
    wrong = sorted(set(prefix) - _PREFIX_CHARACTERS)
    if wrong:
        return (f"frame_prefix '{prefix}' has the character(s) {''.join(wrong)!r}: use "
                "letters, digits, '_' and '/'")
    return ""


def pressure_topic(line: str) -> str:
    """Relative topic of one pressure transducer, e.g. ``pressure/boom_head``."""
    return f"pressure/{line}"


def member_imu_topic(member: str) -> str:
    """Relative topic of one member IMU, e.g. ``imu/boom``."""
    return f"imu/{member}"
