# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Processes started from the colcon install space, as ``ros2 run`` starts them.

One runner for everything that starts the suite's executables in processes of their
own: the benchmarks of this package, ``tools/soak.py`` and the end-to-end tests.  Each
process gets a process group of its own (so that a node's children go with it) and a
log file ``<logs>/<label>.log``; :meth:`Processes.stop_all` stops every group
(SIGTERM, then SIGKILL).  :func:`cpu_seconds` and :func:`machine_busy_seconds` read
``/proc`` for the CPU figures.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Sequence

PACKAGE = "railload_ros"
#: The computing nodes of the suite, in the order the data flows through them.
COMPUTE_NODES = ("ingest_node", "dynamics_node", "wheel_load_node")


def find_install_space() -> Path:
    """The install prefix of railload_ros: on AMENT_PREFIX_PATH, else ``install/``
    beside the sources.

    Raises:
        FileNotFoundError: no install space with the node executables (``make build``).
    """
    candidates = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep)
                  if p]
    candidates.append(Path(__file__).resolve().parents[2] / "install" / PACKAGE)
    for prefix in candidates:
        if all((prefix / "lib" / PACKAGE / name).is_file() for name in COMPUTE_NODES):
            return prefix
    raise FileNotFoundError("no install space with the railload_ros nodes (make build)")


def install_env(install_space: Path) -> dict[str, str]:
    """The environment of a process started from the install space (a fresh copy of
    this process's, the install space first on the paths)."""
    env = dict(os.environ)
    python = f"python{sys.version_info.major}.{sys.version_info.minor}"
    # railload_msgs is installed beside it (colcon's install base): its messages' Python
    # modules and the libraries they load.
    interfaces = Path(install_space).parent / "railload_msgs"
    entries = [("AMENT_PREFIX_PATH", interfaces), ("PYTHONPATH", interfaces / "lib" / python
                                                   / "site-packages"),
               ("LD_LIBRARY_PATH", interfaces / "lib")] if interfaces.is_dir() else []
    entries += [("AMENT_PREFIX_PATH", install_space),
                ("PYTHONPATH", install_space / "lib" / python / "site-packages"),
                ("PATH", Path(sys.executable).parent)]
    for name, entry in entries:
        parts = [p for p in env.get(name, "").split(os.pathsep) if p and p != str(entry)]
        env[name] = os.pathsep.join([str(entry), *parts])
    env["PYTHONUNBUFFERED"] = "1"
    return env


class Processes:
    """Processes in process groups of their own, output to log files, stopped by group.

    Args:
        install_space: the colcon install prefix whose ``lib/railload_ros/<name>``
            :meth:`start` runs.
        env: their environment (:func:`install_env`).
        logs: folder of the log files.
        cwd: their working directory (default: this process's).
    """

    def __init__(self, install_space: Path, env: dict[str, str], logs: Path, *,
                 cwd: Path | None = None):
        self.bin = Path(install_space) / "lib" / PACKAGE
        self.env = env
        self.logs = Path(logs)
        self.cwd = cwd
        self.started: list[tuple[str, subprocess.Popen]] = []

    def start(self, name: str, *args: str, label: str | None = None) -> subprocess.Popen:
        """Start the installed executable ``name`` with ``args``; its output goes to
        ``<logs>/<label>.log`` (``label`` defaults to ``name``)."""
        return self.start_command(label or name, [str(self.bin / name), *args])

    def start_command(self, label: str, command: Sequence[str]) -> subprocess.Popen:
        """Start any ``command``; its output goes to ``<logs>/<label>.log``."""
        with (self.logs / f"{label}.log").open("wb") as log:
            process = subprocess.Popen(list(command), env=self.env, cwd=self.cwd,
                                       stdin=subprocess.DEVNULL, stdout=log,
                                       stderr=subprocess.STDOUT, start_new_session=True)
        self.started.append((label, process))
        return process

    def log(self, label: str) -> str:
        """The output of a process so far."""
        try:
            return (self.logs / f"{label}.log").read_text(errors="replace")
        except OSError:
            return ""

    def wait_for_line(self, label: str, text: str, timeout: float = 20.0) -> bool:
        """Wait until ``text`` is in the output of ``label``."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if text in self.log(label):
                return True
            time.sleep(0.05)
        return False

    def stop(self, process: subprocess.Popen, timeout: float = 10.0) -> int:
        """SIGTERM to the process group, SIGKILL after ``timeout``; the return code."""
        if process.poll() is None:
            signal_group(process, signal.SIGTERM)
        return self._reap(process, time.monotonic() + timeout)

    def stop_all(self, timeout: float = 10.0) -> dict[str, int]:
        """SIGTERM to every group still running, SIGKILL to those that have not ended
        ``timeout`` s later; label -> return code."""
        for _, process in self.started:
            if process.poll() is None:
                signal_group(process, signal.SIGTERM)
        deadline = time.monotonic() + timeout
        return {label: self._reap(process, deadline) for label, process in self.started}

    def summary(self, tail: int = 3000) -> str:
        """The end of every log, for a failure message."""
        return "\n".join(f"--- {label}:\n{self.log(label)[-tail:]}"
                         for label, _ in self.started)

    @staticmethod
    def _reap(process: subprocess.Popen, deadline: float) -> int:
        try:
            return process.wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            signal_group(process, signal.SIGKILL)
            return process.wait()


def signal_group(process: subprocess.Popen, kind: signal.Signals) -> None:
    """Send ``kind`` to the process group of ``process`` (nothing if it is gone)."""
    try:
        os.killpg(process.pid, kind)
    except ProcessLookupError:
        pass


def cpu_seconds(pid: int) -> float | None:
    """utime + stime of a process [s] (None once it is gone)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            fields = stat.read().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def machine_busy_seconds() -> float:
    """CPU seconds all cores spent busy since boot (``/proc/stat``)."""
    with open("/proc/stat") as stat:
        values = [int(v) for v in stat.readline().split()[1:]]
    idle = values[3] + (values[4] if len(values) > 4 else 0)
    return (sum(values[:8]) - idle) / os.sysconf("SC_CLK_TCK")
