"""Reading a 1 kHz, 25 s sensor bag costs little more than rosbags' raw iteration."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.bagio.bench_read import make_bench_bag, measure
from railload_ros.bagio.reader import read_sensor_recording

#: The aim is 1.3; the bound leaves room for a loaded machine (timings are best of 3).
RATIO_BOUND = 1.6


@pytest.mark.slow
def test_read_sensor_recording_is_close_to_raw_iteration(tmp_path, capsys):
    bag = tmp_path / 'bench_1khz'
    assert make_bench_bag(bag, rate_hz=1000.0, duration_s=25.0) == 225_000
    result = measure(bag)
    with capsys.disabled():
        print(f'\nbagio bench: {result["messages"]:.0f} messages, raw iteration '
              f'{result["raw_iteration_s"]:.3f} s, read_sensor_recording '
              f'{result["read_sensor_recording_s"]:.3f} s, ratio {result["ratio"]:.2f}')
    assert result['ratio'] < RATIO_BOUND

    rec = read_sensor_recording(bag)
    assert rec.n_strokes == 25_000 and rec.stroke_valid.all()
    assert all(series.value.size == 25_000 for series in rec.pressures.values())
    assert np.all(np.diff(rec.stroke_stamp) > 0)
