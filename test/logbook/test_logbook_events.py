# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The records made from the suite's messages, without ROS: alarm episodes, the weighing's
cycles with their hysteresis, the parameter file's identity."""

from __future__ import annotations

import hashlib
import math

import pytest

from railload_ros.logbook.events import (
    AlarmEpisodes,
    calibration_header,
    parameters_identity,
)
from railload_ros.logbook.weighing import Weighing
from railload_ros.nodes.alarm_state import STATE_NAMES


def _state(lift_off, q, wheel=0, reason=2.0):
    values = dict.fromkeys(STATE_NAMES, 0.0)
    values.update(lift_off=lift_off, min_q=q, wheel_at_risk=wheel, reason=reason,
                  stability_margin=0.5, utilisation=0.1)
    return values


def test_an_unknown_alarm_value_opens_an_episode_and_nan_loads_are_skipped():
    episodes = AlarmEpisodes()
    assert [e.kind for e in episodes.update(1.0, _state(math.nan, math.nan, -1, 4.0))] \
        == ["alarm_start"]
    assert episodes.update(1.5, _state(1.0, 5e3, 1)) == []
    (end,) = episodes.update(2.0, _state(0.0, 30e3, 2, 0.0))
    assert end.kind == "alarm_end" and end.data["duration"] == pytest.approx(1.0)
    assert end.data["min_q"] == 5e3 and end.data["wheel"] == "B"
    assert end.data["reasons"] == "unknown,lift_off"


def test_noise_about_one_level_does_not_count_cycles():
    weighing = Weighing(loaded_above=150.0, empty_below=75.0)
    events = []
    for kg in (0, 160, 140, 160, 140, 900, 900, 900, 100, 80, 100, 60, 160, 140, 50):
        events += weighing.update(0.0, float(kg))
    # two cycles: the medians of (160 140 160 140 900 900 900 100 80 100) and (160 140)
    assert [e.data["payload"] for e in events] == [pytest.approx(150.0)] * 2
    assert weighing.shift_cycles == 2 and weighing.shift_total == pytest.approx(300.0)


def test_unknown_readings_change_nothing_and_the_tare_needs_a_reading():
    weighing = Weighing(loaded_above=150.0, empty_below=75.0)
    with pytest.raises(ValueError, match="no payload reading yet"):
        weighing.take_tare(0.0)
    assert weighing.update(0.0, math.nan) == []
    assert math.isnan(weighing.totals().bucket)


def test_levels_in_the_wrong_order_are_refused():
    with pytest.raises(ValueError, match="must be below"):
        Weighing(loaded_above=50.0, empty_below=75.0)


def test_the_identity_hashes_the_file_and_keeps_its_calibration_header(tmp_path):
    path = tmp_path / "fitted.yaml"
    text = "# fitted by railload calibrate\n# from: free_air_1, weighbridge\n/**:\n  x: 1\n"
    path.write_text(text)
    identity = parameters_identity(path, {"b": 2, "a": 1}, "excavator_7")
    assert identity["file_sha256"] == hashlib.sha256(text.encode()).hexdigest()
    assert identity["header"] == ["fitted by railload calibrate",
                                  "from: free_air_1, weighbridge"]
    assert identity["values_sha256"] == parameters_identity(
        None, {"a": 1, "b": 2}, "excavator_7")["values_sha256"]
    assert identity["values_sha256"] != parameters_identity(
        None, {"a": 1, "b": 3}, "excavator_7")["values_sha256"]
    assert calibration_header("/**:\n# not a header\n") == []
