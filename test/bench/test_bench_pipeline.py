# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The machinery of the node figures of ``railload bench`` (railload_ros.bench.pipeline)
on a tiny run: the rate search, the bags, the trials of both chains, the rows.

No timing is asserted (the figures are ``make bench``'s job): only that every sample
sent is accounted for, that the counter, the replay and the CPU readings work, and that
``figures`` returns every row.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from railload_ros.bench.bags import make_bench_bag
from railload_ros.bench.pipeline import RATES, RateSearch
from railload_ros.bench.trial import Trial, write_params_file


@pytest.mark.parametrize("limit", [0, 250, 600, 1000, 1600, 2200, 8000, 20000])
def test_the_search_finds_the_highest_passing_rate(limit):
    search = RateSearch(RATES, 1000)
    tried = []
    while not search.done:
        tried.append(search.rate)
        search.record(search.rate <= limit)
    assert search.best == max([r for r in RATES if r <= limit], default=0.0)
    assert tried[0] == 1000 and len(tried) == len(set(tried))
    assert len(tried) <= 8


def test_a_trial_is_lossless_only_with_every_sample_and_the_schedule_kept():
    assert Trial("x", 100.0, sent=10, received=10, span=10.0).lossless
    assert not Trial("x", 100.0, sent=10, received=9, span=10.0).lossless
    assert not Trial("x", 100.0, sent=10, received=10, span=10.0, behind=1.0).lossless
    assert not Trial("x", 100.0, sent=10, received=10, error="no chain").lossless
    assert not Trial("x", 100.0).lossless


def test_the_bag_has_one_strokes_and_eight_pressures_per_sample(tmp_path, params):
    from railload_ros.bagio.reader import read_sensor_recording
    from railload_ros.core.names import PRESSURE_LINES

    count = make_bench_bag(tmp_path / "bag", params, rate_hz=200.0, duration_s=0.5)
    assert count == 100
    recording = read_sensor_recording(tmp_path / "bag")
    assert recording.n_strokes == count
    for line in PRESSURE_LINES:
        np.testing.assert_array_equal(recording.pressures[line].stamp, recording.stroke_stamp)
    assert np.allclose(np.diff(recording.stroke_stamp), 1 / 200.0, rtol=0.1)


def test_the_params_file_gives_the_same_machine(tmp_path, params):
    from railload_ros.core.params import load_params

    again = load_params(write_params_file(params, tmp_path / "params.yaml"))
    assert again.flat == params.flat


def test_a_stamp_is_read_from_the_serialized_bytes():
    pytest.importorskip("rclpy")
    from geometry_msgs.msg import WrenchStamped
    from rclpy.serialization import serialize_message

    from railload_ros.cdr.layout import peek_stamp_ns

    msg = WrenchStamped()
    msg.header.stamp.sec, msg.header.stamp.nanosec = 1_717_200_003, 250_000_001
    assert peek_stamp_ns(serialize_message(msg)) == 1_717_200_003_250_000_001


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.cpu_heavy
def test_figures_on_a_tiny_run(install_space, tmp_path, params):
    pytest.importorskip("rclpy")
    from railload_ros.bench import pipeline

    lines = []
    rows = pipeline.figures(params, duration=1.0, rates=(100, 200), start_rate=100,
                                  cpu_rate=100, install_space=install_space,
                                  log=lines.append, keep=tmp_path / "work")
    names = [row[0] for row in rows]
    assert names[:2] == ["pipeline_max_lossless_rate", "baseline_relay_max_lossless_rate"]
    assert names.count("cpu_per_node_100hz") == 3
    for name, value, unit, note in rows:
        assert isinstance(value, float) and unit in ("Hz", "ms", "%") and note, name
    # Every trial accounted for every sample it sent, and read the CPU of its processes.
    assert len(lines) >= 4, lines
    for path in (tmp_path / "work").glob("*_replay.json"):
        sent = json.loads(path.read_text())
        got = json.loads(path.with_name(path.name.replace("replay", "counter")).read_text())
        rate = float(path.name.split("_")[1])
        assert len(sent["stamp_ns"]) == round(rate * 1.0), path.name   # 1 s of the bag
        assert set(got["stamp_ns"]) <= set(sent["stamp_ns"])
        assert len(got["arrival_ns"]) == len(got["stamp_ns"])
    for line in lines:
        assert "samples" in line and "cpu" in line, line
    if "pipeline_p99_latency_1khz" in names:
        p50 = rows[names.index("pipeline_p50_latency_1khz")][1]
        p99 = rows[names.index("pipeline_p99_latency_1khz")][1]
        assert 0.0 < p50 <= p99 and math.isfinite(p99)
