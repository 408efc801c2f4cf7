# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``make bench``'s calibration figure: ``calibrate`` on 5 minutes of 100 Hz recordings.

Six recordings of the calibration routine (48 s each, 100 Hz, alternately empty and
with 450 kg) are synthesized into a temporary folder, then timed through
:func:`railload_ros.calibration.run.calibrate` as ``railload calibrate`` runs it:
reading the bags, the ingest, the filter, the regressor and the fit.  The baseline
in the same run is reading the same bags with the analysis' reader alone.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from railload_ros.analysis.sensor_arrays import load_recording
from railload_ros.calibration.run import calibrate
from railload_ros.core.params import MachineParams
from railload_ros.synth import START_TIME, synthesize, write_bag

#: (scenario, test load [kg]) of the recordings, repeated to about 5 minutes.
ROUTINE = (("calibration_empty", 0.0), ("calibration_half", 450.0)) * 3


def figures(params: MachineParams) -> list[tuple[str, float, str, str]]:
    """[(name, value, unit, note)] for the bench's lines (best of 2 runs)."""
    with tempfile.TemporaryDirectory(prefix="railload_calibration_bench_") as folder:
        recordings, seconds = [], 0.0
        for index, (scenario, load) in enumerate(ROUTINE):
            run = synthesize(params, scenario=scenario, rate=100.0, seed=index,
                             start=START_TIME + 100.0 * index)
            path = Path(folder) / f"recording_{index}"
            write_bag(run, path, truth=False)
            recordings.append((str(path), load))
            seconds += run.stamps[-1] - run.stamps[0]
        best = read = float("inf")
        for _ in range(2):
            began = time.perf_counter()
            for path, _ in recordings:
                load_recording(path, params)
            read = min(read, time.perf_counter() - began)
            began = time.perf_counter()
            calibrate(params, recordings)
            best = min(best, time.perf_counter() - began)
    return [("calibrate_5min_100hz", best, "s",
             f"aim < 10; {seconds / 60:.1f} min of recordings, reading them alone "
             f"{read:.2f} s")]
