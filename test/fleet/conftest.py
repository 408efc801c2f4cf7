# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Fixtures of the fleet tests: a small synthesized archive and Dask as separate processes.

``archive`` is 3 machines x 4 shifts of one 25 s cycle at 100 Hz (``write_archive``,
the code behind ``railload synth-archive``).  ``dask_processes`` starts ``dask scheduler``
and ``dask worker`` from the venv as separate processes on 127.0.0.1 (a free port, no
dashboard, a bounded lifetime) and kills their process groups at the end of the test.
"""

from __future__ import annotations

from pathlib import Path
import socket
import subprocess
import sys
import time

import pytest

from railload_ros.fleet import write_archive
from support.monitor_harness import source_env, stop_group

#: Seconds after which a test's scheduler and workers end even if the test hangs.
LIFETIME = 300


@pytest.fixture(scope='session')
def archive(tmp_path_factory) -> Path:
    """The 12-bag archive (manifest.csv lists scenario and seed per bag)."""
    folder = tmp_path_factory.mktemp('fleet') / 'archive'
    write_archive(folder, 3, 4, seed=5, scenarios=('paper', 'safe'))
    return folder


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind(('127.0.0.1', 0))
        return probe.getsockname()[1]


def _dask(*args: str, log: Path) -> subprocess.Popen:
    dask = Path(sys.executable).with_name('dask')
    with log.open('w') as out:
        return subprocess.Popen([str(dask), *args], env=source_env(), stdout=out,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                start_new_session=True)


class DaskProcesses:
    """A scheduler and workers, each its own process (group)."""

    def __init__(self, folder: Path):
        self.folder = folder
        self.port = free_port()
        self.address = f'tcp://127.0.0.1:{self.port}'
        self.scheduler = _dask('scheduler', '--host', '127.0.0.1', '--port', str(self.port),
                               '--no-dashboard', '--idle-timeout', f'{LIFETIME}s',
                               log=folder / 'scheduler.log')
        self.workers: list[subprocess.Popen] = []
        self._wait_listening()

    def _wait_listening(self, timeout: float = 60.0) -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.scheduler.poll() is not None:
                raise RuntimeError('dask scheduler exited: '
                                   + (self.folder / 'scheduler.log').read_text())
            with socket.socket() as probe:
                if probe.connect_ex(('127.0.0.1', self.port)) == 0:
                    return
            time.sleep(0.2)
        raise RuntimeError('dask scheduler did not listen within 60 s')

    def add_worker(self) -> subprocess.Popen:
        """One worker process (no nanny, one thread) connected to the scheduler."""
        index = len(self.workers)
        worker = _dask('worker', self.address, '--host', '127.0.0.1', '--nthreads', '1',
                       '--nworkers', '1', '--no-nanny', '--no-dashboard', '--name',
                       f'w{index}', '--lifetime', f'{LIFETIME}s',
                       log=self.folder / f'worker{index}.log')
        self.workers.append(worker)
        return worker

    def wait_for_workers(self, count: int, timeout: float = 90.0) -> None:
        """Until ``count`` workers are connected (asked through a client)."""
        from distributed import Client
        with Client(self.address, timeout='30s') as client:
            client.wait_for_workers(count, timeout=timeout)

    def stop(self) -> None:
        """Kill every process group started here."""
        for process in [*self.workers, self.scheduler]:
            stop_group(process, timeout=5.0)


@pytest.fixture
def dask_processes(tmp_path):
    """A :class:`DaskProcesses` (scheduler up, no worker yet), stopped after the test."""
    processes = DaskProcesses(tmp_path)
    try:
        yield processes
    finally:
        processes.stop()
