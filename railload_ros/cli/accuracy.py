# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload accuracy``: how wrong the monitor is on a machine that is not its file.

The monitor's chain (nominal config/excavator_17t.yaml, or a calibrated file) against
the ground truth of the synthesizer's own model of the machine (railload_ros/synth/
truth, Pinocchio), in four parts: ``machines`` (the nominal machine without any effect,
what every earlier figure measured: noise and filtering only; the as-built machine of
config/excavator_17t_as_built.yaml with every effect, with the nominal and the
calibrated file; its parameters alone), ``effects`` (each effect alone on the nominal
machine), ``scenarios`` (each task on the nominal machine) and ``harsher`` (the
machine of config/excavator_17t_as_built_harsher.yaml with the nominal file and with
the file calibrated on recordings of it, synthesized in-process).  Prints two Markdown
tables (docs/accuracy.md explains them).
"""

from __future__ import annotations

import argparse
import time

EXAMPLES = """\
examples:
  railload accuracy
      the tables of docs/accuracy.md (live causal filter, seed 0, 100 Hz; ~2 min)
  railload accuracy --parts harsher --harsher-scenarios paper,hook_lift
      only the harsher machine, on two tasks (nominal and calibrated file)
  railload accuracy --parts scenarios --scenarios right_rail
      one task on the nominal machine
  railload accuracy --offline --seed 3
      the offline filter of 'railload analyze', other sensor noise
  railload accuracy --as-built my_machine_as_built.yaml
      another truth machine (a parameter file with a truth: block)"""


def _names(text: str) -> tuple[str, ...]:
    return tuple(name.strip() for name in text.split(",") if name.strip())


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``railload accuracy``."""
    from railload_ros.calibration.accuracy_table import (HARSHER_SCENARIOS, PARTS,
                                                         TABLE_SCENARIOS)
    parser.add_argument("--as-built", default=None, metavar="FILE",
                        help="the truth machine (default: config/excavator_17t_as_built.yaml)")
    parser.add_argument("--harsher", default=None, metavar="FILE",
                        help="the machine with every effect (default: "
                             "config/excavator_17t_as_built_harsher.yaml)")
    parser.add_argument("--parts", type=_names, default=PARTS, metavar="LIST",
                        help=f"comma-separated parts of the table (default: {','.join(PARTS)})")
    parser.add_argument("--scenarios", type=_names, default=TABLE_SCENARIOS, metavar="LIST",
                        help="tasks of the scenario rows (default: "
                             f"{','.join(TABLE_SCENARIOS)})")
    parser.add_argument("--harsher-scenarios", type=_names, default=HARSHER_SCENARIOS,
                        metavar="LIST", help="tasks of the harsher machine's rows (default: "
                        f"{','.join(HARSHER_SCENARIOS)})")
    parser.add_argument("--seed", type=int, default=0, metavar="S",
                        help="seed of the sensor noise, jitter and delays (default: 0)")
    parser.add_argument("--offline", action="store_true",
                        help="the offline (centred) rate filter instead of the live one")


def run(args: argparse.Namespace) -> int:
    """Evaluate every case and print the tables."""
    from railload_ros.calibration.accuracy_table import accuracy_table
    from railload_ros.calibration.recordings import CalibrationError
    from railload_ros.core.params import ParameterError
    from railload_ros.synth import SynthesisError

    from railload_ros.cli.main import CommandError

    began = time.monotonic()
    try:
        rows, text = accuracy_table(args.as_built, seed=args.seed, causal=not args.offline,
                                    parts=args.parts, scenarios=args.scenarios,
                                    harsher=args.harsher,
                                    harsher_scenarios=args.harsher_scenarios)
    except (SynthesisError, CalibrationError, ParameterError, ValueError) as error:
        raise CommandError(str(error)) from None
    print(text)
    print(f"\nrailload accuracy: {len(rows)} rows ({', '.join(args.parts)}) at 100 Hz, "
          f"seed {args.seed}, {'offline' if args.offline else 'live causal'} filter, "
          f"in {time.monotonic() - began:.0f} s")
    return 0
