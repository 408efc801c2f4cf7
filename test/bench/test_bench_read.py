# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The read benchmark's machinery on a sensor bag of 5,000 samples (the ratio itself is
reported by `make bench`; a timed assertion would flake on a shared machine, so none is
made here)."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.bench.bags import make_bench_bag
from railload_ros.bench.read import measure


@pytest.mark.slow
def test_the_benchmark_times_raw_iteration_and_the_sensor_read(tmp_path, capsys, params):
    bag = tmp_path / 'bench_200hz'
    assert make_bench_bag(bag, params, rate_hz=200.0, duration_s=25.0) == 5_000
    result = measure(bag, repeat=1)
    with capsys.disabled():
        print(f'\nbagio bench: {result["messages"]:.0f} messages, raw iteration '
              f'{result["raw_iteration_s"]:.3f} s, read_sensor_recording '
              f'{result["read_sensor_recording_s"]:.3f} s, ratio {result["ratio"]:.2f}')
    assert result['messages'] == 45_000
    assert result['ratio'] == pytest.approx(result['read_sensor_recording_s']
                                            / result['raw_iteration_s'])

    rec = read_sensor_recording(bag)
    assert rec.n_strokes == 5_000 and rec.stroke_valid.all()
    assert all(series.fluid_pressure.size == 5_000 for series in rec.pressures.values())
    assert np.all(np.diff(rec.stroke_stamp) > 0)
