# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload bench`` (``make bench``): the suite measured against its speed limits.

Prints one line per figure, ``name: value unit    # note``, each measured in this run
by :mod:`railload_ros.bench` (the table of figures: :mod:`railload_ros.bench.figures`).
"""

from __future__ import annotations

import argparse

from railload_ros.bench.figures import GROUPS, machine, measure
from railload_ros.cli.options import add_params
from railload_ros.core.params import load_params

EXAMPLES = """examples:
  railload bench                    # every figure (a few minutes)
  railload bench --only core        # the core figures only (seconds)
  railload bench --samples 200000   # a smaller batch for a quick look
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``railload bench``."""
    parser.add_argument("--only", choices=GROUPS, default=None,
                        help="measure one group of figures")
    parser.add_argument("--samples", type=int, default=1_000_000,
                        help="samples of the batch throughput run (default 1,000,000)")
    add_params(parser)


def _line(name: str, value: float, unit: str, note: str = "") -> None:
    text = f"{value:,.3f}" if abs(value) < 100 else f"{value:,.0f}"
    print(f"{name}: {text} {unit}".rstrip() + (f"    # {note}" if note else ""), flush=True)


def run(args: argparse.Namespace) -> int:
    """Measure and print."""
    params = load_params(args.params)
    print(f"# railload bench on {machine()}", flush=True)
    for group in GROUPS:
        if args.only in (None, group):
            for name, value, unit, note in measure(group, params, samples=args.samples):
                _line(name, value, unit, note)
    return 0
