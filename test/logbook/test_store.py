# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The logbook's store: records come back as written, the chain shows an edit, a delete
or an insert, rotation keeps the chain across files, and a full file is reported."""

from __future__ import annotations

import math
import sqlite3

import pytest

from railload_ros.logbook.store import (
    GENESIS,
    Logbook,
    LogbookError,
    LogbookFull,
    canonical_json,
    logbook_files,
    read_records,
    verify,
)


def _fill(folder, count, **kwargs):
    book = Logbook(folder, **kwargs)
    written = [book.append("alarm_start" if k % 2 else "alarm_end", 1.7e9 + 0.25 * k,
                           "excavator_17t", {"k": k, "q": -1.5e3 * k, "wheel": "ABCD"[k % 4]})
               for k in range(count)]
    book.close()
    return written


def test_records_come_back_as_written_and_chained(tmp_path):
    written = _fill(tmp_path, 20)
    read = list(read_records([tmp_path]))
    assert read == written
    assert [r.seq for r in read] == list(range(1, 21))
    assert read[0].prev == GENESIS
    assert all(b.prev == a.hash for a, b in zip(read, read[1:]))
    result = verify(tmp_path)
    assert result.ok and result.records == 20


def test_a_reopened_logbook_goes_on_with_the_chain(tmp_path):
    first = _fill(tmp_path, 3)
    again = _fill(tmp_path, 2)
    assert [r.seq for r in again] == [4, 5]
    assert again[0].prev == first[-1].hash
    assert verify(tmp_path).ok


def test_non_finite_values_are_stored_as_text():
    assert canonical_json({"q": math.nan, "t": math.inf}) == '{"q":"nan","t":"inf"}'


def test_the_table_refuses_update_and_delete(tmp_path):
    _fill(tmp_path, 2)
    connection = sqlite3.connect(logbook_files(tmp_path)[0])
    with pytest.raises(sqlite3.DatabaseError, match="append-only"):
        connection.execute("UPDATE records SET kind = 'x' WHERE seq = 1")
    with pytest.raises(sqlite3.DatabaseError, match="append-only"):
        connection.execute("DELETE FROM records WHERE seq = 1")
    connection.close()


def _tamper(path, *statements):
    """What someone with the file can do: drop the triggers, change rows."""
    connection = sqlite3.connect(path)
    connection.execute("DROP TRIGGER records_no_update")
    connection.execute("DROP TRIGGER records_no_delete")
    for statement in statements:
        connection.execute(statement)
    connection.commit()
    connection.close()


@pytest.mark.parametrize("statement, seq, why", [
    ("UPDATE records SET data = replace(data, '-7500.0', '-75000.0') WHERE seq = 6", 6,
     "edited"),
    ("DELETE FROM records WHERE seq = 4", 4, "missing"),
    ("UPDATE records SET hash = 'f' || substr(hash, 2) WHERE seq = 9", 9, "edited"),
])
def test_an_edit_breaks_the_chain_where_it_was_made(tmp_path, statement, seq, why):
    _fill(tmp_path, 12)
    _tamper(logbook_files(tmp_path)[0], statement)
    result = verify(tmp_path)
    assert not result.ok
    path, where, reason = result.broken
    assert where == seq and why in reason and path == logbook_files(tmp_path)[0]


def test_a_record_and_its_hash_rewritten_together_break_the_next_link(tmp_path):
    from railload_ros.logbook.store import record_hash

    written = _fill(tmp_path, 5)
    r = written[2]
    data = canonical_json({**r.data, "q": 0.0})
    forged = record_hash(r.prev, r.seq, r.stamp, r.machine, r.kind, data)
    _tamper(logbook_files(tmp_path)[0],
            f"UPDATE records SET data = '{data}', hash = '{forged}' WHERE seq = 3")
    broken = verify(tmp_path).broken
    assert broken is not None and broken[1] == 4 and "prev hash" in broken[2]


def test_rotation_starts_new_files_and_the_chain_runs_through_them(tmp_path):
    written = _fill(tmp_path, 400, max_file_bytes=16 * 1024)
    files = logbook_files(tmp_path)
    assert len(files) >= 3
    assert list(read_records([tmp_path])) == written
    assert verify(tmp_path).ok


def test_rotation_removes_the_oldest_files_and_the_rest_still_verifies(tmp_path):
    _fill(tmp_path, 400, max_file_bytes=16 * 1024, max_files=2)
    files = logbook_files(tmp_path)
    assert len(files) == 2
    records = list(read_records([tmp_path]))
    assert records[0].seq > 1 and records[-1].seq == 400
    assert verify(tmp_path).ok


def test_a_full_file_fails_as_a_full_disk_and_keeps_what_it_had(tmp_path):
    book = Logbook(tmp_path, max_page_count=8, max_file_bytes=0)
    written = []
    with pytest.raises(LogbookFull, match="full"):
        for k in range(10_000):
            written.append(book.append("cycle", float(k), "m", {"pad": "x" * 200}))
    # The failed record changed nothing: the writer goes on where it was.
    assert book.seq == written[-1].seq
    book.close()
    assert list(read_records([tmp_path])) == written
    assert verify(tmp_path).ok


def test_a_folder_that_cannot_be_made_is_one_line(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(LogbookError, match="cannot make the logbook folder"):
        Logbook(blocker / "logbook")


def test_last_finds_the_newest_record_of_a_kind_across_files(tmp_path):
    written = _fill(tmp_path, 300, max_file_bytes=16 * 1024)
    book = Logbook(tmp_path)
    assert book.last(["alarm_end"]) == [r for r in written if r.kind == "alarm_end"][-1]
    assert book.last(["nothing"]) is None
    book.close()
