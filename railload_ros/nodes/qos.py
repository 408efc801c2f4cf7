# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The QoS profiles of the suite's topics, and their queue depths.

Sensor inputs: ``qos_profile_sensor_data`` (best effort, volatile) with a deeper queue
(:data:`SENSOR_DEPTH`); outputs and internal topics: reliable, volatile, keep last
:data:`OUTPUT_DEPTH`; ``lift_off``: reliable, transient local, keep last 1.  Why the
depths are what they are: docs/design.md#runtime-dds-and-memory.
"""

from __future__ import annotations

from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)

#: Keep-last depth of the sensor subscriptions: 0.5 s of samples at 1 kHz, so that a
#: stall of the node's process (a busy two-core machine stalls one for tens of ms) or a
#: burst of a replay catching up does not overflow the best-effort reader's queue.  The
#: subscriptions allocate a payload only while it is queued (``runtime.FASTDDS_PROFILE``),
#: so the depth costs memory only when it is used.
SENSOR_DEPTH = 500
#: Keep-last depth of the reliable outputs and internal topics: 1 s of samples at 1 kHz
#: (a reader that lags by more than the writer's history loses the samples between).
OUTPUT_DEPTH = 1000


def sensor_qos(depth: int = SENSOR_DEPTH) -> QoSProfile:
    """``qos_profile_sensor_data`` (best effort, volatile) with a keep-last ``depth``."""
    profile = QoSProfile(depth=depth)
    profile.history = qos_profile_sensor_data.history
    profile.reliability = qos_profile_sensor_data.reliability
    profile.durability = qos_profile_sensor_data.durability
    return profile


def output_qos(depth: int = OUTPUT_DEPTH) -> QoSProfile:
    """Outputs and the internal topics: reliable, volatile, keep last ``depth``."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def latched_qos() -> QoSProfile:
    """``lift_off``: reliable, transient local (latched), keep last 1."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)
