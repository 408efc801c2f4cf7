# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload rviz``: the RViz 2 config of one machine (rviz/railload.rviz, its frame prefix).

Prints the config (railload_ros/rviz_config.py) on stdout, or writes it to ``--out``; the
fixed frame is ``<--frame-prefix>track_center``, as the nodes' and the URDF's frames.
"""

from __future__ import annotations

import argparse

from railload_ros.cli.options import write_output
from railload_ros.rviz_config import bundled_rviz_path, rviz_config

EXAMPLES = """\
examples:
  railload rviz --frame-prefix excavator_7/ --out /tmp/excavator_7.rviz
  rviz2 -d /tmp/excavator_7.rviz --ros-args -r __ns:=/excavator_7
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``railload rviz``."""
    parser.add_argument("--frame-prefix", default="", metavar="PREFIX",
                        help="the machine's frame_prefix, e.g. excavator_7/ (default: none)")
    parser.add_argument("--out", metavar="FILE",
                        help="write the config to FILE instead of stdout")


def run(args: argparse.Namespace) -> int:
    """Write the config; a bad prefix raises ParameterError (one line, exit 2)."""
    text = rviz_config(bundled_rviz_path().read_text(encoding="utf-8"), args.frame_prefix)
    return write_output(text, args.out, "rviz")
