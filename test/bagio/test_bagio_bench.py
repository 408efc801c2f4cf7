"""The read benchmark's machinery on a 1 kHz bag (the ratio itself is reported by
`make bench`; a timed assertion would flake on a shared machine, so none is made here)."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.bagio.bench_read import make_bench_bag, measure
from railload_ros.bagio.reader import read_sensor_recording

@pytest.mark.slow
def test_the_benchmark_times_raw_iteration_and_the_sensor_read(tmp_path, capsys):
    bag = tmp_path / 'bench_1khz'
    assert make_bench_bag(bag, rate_hz=1000.0, duration_s=5.0) == 45_000
    result = measure(bag, repeat=1)
    with capsys.disabled():
        print(f'\nbagio bench: {result["messages"]:.0f} messages, raw iteration '
              f'{result["raw_iteration_s"]:.3f} s, read_sensor_recording '
              f'{result["read_sensor_recording_s"]:.3f} s, ratio {result["ratio"]:.2f}')
    assert result['ratio'] == pytest.approx(result['read_sensor_recording_s']
                                            / result['raw_iteration_s'])

    rec = read_sensor_recording(bag)
    assert rec.n_strokes == 5_000 and rec.stroke_valid.all()
    assert all(series.value.size == 5_000 for series in rec.pressures.values())
    assert np.all(np.diff(rec.stroke_stamp) > 0)
