# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload urdf``: the machine's URDF from the parameter file, for robot_state_publisher.

Prints the URDF (railload_ros/urdf.py) on stdout, or writes it to ``--out``.  With the
suite's ``joint_states`` (swing_joint, boom_joint, stick_joint, bucket_joint),
robot_state_publisher then gives RViz the frames track_center, wheel_a..wheel_d, the
members and cutting_edge.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from railload_ros.cli.options import add_params
from railload_ros.core.params import default_params_path, load_params
from railload_ros.urdf import urdf_from_params

EXAMPLES = """\
examples:
  railload urdf > excavator.urdf
  railload urdf --params config/excavator_17t.yaml --out /tmp/excavator.urdf
  ros2 run robot_state_publisher robot_state_publisher \\
      --ros-args -p robot_description:="$(railload urdf)"
  ros2 launch railload_ros railload.launch.py robot_state_publisher:=true
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``railload urdf``."""
    add_params(parser)
    parser.add_argument("--out", metavar="FILE",
                        help="write the URDF to FILE instead of stdout")


def run(args: argparse.Namespace) -> int:
    """Generate the URDF; a bad parameter file raises ParameterError (one line, exit 2)."""
    source = Path(args.params) if args.params else default_params_path()
    text = urdf_from_params(load_params(source), source=source.name)
    if args.out:
        try:
            Path(args.out).write_text(text, encoding="utf-8")
        except OSError as error:
            # Reported here, not raised as CommandError: under `python -m
            # railload_ros.cli.main` the dispatcher's CommandError is another class.
            print(f"railload urdf: error: cannot write '{args.out}': {error.strerror}",
                  file=sys.stderr)
            return 2
        return 0
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except BrokenPipeError:  # e.g. `railload urdf | head`
        sys.stderr.close()
    return 0
