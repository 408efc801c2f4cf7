# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The live join (core.live_join) picks, per sample, the readings the offline join picks.

Each test plays a stream of strokes samples and line readings in order of arrival on a
simulated clock (``now``), with the wait timer of ingest_node (``expire`` every half
age), and compares what the live join released with core.join.join_nearest on the same
readings.  The readings' values are their indices, so that "the same reading" is an
exact integer comparison.
"""

from __future__ import annotations

import heapq
import math

import numpy as np
import pytest

from railload_ros.core.join import join_nearest
from railload_ros.core.live_join import MAX_WAITING, LiveJoin
from railload_ros.core.names import PRESSURE_LINES

AGE = 0.05          # ingest.max_pressure_age [s]
PERIOD = 0.01       # 100 Hz strokes and pressures
LINES = len(PRESSURE_LINES)


class Stream:
    """Arrivals on a simulated clock, played into a :class:`LiveJoin`."""

    def __init__(self, **options):
        self.released: list[tuple] = []
        self.restarts: list[float] = []
        self.join = LiveJoin(AGE, self._release, restarted=self.restarts.append, **options)
        self._events: list[tuple] = []
        self._order = 0

    def _release(self, item, stamp, pressures, stale):
        self.released.append((item, stamp, pressures, stale))

    def _push(self, now, kind, *data):
        heapq.heappush(self._events, (now, self._order, kind, data))
        self._order += 1

    def strokes(self, stamps, arrivals, *, first_item=0):
        for index, (stamp, now) in enumerate(zip(stamps, arrivals)):
            self._push(float(now), "strokes", first_item + index, float(stamp))

    def readings(self, line, stamps, arrivals, values):
        for stamp, now, value in zip(stamps, arrivals, values):
            self._push(float(now), "pressure", line, float(stamp), float(value))

    def play(self, until: float):
        """Deliver every arrival up to ``until``, with the wait timer every AGE / 2."""
        tick = 0.0
        while self._events and self._events[0][0] <= until:
            now, _, kind, data = heapq.heappop(self._events)
            while tick + AGE / 2 <= now:
                tick += AGE / 2
                self.join.expire(tick)
            if kind == "strokes":
                self.join.add_strokes(data[0], data[1], now)
            else:
                self.join.add_pressure(*data)
        while tick + AGE / 2 <= until:
            tick += AGE / 2
            self.join.expire(tick)


def line_readings(rng, stamps, *, jitter=0.003, delay=0.015):
    """Per line: reading stamps near ``stamps`` (a transducer's own clock), arrivals
    later than the stamp by up to ``delay`` and in stamp order (one writer per topic)."""
    out = []
    for _ in range(LINES):
        own = np.sort(stamps + rng.uniform(-jitter, jitter, len(stamps)))
        arrivals = np.maximum.accumulate(own + rng.uniform(0.0, delay, len(own)))
        out.append((own, arrivals))
    return out


def offline(stroke_stamps, readings, first_value=0):
    """(N, 8) reading indices the offline join picks (NaN: stale)."""
    columns = []
    for own, _ in readings:
        values = np.arange(first_value, first_value + len(own), dtype=float)
        columns.append(join_nearest(stroke_stamps, own, values, AGE))
    return np.column_stack(columns)


def picked(released):
    return np.array([pressures for _, _, pressures, _ in released], dtype=float)


def assert_same_readings(live, expected):
    assert live.shape == expected.shape
    assert np.array_equal(np.isnan(live), np.isnan(expected))
    known = ~np.isnan(expected)
    assert np.array_equal(live[known].astype(int), expected[known].astype(int))


def play_pass(stream, stamps, readings, start, first_item=0):
    """One pass of a recording: strokes arriving at their stamp + ``start``, each line's
    readings at their arrivals + ``start``."""
    stream.strokes(stamps, stamps + start, first_item=first_item)
    for line, (own, arrivals) in enumerate(readings):
        stream.readings(line, own, arrivals + start, np.arange(len(own)))


def test_late_and_out_of_order_pressures_are_joined_as_offline():
    rng = np.random.default_rng(1)
    stamps = 100.0 + np.arange(200) * PERIOD
    stream = Stream()
    readings = line_readings(rng, stamps)
    play_pass(stream, stamps, readings, -100.0)
    stream.play(until=10.0)
    assert [item for item, *_ in stream.released] == list(range(len(stamps)))
    assert [stamp for _, stamp, *_ in stream.released] == pytest.approx(stamps.tolist())
    expected = offline(stamps, readings)
    assert_same_readings(picked(stream.released), expected)
    assert not np.isnan(expected).any()
    assert all(stale == "" for *_, stale in stream.released)
    assert stream.join.waiting == 0 and stream.restarts == []


def test_a_sample_waits_for_late_pressures_within_the_age():
    stream = Stream()
    join = stream.join
    join.add_strokes("first", 5.0, now=0.0)
    for line in range(LINES):
        join.add_pressure(line, 4.98, -1.0)       # older: a later one may be nearer
    join.expire(0.6 * AGE)
    assert stream.released == [] and join.waiting == 1
    for line in range(LINES):
        join.add_pressure(line, 5.002, float(line))
    ((item, stamp, pressures, stale),) = stream.released
    assert item == "first" and stamp == pytest.approx(5.0) and stale == ""
    assert pressures == pytest.approx(tuple(range(LINES)))


def test_the_wait_ends_after_the_age_and_on_a_later_stamp():
    stream = Stream()
    join = stream.join
    join.add_strokes("by the clock", 1.0, now=10.0)
    for line in range(LINES):
        join.add_pressure(line, 0.995, 2.0)       # all before the stamp: not ready
    join.expire(10.0 + 0.9 * AGE)
    assert stream.released == []
    join.expire(10.0 + AGE)
    assert [item for item, *_ in stream.released] == ["by the clock"]
    assert stream.released[0][2] == pytest.approx((2.0,) * LINES)
    join.add_strokes("by the stream", 2.0, now=11.0)
    join.add_strokes("next", 2.0 + 0.5 * AGE, now=11.0)
    assert len(stream.released) == 1                # not yet: readings may be due
    join.add_strokes("later", 2.0 + 1.1 * AGE, now=11.0)
    assert [item for item, *_ in stream.released] == ["by the clock", "by the stream"]


def test_a_looping_bag_starts_an_epoch_joined_as_offline():
    rng = np.random.default_rng(2)
    stamps = 50.0 + np.arange(300) * PERIOD     # more readings than a line keeps (256)
    readings = line_readings(rng, stamps)
    stream = Stream()
    play_pass(stream, stamps, readings, -50.0)
    # The bag plays again, 0.2 s after its end: the same stamps, the same readings.
    again = stamps[-1] - 50.0 + 0.2 - stamps[0]
    play_pass(stream, stamps, readings, again, first_item=len(stamps))
    stream.play(until=100.0)
    assert stream.restarts == [pytest.approx(stamps[-1] - stamps[0])]
    assert [item for item, *_ in stream.released] == list(range(2 * len(stamps)))
    expected = offline(stamps, readings)
    live = picked(stream.released)
    assert_same_readings(live[:len(stamps)], expected)
    assert_same_readings(live[len(stamps):], expected)
    assert not np.isnan(expected).any()


def test_a_pressure_line_that_stops_is_stale_as_offline():
    rng = np.random.default_rng(3)
    stamps = 20.0 + np.arange(200) * PERIOD
    stream = Stream()
    stream.strokes(stamps, stamps - 20.0)
    readings = line_readings(rng, stamps)
    stopped = 3
    own, arrivals = readings[stopped]
    keep = own < 21.0
    readings[stopped] = (own[keep], arrivals[keep])
    for line, (own, arrivals) in enumerate(readings):
        stream.readings(line, own, arrivals - 20.0, np.arange(len(own)))
    stream.play(until=10.0)
    live = picked(stream.released)
    expected = offline(stamps, readings)
    assert_same_readings(live, expected)
    stale = np.isnan(expected[:, stopped])
    assert stale[stamps > 21.0 + AGE].all() and not stale[stamps < 21.0].any()
    for (_, _, _, reason), is_stale in zip(stream.released, stale):
        if is_stale:
            assert reason.startswith(f"pressure/{PRESSURE_LINES[stopped]} stale: nearest "
                                     "reading")
            assert "ingest.max_pressure_age 0.05 s" in reason
        else:
            assert reason == ""


def test_a_line_never_heard_of_is_stale_with_no_reading():
    stream = Stream()
    join = stream.join
    join.add_strokes(0, 1.0, now=0.0)
    for line in range(1, LINES):
        join.add_pressure(line, 1.0, 7.0)
    join.expire(AGE)
    ((_, _, pressures, stale),) = stream.released
    assert math.isnan(pressures[0]) and pressures[1:] == pytest.approx((7.0,) * 7)
    assert stale.startswith(f"pressure/{PRESSURE_LINES[0]} stale: no reading received")


def test_the_waiting_queue_is_bounded_and_keeps_the_order():
    bound = 5
    stream = Stream(max_waiting=bound)
    stamps = 3.0 + np.arange(12) * 0.001          # close together: none ends a wait
    for index, stamp in enumerate(stamps):
        stream.join.add_strokes(index, float(stamp), now=0.0)
    assert stream.join.waiting == bound
    assert [item for item, *_ in stream.released] == list(range(len(stamps) - bound))
    expected = offline(stamps, [(np.empty(0), np.empty(0))] * LINES)
    assert_same_readings(picked(stream.released), expected[:len(stamps) - bound])
    assert all("no reading received" in stale for *_, stale in stream.released)
    for line in range(LINES):
        stream.join.add_pressure(line, float(stamps[-1]), 1.0)
    assert [item for item, *_ in stream.released] == list(range(len(stamps)))
    assert picked(stream.released)[-bound:] == pytest.approx(np.ones((bound, LINES)))
    assert MAX_WAITING == 2000


def test_a_sample_without_pressures_to_wait_for_keeps_its_place():
    stream = Stream()
    join = stream.join
    join.add_strokes("waits", 1.0, now=0.0)
    join.add_strokes("rejected", 1.001, now=0.0, needs_pressures=False)
    join.add_strokes("unstamped", None, now=0.0, needs_pressures=False)
    assert stream.released == []
    for line in range(LINES):
        join.add_pressure(line, 1.0005, 3.0)
    assert [(item, pressures is None) for item, _, pressures, _ in stream.released] == \
        [("waits", False), ("rejected", True), ("unstamped", True)]
    assert stream.released[1][1:] == (None, None, "")


def test_with_a_pressure_delay_the_live_join_equals_the_offline_one():
    """ingest.pressure_delay 30 ms: readings stamped 30 ms after the strokes sample they
    belong to (and arriving up to 15 ms later still) are joined as the offline rule
    joins them, each sample waiting the 30 ms more."""
    delay = 0.03
    rng = np.random.default_rng(4)
    stamps = 100.0 + np.arange(200) * PERIOD
    stream = Stream(delay=delay)
    readings = line_readings(rng, stamps + delay)
    play_pass(stream, stamps, readings, -100.0)
    stream.play(until=10.0)
    assert [item for item, *_ in stream.released] == list(range(len(stamps)))
    expected = np.column_stack([join_nearest(stamps, own - delay,
                                             np.arange(len(own), dtype=float), AGE)
                                for own, _ in readings])
    assert_same_readings(picked(stream.released), expected)
    assert not np.isnan(expected).any()
    # Joined by stamp alone, the readings would be 30 ms (three rows) off.
    assert not np.array_equal(expected, offline(stamps, readings))
