"""docs/design.md is the map of the code: its layout lists every module of the package
and of tools/, nothing that is not there, and names each module over ~400 lines."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DESIGN = ROOT / "docs" / "design.md"
#: The trees the layout covers.
MAPPED = ("railload_ros", "tools")
#: Longer than this, a module needs its reason in the design notes.
LONG = 400


def _section(title: str) -> str:
    text = DESIGN.read_text()
    start = text.index(f"\n{title}\n")
    end = text.find("\n## ", start + 1)
    return text[start:end if end >= 0 else None]


def layout_paths() -> list[str]:
    """The paths of the layout block, from its indentation (two spaces a level)."""
    block = _section("## Layout").split("```")[1]
    paths, folders = [], []
    for line in block.splitlines():
        if not line.strip():
            continue
        depth = (len(line) - len(line.lstrip(" "))) // 2
        name = line.split()[0]
        del folders[depth:]
        assert len(folders) == depth, f"layout line indented too far: {line!r}"
        if name.endswith("/"):
            folders.append(name.rstrip("/"))
        else:
            paths.append("/".join([*folders, name]))
    return paths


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


def test_the_layout_lists_every_module_once_and_only_modules_that_exist():
    listed = layout_paths()
    assert len(listed) == len(set(listed)), sorted(p for p in listed if listed.count(p) > 1)
    tree = tree_paths()
    assert sorted(tree - set(listed)) == [], "in the tree, missing from docs/design.md"
    assert sorted(set(listed) - tree) == [], "in docs/design.md, not in the tree"


def test_every_package_folder_of_the_layout_is_a_package():
    for path in layout_paths():
        folder = (ROOT / path).parent
        if folder.name != "tools" and folder != ROOT / "railload_ros":
            assert (folder / "__init__.py").is_file(), folder


def test_the_modules_over_400_lines_are_named_with_their_reason():
    named = set(re.findall(r"^- `([\w/]+\.py)`: \S", _section("### Modules over 400 lines"),
                           flags=re.M))
    long = set()
    for path in tree_paths():
        lines = len((ROOT / path).read_text().splitlines())
        if lines > LONG:
            long.add(path.removeprefix("railload_ros/"))
    assert sorted(long - named) == [], "over 400 lines without a reason in docs/design.md"
    assert sorted(named - long) == [], "named as long in docs/design.md but not over 400"


def test_the_layout_parser_reads_nesting():
    # The check above rests on the parser; a folder's files must land in the folder.
    listed = layout_paths()
    assert "railload_ros/synth/truth/closure.py" in listed
    assert "railload_ros/urdf.py" in listed
    assert "tools/soak.py" in listed
