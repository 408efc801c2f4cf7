# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""docs/design.md is the map of the code: its layout lists every module of the package
and of tools/, nothing that is not there, each with its one concern; module names are
unique outside cli/ and nodes/ (the rule of its "One concern per module")."""

from __future__ import annotations

import ast
from collections import Counter
from pathlib import Path

from support.design_map import layout_entries, layout_paths, ROOT, tree_paths

#: The longest line the layout gives a module's concern.
CONCERN_WIDTH = 80
#: Folders whose module names repeat others' on purpose: a subcommand, a node.
NAMED_AFTER_WHAT_THEY_RUN = ("railload_ros/cli", "railload_ros/nodes")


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


def test_every_module_of_the_layout_has_its_one_concern_in_a_line():
    for path, concern in layout_entries():
        assert concern, f"{path}: no concern in docs/design.md"
        assert len(concern) <= CONCERN_WIDTH, f"{path}: concern longer than one line"


def test_every_module_opens_with_a_docstring_saying_what_it_holds():
    for path in sorted(tree_paths()):
        if path.endswith(".py"):
            doc = ast.get_docstring(ast.parse((ROOT / path).read_text(encoding="utf-8")))
            assert doc and doc.splitlines()[0].strip(), f"{path}: no module docstring"


def test_module_names_are_unique_outside_the_subcommands_and_the_nodes():
    names = Counter(Path(path).name for path in tree_paths()
                    if not path.startswith(NAMED_AFTER_WHAT_THEY_RUN))
    assert sorted(name for name, count in names.items() if count > 1) == []


def test_the_test_helper_package_lists_each_of_its_modules_once():
    support = ROOT / "test" / "support"
    doc = ast.get_docstring(ast.parse((support / "__init__.py").read_text(encoding="utf-8")))
    listed = [line.split()[0] for line in doc.splitlines() if line.startswith("    ")]
    modules = sorted(path.stem for path in support.glob("*.py") if path.stem != "__init__")
    assert sorted(listed) == modules


def test_the_layout_parser_reads_nesting():
    # The check above rests on the parser; a folder's files must land in the folder.
    listed = layout_paths()
    assert "railload_ros/synth/truth/closure.py" in listed
    assert "railload_ros/urdf.py" in listed
    assert "tools/soak.py" in listed
    concerns = dict(layout_entries())
    assert concerns["railload_ros/core/names.py"].startswith("joint, line, wheel")
