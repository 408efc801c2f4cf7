# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Every Python file of the repository carries the licence header of package.xml's
licence (tools/license_headers.py adds it), and the check sees a file without one."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _tool():
    spec = importlib.util.spec_from_file_location('license_headers',
                                                  ROOT / 'tools' / 'license_headers.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_python_file_has_the_licence_header():
    tool = _tool()
    files = tool.python_files()
    assert len(files) > 150
    assert [str(path.relative_to(ROOT)) for path in
            tool.missing(files, tool.package_license())] == []


def test_the_check_sees_a_file_without_the_header_and_the_tool_adds_it(tmp_path):
    tool = _tool()
    license_id = tool.package_license()
    assert license_id == 'Apache-2.0'
    bare = '#!/usr/bin/env python3\n"""A module."""\n'
    path = tmp_path / 'bare.py'
    path.write_text(bare)
    assert tool.missing([path], license_id) == [path]
    path.write_text(tool.with_header(bare, license_id))
    assert tool.missing([path], license_id) == []
    assert path.read_text().startswith('#!/usr/bin/env python3\n# Copyright ')
