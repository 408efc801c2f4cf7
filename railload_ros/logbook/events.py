# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""What the logbook records, made from what the suite publishes: alarm episodes,
permit changes, faults and the parameter file's identity.  Pure Python; the node
(nodes/logbook_node.py) feeds these trackers the decoded messages.

Each tracker returns the records to write as :class:`Event` (kind, stamp, fields).
The kinds (docs/logbook.md):

    alarm_start   lift_off raised: reason, wheel at risk, Q, margin, utilisation
    alarm_end     lift_off cleared: start, end, duration, the smallest Q over the
                  episode and its wheel, the smallest margin, the largest utilisation,
                  the reasons seen
    permit        motion_permit changed: value, reason (permit_node's status)
    fault         a status on /diagnostics turned ERROR or STALE, or was not heard of
                  for ``lost_after`` s (a node lost); ``fault_cleared`` when it is OK or
                  WARN again
    parameters    the parameter file: its path, SHA-256, calibration header, machine_id
                  and the SHA-256 of the parameter values in force
    cycle, tare, shift_reset  the weighing (logbook/weighing.py)
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from railload_ros.core.alarm import Reason
from railload_ros.core.names import WHEELS


@dataclass(frozen=True)
class Event:
    """One record to write: its kind, when [s since the epoch] and its fields."""

    kind: str
    stamp: float
    data: dict[str, Any]


def _wheel_name(index: float) -> str:
    return WHEELS[int(index)].upper() if index == index and 0 <= index < len(WHEELS) \
        else "-"


def reason_name(value: float) -> str:
    try:
        return Reason(int(value)).name.lower()
    except (ValueError, OverflowError):
        return "unknown"


def _finite_min(a: float, b: float) -> float:
    return b if not math.isfinite(a) or (math.isfinite(b) and b < a) else a


def _finite_max(a: float, b: float) -> float:
    return b if not math.isfinite(a) or (math.isfinite(b) and b > a) else a


@dataclass
class _Episode:
    start: float
    min_q: float = math.nan
    min_q_wheel: str = "-"
    min_margin: float = math.nan
    max_utilisation: float = math.nan
    reasons: list[str] = field(default_factory=list)


class AlarmEpisodes:
    """Alarm start and end from ``alarm/state`` samples (the named values of
    nodes.alarm_state.STATE_NAMES, as :func:`nodes.logbook_node.read_alarm_state`
    gives them)."""

    def __init__(self):
        self.episode: _Episode | None = None
        self.raised: bool | None = None

    def update(self, stamp: float, state: Mapping[str, float]) -> list[Event]:
        """Feed one sample; the events it ends or starts."""
        raised = not state["lift_off"] < 0.5   # NaN (unknown) counts as raised
        reason = reason_name(state["reason"])
        wheel = _wheel_name(state["wheel_at_risk"])
        events: list[Event] = []
        if raised and self.episode is None:
            self.episode = _Episode(stamp)
            events.append(Event("alarm_start", stamp, {
                "reason": reason, "wheel": wheel, "q": state["min_q"],
                "margin": state["stability_margin"],
                "utilisation": state["utilisation"]}))
        if raised:
            episode = self.episode
            q = state["min_q"]
            if math.isfinite(q) and not (q >= episode.min_q):
                episode.min_q, episode.min_q_wheel = q, wheel
            episode.min_margin = _finite_min(episode.min_margin, state["stability_margin"])
            episode.max_utilisation = _finite_max(episode.max_utilisation,
                                                  state["utilisation"])
            if reason not in episode.reasons:
                episode.reasons.append(reason)
        elif self.episode is not None:
            # The clearing sample ends the episode; its values are not the alarm's.
            episode, self.episode = self.episode, None
            events.append(Event("alarm_end", stamp, {
                "start": episode.start, "end": stamp, "duration": stamp - episode.start,
                "wheel": episode.min_q_wheel, "min_q": episode.min_q,
                "min_margin": episode.min_margin,
                "max_utilisation": episode.max_utilisation,
                "reasons": ",".join(episode.reasons)}))
        self.raised = raised
        return events


#: Seconds a permit change waits for permit_node's status to say why.
PERMIT_REASON_WAIT = 0.5


class PermitChanges:
    """motion_permit changes, each with permit_node's reason.

    The Bool comes on ``motion_permit`` and the reason in permit_node's status on
    /diagnostics, published right after it but on another topic (no order between
    them): a change waits up to :data:`PERMIT_REASON_WAIT` s for a status that agrees.
    """

    def __init__(self):
        self.value: bool | None = None
        self.pending: tuple[bool, float, float] | None = None   # value, stamp, seen at
        self.reason = ""

    def on_permit(self, value: bool, stamp: float, now: float) -> list[Event]:
        """A motion_permit message (stamp: when, now: monotonic seconds)."""
        if value == self.value:
            return []
        self.value = value
        self.pending = (value, stamp, now)
        return []

    def on_status(self, permitted: bool, reason: str, now: float) -> list[Event]:
        """permit_node's status: whether it permits and why."""
        self.reason = reason
        if self.pending is not None and self.pending[0] == permitted:
            value, stamp, _ = self.pending
            self.pending = None
            return [Event("permit", stamp, {"permitted": value, "reason": reason})]
        return []

    def tick(self, now: float) -> list[Event]:
        """A change whose reason did not come in time, written without it."""
        if self.pending is not None and now - self.pending[2] > PERMIT_REASON_WAIT:
            value, stamp, _ = self.pending
            self.pending = None
            return [Event("permit", stamp, {"permitted": value,
                                            "reason": "(no status from permit_node)"})]
        return []


#: Levels of diagnostic_msgs/DiagnosticStatus, by byte value.
LEVEL_NAMES = {0: "OK", 1: "WARN", 2: "ERROR", 3: "STALE"}
_FAULT_LEVELS = {2, 3}


class Faults:
    """Faults the nodes diagnose: a status turning ERROR or STALE, a status not heard
    for ``lost_after`` s (its node lost), and their clearing.

    Args:
        lost_after: seconds without a status before its node counts as lost.
        ignore_prefix: statuses whose name starts with this are not tracked (the
            logbook's own: a full disk must not make records about itself).
    """

    def __init__(self, lost_after: float, ignore_prefix: str = ""):
        self.lost_after = lost_after
        self.ignore_prefix = ignore_prefix
        self.level: dict[str, int] = {}
        self.heard: dict[str, float] = {}
        self.lost: set[str] = set()

    def on_status(self, name: str, level: int, message: str, hardware_id: str,
                  stamp: float, now: float) -> list[Event]:
        """One DiagnosticStatus (stamp: the array's header stamp; now: monotonic)."""
        if self.ignore_prefix and name.startswith(self.ignore_prefix):
            return []
        self.heard[name] = now
        events = []
        if name in self.lost:
            self.lost.discard(name)
            events.append(Event("fault_cleared", stamp, {
                "status": name, "level": LEVEL_NAMES.get(level, str(level)),
                "message": f"heard again: {message}", "hardware_id": hardware_id}))
        before = self.level.get(name, 0)
        self.level[name] = level
        fault, was = level in _FAULT_LEVELS, before in _FAULT_LEVELS
        if fault and (not was or level != before):
            events.append(Event("fault", stamp, {
                "status": name, "level": LEVEL_NAMES.get(level, str(level)),
                "message": message, "hardware_id": hardware_id}))
        elif was and not fault:
            events.append(Event("fault_cleared", stamp, {
                "status": name, "level": LEVEL_NAMES.get(level, str(level)),
                "message": message, "hardware_id": hardware_id}))
        return events

    def tick(self, stamp: float, now: float) -> list[Event]:
        """Statuses not heard for ``lost_after`` s: their node is lost."""
        events = []
        for name, heard in self.heard.items():
            if name not in self.lost and now - heard > self.lost_after:
                self.lost.add(name)
                events.append(Event("fault", stamp, {
                    "status": name, "level": "LOST",
                    "message": f"no status for {now - heard:.1f} s (node lost?)",
                    "hardware_id": ""}))
        return events


def calibration_header(text: str) -> list[str]:
    """The comment lines at the top of a parameter file (calibrate writes what it was
    fitted from there), without their ``#``."""
    header = []
    for line in text.splitlines():
        stripped = line.strip()
        if not stripped.startswith("#"):
            break
        header.append(stripped.lstrip("#").strip())
    return header


def parameters_identity(path: str | Path | None, flat: Mapping[str, Any],
                        machine_id: str) -> dict[str, Any]:
    """The fields of a ``parameters`` record: the file (path, SHA-256 of its bytes, its
    calibration header) and the SHA-256 of the values in force (file and overrides)."""
    values = json.dumps({k: flat[k] for k in sorted(flat)}, sort_keys=True, default=str)
    identity: dict[str, Any] = {"machine_id": machine_id,
                                "values_sha256": hashlib.sha256(values.encode()).hexdigest()}
    if path is None:
        identity.update(file="", file_sha256="", header=[])
        return identity
    try:
        data = Path(path).read_bytes()
    except OSError as error:
        identity.update(file=str(path), file_sha256="", header=[],
                        error=error.strerror or str(error))
        return identity
    identity.update(file=str(path), file_sha256=hashlib.sha256(data).hexdigest(),
                    header=calibration_header(data.decode("utf-8", "replace")))
    return identity
