# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Running ``railload monitor`` for the tests: under a pseudo-terminal, with a recorder.

``run_in_pty`` starts ``python -m railload_ros.cli.main <args>`` with a pseudo-terminal
as its stdin and stdout (so it draws its view, with colours, as on a real terminal),
stderr in a file, in a process group of its own; it reads the terminal until the
process ends and kills the group if it outlives its timeout.  ``Recorder`` runs
``railload record`` as another process (support.live_vs_batch.read_outputs reads
what it recorded).
"""

from __future__ import annotations

import fcntl
import os
import pty
import re
import select
import signal
import struct
import subprocess
import sys
import termios
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable


SOURCE = Path(__file__).resolve().parents[2]
HOME = "\x1b[H"
_ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")
_STAMP = re.compile(r"\bt =\s+(-?\d+\.\d+) s")


def strip_ansi(text: str) -> str:
    """The text without ANSI escapes and carriage returns."""
    return _ANSI.sub("", text).replace("\r", "")


def source_env() -> dict[str, str]:
    """This environment with the source tree first on PYTHONPATH."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(SOURCE)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    env["PYTHONUNBUFFERED"] = "1"
    return env


def railload_command(*args: object) -> list[str]:
    """``python -m railload_ros.cli.main args...``."""
    return [sys.executable, "-m", "railload_ros.cli.main", *map(str, args)]


def stop_group(process: subprocess.Popen, sig: int = signal.SIGTERM,
               timeout: float = 10.0) -> int:
    """``sig`` to the process's group, SIGKILL after ``timeout``; its return code."""
    if process.poll() is None:
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            pass
        try:
            process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
    return process.returncode


@dataclass
class PtyRun:
    """What a monitor wrote to its terminal, and how it ended."""

    returncode: int
    raw: str
    stderr: str
    seconds: float

    @property
    def text(self) -> str:
        """The output without escapes."""
        return strip_ansi(self.raw)

    def frames(self) -> list[list[str]]:
        """The frames as drawn (each begins at the cursor's home), as lines."""
        return [strip_ansi(chunk).splitlines() for chunk in self.raw.split(HOME)[1:]]


def frame_time(frame: list[str]) -> float:
    """The ``t = ... s`` of a frame's header (NaN before the first sample)."""
    match = _STAMP.search(frame[0]) if frame else None
    return float(match.group(1)) if match else float("nan")


def run_in_pty(args: list[object], *, stderr_path: Path, timeout: float,
               columns: int = 100, rows: int = 40,
               on_output: Callable[[str, subprocess.Popen], None] | None = None) -> PtyRun:
    """Run ``railload args...`` on a pseudo-terminal until it exits.

    Args:
        args: the railload arguments.
        stderr_path: where its stderr goes.
        timeout: seconds before its group is killed (the run then fails).
        columns, rows: the terminal size.
        on_output: called with all output so far and the process after each read
            (e.g. to send a signal once something has been drawn).
    """
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", rows, columns, 0, 0))
    started = time.monotonic()
    with open(stderr_path, "wb") as errors:
        process = subprocess.Popen(railload_command(*args), env=source_env(), cwd=SOURCE,
                                   stdin=slave, stdout=slave, stderr=errors,
                                   start_new_session=True)
    os.close(slave)
    chunks: list[bytes] = []
    try:
        deadline = started + timeout
        while True:
            if time.monotonic() > deadline:
                stop_group(process, signal.SIGKILL)
                screen = strip_ansi(b"".join(chunks).decode(errors="replace"))
                raise AssertionError(f"railload {' '.join(map(str, args))} ran longer than "
                                     f"{timeout} s; its screen:\n{screen[-3000:]}")
            ready, _, _ = select.select([master], [], [], 0.1)
            if ready:
                try:
                    data = os.read(master, 65536)
                except OSError:  # EIO: the terminal's last writer has gone
                    data = b""
                if not data:
                    break
                chunks.append(data)
                if on_output is not None:
                    on_output(b"".join(chunks).decode(errors="replace"), process)
            elif process.poll() is not None:
                break
        process.wait(timeout=max(1.0, deadline - time.monotonic()))
    finally:
        stop_group(process, signal.SIGKILL, timeout=5.0)
        os.close(master)
    return PtyRun(process.returncode, b"".join(chunks).decode(errors="replace"),
                  stderr_path.read_text(errors="replace"), time.monotonic() - started)


class Recorder:
    """``railload record OUT --topics ...`` as a process of its own."""

    def __init__(self, out: Path, topics: list[str], log: Path, *, namespace: str = ""):
        self.log = log
        with open(log, "wb") as handle:
            self.process = subprocess.Popen(
                railload_command("record", out, "--topics", *topics,
                                 *(["--namespace", namespace] if namespace else [])),
                env=source_env(), cwd=SOURCE, stdin=subprocess.DEVNULL, stdout=handle,
                stderr=subprocess.STDOUT, start_new_session=True)

    def stop(self) -> int:
        """SIGTERM (the recorder takes what is queued for it, closes its bag); the return
        code.  Its drain (nodes/record.py DRAIN_LIMIT) is bounded well within the wait."""
        return stop_group(self.process, timeout=60.0)

    def output(self) -> str:
        return self.log.read_text(errors="replace")
