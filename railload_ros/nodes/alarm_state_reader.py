# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The one place where a reader of ``alarm/state`` decodes it (logbook_node,
cab_display_node): should the message change type, only this module changes.

``alarm/state`` is a railload_msgs/AlarmState (nodes.alarm_state); its readers take it
as a row by the names of :data:`railload_ros.nodes.alarm_state.STATE_NAMES`.
"""

from __future__ import annotations

from railload_msgs.msg import AlarmState

from railload_ros.nodes.alarm_state import STATE_NAMES, STATE_TOPIC, state_rows
from railload_ros.nodes.messages import stamp_seconds

#: The message type to subscribe ``alarm/state`` with, and its topic.
STATE_TYPE = AlarmState
TOPIC = STATE_TOPIC


def read_alarm_state(msg: AlarmState) -> tuple[float, dict[str, float]]:
    """``(stamp [s], {name: value})`` of one alarm/state message (NaN where the load is
    unknown, as the message carries it)."""
    row = state_rows([msg])[0]
    return stamp_seconds(msg.header.stamp), {
        name: float(value) for name, value in zip(STATE_NAMES, row)}
