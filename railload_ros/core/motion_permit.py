# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The motion permit: a positive, expiring "healthy and safe" a relay can mirror.

Rail rated-capacity indicators permit motion only while a fresh "healthy and safe"
keeps arriving; any fault, the indicator's own death included, drops the permit and the
cut-out relays open.  :class:`Permit` decides it from what a consumer of ``lift_off``
sees.  It is true only while all of these hold:

* every publisher of ``lift_off`` is the node named :data:`SOURCE_NODE` in the
  permit's namespace, and exactly one of them is alive by the DDS's liveliness (the
  lease of ``alarm.liveliness_lease``).  None alive: nobody watches the wheels, or
  its process died or froze; two: which one is right?  (The ROS graph keeps a killed
  node's publisher until the DDS participant's own lease, many seconds, runs out, so
  the graph alone cannot tell the restarted node from its dead predecessor: the
  liveliness count can.);
* the latest ``lift_off`` is False and arrived within the QoS deadline (two periods of
  ``alarm.heartbeat_rate``), and the DDS reported no missed deadline since;
* the stamp of the latest ``alarm/state`` advanced within ``ingest.input_timeout``: a
  wheel_load_node that keeps sending its last value while no sample comes through is
  not fresh.  Only the progress of the stamp counts, never its distance to this
  computer's clock (a replayed bag, a sensor computer with its own clock);
* the permit has seen one such fresh False since its own start (it starts False).

Times are monotonic seconds of the permit's computer, given by the caller, so that the
rule is pure and testable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: The node whose lift_off the permit trusts.
SOURCE_NODE = "wheel_load_node"


@dataclass
class PermitInputs:
    """What the consumer of ``lift_off`` has seen (monotonic times [s])."""

    publishers: tuple[str, ...] = ()      #: fully qualified names of lift_off's publishers
    alive: int = 0                        #: publishers alive by the DDS's liveliness
    lift_off: bool | None = None          #: the latest value (None: none yet)
    lift_off_at: float = -math.inf        #: when it arrived
    deadline_missed_at: float = -math.inf  #: latest "requested deadline missed"
    stamp: float = -math.inf              #: the latest alarm/state stamp [s]
    stamp_advanced_at: float = -math.inf  #: when that stamp last increased


class Permit:
    """The permit rule of the module docstring.

    Args:
        source: the fully qualified name of the trusted publisher, e.g.
            ``/excavator_7/wheel_load_node``.
        deadline: the QoS deadline of lift_off [s].
        stamp_timeout: the stamp must advance within this [s].
    """

    def __init__(self, source: str, deadline: float, stamp_timeout: float):
        self.source = source
        self.deadline = deadline
        self.stamp_timeout = stamp_timeout
        self.seen = PermitInputs()

    # ------------------------------------------------------------------ what arrives
    def on_lift_off(self, value: bool, now: float) -> None:
        """A lift_off sample."""
        self.seen.lift_off = bool(value)
        self.seen.lift_off_at = now
        # A sample proves a live writer, should the DDS's first liveliness event have
        # come before the permit's handler was in place (seen at start-up).
        self.seen.alive = max(self.seen.alive, 1)

    def on_state(self, stamp: float, now: float) -> None:
        """An alarm/state sample with header stamp ``stamp`` [s]."""
        if stamp > self.seen.stamp:
            self.seen.stamp = stamp
            self.seen.stamp_advanced_at = now
        elif stamp < self.seen.stamp:
            # A jump back (a replay starting again, a clock set back): a new timeline,
            # fresh once its stamps advance.
            self.seen.stamp = stamp

    def on_deadline_missed(self, now: float) -> None:
        """The DDS reported a missed deadline on lift_off."""
        self.seen.deadline_missed_at = now

    def on_liveliness(self, alive_count: int) -> None:
        """The DDS reported a liveliness change; ``alive_count`` live publishers."""
        self.seen.alive = max(0, alive_count)  # Fast DDS was seen to report -1

    def on_publishers(self, names) -> None:
        """The publishers of lift_off now (fully qualified node names)."""
        self.seen.publishers = tuple(names)

    # ------------------------------------------------------------------ the decision
    def decide(self, now: float) -> tuple[bool, str]:
        """(permit, why) at ``now``."""
        seen = self.seen
        if not seen.publishers:
            return False, "no publisher of lift_off"
        others = sorted(set(seen.publishers) - {self.source})
        if others:
            return False, f"lift_off published by {', '.join(others)}, not {self.source}"
        if seen.alive != 1:
            return False, ("liveliness of lift_off lost" if seen.alive < 1 else
                           f"{seen.alive} live publishers of lift_off")
        if seen.lift_off is None:
            return False, "no lift_off received yet"
        age = now - seen.lift_off_at
        if age > self.deadline or seen.deadline_missed_at >= seen.lift_off_at:
            return False, f"deadline missed: the last lift_off is {age:.2f} s old"
        if seen.lift_off:
            return False, "lift-off alarm raised"
        stale = now - seen.stamp_advanced_at
        if stale > self.stamp_timeout:
            return False, ("no alarm/state received yet" if math.isinf(seen.stamp)
                           else f"stale stamp: alarm/state has not advanced for "
                                f"{stale:.2f} s")
        return True, "a fresh lift_off = false with an advancing stamp"
