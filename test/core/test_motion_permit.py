# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""core.motion_permit: the permit is true only while every condition holds, false on each fault."""

from __future__ import annotations

import pytest

from railload_ros.core.motion_permit import Permit

SOURCE = "/excavator_7/wheel_load_node"
DEADLINE = 0.2
STAMP_TIMEOUT = 0.2


def healthy(now: float = 10.0) -> Permit:
    """A permit that has seen a fresh lift_off = False and an advancing stamp at ``now``."""
    permit = Permit(SOURCE, DEADLINE, STAMP_TIMEOUT)
    permit.on_publishers([SOURCE])
    permit.on_liveliness(1)
    permit.on_state(1000.0, now - 0.01)
    permit.on_state(1000.01, now)
    permit.on_lift_off(False, now)
    return permit


def test_false_from_the_start_until_a_fresh_false_arrives():
    permit = Permit(SOURCE, DEADLINE, STAMP_TIMEOUT)
    assert permit.decide(0.0) == (False, "no publisher of lift_off")
    permit.on_publishers([SOURCE])
    permit.on_liveliness(1)
    assert permit.decide(0.0)[0] is False        # nothing received yet
    permit.on_lift_off(True, 0.0)
    assert permit.decide(0.0) == (False, "lift-off alarm raised")
    permit.on_lift_off(False, 0.1)
    assert permit.decide(0.1) == (False, "no alarm/state received yet")
    permit.on_state(5.0, 0.1)
    assert permit.decide(0.1)[0] is True
    assert healthy().decide(10.0)[0] is True


def test_the_permit_expires_with_the_deadline():
    permit = healthy()
    permit.on_state(1000.1, 10.15)
    assert permit.decide(10.0 + DEADLINE)[0] is True
    permitted, why = permit.decide(10.0 + DEADLINE + 0.001)
    assert not permitted and why.startswith("deadline missed")


def test_a_missed_deadline_event_drops_it_until_the_next_sample():
    permit = healthy()
    permit.on_deadline_missed(10.05)
    assert not permit.decide(10.05)[0]
    permit.on_lift_off(False, 10.06)
    permit.on_state(1000.02, 10.06)
    assert permit.decide(10.06)[0]


@pytest.mark.parametrize("alive, expected", [(0, "liveliness of lift_off lost"),
                                             (2, "2 live publishers of lift_off")])
def test_liveliness_must_show_exactly_one_live_publisher(alive, expected):
    permit = healthy()
    permit.on_liveliness(alive)
    assert permit.decide(10.0) == (False, expected)


def test_another_publisher_of_lift_off_or_none_drops_it():
    permit = healthy()
    permit.on_publishers([SOURCE, "/excavator_7/impostor"])
    permitted, why = permit.decide(10.0)
    assert not permitted and "impostor" in why
    permit.on_publishers([])
    assert permit.decide(10.0) == (False, "no publisher of lift_off")
    # A killed wheel_load_node lingers in the graph beside its successor: same name.
    permit.on_publishers([SOURCE, SOURCE])
    assert permit.decide(10.0)[0]


def test_a_stamp_that_stops_advancing_is_stale_even_with_fresh_heartbeats():
    permit = healthy()
    for k in range(1, 4):                    # heartbeats every 0.1 s, the same stamp
        permit.on_lift_off(False, 10.0 + 0.1 * k)
        permit.on_state(1000.01, 10.0 + 0.1 * k)
    permitted, why = permit.decide(10.3)
    assert not permitted and why.startswith("stale stamp")


def test_a_stamp_jumping_back_counts_once_it_advances_again():
    permit = healthy()
    permit.on_state(500.0, 10.1)             # a replay looping: a new timeline
    permit.on_lift_off(False, 10.25)
    assert not permit.decide(10.25)[0]       # no advance for 0.25 s
    permit.on_state(500.01, 10.26)
    permit.on_lift_off(False, 10.26)
    assert permit.decide(10.26)[0]


def test_a_sample_proves_a_live_writer_when_the_first_liveliness_event_was_missed():
    permit = Permit(SOURCE, DEADLINE, STAMP_TIMEOUT)
    permit.on_publishers([SOURCE])
    permit.on_state(1.0, 0.0)
    permit.on_state(1.01, 0.01)
    permit.on_lift_off(False, 0.01)
    assert permit.decide(0.01)[0]
    permit.on_liveliness(0)                  # then lost: False until a sample comes
    assert not permit.decide(0.02)[0]
