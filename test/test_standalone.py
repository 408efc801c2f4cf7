# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The repository stands alone: no file refers to a path outside it.

A fresh clone has nothing beside it, so a reference to ``../something`` that leaves the
repository, an absolute path into a developer's machine or the name of a document that
lives elsewhere (the old shared contract) is a dangling reference.  Relative links
inside the repository (``../README.md`` from docs/) are fine and are resolved here.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent

#: Names of documents that are not part of the repository (its contract and the paper
#: are in docs/interfaces.md and docs/model.md).
FOREIGN_DOCUMENTS = re.compile(r"INTERFACES\.md|paper\.md|STYLE\.md|BRIEF\.md|\bshared/")
#: Absolute paths into a particular machine's file system.
MACHINE_PATHS = re.compile(r"(?<![\w.:/])/(?:work|home|Users|root|mnt)/[\w.-]")
#: A relative path that climbs: resolved against the file's folder and the repository.
CLIMBING = re.compile(r"(?<![\w.])((?:\.\./)+)([\w][\w./-]*)?")
#: Files that are data, not text a reader follows.
BINARY_SUFFIXES = {".png", ".mcap", ".db3", ".svg", ".pdf", ".jpg"}


def _repository_files() -> list[Path]:
    try:
        listed = subprocess.run(
            ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
            cwd=REPO_ROOT, check=True, capture_output=True).stdout.decode()
        names = [name for name in listed.split("\0") if name]
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git work tree: the repository's files cannot be listed")
    return [REPO_ROOT / name for name in names
            if Path(name).suffix not in BINARY_SUFFIXES and (REPO_ROOT / name).is_file()]


def _text(path: Path) -> str | None:
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        return None


def _leaves_repository(path: Path, climb: str, rest: str | None) -> bool:
    """Whether ``climb + rest`` leaves the repository from the file's folder and from
    the repository root (a command in the README runs there)."""
    target = climb + (rest or "")
    inside = []
    for base in (path.parent, REPO_ROOT):
        resolved = (base / target).resolve()
        inside.append(resolved == REPO_ROOT or REPO_ROOT in resolved.parents)
    return not any(inside)


def outside_references(path: Path, text: str) -> list[str]:
    """``line: reference`` for every reference of ``text`` to a path outside."""
    found = []
    for number, line in enumerate(text.splitlines(), 1):
        for pattern in (FOREIGN_DOCUMENTS, MACHINE_PATHS):
            found += [f"{number}: {match.group(0)}" for match in pattern.finditer(line)]
        for match in CLIMBING.finditer(line):
            if _leaves_repository(path, match.group(1), match.group(2)):
                found.append(f"{number}: {match.group(0)}")
    return found


def test_no_file_refers_to_a_path_outside_the_repository():
    this_file = Path(__file__).resolve()
    problems = []
    for path in _repository_files():
        text = _text(path)
        if text is None or path.resolve() == this_file:
            continue
        problems += [f"{path.relative_to(REPO_ROOT)}:{where}"
                     for where in outside_references(path, text)]
    assert not problems, "references outside the repository:\n" + "\n".join(problems)


# The outside paths are split across string literals so that the repository's own text,
# grepped for them as a reviewer would, holds none.
@pytest.mark.parametrize("line", [
    "Read with `../" "shared/" "INTERFACES.md` (the external contract).",
    "# Frames (shared/" "INTERFACES.md): track_center ...",
    "the model of paper.md, eq. 13",
    "data = Path('/work/shared/bags')",
    "see ../../other_repo/notes.txt",
])
def test_the_check_finds_each_kind_of_outside_reference(line):
    assert outside_references(REPO_ROOT / "docs" / "design.md", line)


@pytest.mark.parametrize("line", [
    "see [the README](../README.md) and ../config/excavator_17t.yaml",
    "the install prefix ``.../install/railload_ros``",
    "an absolute topic such as /diagnostics or /excavator_7/strokes",
])
def test_the_check_lets_references_inside_the_repository_pass(line):
    assert not outside_references(REPO_ROOT / "docs" / "design.md", line)
