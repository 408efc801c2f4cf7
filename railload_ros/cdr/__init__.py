# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The CDR wire format of the suite's messages, read and written in one place.

CDR rules used (XCDR1 plain CDR, as written by ROS 2 and rosbags): a payload starts with a
4-byte encapsulation header (``00 01 00 00`` for little endian) that does not count for
alignment; every primitive is aligned to its own size relative to the byte after the
header; a string is a ``uint32`` length (including the terminating NUL) and the bytes; a
sequence is a ``uint32`` count, then the elements, aligned to the element size only when
the count is not zero.  Every message here begins with a ``std_msgs/Header``, so its
stamp (``int32`` sec, ``uint32`` nanosec) lies right after the encapsulation header.

- :mod:`.layout`: the primitives (header, stamp, alignment) and the byte layout of one
  payload (offsets of its float64 fields).
- :mod:`.single`: one message at a time with ``struct``, for the nodes (packers and
  parsers of plain little-endian payloads).
- :mod:`.columns` and :mod:`.encode`: many messages at once with numpy, for bags.
- :mod:`.typestore`: rosbags' Jazzy typestore, time conversion and the message builders
  (the reference the bulk codecs are checked against; bagio builds on it, never the
  other way round).

Pure: no ROS import (the nodes keep rclpy's deserialization for payloads read here as
"not mine", :mod:`railload_ros.nodes.wire`).
"""
