"""Reading fast (issue item 4): analysing a 1 kHz, 4-cycle bag costs at most 1.5 times
rosbags' bare iteration over the same bag's raw messages."""

from __future__ import annotations

import pytest

from railload_ros.analysis.bench import make_bench_bag, measure, RATIO_LIMIT


@pytest.mark.slow
def test_analyze_within_1_5_times_raw_iteration(tmp_path, params):
    bag = tmp_path / 'bench_1khz_4cycles'
    make_bench_bag(bag, params, rate_hz=1000.0, cycles=4)
    result = measure(bag, repeat=2, params=params)
    assert result['samples'] >= 99_000
    assert result['ratio'] <= RATIO_LIMIT, result
