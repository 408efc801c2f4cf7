# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload logbook``: list, filter, export and verify a machine's logbook.

Reads logbook folders (logbook_node's ``folder``) or single logbook files; lists the
records oldest first, one a line; ``--since``/``--until``/``--machine``/``--kind``
choose which; ``--csv`` writes the chosen records (one row each, a column per field);
``--verify`` checks the hash chain and says where it breaks (exit code 1).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from datetime import datetime, timezone
from typing import Any, Iterable, TextIO

from railload_ros.cli.main import CommandError
from railload_ros.logbook.store import LogbookError, Record, read_records, verify

EXAMPLES = """\
examples:
  railload logbook ~/.ros/railload_logbook
  railload logbook ~/.ros/railload_logbook --kind alarm_end --since 2026-12-21T06:00
  railload logbook ~/.ros/railload_logbook --csv alarms.csv --kind alarm_start alarm_end
  railload logbook ~/.ros/railload_logbook --verify
  railload logbook fleet/*/logbook --fleet out/fleet     # per machine and day, Parquet

Times: seconds since the epoch, or ISO 8601 (UTC unless it names a zone).  Kinds:
parameters, alarm_start, alarm_end, permit, fault, fault_cleared, cycle, tare,
shift_reset (docs/logbook.md).
"""

#: The leading CSV columns; the records' fields follow, then the hash.
CSV_COLUMNS = ("seq", "stamp", "time", "machine", "kind")
#: Fields that hold a time [s since the epoch], shown as UTC times in the listing.
TIME_FIELDS = ("start", "end")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``railload logbook``."""
    parser.add_argument("logbooks", nargs="+", metavar="LOGBOOK",
                        help="logbook folders or logbook-NNNNN.sqlite files")
    parser.add_argument("--since", type=parse_time, help="records at or after this time")
    parser.add_argument("--until", type=parse_time, help="records at or before this time")
    parser.add_argument("--machine", action="append",
                        help="only this machine_id (repeatable)")
    parser.add_argument("--kind", nargs="+", help="only these kinds of record")
    parser.add_argument("--csv", metavar="FILE", help="write the records to FILE as CSV "
                        "('-': standard output) instead of listing them")
    parser.add_argument("--verify", action="store_true",
                        help="check the hash chain of each logbook (exit 1 if broken)")
    parser.add_argument("--fleet", metavar="OUT", help="the fleet's table instead: per "
                        "machine and day, OUT/logbooks.parquet (railload_ros.fleet.logbooks)")


def parse_time(text: str) -> float:
    """Seconds since the epoch from a number or an ISO 8601 time (UTC if no zone)."""
    try:
        return float(text)
    except ValueError:
        pass
    try:
        moment = datetime.fromisoformat(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"not a time: {text!r} (seconds since the epoch or ISO 8601)") from None
    if moment.tzinfo is None:
        moment = moment.replace(tzinfo=timezone.utc)
    return moment.timestamp()


def utc(stamp: float) -> str:
    """``2026-12-21T23:59:59.123Z``."""
    moment = datetime.fromtimestamp(stamp, tz=timezone.utc)
    return moment.strftime("%Y-%m-%dT%H:%M:%S.") + f"{moment.microsecond // 1000:03d}Z"


def chosen(records: Iterable[Record], args: argparse.Namespace) -> Iterable[Record]:
    """The records the filters let through."""
    for record in records:
        if args.since is not None and record.stamp < args.since:
            continue
        if args.until is not None and record.stamp > args.until:
            continue
        if args.machine and record.machine not in args.machine:
            continue
        if args.kind and record.kind not in args.kind:
            continue
        yield record


def _shown(key: str, value: Any) -> str:
    if isinstance(value, float):
        if key in TIME_FIELDS and math.isfinite(value):
            return utc(value)
        if key in ("q", "min_q"):
            return f"{value / 1000:.2f} kN"
        if key == "duration":
            return f"{value:.3f} s"
        return f"{value:.6g}"
    if isinstance(value, (list, dict)):
        return json.dumps(value)
    return str(value)


def line_of(record: Record) -> str:
    """One record as one line of the listing."""
    fields = " ".join(f"{key}={_shown(key, value)}" for key, value in record.data.items())
    return f"#{record.seq:<6d} {utc(record.stamp)} {record.machine} {record.kind:<13s} " \
           f"{fields}"


def write_csv(records: list[Record], stream: TextIO) -> None:
    """The records as CSV: :data:`CSV_COLUMNS`, every field of any record, the hash."""
    fields: list[str] = []
    for record in records:
        fields.extend(key for key in record.data if key not in fields)
    writer = csv.writer(stream, lineterminator="\n")
    writer.writerow([*CSV_COLUMNS, *fields, "hash"])
    for record in records:
        values = [record.data.get(key, "") for key in fields]
        writer.writerow([record.seq, repr(record.stamp), utc(record.stamp), record.machine,
                         record.kind,
                         *(json.dumps(v) if isinstance(v, (list, dict)) else
                           repr(v) if isinstance(v, float) else v for v in values),
                         record.hash])


def run(args: argparse.Namespace) -> int:
    """List, export or verify (module docstring)."""
    try:
        if args.fleet:
            from railload_ros.fleet.logbooks import (
                format_logbook_rows,
                logbook_rows,
                write_logbook_table,
            )
            rows = logbook_rows(args.logbooks)
            print(format_logbook_rows(rows))
            print(f"table: {write_logbook_table(rows, args.fleet)}")
            return 0
        if args.verify:
            broken = 0
            for logbook in args.logbooks:
                result = verify(logbook)
                if result.ok:
                    print(f"{logbook}: {result.records} records, the chain holds")
                else:
                    path, seq, why = result.broken
                    broken += 1
                    print(f"{logbook}: the chain breaks at record {seq} in {path.name}: "
                          f"{why}")
            return 1 if broken else 0
        records = list(chosen(read_records(args.logbooks), args))
    except LogbookError as error:
        raise CommandError(str(error)) from None
    if args.csv:
        if args.csv == "-":
            write_csv(records, sys.stdout)
        else:
            try:
                with open(args.csv, "w", newline="") as stream:
                    write_csv(records, stream)
            except OSError as error:
                raise CommandError(f"cannot write {args.csv}: {error.strerror}") from None
        return 0
    for record in records:
        print(line_of(record))
    if not records:
        print("no records", file=sys.stderr)
    return 0
