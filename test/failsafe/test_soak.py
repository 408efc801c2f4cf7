# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The 20-second version of tools/soak.py at 200 Hz (the full one, 600 s at 1 kHz, is
not run in CI; see SOAK_RATE for why the rate is lower here).

tools/soak.py synthesizes a bag of the paper's task, runs the three nodes as processes
from the install space fed by bag_replay, and reports messages in and out, the alarm
transitions against the offline chain, and the memory and CPU of each node.  Here: no
sample lost on the way through the three nodes, no node growing by 5 MB or more, and
every alarm transition where Chain.batch(causal=True) has it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.timing]

REPO = Path(__file__).resolve().parents[2]
#: The rate of the CI version [Hz]: 200 Hz, not the soak's 1 kHz.  At 1 kHz the three
#: nodes and bag_replay need 1.3 of the 2 cores of the machine this runs on, and a long
#: stall of the machine (the project's: up to 200 ms now and then) can lose samples: of
#: the last four 600 s runs at 1 kHz two lost none, two lost 22 and 28 of ~601,000 in
#: one gap each (docs/what_happens_when.md).  At 200 Hz every queue holds five times as
#: long.
#: RAILLOAD_SOAK_RATE=1000 runs the full rate (on a machine of its own).
SOAK_RATE = float(os.environ.get("RAILLOAD_SOAK_RATE", "200"))
DURATION = 20.0


def test_soak_20_s(install_space, install_env, tmp_path, params_file_with):
    # Ingest's two wall-time limits at 1 s: the watchdog (ingest.input_timeout, 0.2 s)
    # rightly makes the load unknown when the input stops for longer; on this shared
    # two-core machine bag_replay itself was once held up 0.33 s, and the alarm rose and
    # cleared where the offline chain (which sees only stamps) does not (CI: 5
    # transitions against 3).  The watchdog and the join's wait have tests of their own
    # (test_silence, test_stamps).  The pressure join picks the same readings with 1 s:
    # the synthesized bag stamps each pressure with the stamp of its strokes sample.
    params = params_file_with(ingest__input_timeout=1.0, ingest__max_pressure_age=1.0)
    out = tmp_path / "soak.json"
    done = subprocess.run(
        [sys.executable, str(REPO / "tools" / "soak.py"), "--duration", str(DURATION),
         "--rate", str(SOAK_RATE), "--cycles", "1", "--warmup", "3", "--install",
         str(install_space), "--work", str(tmp_path / "work"), "--json", str(out),
         "--params", str(params)],
        env=install_env, capture_output=True, text=True, timeout=300)
    print(done.stdout)
    assert done.returncode in (0, 1), done.stderr[-3000:]
    report = json.loads(out.read_text())
    assert report["no loss"], f"samples lost at {SOAK_RATE:g} Hz:\n{done.stdout}"
    for node in ("ingest_node", "dynamics_node", "wheel_load_node"):
        growth = report["nodes"][node]["rss growth [MiB]"]
        assert growth < 5.0, f"{node} grew by {growth:.2f} MiB"
    assert report["transitions match"], done.stdout
    assert report["transitions"]["offline"] >= 3   # cleared, raised, cleared: a lift-off
    assert done.returncode == 0
