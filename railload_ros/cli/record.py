# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload record``: record the suite's inputs and outputs to a rosbag2 bag.

The messages are recorded as received (raw CDR bytes), stamped with their receive time.
Stop with Ctrl-C or SIGTERM (or ``--duration``): the bag is closed and readable, with
every message received up to the stop.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

EXAMPLES = """\
examples:
  railload record out/cycle                      # inputs and outputs, MCAP, until Ctrl-C
  railload record out/cycle --duration 60 --storage sqlite3
  railload record out/ex7 --namespace /excavator_7
  railload record out/alarm --topics lift_off /diagnostics wheel/a/load
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``railload record``."""
    parser.add_argument("out", help="rosbag2 folder to create (must not exist)")
    parser.add_argument("--topics", nargs="+", metavar="TOPIC",
                        help="topics to record (relative names resolve in the namespace); "
                             "default: strokes, pressure/*, joint_states, load/*, "
                             "digging_force, wheel/*/load, wheel/*/static_load, "
                             "wheel/loads, payload, lift_off, alarm/state, motion_permit, "
                             "/diagnostics, /rosout (the alarm events)")
    parser.add_argument("--duration", type=float, metavar="S",
                        help="stop after S seconds (default: until Ctrl-C / SIGTERM)")
    parser.add_argument("--storage", choices=("mcap", "sqlite3"), default="mcap",
                        help="storage plugin of the bag (default: mcap)")
    parser.add_argument("--namespace", default="", metavar="NS",
                        help="namespace of the machine's topics, e.g. /excavator_7")


def run(args: argparse.Namespace) -> int:
    """Record until stopped; 0 on a clean stop."""
    from railload_ros.cli.main import CommandError

    if Path(args.out).exists():
        raise CommandError(f"'{args.out}' exists already, not overwriting")
    if args.duration is not None and not args.duration > 0:
        raise CommandError(f"--duration must be > 0, got {args.duration}")
    from railload_ros.nodes.record import RecorderNode, run_recorder

    def factory() -> RecorderNode:
        return RecorderNode(args.out, args.topics, storage=args.storage,
                            duration=args.duration, namespace=args.namespace or None)

    return run_recorder(factory)


def main(args: list[str] | None = None) -> int:
    """``railload record`` as a plain entry point: ``python -m railload_ros.cli.record``."""
    from railload_ros.cli.main import main as railload_main
    return railload_main(["record", *(sys.argv[1:] if args is None else args)])


if __name__ == "__main__":
    sys.exit(main())
