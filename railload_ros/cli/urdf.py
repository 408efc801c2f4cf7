# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload urdf``: the machine's URDF from the parameter file, for robot_state_publisher.

Prints the URDF (railload_ros/urdf.py) on stdout, or writes it to ``--out``.  With the
suite's ``joint_states`` (swing_joint, boom_joint, stick_joint, bucket_joint),
robot_state_publisher then gives RViz the frames track_center, wheel_a..wheel_d, the
members and cutting_edge: each with ``--frame-prefix`` in front (robot_state_publisher
then without a frame_prefix of its own), under ``--parent-frame`` if given.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from railload_ros.cli.options import add_params, write_output
from railload_ros.core.params import default_params_path, load_params
from railload_ros.urdf import urdf_from_params

EXAMPLES = """\
examples:
  railload urdf > excavator.urdf
  railload urdf --params config/excavator_17t.yaml --out /tmp/excavator.urdf
  railload urdf --frame-prefix excavator_7/ --parent-frame excavator_7/base_link
  ros2 run robot_state_publisher robot_state_publisher \\
      --ros-args -p robot_description:="$(railload urdf)"
  ros2 launch railload_ros railload.launch.py robot_state_publisher:=true
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``railload urdf``."""
    add_params(parser)
    parser.add_argument("--out", metavar="FILE",
                        help="write the URDF to FILE instead of stdout")
    parser.add_argument("--frame-prefix", default="", metavar="PREFIX",
                        help="put in front of every link name, e.g. excavator_7/ (as the "
                             "nodes' frame_prefix; default: none)")
    parser.add_argument("--parent-frame", default="", metavar="FRAME",
                        help="hang <prefix>track_center under FRAME (taken as given), e.g. "
                             "base_link (REP-105) or a link of another robot description")
    parser.add_argument("--mount-xyz", nargs=3, type=float, default=(0.0, 0.0, 0.0),
                        metavar=("X", "Y", "Z"),
                        help="position of track_center in the parent frame [m] (default 0)")
    parser.add_argument("--mount-rpy", nargs=3, type=float, default=(0.0, 0.0, 0.0),
                        metavar=("R", "P", "Y"),
                        help="its roll, pitch, yaw in the parent frame [rad] (default 0)")


def run(args: argparse.Namespace) -> int:
    """Generate the URDF; a bad parameter file raises ParameterError (one line, exit 2)."""
    source = Path(args.params) if args.params else default_params_path()
    text = urdf_from_params(load_params(source), source=source.name,
                            frame_prefix=args.frame_prefix, parent_frame=args.parent_frame,
                            mount_xyz=args.mount_xyz, mount_rpy=args.mount_rpy)
    return write_output(text, args.out, "urdf")
