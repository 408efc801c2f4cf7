# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Wheel-rail loads of a rail-mounted excavator from its stroke and pressure sensors."""
