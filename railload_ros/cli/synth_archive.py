# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload synth-archive``: a test archive of N machines x M shifts of synthesized bags."""

from __future__ import annotations

import argparse
import sys
import time

from railload_ros.cli.main import CommandError
from railload_ros.cli.options import add_params, add_sensor_rate

EXAMPLES = """\
examples:
  railload synth-archive --machines 8 --shifts 5 --out /tmp/archive
      40 bags of one 25 s cycle at 100 Hz each, scenarios and seeds drawn from seed 0
  railload synth-archive --machines 2 --shifts 3 --cycles 4 --seed 7 --out /tmp/small
  railload analyze /tmp/archive --out /tmp/archive_results

Layout: <out>/machine_<m>/shift_<s> (topics under /excavator_<m>/), and <out>/manifest.csv
(machine, shift, bag, scenario, seed)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``railload synth-archive``."""
    from railload_ros.synth import SCENARIOS

    parser.add_argument("--out", required=True, metavar="DIR",
                        help="folder of the archive (must not exist or be empty)")
    parser.add_argument("--machines", type=int, required=True, metavar="N")
    parser.add_argument("--shifts", type=int, required=True, metavar="M",
                        help="bags per machine")
    parser.add_argument("--cycles", type=int, default=1, metavar="K",
                        help="25 s work cycles per bag (default: 1)")
    add_sensor_rate(parser)
    parser.add_argument("--seed", type=int, default=0, metavar="S",
                        help="seed of the scenario and seed draws (default: 0)")
    parser.add_argument("--scenarios", nargs="+", choices=sorted(SCENARIOS), default=None,
                        help="scenarios to draw from (default: all)")
    parser.add_argument("--storage", default="mcap", choices=("mcap", "sqlite3"))
    add_params(parser, what="machine parameter file")


def run(args: argparse.Namespace) -> int:
    """Write the archive; one line per bag on stderr, a summary line on stdout."""
    from railload_ros.fleet import write_archive
    from railload_ros.synth import SynthesisError

    began = time.monotonic()

    def report(item) -> None:
        print(f"railload synth-archive: {item.path} ({item.scenario}, seed {item.seed})",
              file=sys.stderr, flush=True)

    try:
        plan = write_archive(args.out, args.machines, args.shifts, cycles=args.cycles,
                             rate=args.rate, seed=args.seed, storage=args.storage,
                             scenarios=tuple(args.scenarios) if args.scenarios else None,
                             params_path=args.params, progress=report)
    except (FileExistsError, ValueError, SynthesisError) as error:
        raise CommandError(str(error)) from None
    print(f"railload synth-archive: wrote {len(plan)} bags ({args.machines} machines x "
          f"{args.shifts} shifts) into {args.out} in {time.monotonic() - began:.1f} s")
    return 0
