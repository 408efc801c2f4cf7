# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``alarm/state`` and ``wheel/loads``: the numbers behind the lift-off alarm and the four
wheel loads, one stamped message each a sample (railload_msgs/AlarmState, WheelLoads).

Both go out as bytes (:mod:`railload_ros.cdr.own_messages`: a quarter of the cost of
rclpy's message conversion), stamped with the input sample's stamp, in the frame
``<frame_prefix>track_center``.  The field meanings are the .msg files' (railload_msgs/msg);
:data:`STATE_NAMES` is one AlarmState as a flat row, the order in which
:func:`state_values` gives the values and :func:`state_rows` reads them back (tests,
tables).  NaN wherever the load is unknown.
"""

from __future__ import annotations

import math
from typing import Iterable

import numpy as np
from railload_msgs.msg import AlarmState, WheelLoads
from rclpy.node import Node

from railload_ros.cdr.own_messages import AlarmStatePacker, WHEEL_DOUBLES, WheelLoadsPacker
from railload_ros.core.alarm import Reason
from railload_ros.core.names import WHEELS
from railload_ros.core.params import MachineParams
from railload_ros.core.risk import Forecast, utilisation, wheel_at_risk
from railload_ros.nodes.qos import output_qos

STATE_TOPIC = "alarm/state"
WHEEL_LOADS_TOPIC = "wheel/loads"
STATE_NAMES: tuple[str, ...] = (
    "reason", "wheel_at_risk", "min_q", "stability_margin", "utilisation",
    *(f"utilisation_{wheel}" for wheel in WHEELS), "time_to_lift_off", "lift_off",
    "lift_off_forecast")
#: Index of each name in a row.
INDEX = {name: k for k, name in enumerate(STATE_NAMES)}
#: The wheel loads of a sample whose load is unknown.
UNKNOWN_WHEEL_VALUES = (math.nan,) * WHEEL_DOUBLES


def state_values(params: MachineParams, reason: Reason, q, margin: float,
                 forecast: Forecast, raised: bool) -> list[float]:
    """One sample's AlarmState as a row in :data:`STATE_NAMES` order (q NaN if unknown)."""
    shares = utilisation(params, q)
    at_risk = wheel_at_risk(q)
    known = at_risk >= 0
    return [float(reason), float(at_risk), q[at_risk] if known else math.nan,
            float(margin) if known else math.nan,
            max(shares) if known else math.nan, *shares,
            forecast.time_to_lift_off, 1.0 if raised else 0.0, 1.0 if forecast.warn else 0.0]


def state_rows(messages: Iterable[object]) -> np.ndarray:
    """AlarmState messages (rclpy's or rosbags') as rows in :data:`STATE_NAMES` order."""
    rows = [[float(m.reason), float(m.wheel_at_risk), m.min_q, m.stability_margin,
             m.utilisation, *(float(u) for u in m.wheel_utilisation), m.time_to_lift_off,
             float(bool(m.lift_off)), float(bool(m.lift_off_forecast))] for m in messages]
    return np.array(rows, dtype=np.float64).reshape(-1, len(STATE_NAMES))


def state_message(values: dict[str, float]) -> AlarmState:
    """An AlarmState from a row as a mapping (names of :data:`STATE_NAMES`; a name left
    out is 0): the inverse of :func:`state_rows`, for tests and tools (no stamp set)."""
    row = {name: float(values.get(name, 0.0)) for name in STATE_NAMES}
    msg = AlarmState()
    msg.reason = int(row["reason"])
    msg.lift_off = row["lift_off"] != 0.0
    msg.wheel_at_risk = int(row["wheel_at_risk"])
    msg.min_q = row["min_q"]
    msg.stability_margin = row["stability_margin"]
    msg.utilisation = row["utilisation"]
    msg.wheel_utilisation = [row[f"utilisation_{wheel}"] for wheel in WHEELS]
    msg.time_to_lift_off = row["time_to_lift_off"]
    msg.lift_off_forecast = row["lift_off_forecast"] != 0.0
    return msg


def wheel_values(wheels) -> list[float]:
    """WheelLoads' doubles of a known sample (a core.stages.WheelResult), in .msg order."""
    values: list[float] = []
    for forces in (wheels.force, wheels.static_force):
        for force in forces:
            values.extend(float(f) for f in force)
    for column in (wheels.q, wheels.y_over_q, wheels.unloading):
        values.extend(float(v) for v in column)
    values.append(float(wheels.margin))
    return values


class AlarmStatePublisher:
    """Publishes ``alarm/state`` (reliable, like the other outputs) in ``frame_id``."""

    def __init__(self, node: Node, frame_id: str):
        self.publisher = node.create_publisher(AlarmState, STATE_TOPIC, output_qos())
        self._packer = AlarmStatePacker(frame_id)
        self._lift_off = INDEX["lift_off"]

    def publish(self, stamp, values: list[float]) -> None:
        """Send ``values`` (:func:`state_values`) with the sample's ``stamp``."""
        self.publisher.publish(self._packer.pack(
            stamp.sec, stamp.nanosec, int(values[0]), values[self._lift_off] == 1.0,
            int(values[1]), values[2:self._lift_off], values[self._lift_off + 1] == 1.0))


class WheelLoadsPublisher:
    """Publishes ``wheel/loads`` (reliable) in ``frame_id``."""

    def __init__(self, node: Node, frame_id: str):
        self.publisher = node.create_publisher(WheelLoads, WHEEL_LOADS_TOPIC, output_qos())
        self._packer = WheelLoadsPacker(frame_id)

    def publish(self, sec: int, nanosec: int, wheels) -> None:
        """Send the sample's wheel loads (``wheels`` None while the load is unknown)."""
        if wheels is None:
            self.publisher.publish(self._packer.pack(sec, nanosec, False,
                                                     UNKNOWN_WHEEL_VALUES))
        else:
            self.publisher.publish(self._packer.pack(sec, nanosec, True,
                                                     wheel_values(wheels)))
