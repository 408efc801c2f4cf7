"""The live suite's outputs against the offline chain: the bundled bag, the batch the
live nodes must equal (causal filter, live join rule) and the row comparisons.  Used by
test/nodes/test_suite_e2e.py (separate processes), test/cli/test_monitor.py (the
in-process suite) and test/nodes/test_record.py.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.core.chain import BatchResult, Chain
from railload_ros.core.join import join_nearest
from railload_ros.core.names import PRESSURE_LINES
from railload_ros.core.params import MachineParams
from support.alarm_margins import assert_decisions_clear

BAGS = Path(os.environ.get("RAILLOAD_TEST_BAGS") or Path(__file__).resolve().parents[2] / "bags")
#: Live against batch: relative tolerance of each row.
RTOL = 1e-6


def required_bag(name: str) -> Path:
    """A bundled bag; they exist now (railload synth), so a missing one is a failure."""
    path = BAGS / name
    assert (path / "metadata.yaml").is_file(), f"{path} is missing (railload synth makes it)"
    return path


def batch_of(bag: Path, params: MachineParams) -> BatchResult:
    """The offline chain with the live (causal) filter and the live join rule."""
    recording = read_sensor_recording(bag)
    stamps = recording.stroke_stamp
    pressures = np.stack([join_nearest(stamps, recording.pressures[line].stamp,
                                       recording.pressures[line].value,
                                       params.max_pressure_age)
                          for line in PRESSURE_LINES], axis=1)
    chain = Chain(params)
    batch = chain.batch(stamps, recording.strokes, pressures, causal=True)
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
