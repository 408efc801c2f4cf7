# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload analyze --out --scheduler tcp://...`` against Dask started as separate
processes (``dask scheduler``, ``dask worker``), and a worker killed in the middle.
"""

from __future__ import annotations

import signal
import subprocess
import time

import pyarrow.parquet as pq
import pytest

from railload_ros.fleet.archive_run import SUMMARY_NAME

from support.monitor_harness import railload_command, source_env, stop_group

#: Dask workers and the analysis of whole bags keep both cores busy.
pytestmark = pytest.mark.cpu_heavy


def _tables(out):
    return sorted(path for path in out.rglob('*.parquet') if path.name != SUMMARY_NAME)


def _check_complete(out, names: list[str]) -> None:
    """Every bag once in the summary, done, and its table complete; nothing else."""
    rows = pq.read_table(out / SUMMARY_NAME).to_pylist()
    whole = [row for row in rows if row['cycle'] is None]
    assert sorted(row['bag'] for row in whole) == sorted(names)
    assert {row['status'] for row in whole} <= {'analysed', 'skipped'}
    assert _tables(out) == sorted(out / f'{name}.parquet' for name in names)
    for row in whole:
        table = pq.read_table(out / f'{row["bag"]}.parquet')
        assert table.num_rows == row['samples'] > 2000       # 25 s at 100 Hz
        cycles = [item for item in rows if item['bag'] == row['bag'] and
                  item['cycle'] is not None]
        assert [item['cycle'] for item in cycles] == list(range(len(cycles)))
        assert sum(item['samples'] for item in cycles) == row['samples']
    assert not [path for path in out.rglob('*') if path.name.endswith('.tmp')]


def test_a_run_on_a_scheduler_and_a_worker_started_as_processes(
        archive, dask_processes, railload, tmp_path):
    dask_processes.add_worker()
    dask_processes.wait_for_workers(1)
    out = tmp_path / 'out'
    done = railload('analyze', str(archive / 'machine_02' / 'shift_0[123]'), '--out',
                        out, '--scheduler', dask_processes.address)
    assert done.returncode == 0, done.stderr
    assert 'on 1 worker(s)' in done.stdout
    _check_complete(out, [f'shift_0{shift}' for shift in (1, 2, 3)])


def test_a_worker_killed_mid_run_loses_and_doubles_nothing(archive, dask_processes,
                                                           tmp_path):
    victim = dask_processes.add_worker()
    dask_processes.add_worker()
    dask_processes.wait_for_workers(2)
    out = tmp_path / 'out'
    run = subprocess.Popen(railload_command('analyze', archive, '--out', out, '--scheduler',
                                            dask_processes.address),
                           env=source_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 180
        while not _tables(out) and run.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        done_at_kill = len(_tables(out))
        stop_group(victim, signal.SIGKILL)
        stdout, stderr = run.communicate(timeout=240)
    finally:
        stop_group(run)
    assert 1 <= done_at_kill < 12, 'the worker was not killed during the run'
    assert run.returncode == 0, stderr
    # A bag whose table the victim had renamed into place before it died is found done
    # by the task's rerun (the same key): "already done", not analysed twice.
    assert '12 bags (' in stdout and ' 0 failed)' in stdout
    _check_complete(out, [f'machine_{m:02d}/shift_{s:02d}' for m in (1, 2, 3)
                          for s in (1, 2, 3, 4)])
