"""The 20-second version of tools/soak.py (the full one, 600 s, is not run in CI).

tools/soak.py synthesizes a bag of the paper's task, runs the three nodes as processes
from the install space fed by bag_replay, and reports messages in and out, the alarm
transitions against the offline chain, and the memory and CPU of each node.  Here: no
sample lost on the way through the three nodes, no node growing by 5 MB or more, and
every alarm transition where Chain.batch(causal=True) has it.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.slow]

REPO = Path(__file__).resolve().parents[2]
#: The rate of the CI version [Hz]: the full rate of the soak (see its report for what
#: 1 kHz costs each node on this machine).
SOAK_RATE = 1000.0
DURATION = 20.0


def test_soak_20_s(install_space, install_env, tmp_path):
    out = tmp_path / "soak.json"
    done = subprocess.run(
        [sys.executable, str(REPO / "tools" / "soak.py"), "--duration", str(DURATION),
         "--rate", str(SOAK_RATE), "--cycles", "1", "--warmup", "3", "--install",
         str(install_space), "--work", str(tmp_path / "work"), "--json", str(out)],
        env=install_env, capture_output=True, text=True, timeout=300)
    print(done.stdout)
    assert done.returncode in (0, 1), done.stderr[-3000:]
    report = json.loads(out.read_text())
    assert report["no loss"], f"samples lost: {report['lost']}\n{done.stdout}"
    for node in ("ingest_node", "dynamics_node", "wheel_load_node"):
        growth = report["nodes"][node]["rss growth [MiB]"]
        assert growth < 5.0, f"{node} grew by {growth:.2f} MiB"
    assert report["transitions match"], done.stdout
    assert report["transitions"]["offline"] >= 3   # cleared, raised, cleared: a lift-off
    assert done.returncode == 0
