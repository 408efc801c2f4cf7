# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload accuracy``: how wrong the monitor is on a machine that is not its file.

For the paper's task, the monitor's chain (nominal config/excavator_17t.yaml) against
the ground truth of the synthesizer's own model of the machine (railload_ros/synth/
truth, Pinocchio): the nominal machine without friction (what every earlier figure
measured: noise and filtering only), the as-built machine of
config/excavator_17t_as_built.yaml with every effect, its parameters alone, and each
effect alone.  Prints two Markdown tables (docs/accuracy.md explains them).
"""

from __future__ import annotations

import argparse
import time

EXAMPLES = """\
examples:
  railload accuracy
      the tables of docs/accuracy.md (live causal filter, seed 0, 100 Hz)
  railload accuracy --offline --seed 3
      the offline filter of 'railload analyze', other sensor noise
  railload accuracy --as-built my_machine_as_built.yaml
      another truth machine (a parameter file with a truth: block)"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``railload accuracy``."""
    parser.add_argument("--as-built", default=None, metavar="FILE",
                        help="the truth machine (default: config/excavator_17t_as_built.yaml)")
    parser.add_argument("--seed", type=int, default=0, metavar="S",
                        help="seed of the sensor noise, jitter and delays (default: 0)")
    parser.add_argument("--offline", action="store_true",
                        help="the offline (centred) rate filter instead of the live one")


def run(args: argparse.Namespace) -> int:
    """Evaluate every case and print the tables."""
    from railload_ros.calibration.accuracy_table import accuracy_table
    from railload_ros.synth import SynthesisError

    from railload_ros.cli.main import CommandError

    began = time.monotonic()
    try:
        rows, text = accuracy_table(args.as_built, seed=args.seed, causal=not args.offline)
    except SynthesisError as error:
        raise CommandError(str(error)) from None
    print(text)
    print(f"\nrailload accuracy: {len(rows)} truth machines, the paper's task at 100 Hz, "
          f"seed {args.seed}, {'offline' if args.offline else 'live causal'} filter, "
          f"in {time.monotonic() - began:.0f} s")
    return 0
