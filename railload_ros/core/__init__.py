# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Pure numpy/Python load model (no rclpy): kinematics, dynamics, wheel loads, alarm."""
