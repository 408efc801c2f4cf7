# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The task a worker runs for one bag: analyse it, write its Parquet table atomically.

The table holds every sample with the columns of ``railload analyze --csv``
(:data:`railload_ros.analysis.COLUMNS`, SI units, NaN where unknown; the flags and the
phase as small integers), from :func:`railload_ros.analysis.chunked.analyze_in_chunks`,
the same chain as :func:`railload_ros.analysis.analyze` run over pieces of the bag, so
that a worker holds a piece and not the bag (equal to the whole-bag rows:
test/analysis/test_chunked.py).  The file's key-value metadata ``railload`` holds the bag's
content key and its summary rows (:func:`railload_ros.fleet.cycles.cycle_rows`): a
table is the whole result of its bag, and a later run that finds the same key reads
the rows back instead of analysing again.

The table is written to a hidden temporary file in the same folder and renamed over the
target only when complete (``os.replace``), so a worker killed at any point leaves
either the previous result or the new one, never a half table; a rerun of the same
task (Dask reschedules the tasks of a lost worker) writes the same file again.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import json
import math
import os
from pathlib import Path
import time
from typing import NamedTuple
import uuid

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from railload_ros.analysis import AnalysisError, COLUMNS, Phases, table
from railload_ros.analysis.chunked import analyze_in_chunks, StreamedAnalysis
from railload_ros.analysis.phases import NO_PHASE
from railload_ros.analysis.table import INTEGER_COLUMNS
from railload_ros.bagio.errors import BagError, one_line
from railload_ros.core.chain import BatchResult
from railload_ros.core.kinematics import KinematicsError
from railload_ros.core.params import load_params, MachineParams

from .archive import content_key
from .cycles import cycle_rows

#: Key of the file metadata that holds the content key and the summary rows.
METADATA_KEY = b'railload'
#: Rows per Parquet row group (a reader of one stretch reads about 20 MB of it).
ROW_GROUP = 32_768
#: Name pattern of the temporary files (``.<name>.<random>.tmp``).
TEMPORARY_SUFFIX = '.tmp'
#: Samples of a bag in work at a time (:mod:`railload_ros.analysis.chunked`); with
#: about 3.5 kB each in work that is about 60 MB, plus ~125 bytes per sample of the bag.
CHUNK = 16_384
_ANALYSIS_ERRORS = (BagError, AnalysisError, KinematicsError)
_params_cache: dict[tuple[str, str], MachineParams] = {}


@dataclass(frozen=True)
class BagJob:
    """What a worker needs for one bag (paths must mean the same on every worker)."""

    bag: str
    """The bag folder."""
    name: str
    """Its name in the archive (the table is ``<out>/<name>.parquet``)."""
    out: str
    """The archive folder."""
    params_path: str
    """The machine's parameter file."""
    params_digest: str
    """The SHA-256 of that file's bytes (:func:`railload_ros.fleet.archive.file_digest`):
    part of the content key, so a changed file makes every table stale."""
    causal: bool = False
    """Rates by the live causal filter (what the nodes publish) instead of the centred
    offline one."""
    namespace: str | None = None
    """Of the machine's topics in the bag; None: the one under which ``strokes`` is."""

    @property
    def options(self) -> str:
        """The analysis options as they enter the content key."""
        return f'causal={self.causal} namespace={self.namespace}'

    @property
    def target(self) -> Path:
        """The bag's Parquet table."""
        return Path(self.out) / f'{self.name}.parquet'


@dataclass
class BagOutcome:
    """What became of one bag."""

    name: str
    status: str
    """``analysed``, ``skipped`` (the stored result has the same key) or ``failed``."""
    rows: list[dict] = field(default_factory=list)
    """Summary rows (:mod:`railload_ros.fleet.cycles`); one row with the error if failed."""
    key: str = ''
    error: str = ''
    samples: int = 0
    seconds: float = 0.0


def stored_result(target: Path) -> dict | None:
    """The metadata of an existing table (``key``, ``rows``), None if absent or unreadable."""
    try:
        metadata = pq.read_schema(target).metadata or {}
        return json.loads(metadata[METADATA_KEY])
    except (OSError, KeyError, ValueError, pa.ArrowException):
        return None


def arrow_table(values: np.ndarray, metadata: dict) -> pa.Table:
    """The (N, len(COLUMNS)) values of :func:`railload_ros.analysis.table` as Arrow."""
    arrays = [pa.array(values[:, index].astype(np.int8) if name in INTEGER_COLUMNS
                       else values[:, index]) for index, name in enumerate(COLUMNS)]
    schema = pa.schema([pa.field(name, array.type) for name, array in zip(COLUMNS, arrays)],
                       metadata={METADATA_KEY: json.dumps(metadata).encode()})
    return pa.Table.from_arrays(arrays, schema=schema)


def write_atomically(data: pa.Table, target: Path) -> None:
    """Write a Parquet file by a temporary file in the same folder and a rename."""
    target.parent.mkdir(parents=True, exist_ok=True)
    temporary = _temporary(target)
    try:
        with temporary.open('wb') as stream:
            pq.write_table(data, stream, row_group_size=ROW_GROUP, compression='zstd')
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, target)
    finally:
        temporary.unlink(missing_ok=True)


def _params(job: BagJob) -> MachineParams:
    cached = _params_cache.get((job.params_path, job.params_digest))
    if cached is None:
        cached = _params_cache[(job.params_path, job.params_digest)] = load_params(
            job.params_path)
    return cached


def _failed(job: BagJob, key: str, error: str, began: float) -> BagOutcome:
    row = {'bag': job.name, 'status': 'failed', 'error': error, 'cycle': None}
    return BagOutcome(job.name, 'failed', [row], key=key, error=error,
                      seconds=time.perf_counter() - began)


def analyse_bag(job: BagJob) -> BagOutcome:
    """Analyse one bag into ``job.target``, or reuse the result stored there.

    Expected failures (an unreadable, corrupt or unusable bag) come back as a
    ``failed`` outcome with a one-line reason, so that the other bags go on.
    """
    began = time.perf_counter()
    try:
        key = content_key(Path(job.bag), job.params_digest, job.options)
    except OSError as error:
        return _failed(job, '', f"bag '{job.bag}': {one_line(error)}", began)
    stored = stored_result(job.target)
    if stored is not None and stored.get('key') == key:
        rows = stored['rows']
        return BagOutcome(job.name, 'skipped', [{**row, 'status': 'skipped'} for row in rows],
                          key=key, samples=int(rows[0].get('samples') or 0),
                          seconds=time.perf_counter() - began)
    try:
        analysis = write_streamed(job, key)
    except _ANALYSIS_ERRORS as error:
        return _failed(job, key, one_line(error), began)
    return BagOutcome(job.name, 'analysed', analysis.rows, key=key, samples=len(analysis.t),
                      seconds=time.perf_counter() - began)


class _Piece(NamedTuple):
    """A piece of the chain's output as :func:`railload_ros.analysis.table` reads it."""

    result: BatchResult
    t: np.ndarray
    phases: Phases


def _temporary(target: Path, what: str = '') -> Path:
    return target.with_name(f'.{target.name}.{uuid.uuid4().hex}{what}{TEMPORARY_SUFFIX}')


def write_streamed(job: BagJob, key: str, *, chunk: int = CHUNK) -> StreamedAnalysis:
    """Analyse a bag in pieces into ``job.target`` (memory bounded by ``chunk``).

    The pieces go to a first temporary table as they come, with the phase unknown
    (the phases need the whole bag); a second pass copies it, a row group at a time,
    with the phases and the summary rows into a second temporary file, which then
    replaces the target.  Returns the analysis with ``rows``, the summary rows, set.
    """
    target = job.target
    target.parent.mkdir(parents=True, exist_ok=True)
    scratch, first, final = (_temporary(target, '.inputs'), _temporary(target, '.pieces'),
                             _temporary(target))
    writer: list[pq.ParquetWriter] = []

    def sink(t: np.ndarray, result: BatchResult) -> None:
        unknown = Phases(np.full(len(t), NO_PHASE), [], math.nan, math.nan)
        data = arrow_table(table(_Piece(result, t, unknown)), {})
        if not writer:
            writer.append(pq.ParquetWriter(first, data.schema, compression='zstd'))
        writer[0].write_table(data, row_group_size=ROW_GROUP)

    try:
        try:
            analysis = analyze_in_chunks(job.bag, _params(job), sink, causal=job.causal,
                                         namespace=job.namespace, chunk=chunk,
                                         scratch=scratch)
        finally:
            for open_writer in writer:
                open_writer.close()
        analysis.rows = cycle_rows(analysis, job.name)
        metadata = {'key': key, 'bag': job.bag, 'rows': analysis.rows}
        pieces = pq.ParquetFile(first)
        schema = pieces.schema_arrow.with_metadata({METADATA_KEY: json.dumps(metadata)})
        phase = schema.get_field_index('phase')
        done = 0
        with final.open('wb') as stream:
            with pq.ParquetWriter(stream, schema, compression='zstd') as out:
                for group in range(pieces.num_row_groups):
                    data = pieces.read_row_group(group)
                    labels = analysis.phases.labels[done:done + data.num_rows]
                    done += data.num_rows
                    out.write_table(data.set_column(phase, schema.field(phase),
                                                    pa.array(labels.astype(np.int8)))
                                    .replace_schema_metadata(schema.metadata))
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(final, target)
    finally:
        first.unlink(missing_ok=True)
        final.unlink(missing_ok=True)
    return analysis
