# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Reading and writing rosbag2 recordings with rosbags (the bytes of the messages are
read and written by :mod:`railload_ros.cdr`)."""
