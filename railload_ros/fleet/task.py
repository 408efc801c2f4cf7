"""The task a worker runs for one bag: analyse it, write its Parquet table atomically.

The table holds every sample with the columns of ``railload analyze --csv``
(:data:`railload_ros.analysis.COLUMNS`, SI units, NaN where unknown; the flags and the
phase as small integers), from the same :func:`railload_ros.analysis.analyze` call, so
the two cannot differ.  The file's key-value metadata ``railload`` holds the bag's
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
import os
from pathlib import Path
import time
import uuid

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import yaml

from railload_ros.analysis import analyze, AnalysisError, COLUMNS, table
from railload_ros.analysis.table import INTEGER_COLUMNS
from railload_ros.bagio.errors import BagError, one_line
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
#: Memory one sample takes while its bag is analysed [bytes]: 3.5 kB measured on a
#: 40,000-sample bag (the raw messages, the decoded arrays, the chain's output, the table).
BYTES_PER_SAMPLE = 4096
#: Share of a worker's memory limit that one bag may need; a longer bag is refused.
MEMORY_SHARE = 0.6
_ANALYSIS_ERRORS = (BagError, AnalysisError, KinematicsError)
_YAML_LOADER = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)
_params_cache: dict[tuple[str, str], MachineParams] = {}


@dataclass(frozen=True)
class BagJob:
    """What a worker needs for one bag (paths must mean the same on every worker)."""

    bag: str
    """The bag folder."""
    name: str
    """Its name in the archive (the table is ``<out>/<name>.parquet``)."""
    out: str
    params_path: str
    params_digest: str
    causal: bool = False
    namespace: str | None = None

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
    temporary = target.with_name(f'.{target.name}.{uuid.uuid4().hex}{TEMPORARY_SUFFIX}')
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


def strokes_messages(bag: Path) -> int:
    """The ``strokes`` messages a bag's ``metadata.yaml`` announces (0 if it cannot say)."""
    try:
        info = yaml.load((bag / 'metadata.yaml').read_text(), Loader=_YAML_LOADER)
        topics = info['rosbag2_bagfile_information']['topics_with_message_count']
        return max((int(item['message_count']) for item in topics
                    if item['topic_metadata']['name'].endswith('/strokes')), default=0)
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError):
        return 0


def memory_refusal(job: BagJob) -> str:
    """Why the bag is too long for this worker's memory limit ('' if it fits).

    The analysis holds a whole bag (the centred rate filter and the phases look at all
    of it), so a bag that would exceed the worker's limit is reported instead of having
    Dask kill and restart the worker again and again.
    """
    try:
        from distributed import get_worker
        limit = get_worker().memory_manager.memory_limit
    except (ImportError, ValueError, AttributeError):
        return ''
    need = strokes_messages(Path(job.bag)) * BYTES_PER_SAMPLE
    if not limit or need <= MEMORY_SHARE * limit:
        return ''
    return (f"bag '{job.bag}' needs about {need / 2**30:.1f} GiB to analyse, more than "
            f"{MEMORY_SHARE:.0%} of the worker's {limit / 2**30:.1f} GiB; give the workers "
            "more memory (dask worker --memory-limit) or split the bag")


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
    refusal = memory_refusal(job)
    if refusal:
        return _failed(job, key, refusal, began)
    try:
        analysis = analyze(job.bag, _params(job), causal=job.causal, namespace=job.namespace)
    except _ANALYSIS_ERRORS as error:
        return _failed(job, key, one_line(error), began)
    rows = cycle_rows(analysis, job.name)
    write_atomically(arrow_table(table(analysis), {'key': key, 'bag': job.bag, 'rows': rows}),
                     job.target)
    return BagOutcome(job.name, 'analysed', rows, key=key, samples=len(analysis.t),
                      seconds=time.perf_counter() - began)
