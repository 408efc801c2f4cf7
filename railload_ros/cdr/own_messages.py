# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""railload_msgs' AlarmState and WheelLoads, packed with ``struct`` (no ROS import).

Why packed here and not built as rclpy messages: the reasons of :mod:`.single` (a message
built in Python and converted by rclpy costs several times the packing).  The layouts
follow railload_msgs/msg/*.msg field by field, in plain little-endian CDR; the tests
hold them against rclpy's serialization of the generated classes.
"""

from __future__ import annotations

import struct
from typing import Sequence

from railload_ros.cdr.layout import CDR_LE_HEADER, pad

ALARM_STATE = 'railload_msgs/msg/AlarmState'
WHEEL_LOADS = 'railload_msgs/msg/WheelLoads'

#: AlarmState's float64 fields after wheel_at_risk: min_q, stability_margin, utilisation,
#: wheel_utilisation[4], time_to_lift_off.
ALARM_DOUBLES = 8
#: WheelLoads' float64 fields after known: force[4] and static_force[4] (Vector3 each),
#: q[4], y_over_q[4], unloading[4], stability_margin.
WHEEL_DOUBLES = 12 + 12 + 4 + 4 + 4 + 1


def _frame(frame_id: str) -> bytes:
    """A CDR string's bytes (UTF-8 and the terminating NUL; the length goes before)."""
    return frame_id.encode() + b'\x00'


class AlarmStatePacker:
    """Serialized ``railload_msgs/AlarmState`` of one ``frame_id``."""

    def __init__(self, frame_id: str):
        self.frame_id = frame_id
        self._frame = _frame(frame_id)
        # header (stamp, frame_id), reason uint8, lift_off bool, wheel_at_risk int8,
        # then the doubles (8-aligned), then lift_off_forecast bool.
        gap = pad(12 + len(self._frame) + 3, 8)
        self._struct = struct.Struct(
            f'<4siII{len(self._frame)}sBBb{gap}x{ALARM_DOUBLES}d?')

    def pack(self, sec: int, nanosec: int, reason: int, lift_off: bool, wheel_at_risk: int,
             values: Sequence[float], forecast: bool) -> bytes:
        """The serialized message; ``values`` the :data:`ALARM_DOUBLES` doubles in order."""
        return self._struct.pack(CDR_LE_HEADER, sec, nanosec, len(self._frame), self._frame,
                                 reason, lift_off, wheel_at_risk, *values, forecast)


class WheelLoadsPacker:
    """Serialized ``railload_msgs/WheelLoads`` of one ``frame_id``."""

    def __init__(self, frame_id: str):
        self.frame_id = frame_id
        self._frame = _frame(frame_id)
        gap = pad(12 + len(self._frame) + 1, 8)
        self._struct = struct.Struct(f'<4siII{len(self._frame)}s?{gap}x{WHEEL_DOUBLES}d')

    def pack(self, sec: int, nanosec: int, known: bool, values: Sequence[float]) -> bytes:
        """The serialized message; ``values`` the :data:`WHEEL_DOUBLES` doubles in order."""
        return self._struct.pack(CDR_LE_HEADER, sec, nanosec, len(self._frame), self._frame,
                                 known, *values)
