# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A whole archive on Dask: one task per bag, the summary table at the end.

Without a scheduler address :func:`run_fleet` starts a ``distributed.LocalCluster`` on
127.0.0.1: a worker process per core, one thread each (the chain is numpy and holds
the GIL between its calls, so threads would not add speed), each with Dask's share of
the memory.  With an address (``tcp://host:port``) it uses that running cluster; the
bag folders and the output folder must then have the same paths on every worker (a
shared file system) and the workers must import ``railload_ros``.

A worker holds one bag at a time (one thread), its arrays and its table; Dask restarts
the tasks of a worker that dies on another one, and the result of a bag is one file
written atomically (:mod:`railload_ros.fleet.task`), so the outputs hold each bag once
whatever happens to the workers.  Only one run writes into an output folder at a time
(a lock file there).
"""

from __future__ import annotations

from contextlib import contextmanager, ExitStack
from dataclasses import dataclass
import fcntl
import logging
import math
import os
from pathlib import Path
import sys
import time
import uuid
from typing import Iterable, Iterator

import pyarrow as pa

from railload_ros.bagio.errors import one_line
from railload_ros.core.params import default_params_path

from .archive import file_digest, find_bags, FleetInputError
from .cycles import SUMMARY_COLUMNS
from .task import analyse_bag, BagJob, BagOutcome, TEMPORARY_SUFFIX, write_atomically

#: The summary table in the output folder.
SUMMARY_NAME = 'summary.parquet'
_LOCK_NAME = '.railload-fleet.lock'
#: Seconds to wait for the first worker of a running cluster.
WORKER_WAIT = 120.0
_TEXT_COLUMNS = frozenset({'bag', 'status', 'error'})
_INT_COLUMNS = frozenset({'cycle', 'samples', 'alarm_count'})


@dataclass
class FleetResult:
    """One run over an archive."""

    outcomes: list[BagOutcome]
    """One per bag, in the archive's order."""
    summary_path: Path
    rows: list[dict]
    seconds: float
    workers: int

    def count(self, status: str) -> int:
        """Bags with this status (``analysed``, ``skipped``, ``failed``)."""
        return sum(outcome.status == status for outcome in self.outcomes)


@contextmanager
def local_client(workers: int) -> Iterator:
    """A client of a new local cluster: ``workers`` processes of one thread each."""
    from distributed import Client, LocalCluster
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      host='127.0.0.1', dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        yield client


@contextmanager
def _client(scheduler: str | None, workers: int | None, client=None) -> Iterator:
    from distributed import Client
    if client is not None:
        yield client
        return
    if scheduler:
        with Client(scheduler, timeout='20s') as client:
            try:
                client.wait_for_workers(1, timeout=WORKER_WAIT)
            except TimeoutError:
                raise FleetInputError(f"no Dask worker joined the scheduler at {scheduler} "
                                      f"within {WORKER_WAIT:g} s") from None
            yield client
        return
    with local_client(workers or os.cpu_count() or 1) as client:
        yield client


@contextmanager
def _locked(out: Path) -> Iterator[None]:
    out.mkdir(parents=True, exist_ok=True)
    with (out / _LOCK_NAME).open('w') as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise FleetInputError(f"another run writes into '{out}'") from None
        yield


def _progress(total: int, enabled: bool | None):
    from tqdm import tqdm
    # disable=None: tqdm stays quiet when stderr is not a terminal.
    return tqdm(total=total, unit='bag', file=sys.stderr, dynamic_ncols=True,
                disable=None if enabled is None else not enabled)


def _lost(job: BagJob, error: BaseException) -> BagOutcome:
    message = f'the task failed: {type(error).__name__}: {one_line(error)}'
    return BagOutcome(job.name, 'failed', [{'bag': job.name, 'status': 'failed',
                                            'error': message, 'cycle': None}], error=message)


def summary_table(rows: list[dict]) -> pa.Table:
    """The summary rows as Arrow (``utilisation_max`` only if some row has it)."""
    names = [name for name in SUMMARY_COLUMNS
             if name != 'utilisation_max' or any(name in row for row in rows)]
    types = {name: pa.string() if name in _TEXT_COLUMNS else
             pa.int64() if name in _INT_COLUMNS else pa.float64() for name in names}
    columns = {name: pa.array([row.get(name) for row in rows], type=types[name],
                              from_pandas=True) for name in names}
    return pa.table(columns)


def _remove_temporaries(out: Path) -> None:
    """Temporary tables of killed workers (none is being written once the run is over)."""
    for leftover in out.rglob(f'.*{TEMPORARY_SUFFIX}'):
        if leftover.name.startswith('.') and '.parquet.' in leftover.name:
            leftover.unlink(missing_ok=True)


def run_fleet(sources: Iterable[str], out: str | os.PathLike[str], *,
              params: str | None = None, causal: bool = False, namespace: str | None = None,
              scheduler: str | None = None, workers: int | None = None,
              progress: bool | None = None, client=None) -> FleetResult:
    """Analyse every bag of an archive into ``out`` (module docstring).

    Args:
        sources: bag folders, folder trees, globs and list files
            (:func:`railload_ros.fleet.find_bags`).
        out: output folder: ``<name>.parquet`` per bag and ``summary.parquet``.
        params: parameter file (default: the bundled one).
        causal, namespace: as for ``railload analyze``.
        scheduler: address of a running Dask scheduler; None: a local cluster.
        workers: worker processes of the local cluster (default: one per core).
        progress: show a progress bar; None: only on a terminal.
        client: a ``distributed.Client`` to use (then ``scheduler`` and ``workers`` are
            not used and the client stays open).

    Raises:
        FleetInputError: no bag, a source of an unknown kind, or the folder is in use.
        OSError: the parameter file or the output folder cannot be used.
    """
    began = time.perf_counter()
    bags = find_bags(sources)
    params_path = str(Path(params).resolve()) if params else str(default_params_path())
    digest = file_digest(Path(params_path))
    out = Path(out).resolve()
    jobs = [BagJob(str(bag.path), bag.name, str(out), params_path, digest, causal, namespace)
            for bag in bags]
    summary = out / SUMMARY_NAME
    if any(job.target == summary for job in jobs):
        raise FleetInputError(f"a bag's table would be the summary table '{summary}'; "
                              "give the bags' parent folder instead")
    outcomes: dict[str, BagOutcome] = {}
    with ExitStack() as stack:
        stack.enter_context(_locked(out))
        client = stack.enter_context(_client(scheduler, workers, client))
        from distributed import as_completed
        run_id = uuid.uuid4().hex[:8]
        futures = {client.submit(analyse_bag, job, key=f'railload-bag-{run_id}-{index}',
                                 pure=False): job for index, job in enumerate(jobs)}
        bar = stack.enter_context(_progress(len(jobs), progress))
        for future in as_completed(futures):
            job = futures[future]
            try:
                outcomes[job.name] = future.result()
            except Exception as error:  # noqa: BLE001 - KilledWorker, a bug: reported
                outcomes[job.name] = _lost(job, error)
            bar.update()
        worker_count = len(client.scheduler_info(n_workers=-1)['workers'])
        _remove_temporaries(out)
        ordered = [outcomes[job.name] for job in jobs]
        rows = [row for outcome in ordered for row in outcome.rows]
        write_atomically(summary_table(rows), summary)
    return FleetResult(ordered, summary, rows, time.perf_counter() - began, worker_count)


def _kilo(value, digits: int = 1) -> str:
    return '-' if value is None or not math.isfinite(value) else f'{value / 1e3:.{digits}f}'


def _plain(value, fmt: str) -> str:
    return '-' if value is None or not math.isfinite(value) else format(value, fmt)


def format_fleet(result: FleetResult) -> str:
    """The summary as text: a line per bag and per work cycle (forces in kN)."""
    lines = [f'railload analyze: {len(result.outcomes)} bags ({result.count("analysed")} '
             f'analysed, {result.count("skipped")} already done, {result.count("failed")} '
             f'failed) on {result.workers} worker(s) in {result.seconds:.1f} s',
             f'{"bag":<28} {"cycle":>5} {"t [s]":>13} {"min Q kN":>9} {"wheel":>5} '
             f'{"margin m":>8} {"alarms":>6} {"alarm s":>7} {"payload kg":>10} '
             f'{"W res kN*m":>10}']
    for row in result.rows:
        if row['status'] == 'failed':
            lines.append(f'{row["bag"]:<28} FAILED: {row["error"]}')
            continue
        mins = [(row[f'q_min_{w}'], w.upper()) for w in 'abcd'
                if row[f'q_min_{w}'] is not None and math.isfinite(row[f'q_min_{w}'])]
        low, wheel = min(mins) if mins else (math.nan, '-')
        label = row['bag'] if row['cycle'] is None else ''
        cycle = 'all' if row['cycle'] is None else str(row['cycle'])
        lines.append(f'{label:<28} {cycle:>5} {row["start"]:6.1f}-{row["end"]:6.1f} '
                     f'{_kilo(low):>9} {wheel:>5} {_plain(row["margin_min"], ".3f"):>8} '
                     f'{row["alarm_count"]:>6} {row["alarm_time"]:7.2f} '
                     f'{_plain(row["payload"], ".0f"):>10} '
                     f'{_kilo(row["w_residual_max"], 2):>10}')
    lines.append(f'summary table -> {result.summary_path}')
    return '\n'.join(lines)
