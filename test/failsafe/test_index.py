# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""docs/what_happens_when.md against the tests: every case has a test, and every test it
names exists.

Some cases are tested where they were first built and are referenced, not repeated:
case 13 (``railload record`` stopped by SIGTERM or SIGINT leaves a readable bag with
every message up to the stop) is test/nodes/test_record.py::test_a_stop_mid_recording_
leaves_a_readable_bag_of_everything_received; others are listed in the table.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DOC = REPO / "docs" / "what_happens_when.md"

#: The cases of the fail-safe issue, by a word of their row's "situation".
CASES = {
    1: "NaN", 2: "outside its cylinder", 3: "negative pressure", 4: "missing, duplicated",
    5: "transducer silent", 6: "strokes topic silent", 7: "stamps repeated",
    8: "pressures late", 9: "huge strokes message", 10: "killed (SIGKILL)",
    11: "parameter file", 12: "corrupt or truncated bag", 13: "`railload record` stopped",
    "pre-warning": "warn_fraction", "events": "raised or cleared",
}


def rows() -> list[tuple[str, str]]:
    """(situation, tested by) of every row of the table."""
    out = []
    for line in DOC.read_text().splitlines():
        cells = [cell.strip() for cell in re.split(r"(?<!\\)\|", line.strip().strip("|"))]
        if len(cells) == 5 and cells[0] not in ("situation", "---"):
            out.append((cells[0], cells[4]))
    return out


def references(cell: str) -> list[tuple[Path, str]]:
    """``file.py::test`` and ``::test`` (same file as the one before) of a cell."""
    found = []
    current = None
    for path, name in re.findall(r"`([\w/.]*?\.py)?::(\w+)`", cell):
        if path:
            current = REPO / path if "/" in path else Path(__file__).parent / path
        assert current is not None, cell
        found.append((current, name))
    return found


def functions(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    return {node.name for node in ast.walk(tree) if isinstance(node, ast.FunctionDef)}


def test_every_case_has_a_row_with_a_test():
    table = rows()
    for case, word in CASES.items():
        matching = [tested for situation, tested in table if word in situation]
        assert matching, f"case {case}: no row whose situation mentions {word!r}"
        assert any(references(tested) for tested in matching), f"case {case}: no test"


def test_every_test_named_exists():
    named = [ref for _, tested in rows() for ref in references(tested)]
    assert len(named) > 20
    for path, name in named:
        assert path.is_file(), path
        assert name in functions(path), f"{path.relative_to(REPO)} has no {name}"
