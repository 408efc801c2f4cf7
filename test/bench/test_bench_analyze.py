# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The analysis benchmark's machinery (the figure itself is `make bench`'s job: a timed
assertion would flake on a shared machine, so none is made here)."""

from __future__ import annotations

import importlib.util
import math

import pytest

from railload_ros.bench import analyze
from railload_ros.bench.analyze import measure, write_synth_bag
from railload_ros.bagio.info import bag_info
from railload_ros.synth import TOPICS


@pytest.mark.slow
def test_the_benchmark_measures_analyze_against_raw_iteration(tmp_path, params):
    bag = tmp_path / 'bench_1khz'
    write_synth_bag(bag, params, rate_hz=1000.0, cycles=1)
    result = measure(bag, repeat=1, params=params)
    assert result['samples'] >= 24_000
    assert result['messages'] >= 9 * result['samples']
    assert result['raw_iteration_s'] > 0 and result['analyze_s'] > 0
    assert math.isclose(result['ratio'], result['analyze_s'] / result['raw_iteration_s'])
    assert set(result['stages']) >= {'read_s', 'chain_s'}


def test_without_the_command_the_synthesizer_writes_the_bag(tmp_path, params, monkeypatch):
    """Where ``railload synth`` is not installed, railload_ros.synth writes the bag in
    this process: every topic, one message a sample."""
    find_spec = importlib.util.find_spec
    monkeypatch.setattr(analyze.importlib.util, 'find_spec',
                        lambda name, *args: None if name == 'railload_ros.cli.synth'
                        else find_spec(name, *args))
    bag = tmp_path / 'bench_fallback'
    assert write_synth_bag(bag, params, rate_hz=20.0, cycles=1) == 'railload_ros.synth'
    info = bag_info(bag)
    assert set(info.topics) == {'/' + name for name, _, _ in TOPICS}
    assert {topic.count for topic in info.topics.values()} == {501}   # 25 s at 20 Hz
