# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The ``railload`` command run in this process: ``main(argv)`` as the console script
calls it, its output taken with pytest's capture fixture (``capfd``: file descriptors,
so that what a library or a child process writes is taken too).

The result has the fields of ``subprocess.CompletedProcess`` (``returncode``,
``stdout``, ``stderr``): argparse's exit (``--help``: 0, a bad option: 2) is the return
code, as the executable's exit status would be.  One subprocess test per command
(test/cli/test_installed_commands.py) runs the installed executable itself.
"""

from __future__ import annotations

import gc
import subprocess


def run_in_process(capture, *args: object) -> subprocess.CompletedProcess:
    """``railload args...`` through ``railload_ros.cli.main.main``; ``capture`` is the
    test's ``capfd`` (or ``capsys``)."""
    from railload_ros.cli.main import main

    words = [str(arg) for arg in args]
    capture.readouterr()
    try:
        code = main(words)
    except SystemExit as done:
        code = done.code if isinstance(done.code, int) else (0 if done.code is None else 1)
    # An in-process monitor's DDS participant goes with its nodes, which only a full
    # collection frees (support/ros_harness.py says why that matters).
    gc.collect()
    out, err = capture.readouterr()
    return subprocess.CompletedProcess(['railload', *words], code, out, err)
