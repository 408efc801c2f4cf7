"""The live suite's outputs against the offline chain: the batch the live nodes must
equal (causal filter, live join rule) and the row comparisons.  Used by
test/nodes/test_suite_e2e.py (separate processes), test/cli/test_monitor.py (the
in-process suite) and test/nodes/test_record.py.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from railload_ros.analysis.recording import load_recording
from railload_ros.core.chain import BatchResult, Chain
from railload_ros.core.params import MachineParams
from support.alarm_margins import assert_decisions_clear

#: Live against batch: relative tolerance of each row.
RTOL = 1e-6


def batch_of(bag: Path, params: MachineParams) -> BatchResult:
    """The offline chain with the live (causal) filter and the live join rule."""
    stamps, strokes, pressures = load_recording(bag, params)
    chain = Chain(params)
    batch = chain.batch(stamps, strokes, pressures, causal=True)
    assert_decisions_clear(batch, chain.wheel_model.limits)   # lift_off is compared exactly
    return batch


def assert_rows_close(live: np.ndarray, batch: np.ndarray, rows: np.ndarray, what: str):
    """Row by row (a vector per sample): |live - batch| <= 1e-6 |batch| (+ 1e-9)."""
    live = live.reshape(len(live), -1)[rows]
    batch = batch.reshape(len(batch), -1)[rows]
    error = np.linalg.norm(live - batch, axis=1)
    scale = np.linalg.norm(batch, axis=1)
    worst = int(np.argmax(error - RTOL * scale))
    assert np.all(error <= RTOL * scale + 1e-9), (
        f"{what}: row {np.flatnonzero(rows)[worst]} live {live[worst]} batch {batch[worst]}")


def assert_sensor_subset(recorded: np.ndarray, source: np.ndarray, what: str) -> None:
    """Stamps a recorder heard on a best-effort sensor topic: each one of ``source``'s,
    each once, in order (a starved recorder may miss samples, never invent or repeat
    them; the suite's reliable outputs show that the suite itself got every one)."""
    assert len(recorded), f"no {what} recorded"
    assert np.all(np.diff(recorded) > 0), f"{what}: stamps repeated or out of order"
    missing = recorded[~np.isin(recorded, source)]
    assert not len(missing), f"{what}: {len(missing)} stamps not in the bag"
