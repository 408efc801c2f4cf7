"""The one place where a reader of ``alarm/state`` decodes it (logbook_node,
cab_display_node): should the message change type, only this module changes.

Today ``alarm/state`` is a sensor_msgs/JointState used as a named vector
(nodes.alarm_state): ``name`` the fixed STATE_NAMES, ``position`` their values.
"""

from __future__ import annotations

import math

from sensor_msgs.msg import JointState

from railload_ros.nodes.alarm_state import STATE_NAMES, STATE_TOPIC
from railload_ros.nodes.messages import stamp_seconds

#: The message type to subscribe ``alarm/state`` with, and its topic.
STATE_TYPE = JointState
TOPIC = STATE_TOPIC


def read_alarm_state(msg: JointState) -> tuple[float, dict[str, float]]:
    """``(stamp [s], {name: value})`` of one alarm/state message; a name the message
    lacks is NaN (unknown), so that a reader never takes a missing value for safe."""
    values = dict(zip(msg.name, msg.position))
    return stamp_seconds(msg.header.stamp), {
        name: float(values.get(name, math.nan)) for name in STATE_NAMES}
