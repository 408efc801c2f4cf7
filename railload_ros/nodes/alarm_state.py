# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``alarm/state``: the numbers behind the lift-off alarm, one stamped message a sample.

A ``sensor_msgs/JointState`` used as a stamped, named vector: ``header.stamp`` is the
input sample's stamp, ``name`` the fixed list :data:`STATE_NAMES`, ``position`` their
values (``velocity`` and ``effort`` empty).  Why this message and not one of its own,
and how a plot or a bag reads it: docs/permit.md.

    reason            core.alarm.Reason: 0 clear, 1 recovering, 2 lift-off, 3 tipping,
                      4 load unknown, 5 no input (watchdog)
    wheel_at_risk     0..3 = A..D, the least loaded wheel; -1 while unknown
    min_q             its vertical load Q [N]
    stability_margin  centre of pressure to the edge of the support rectangle [m]
    utilisation       share of the unloading limit in use by the most unloaded wheel
                      [-] (core.risk: 0 at rest or heavier, 1 at the alarm limit)
    utilisation_a..d  the same per wheel
    time_to_lift_off  forecast [s]: +inf beyond alarm.forecast_horizon, NaN unknown
    lift_off          the alarm after the sample (1 raised, 0 clear)

NaN wherever the load is unknown.
"""

from __future__ import annotations

import math

from rclpy.node import Node
from sensor_msgs.msg import JointState

from railload_ros.cdr.single import JointStatePacker
from railload_ros.core.alarm import Reason
from railload_ros.core.names import TRACK_FRAME, WHEELS
from railload_ros.core.params import MachineParams
from railload_ros.core.risk import Forecast, utilisation, wheel_at_risk
from railload_ros.nodes.qos import output_qos

STATE_TOPIC = "alarm/state"
STATE_NAMES: tuple[str, ...] = (
    "reason", "wheel_at_risk", "min_q", "stability_margin", "utilisation",
    *(f"utilisation_{wheel}" for wheel in WHEELS), "time_to_lift_off", "lift_off")
#: Index of each name in ``position``.
INDEX = {name: k for k, name in enumerate(STATE_NAMES)}


def state_values(params: MachineParams, reason: Reason, q, margin: float,
                 forecast: Forecast, raised: bool) -> list[float]:
    """``position`` of one sample, in :data:`STATE_NAMES` order (q NaN while unknown)."""
    shares = utilisation(params, q)
    at_risk = wheel_at_risk(q)
    known = at_risk >= 0
    return [float(reason), float(at_risk), q[at_risk] if known else math.nan,
            float(margin) if known else math.nan,
            max(shares) if known else math.nan, *shares,
            forecast.time_to_lift_off, 1.0 if raised else 0.0]


class AlarmStatePublisher:
    """Publishes ``alarm/state`` (reliable, like the other outputs), packed as bytes
    (cdr.single: a quarter of the cost of rclpy's message conversion)."""

    def __init__(self, node: Node):
        self.publisher = node.create_publisher(JointState, STATE_TOPIC, output_qos())
        self._packer = JointStatePacker(STATE_NAMES, position_only=True)

    def publish(self, stamp, values: list[float]) -> None:
        """Send ``values`` (:func:`state_values`) with the sample's ``stamp``."""
        self.publisher.publish(self._packer.pack(stamp.sec, stamp.nanosec, TRACK_FRAME,
                                                 values, (), ()))
