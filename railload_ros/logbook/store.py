# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The logbook's store: SQLite files in WAL mode, written synchronously, append-only,
each record chained to the one before by a SHA-256 hash, rotated by size.

A logbook is a folder of files ``logbook-00001.sqlite``, ``logbook-00002.sqlite``, ...
(:data:`FILE_PATTERN`).  Each holds one table ``records`` (seq, stamp, machine, kind,
data, prev, hash): ``seq`` counts on across the files, ``data`` is the record's fields
as canonical JSON, ``prev`` the hash of the record before (the last one of the previous
file for a file's first record; :data:`GENESIS` for the very first) and ``hash`` =
SHA-256 of ``prev`` and the record's canonical fields (:func:`record_hash`).  Editing,
inserting or deleting a record by hand changes a hash that a later record or the record
itself holds, so :func:`verify` finds the first record where the chain breaks.

Durability: ``journal_mode=WAL`` with ``synchronous=FULL``: :meth:`Logbook.append`
returns only once its transaction is on the disk (the WAL fsynced), so a record it
returned survives a SIGKILL or a power cut; a half-written transaction is rolled back
by SQLite when the file is opened again.  Triggers refuse UPDATE and DELETE on the
table (append-only against a bug, not against someone with the file: the chain is
against that).

Rotation: when the current file's pages exceed ``max_file_bytes`` the next record goes
to a new file; the oldest files are removed while the folder holds more than
``max_files`` (0: keep all).  ``max_page_count`` caps a file's pages (SQLite's
``PRAGMA max_page_count``): a full file fails like a full disk (SQLITE_FULL), which
:class:`LogbookFull` reports.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
import sqlite3
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Iterator

#: The name of a logbook file; its number orders the files.
FILE_PATTERN = re.compile(r"^logbook-(\d{5})\.sqlite$")
#: ``prev`` of the first record of a logbook.
GENESIS = "0" * 64

_SCHEMA = """
CREATE TABLE IF NOT EXISTS records (
    seq INTEGER PRIMARY KEY,
    stamp REAL NOT NULL,
    machine TEXT NOT NULL,
    kind TEXT NOT NULL,
    data TEXT NOT NULL,
    prev TEXT NOT NULL,
    hash TEXT NOT NULL
);
CREATE TRIGGER IF NOT EXISTS records_no_update BEFORE UPDATE ON records
BEGIN SELECT RAISE(ABORT, 'the logbook is append-only'); END;
CREATE TRIGGER IF NOT EXISTS records_no_delete BEFORE DELETE ON records
BEGIN SELECT RAISE(ABORT, 'the logbook is append-only'); END;
"""


class LogbookError(Exception):
    """The logbook cannot be opened, read or written (one line: why)."""


class LogbookFull(LogbookError):
    """The disk, or the file's ``max_page_count``, is full: the record was not written."""


@dataclass(frozen=True)
class Record:
    """One logbook record.

    Attributes:
        seq: its number, 1, 2, ... across the files of a logbook.
        stamp: when it happened [s since the epoch] (a header stamp where it has one).
        machine: the machine's ``machine_id``.
        kind: what it is (``alarm_start``, ``alarm_end``, ``permit``, ``fault``, ...).
        data: its fields (JSON values).
        prev: the hash of the record before.
        hash: SHA-256 of ``prev`` and this record's fields (hex).
    """

    seq: int
    stamp: float
    machine: str
    kind: str
    data: dict[str, Any]
    prev: str
    hash: str


def canonical_json(data: dict[str, Any]) -> str:
    """``data`` as JSON with sorted keys and no spaces; non-finite floats as strings
    (``"nan"``, ``"inf"``), since JSON has no such numbers."""
    return json.dumps(_finite(data), sort_keys=True, separators=(",", ":"),
                      allow_nan=False)


def _finite(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    if isinstance(value, dict):
        return {str(k): _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    return value


def record_hash(prev: str, seq: int, stamp: float, machine: str, kind: str,
                data_json: str) -> str:
    """SHA-256 (hex) of a record's fields and the hash of the record before."""
    text = "\x1f".join((prev, str(seq), repr(float(stamp)), machine, kind, data_json))
    return hashlib.sha256(text.encode()).hexdigest()


def logbook_files(folder: str | Path) -> list[Path]:
    """The logbook files of ``folder``, oldest first ([] for a missing folder)."""
    folder = Path(folder)
    if not folder.is_dir():
        return []
    found = [(int(m.group(1)), path) for path in folder.iterdir()
             if (m := FILE_PATTERN.match(path.name))]
    return [path for _, path in sorted(found)]


def _connect(path: Path) -> sqlite3.Connection:
    """A connection in WAL mode with synchronous commits (also for readers: a reader of
    a WAL file that a killed writer left must write its -shm index; no record changes)."""
    try:
        connection = sqlite3.connect(path, timeout=5.0, isolation_level=None)
        connection.execute("PRAGMA journal_mode=WAL")
        connection.execute("PRAGMA synchronous=FULL")
        return connection
    except sqlite3.Error as error:
        raise LogbookError(f"cannot open the logbook file {path}: {error}") from error


def _row_record(row: tuple) -> Record:
    seq, stamp, machine, kind, data, prev, digest = row
    try:
        fields = json.loads(data)
    except ValueError:
        fields = {"unreadable": data}
    return Record(int(seq), float(stamp), machine, kind, fields, prev, digest)


class Logbook:
    """The writer of a logbook folder (one writer at a time).

    Args:
        folder: the logbook's folder (made if missing).
        max_file_bytes: start a new file once the current one is larger [bytes].
        max_files: keep at most this many files, removing the oldest (0: keep all).
        max_page_count: SQLite's ``max_page_count`` of each file (0: SQLite's default);
            a file that reaches it fails as a full disk does.

    Raises:
        LogbookError: the folder or its newest file cannot be opened.
    """

    def __init__(self, folder: str | Path, *, max_file_bytes: int = 64 * 2**20,
                 max_files: int = 0, max_page_count: int = 0):
        self.folder = Path(folder)
        self.max_file_bytes = int(max_file_bytes)
        self.max_files = int(max_files)
        self.max_page_count = int(max_page_count)
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise LogbookError(f"cannot make the logbook folder {self.folder}: "
                               f"{error.strerror or error}") from error
        files = logbook_files(self.folder)
        self._connection: sqlite3.Connection | None = None
        self.seq = 0
        self.last_hash = GENESIS
        if files:
            self._open(files[-1])
            last = self._connection.execute(
                "SELECT seq, hash FROM records ORDER BY seq DESC LIMIT 1").fetchone()
            if last is None and len(files) > 1:
                last = _last_of(files[-2])
            if last is not None:
                self.seq, self.last_hash = int(last[0]), last[1]
        else:
            self._open(self.folder / "logbook-00001.sqlite")

    @property
    def path(self) -> Path:
        """The file written now."""
        return self._path

    def _open(self, path: Path) -> None:
        if self._connection is not None:
            self._connection.close()
        self._path = path
        self._connection = _connect(path)
        try:
            if self.max_page_count > 0:
                self._connection.execute(f"PRAGMA max_page_count={self.max_page_count}")
            self._connection.executescript(_SCHEMA)
        except sqlite3.Error as error:
            raise _error_of(error, f"cannot set up the logbook file {path}") from error

    def _file_bytes(self) -> int:
        count = self._connection.execute("PRAGMA page_count").fetchone()[0]
        size = self._connection.execute("PRAGMA page_size").fetchone()[0]
        return int(count) * int(size)

    def _rotate(self) -> None:
        number = int(FILE_PATTERN.match(self._path.name).group(1)) + 1
        self._connection.execute("PRAGMA wal_checkpoint(TRUNCATE)")
        self._open(self.folder / f"logbook-{number:05d}.sqlite")
        files = logbook_files(self.folder)
        if self.max_files > 0:
            for old in files[:max(0, len(files) - self.max_files)]:
                for suffix in ("", "-wal", "-shm"):
                    Path(str(old) + suffix).unlink(missing_ok=True)

    def append(self, kind: str, stamp: float, machine: str, data: dict[str, Any]) -> Record:
        """Write one record and return it once it is on the disk.

        Raises:
            LogbookFull: the disk or the file's page limit is full (nothing written).
            LogbookError: any other failure to write (nothing written).
        """
        data_json = canonical_json(data)
        seq = self.seq + 1
        digest = record_hash(self.last_hash, seq, stamp, machine, kind, data_json)
        try:
            if self.max_file_bytes > 0 and self._file_bytes() > self.max_file_bytes:
                self._rotate()
            self._connection.execute(
                "INSERT INTO records (seq, stamp, machine, kind, data, prev, hash) "
                "VALUES (?, ?, ?, ?, ?, ?, ?)",
                (seq, float(stamp), machine, kind, data_json, self.last_hash, digest))
        except sqlite3.Error as error:
            raise _error_of(error, f"cannot write to the logbook {self._path}") from error
        record = Record(seq, float(stamp), machine, kind, json.loads(data_json),
                        self.last_hash, digest)
        self.seq, self.last_hash = seq, digest
        return record

    def last(self, kinds: Iterable[str]) -> Record | None:
        """The newest record of one of ``kinds`` (None if there is none)."""
        kinds = list(kinds)
        marks = ",".join("?" * len(kinds))
        for path in reversed(logbook_files(self.folder)):
            connection = self._connection if path == self._path else _connect(path)
            try:
                row = connection.execute(
                    "SELECT seq, stamp, machine, kind, data, prev, hash FROM records "
                    f"WHERE kind IN ({marks}) ORDER BY seq DESC LIMIT 1", kinds).fetchone()
            except sqlite3.Error as error:
                raise LogbookError(f"cannot read the logbook file {path}: {error}") from error
            finally:
                if connection is not self._connection:
                    connection.close()
            if row is not None:
                return _row_record(row)
        return None

    def close(self) -> None:
        """Close the current file (a later append is an error)."""
        if self._connection is not None:
            self._connection.close()
            self._connection = None


def _error_of(error: sqlite3.Error, what: str) -> LogbookError:
    full = (getattr(error, "sqlite_errorcode", None) == sqlite3.SQLITE_FULL
            or "full" in str(error))
    return (LogbookFull if full else LogbookError)(f"{what}: {error}")


def _has_table(connection: sqlite3.Connection) -> bool:
    """Whether the file has its table: a writer killed while it made a new file leaves
    one without (SQLite rolls the half-made schema back), which holds no record."""
    return connection.execute("SELECT count(*) FROM sqlite_master WHERE type = 'table' "
                              "AND name = 'records'").fetchone()[0] > 0


def _last_of(path: Path) -> tuple | None:
    connection = _connect(path)
    try:
        if not _has_table(connection):
            return None
        return connection.execute(
            "SELECT seq, hash FROM records ORDER BY seq DESC LIMIT 1").fetchone()
    except sqlite3.Error as error:
        raise LogbookError(f"cannot read the logbook file {path}: {error}") from error
    finally:
        connection.close()


def _file_rows(path: Path) -> Iterator[tuple]:
    connection = _connect(path)
    try:
        if not _has_table(connection):
            return
        yield from connection.execute(
            "SELECT seq, stamp, machine, kind, data, prev, hash FROM records ORDER BY seq")
    except sqlite3.Error as error:
        raise LogbookError(f"cannot read the logbook file {path}: {error}") from error
    finally:
        connection.close()


def logbook_paths(sources: Iterable[str | Path]) -> list[Path]:
    """The logbook files of folders and files named in ``sources``, in the order given
    (a folder's oldest first).

    Raises:
        LogbookError: a source is neither a logbook folder nor a logbook file.
    """
    paths: list[Path] = []
    for source in sources:
        source = Path(source)
        if source.is_dir():
            files = logbook_files(source)
            if not files:
                raise LogbookError(f"{source} holds no logbook file (logbook-NNNNN.sqlite)")
            paths.extend(files)
        elif source.is_file():
            paths.append(source)
        else:
            raise LogbookError(f"no logbook at {source}")
    return paths


def read_records(sources: Iterable[str | Path]) -> Iterator[Record]:
    """Every record of the logbooks ``sources`` (folders or files), in file order."""
    for path in logbook_paths(sources):
        for row in _file_rows(path):
            yield _row_record(row)


@dataclass(frozen=True)
class Verification:
    """What :func:`verify` found.

    Attributes:
        records: how many records it checked.
        broken: None if the chain holds; else where it breaks: ``(file, seq, why)``.
    """

    records: int
    broken: tuple[Path, int, str] | None

    @property
    def ok(self) -> bool:
        """Whether every record is chained to the one before."""
        return self.broken is None


def verify(folder: str | Path) -> Verification:
    """Check the chain of every record of a logbook folder (or of one file)."""
    paths = logbook_paths([folder])
    prev, expected_seq, count = None, None, 0
    for path in paths:
        for row in _file_rows(path):
            seq, stamp, machine, kind, data, stored_prev, digest = row
            count += 1
            if expected_seq is None:
                expected_seq = int(seq)
                # Rotation may have removed the oldest files: then the first record
                # kept starts the chain.
                prev = GENESIS if int(seq) == 1 else stored_prev
            if int(seq) != expected_seq:
                why = (f"record {expected_seq} is missing (the next is {seq})"
                       if int(seq) > expected_seq else f"record {seq} is out of order")
                return Verification(count, (path, expected_seq, why))
            if stored_prev != prev:
                return Verification(count, (path, int(seq), "it does not follow the record "
                                                            "before (prev hash differs)"))
            if record_hash(stored_prev, int(seq), stamp, machine, kind, data) != digest:
                return Verification(count, (path, int(seq), "its contents do not match "
                                                            "its hash (edited)"))
            prev, expected_seq = digest, int(seq) + 1
    return Verification(count, None)
