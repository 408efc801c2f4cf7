# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""railload logbook: the listing and its filters, the CSV of the same records, --verify
naming the record where a hand edit broke the chain, and the fleet's table."""

from __future__ import annotations

import csv
import io
import math
import sqlite3

import pytest

from railload_ros.logbook.store import Logbook, logbook_files

T0 = 1_800_000_000.0    # 2027-01-15T08:00:00Z


@pytest.fixture
def logbook(tmp_path):
    folder = tmp_path / "logbook"
    book = Logbook(folder)
    book.append("parameters", T0, "excavator_7", {"file_sha256": "ab" * 32, "header": []})
    book.append("alarm_start", T0 + 2.32, "excavator_7",
                {"reason": "lift_off", "wheel": "A", "q": 1740.0, "margin": 0.04,
                 "utilisation": 1.006})
    book.append("alarm_end", T0 + 3.30, "excavator_7",
                {"start": T0 + 2.32, "end": T0 + 3.30, "duration": 0.98, "wheel": "A",
                 "min_q": 12.5, "min_margin": 0.0013, "max_utilisation": 1.05,
                 "reasons": "lift_off,recovering"})
    book.append("cycle", T0 + 16.6, "excavator_7", {"payload": 889.5, "shift_total": 889.5,
                                                    "shift_cycles": 1, "tare": 0.0})
    book.append("alarm_start", T0 + 86400, "excavator_8",
                {"reason": "unknown", "wheel": "-", "q": math.nan, "margin": math.nan,
                 "utilisation": math.nan})
    book.close()
    return folder


def _seqs(text: str) -> list[int]:
    return [int(line.split()[0][1:]) for line in text.splitlines()]


def test_it_lists_every_record_oldest_first(railload, logbook):
    done = railload("logbook", logbook)
    assert done.returncode == 0, done.stderr
    assert _seqs(done.stdout) == [1, 2, 3, 4, 5]
    end = done.stdout.splitlines()[2]
    assert "alarm_end" in end and "wheel=A" in end and "min_q=0.01 kN" in end
    assert "start=2027-01-15T08:00:02.320Z" in end and "duration=0.980 s" in end


@pytest.mark.parametrize("options, expected", [
    (["--kind", "alarm_start", "alarm_end"], [2, 3, 5]),
    (["--machine", "excavator_8"], [5]),
    (["--since", "2027-01-15T08:00:03", "--until", str(T0 + 20)], [3, 4]),
    (["--since", "2027-01-16T00:00:00+00:00"], [5]),
])
def test_the_filters_choose_by_kind_machine_and_time(railload, logbook, options, expected):
    done = railload("logbook", logbook, *options)
    assert done.returncode == 0, done.stderr
    assert _seqs(done.stdout) == expected


def test_the_csv_holds_the_same_records_as_the_listing(railload, logbook, tmp_path):
    listed = railload("logbook", logbook, "--kind", "alarm_start", "alarm_end")
    out = tmp_path / "alarms.csv"
    assert railload("logbook", logbook, "--kind", "alarm_start", "alarm_end",
                    "--csv", out).returncode == 0
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert [int(r["seq"]) for r in rows] == _seqs(listed.stdout)
    assert [r["kind"] for r in rows] == ["alarm_start", "alarm_end", "alarm_start"]
    assert float(rows[1]["start"]) == T0 + 2.32 and rows[1]["wheel"] == "A"
    assert float(rows[1]["min_q"]) == 12.5
    assert rows[2]["q"] == "nan" and rows[2]["machine"] == "excavator_8"
    assert list(rows[0])[:5] == ["seq", "stamp", "time", "machine", "kind"]


def test_verify_holds_an_untouched_logbook(railload, logbook):
    done = railload("logbook", logbook, "--verify")
    assert done.returncode == 0
    assert "5 records, the chain holds" in done.stdout


def test_verify_says_where_a_hand_edit_breaks_the_chain(railload, logbook):
    # What someone with the file and sqlite3 can do: drop the guard, lessen the alarm.
    path = logbook_files(logbook)[0]
    connection = sqlite3.connect(path)
    connection.execute("DROP TRIGGER records_no_update")
    connection.execute("UPDATE records SET data = replace(data, '\"min_q\":12.5', "
                       "'\"min_q\":9000.0') WHERE seq = 3")
    connection.commit()
    connection.close()
    assert "min_q=9.00 kN" in railload("logbook", logbook, "--kind", "alarm_end").stdout
    done = railload("logbook", logbook, "--verify")
    assert done.returncode == 1
    assert f"the chain breaks at record 3 in {path.name}: its contents do not match" \
        in done.stdout


def test_a_missing_logbook_is_one_line(railload, tmp_path):
    done = railload("logbook", tmp_path / "nothing")
    assert done.returncode == 2
    assert done.stderr.strip() == f"railload logbook: error: no logbook at {tmp_path}/nothing"


def test_a_bad_time_is_refused(railload, logbook):
    done = railload("logbook", logbook, "--since", "yesterday")
    assert done.returncode == 2 and "not a time" in done.stderr


def test_the_fleet_table_sums_each_machine_and_day(railload, logbook, tmp_path):
    pytest.importorskip("pyarrow")
    import pyarrow.parquet as pq

    done = railload("logbook", logbook, "--fleet", tmp_path / "fleet")
    assert done.returncode == 0, done.stderr
    table = pq.read_table(tmp_path / "fleet" / "logbooks.parquet").to_pylist()
    assert [(r["machine"], r["day"]) for r in table] == [("excavator_7", "2027-01-15"),
                                                         ("excavator_8", "2027-01-16")]
    first = table[0]
    assert first["chain_ok"] and first["lift_off_alarms"] == 1
    assert first["alarm_time"] == pytest.approx(0.98) and first["min_q"] == 12.5
    assert first["cycles"] == 1 and first["payload"] == pytest.approx(889.5)
