# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The layout of docs/design.md read as data: the modules it lists with their concerns,
and the modules of the tree it covers."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DESIGN = ROOT / "docs" / "design.md"
#: The trees the layout covers.
MAPPED = ("railload_ros", "tools")


def section(title: str) -> str:
    text = DESIGN.read_text()
    start = text.index(f"\n{title}\n")
    end = text.find("\n## ", start + 1)
    return text[start:end if end >= 0 else None]


def layout_entries() -> list[tuple[str, str]]:
    """(path, concern) of each module of the layout block, from its indentation (two
    spaces a level)."""
    block = section("## Layout").split("```")[1]
    entries, folders = [], []
    for line in block.splitlines():
        if not line.strip():
            continue
        depth = (len(line) - len(line.lstrip(" "))) // 2
        name, _, concern = line.strip().partition(" ")
        del folders[depth:]
        assert len(folders) == depth, f"layout line indented too far: {line!r}"
        if name.endswith("/"):
            folders.append(name.rstrip("/"))
        else:
            entries.append(("/".join([*folders, name]), concern.strip()))
    return entries


def layout_paths() -> list[str]:
    """The paths of the layout block, in its order."""
    return [path for path, _ in layout_entries()]


def tree_paths() -> set[str]:
    found = set()
    for top in MAPPED:
        for path in (ROOT / top).rglob("*"):
            if path.suffix not in (".py", ".sh") or path.name == "__init__.py":
                continue
            if "__pycache__" in path.parts:
                continue
            found.add(path.relative_to(ROOT).as_posix())
    return found


def layers() -> list[str]:
    """The package's top-level entries (folders and modules, without ``.py``) in the
    order of the layout: each may import only itself and those before it."""
    order: list[str] = []
    for path in layout_paths():
        parts = path.split("/")
        if parts[0] == "railload_ros":
            top = parts[1].removesuffix(".py")
            if top not in order:
                order.append(top)
    return order
