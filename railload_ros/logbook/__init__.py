# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The machine's logbook: a durable, append-only, hash-chained record of what the suite
saw (alarms, permit changes, faults, the parameter file, payload), and the live weighing
totals.  Pure Python and the standard library's sqlite3; no ROS import."""
