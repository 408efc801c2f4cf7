# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A fleet's logbooks: per machine and UTC day, what the machines' logbooks hold.

Alongside the bags (:mod:`.run`), the fleet analysis takes logbook folders
(logbook_node's, one per machine, or many under a tree): ``railload logbook LOGBOOK...
--fleet OUT`` writes ``OUT/logbooks.parquet`` with one row per machine and day
(:data:`LOGBOOK_COLUMNS`) and prints it.  A logbook whose chain does not verify is
still summarised; its rows say so (``chain_ok`` false), since an edited logbook is a
finding in itself.
"""

from __future__ import annotations

import math
from collections import defaultdict
from datetime import datetime, timezone
from pathlib import Path
from typing import Iterable

import pyarrow as pa
import pyarrow.parquet as pq

from railload_ros.logbook.store import read_records, verify

#: The columns of the logbook table, in order, with their meaning.
LOGBOOK_COLUMNS = {
    "machine": "machine_id",
    "day": "UTC date of the records (YYYY-MM-DD)",
    "logbook": "the logbook folder",
    "chain_ok": "the logbook's hash chain verifies",
    "lift_off_alarms": "alarm episodes with a lift-off or tipping reason",
    "unknown_alarms": "alarm episodes of unknown load only (faults, starts)",
    "alarm_time": "seconds under the alarm in all episodes [s]",
    "longest_alarm": "the longest episode [s]",
    "min_q": "the smallest wheel load of the lift-off episodes [N] (NaN: none)",
    "faults": "fault records (ERROR, STALE, a node lost)",
    "permit_withdrawals": "times the motion permit was withdrawn",
    "cycles": "weighed cycles",
    "payload": "their payload in all [kg]",
}


def _day(stamp: float) -> str:
    return datetime.fromtimestamp(stamp, tz=timezone.utc).strftime("%Y-%m-%d")


def logbook_rows(folders: Iterable[str | Path]) -> list[dict]:
    """The table's rows (:data:`LOGBOOK_COLUMNS`) of the logbook ``folders``."""
    rows: list[dict] = []
    for folder in folders:
        chain_ok = verify(folder).ok
        table: dict[tuple[str, str], dict] = defaultdict(lambda: {
            "lift_off_alarms": 0, "unknown_alarms": 0, "alarm_time": 0.0,
            "longest_alarm": 0.0, "min_q": math.nan, "faults": 0, "permit_withdrawals": 0,
            "cycles": 0, "payload": 0.0})
        for record in read_records([folder]):
            row = table[(record.machine, _day(record.stamp))]
            data = record.data
            if record.kind == "alarm_end":
                reasons = set(str(data.get("reasons", "")).split(","))
                if reasons & {"lift_off", "tipping"}:
                    row["lift_off_alarms"] += 1
                    q = data.get("min_q")
                    if isinstance(q, float) and not q >= row["min_q"]:
                        row["min_q"] = q
                else:
                    row["unknown_alarms"] += 1
                duration = float(data.get("duration", 0.0))
                row["alarm_time"] += duration
                row["longest_alarm"] = max(row["longest_alarm"], duration)
            elif record.kind == "fault":
                row["faults"] += 1
            elif record.kind == "permit" and data.get("permitted") is False:
                row["permit_withdrawals"] += 1
            elif record.kind == "cycle":
                row["cycles"] += 1
                row["payload"] += float(data.get("payload", 0.0))
        for (machine, day), values in sorted(table.items()):
            rows.append({"machine": machine, "day": day, "logbook": str(folder),
                         "chain_ok": chain_ok, **values})
    return rows


def write_logbook_table(rows: list[dict], out: str | Path) -> Path:
    """``<out>/logbooks.parquet`` of ``rows``; its path."""
    path = Path(out) / "logbooks.parquet"
    path.parent.mkdir(parents=True, exist_ok=True)
    columns = {name: [row[name] for row in rows] for name in LOGBOOK_COLUMNS}
    pq.write_table(pa.table(columns), path)
    return path


def format_logbook_rows(rows: list[dict]) -> str:
    """The rows as the text ``railload logbook --fleet`` prints."""
    lines = [f"{'machine':16s} {'day':10s} chain  lift-off unknown  alarm s  faults "
             f"cycles  payload kg  min Q kN"]
    for row in rows:
        min_q = "-" if math.isnan(row["min_q"]) else f"{row['min_q'] / 1e3:.2f}"
        lines.append(f"{row['machine']:16s} {row['day']:10s} "
                     f"{'ok' if row['chain_ok'] else 'BROKEN':5s} {row['lift_off_alarms']:8d} "
                     f"{row['unknown_alarms']:7d} {row['alarm_time']:8.1f} {row['faults']:7d} "
                     f"{row['cycles']:6d} {row['payload']:11.0f} {min_q:>9s}")
    return "\n".join(lines)
