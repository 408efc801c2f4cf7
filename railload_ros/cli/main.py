# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The ``railload`` command: offline analysis, figures, synthesis, monitor and tools.

Each subcommand lives in its own module ``railload_ros.cli.<name>`` with
``add_arguments(parser)`` and ``run(args) -> int``; this file only dispatches and turns
every expected failure into one line on stderr and a non-zero exit code.
"""

from __future__ import annotations

import argparse
import importlib
import sys

#: name -> (module, one-line help).  The module is imported only when its command runs.
COMMANDS: dict[str, tuple[str, str]] = {
    "analyze": ("railload_ros.cli.analyze", "summarize a recorded cycle (and write a CSV)"),
    "plot": ("railload_ros.cli.plot", "write the paper's figures 6-9 of a recorded cycle"),
    "synth": ("railload_ros.cli.synth", "synthesize a bag of the paper's manipulation task"),
    "synth-archive": ("railload_ros.cli.synth_archive", "write a test archive: N machines x "
                      "M shifts of synthesized bags"),
    "monitor": ("railload_ros.cli.monitor", "run the whole suite in one process with a "
                "terminal view"),
    "record": ("railload_ros.cli.record", "record the suite's topics to a bag"),
    "logbook": ("railload_ros.cli.logbook", "list, filter, export (CSV) and verify a "
                "machine's logbook"),
    "urdf": ("railload_ros.cli.urdf", "print a URDF of the machine from the parameter file"),
    "rviz": ("railload_ros.cli.rviz", "print the RViz config of a machine (its frame prefix)"),
    "demo": ("railload_ros.cli.demo", "the demo: replay the paper cycle, then the figures"),
    "calibrate": ("railload_ros.cli.calibrate", "fit the parameter file to the machine from "
                  "free-air recordings and a weighbridge"),
    "bench": ("railload_ros.cli.bench", "measure the suite against its speed limits"),
    "accuracy": ("railload_ros.cli.accuracy", "how wrong the monitor is on a real (as-built) "
                 "machine: the accuracy table"),
}


class CommandError(Exception):
    """A failure to report in one line (bad input, missing file, ...)."""


def _expected_errors() -> tuple[type[BaseException], ...]:
    from railload_ros.core.kinematics import KinematicsError
    from railload_ros.core.params import ParameterError
    errors: list[type[BaseException]] = [CommandError, ParameterError, KinematicsError,
                                         FileNotFoundError, NotADirectoryError,
                                         PermissionError]
    try:
        from railload_ros.bagio.errors import BagError
        errors.append(BagError)
    except ImportError:  # pragma: no cover - bagio always ships with the package
        pass
    return tuple(errors)


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser with every subcommand; only the options of the subcommand that
    ``argv`` (the arguments after ``railload``; None: none) names are loaded."""
    parser = argparse.ArgumentParser(
        prog="railload", description=__doc__.splitlines()[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Run 'railload <command> --help' for a command's options and examples.")
    sub = parser.add_subparsers(dest="command", metavar="<command>")
    sub.required = True
    for name, (module_name, help_text) in COMMANDS.items():
        module = importlib.import_module(module_name) if argv and argv[0] == name else None
        epilog = getattr(module, "EXAMPLES", None) if module else None
        command = sub.add_parser(name, help=help_text, description=help_text, epilog=epilog,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
        if module is not None:
            module.add_arguments(command)
    return parser


#: Packages that rosdep cannot or need not install for the nodes, the commands that need
#: them, and how a user gets them (docs/install.md).
OPTIONAL_PACKAGES = {
    "pinocchio": "the simulator's Pinocchio: apt install ros-jazzy-pinocchio, or pip install pin",
    "dask": "the fleet extra: python3 -m pip install dask distributed pyarrow",
    "distributed": "the fleet extra: python3 -m pip install dask distributed pyarrow",
    "pyarrow": "the fleet extra: python3 -m pip install dask distributed pyarrow",
}


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``railload`` console script: ``argv`` are the arguments after
    ``railload`` (None: ``sys.argv[1:]``, which is left as it is)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    command = argv[0] if argv else "railload"
    try:
        parser = build_parser(argv)
        args = parser.parse_args(argv)
        command = args.command
        module = importlib.import_module(COMMANDS[args.command][0])
        return int(module.run(args) or 0)
    except KeyboardInterrupt:
        return 130
    except ModuleNotFoundError as error:
        top = (error.name or "").split(".")[0]
        if top not in OPTIONAL_PACKAGES:
            raise
        print(f"railload {command}: error: needs {top}, which is not installed "
              f"({OPTIONAL_PACKAGES[top]}; docs/install.md)", file=sys.stderr)
        return 2
    except _expected_errors() as error:
        message = str(error).splitlines()[0] if str(error) else type(error).__name__
        print(f"railload {command}: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    # ``python -m railload_ros.cli.main`` runs this file as __main__, a second copy of the
    # module: hand over to the imported one so that CommandError is one class everywhere.
    from railload_ros.cli import main as _dispatcher
    sys.exit(_dispatcher.main())
