# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Command-line options that several ``railload`` subcommands share, written once."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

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


def write_output(text: str, out: str | None, command: str) -> int:
    """``text`` to the file ``out``, or to stdout (None); the exit code.  A file that
    cannot be written is one line on stderr and exit 2 (not a CommandError: under
    ``python -m railload_ros.cli.main`` the dispatcher's CommandError is another class);
    a closed stdout (``railload urdf | head``) is no error."""
    if out:
        try:
            Path(out).write_text(text, encoding="utf-8")
        except OSError as error:
            print(f"railload {command}: error: cannot write '{out}': {error.strerror}",
                  file=sys.stderr)
            return 2
        return 0
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except BrokenPipeError:
        sys.stderr.close()
    return 0
