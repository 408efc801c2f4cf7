# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""What each entry point imports: only what its command needs.

scipy (1-2 s to import on the project's machines, most of a node's start before the
change) and the synthesizer (scipy.interpolate, Pinocchio) are not imported by a node of
the live suite, by the task a Dask worker unpickles, or by ``railload analyze``; checked
in a fresh interpreter each, from ``sys.modules`` (facts, not timings: the times are
``make bench``'s ``node_cold_start_ms``).
"""

from __future__ import annotations

import ast
import subprocess
import sys

import pytest

#: Modules none of the entry points below may import (prefixes).
HEAVY = ("scipy", "railload_ros.synth", "pinocchio", "matplotlib", "dask", "pandas")

ENTRY_POINTS = {
    "ingest_node": "import railload_ros.nodes.ingest",
    "dynamics_node": "import railload_ros.nodes.dynamics",
    "wheel_load_node": "import railload_ros.nodes.wheel_load",
    "permit_node": "import railload_ros.nodes.permit_node",
    "bag_replay": "import railload_ros.nodes.replay",
    "a Dask worker's task": "import railload_ros.fleet.task",
    "railload analyze": ("from railload_ros.cli.main import build_parser; "
                         "build_parser(['analyze']); import railload_ros.cli.analyze, "
                         "railload_ros.analysis.bag_analysis, railload_ros.analysis.report"),
    # a bundled bag holds its truth: analyze compares with the truth's own wheel loads
    "railload analyze's truth comparison": (
        "import numpy as np\n"
        "from railload_ros.analysis.truth import truth_alarm\n"
        "from railload_ros.core.params import load_params\n"
        "force = np.tile([0.0, 0.0, -2.0e5], (3, 1))\n"
        "truth_alarm(load_params(), np.arange(3.0), force, np.zeros((3, 3)), start=0.0)"),
}


#: What an entry point may import of HEAVY's packages: the truth's contacts (numpy
#: only) and the package modules that hold it, which import nothing more themselves.
ALLOWED = {"railload analyze's truth comparison": {
    "railload_ros.synth", "railload_ros.synth.truth", "railload_ros.synth.truth.contacts"}}


@pytest.mark.parametrize("entry", sorted(ENTRY_POINTS))
def test_an_entry_point_imports_no_scipy_and_no_synthesizer(entry):
    if entry.endswith("_node") or entry == "bag_replay":
        pytest.importorskip("rclpy")
    if entry.startswith("a Dask"):
        pytest.importorskip("pyarrow")
    probe = (f"{ENTRY_POINTS[entry]}\n"
             "import sys\n"
             f"print(sorted({{m.split('.')[0] if not m.startswith('railload_ros') else m "
             f"for m in sys.modules if m.startswith({HEAVY!r})}}))\n")
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
    imported = set(ast.literal_eval(result.stdout.strip()))
    assert not imported - ALLOWED.get(entry, set()), f"{entry} imports {sorted(imported)}"
