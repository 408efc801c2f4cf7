# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Thin rclpy nodes around the core chain, one node per module."""
