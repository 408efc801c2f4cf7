# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Command-line options that several ``railload`` subcommands share, written once."""

from __future__ import annotations

import argparse

#: What ``--params`` defaults to, as the help shows it.
BUNDLED_PARAMS = "config/excavator_17t.yaml"


def add_params(parser: argparse.ArgumentParser | argparse._ArgumentGroup, *,
               what: str = "parameter file") -> None:
    """``--params FILE``: the machine's parameter file (None: the bundled one)."""
    parser.add_argument("--params", default=None, metavar="FILE",
                        help=f"{what} (default: {BUNDLED_PARAMS})")


def add_namespace(parser: argparse.ArgumentParser) -> None:
    """``--namespace NS`` of a recording's topics (None: where ``strokes`` is)."""
    parser.add_argument("--namespace", metavar="NS", default=None,
                        help="namespace of the machine's topics (default: where strokes is)")


def add_sensor_rate(parser: argparse.ArgumentParser) -> None:
    """``--rate HZ`` of synthesized sensors."""
    parser.add_argument("--rate", type=float, default=100.0, metavar="HZ",
                        help="sampling rate of every sensor (default: 100 Hz)")
