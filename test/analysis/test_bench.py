"""The analysis benchmark's machinery (the figure itself is `make bench`'s job: a timed
assertion would flake on a shared machine, so none is made here)."""

from __future__ import annotations

import math

import pytest

from railload_ros.analysis.bench import make_bench_bag, measure


@pytest.mark.slow
def test_the_benchmark_measures_analyze_against_raw_iteration(tmp_path, params):
    bag = tmp_path / 'bench_1khz'
    make_bench_bag(bag, params, rate_hz=1000.0, cycles=1)
    result = measure(bag, repeat=1, params=params)
    assert result['samples'] >= 24_000
    assert result['messages'] >= 9 * result['samples']
    assert result['raw_iteration_s'] > 0 and result['analyze_s'] > 0
    assert math.isclose(result['ratio'], result['analyze_s'] / result['raw_iteration_s'])
    assert set(result['stages']) >= {'read_s', 'chain_s'}
