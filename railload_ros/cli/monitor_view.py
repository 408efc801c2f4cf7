"""The terminal view of ``railload monitor``: what it keeps of the samples and how it
draws them; no ROS, no curses.

:class:`Tally` counts the processed samples (alarms, min Q per wheel, the summary line);
:func:`view_state` makes the :class:`ViewState` of the latest one.  :func:`render` turns
a :class:`ViewState` into lines: a header, the alarm and its reason, one bar per wheel
(vertical load Q against its static load and the alarm limit), the lateral load, Y/Q
against Nadal's limit, dQ/Q, and the stability margin.  :class:`Screen` redraws them in
place with ANSI escapes; tests read the same lines from a pseudo-terminal or a tmux pane.
"""

from __future__ import annotations

import math
import shutil
from dataclasses import dataclass, field
from typing import Any, TextIO

WHEEL_NAMES = ("A", "B", "C", "D")
WHEEL_PLACES = ("rear left", "rear right", "front left", "front right")

RED = "\x1b[1;37;41m"
GREEN = "\x1b[1;30;42m"
YELLOW = "\x1b[1;30;43m"
RESET = "\x1b[0m"
CLEAR = "\x1b[2J"
HOME = "\x1b[H"
ERASE_LINE = "\x1b[K"
ERASE_BELOW = "\x1b[J"
HIDE_CURSOR = "\x1b[?25l"
SHOW_CURSOR = "\x1b[?25h"


@dataclass
class ViewState:
    """What the view shows; NaN = not known yet."""

    title: str = "railload monitor"
    source: str = "live topics"
    stamp: float = math.nan            # seconds since the first sample
    rate: float = math.nan             # input samples per second
    q: list = field(default_factory=lambda: [math.nan] * 4)          # [N]
    static_q: list = field(default_factory=lambda: [math.nan] * 4)   # [N]
    y: list = field(default_factory=lambda: [math.nan] * 4)          # [N]
    y_over_q: list = field(default_factory=lambda: [math.nan] * 4)
    unloading: list = field(default_factory=lambda: [math.nan] * 4)
    margin: float = math.nan           # [m]
    lift_off: bool = True
    reason: str = "waiting for data"
    samples: int = 0
    finished: bool = False
    footer: list = field(default_factory=list)   # further lines under the frame


def _bar(value: float, static: float, limit: float, full_scale: float, width: int) -> str:
    """A bar of ``width`` cells: '#' up to Q, '|' at the static load, '!' at the limit."""
    cells = [" "] * width

    def cell(x: float) -> int:
        return min(width - 1, max(0, int(round(x / full_scale * (width - 1)))))

    if math.isfinite(value):
        for i in range(cell(max(value, 0.0)) + (1 if value > 0 else 0)):
            cells[i] = "#"
    else:
        cells = list(("?" * width))
    if math.isfinite(static):
        cells[cell(static)] = "|"
    cells[cell(limit)] = "!"
    return "".join(cells)


def _num(value: float, scale: float = 1.0, digits: int = 1, width: int = 7) -> str:
    if value is None or not math.isfinite(value):
        return "inf".rjust(width) if value == math.inf else "--".rjust(width)
    return f"{value / scale:{width}.{digits}f}"


def render(state: ViewState, *, limit: float, nadal: float, full_scale: float,
           width: int = 80, color: bool = False) -> list[str]:
    """The lines of one frame.

    Args:
        state: what to show.
        limit: alarm.min_wheel_load [N] (marked '!' on the bars).
        nadal: Nadal's limit of Y/Q.
        full_scale: the load at the right end of the bars [N].
        width: terminal columns.
        color: ANSI colours for the alarm line.
    """
    bar_width = max(10, width - 52)
    stamp = "--" if not math.isfinite(state.stamp) else f"{state.stamp:8.2f} s"
    rate = "" if not math.isfinite(state.rate) else f"  {state.rate:5.0f} Hz"
    lines = [f"{state.title}  [{state.source}]  t = {stamp}{rate}  samples {state.samples}"]
    if state.lift_off:
        alarm = f"LIFT-OFF ALARM: {state.reason}"[:width - 1]
        lines.append((RED + alarm.ljust(width - 1) + RESET) if color else alarm)
    else:
        ok = f"ok: {state.reason}"[:width - 1]
        lines.append((GREEN + ok.ljust(width - 1) + RESET) if color else ok)
    lines.append(f"wheel          Q kN  static  0{' ' * (bar_width - 6)}{full_scale / 1e3:4.0f}"
                 f"  Y kN   Y/Q  dQ/Q")
    for k in range(4):
        ratio = state.y_over_q[k]
        flag = "*" if math.isfinite(ratio) and ratio > nadal or ratio == math.inf else " "
        row = (f"{WHEEL_NAMES[k]} {WHEEL_PLACES[k]:<11}{_num(state.q[k], 1e3)}"
               f"{_num(state.static_q[k], 1e3)}  "
               f"{_bar(state.q[k], state.static_q[k], limit, full_scale, bar_width)}"
               f"{_num(state.y[k], 1e3, 1, 6)}{_num(ratio, 1.0, 2, 6)}{flag}"
               f"{_num(state.unloading[k], 1.0, 2, 5)}")[:width - 1]
        if color and math.isfinite(state.q[k]) and not state.q[k] > limit:
            row = RED + row + RESET  # this wheel is at or below the alarm limit
        lines.append(row)
    margin = "--" if not math.isfinite(state.margin) else f"{state.margin:+.3f} m"
    lines.append(f"stability margin {margin}  limit '!' {limit / 1e3:.1f} kN  static '|'  "
                 f"Nadal '*' Y/Q > {nadal:.2f}")
    if state.finished:
        lines.append("replay finished")
    lines.extend(state.footer)
    # Coloured lines are cut to the width above; the escapes take no columns.
    return [line if line.startswith("\x1b") else line[:width - 1] for line in lines]


@dataclass
class Tally:
    """What the monitor keeps of the processed samples (no ROS; fed one Sample at a time).

    ``alarm_stamps`` are the stamps at which the alarm went from clear to raised: the
    raised state before the first clear (filters not primed) is no lift-off alarm.
    """

    samples: int = 0
    known: int = 0
    first_stamp: float = math.nan
    last_stamp: float = math.nan
    min_q: list = field(default_factory=lambda: [math.inf] * 4)
    min_q_stamp: list = field(default_factory=lambda: [math.nan] * 4)
    alarm_stamps: list = field(default_factory=list)
    latest: Any = None
    #: Why the alarm was last raised from clear (kept while it is held).
    raised_reason: str = ""
    #: The alarm changed since the view last looked (it then draws at once).
    changed: bool = False
    _previous_alarm: bool | None = None

    def add(self, sample: Any) -> None:
        """Count one :class:`railload_ros.nodes.wheel_load.Sample`."""
        stamp = sample.stamp.sec + sample.stamp.nanosec * 1e-9
        if self.samples == 0:
            self.first_stamp = stamp
        self.samples += 1
        self.last_stamp = stamp
        self.latest = sample
        if sample.known:
            self.known += 1
            for k, q in enumerate(sample.wheels.q):
                if q < self.min_q[k]:
                    self.min_q[k] = q
                    self.min_q_stamp[k] = stamp
        if sample.lift_off and self._previous_alarm is False:
            self.alarm_stamps.append(stamp)
            self.raised_reason = sample.reason
        if bool(sample.lift_off) != self._previous_alarm:
            self.changed = True
        self._previous_alarm = bool(sample.lift_off)

    def since_start(self, stamp: float) -> float:
        """Seconds from the first sample to ``stamp``."""
        return stamp - self.first_stamp

    def summary(self, expected: int | None = None) -> str:
        """The one-line summary: samples, lift-off alarms, min Q per wheel."""
        count = f"{self.samples}" if expected is None else f"{self.samples}/{expected}"
        alarms = len(self.alarm_stamps)
        when = ", ".join(f"{self.since_start(t):.2f} s" for t in self.alarm_stamps[:5])
        when += ", ..." if alarms > 5 else ""
        text = (f"railload monitor: {count} samples ({self.known} with known loads), "
                f"{alarms} lift-off alarm{'' if alarms == 1 else 's'}"
                f"{f' (at {when})' if alarms else ''}, min Q: ")
        parts = []
        for k, wheel in enumerate("ABCD"):
            if math.isfinite(self.min_q[k]):
                parts.append(f"{wheel} {self.min_q[k] / 1e3:.2f} kN at "
                             f"{self.since_start(self.min_q_stamp[k]):.2f} s")
            else:
                parts.append(f"{wheel} --")
        return text + ", ".join(parts)


def view_state(tally: Tally, *, source: str, rate: float, stale_reason: str | None,
               waiting: str) -> ViewState:
    """The view of the latest sample.

    Args:
        tally: the samples so far.
        source: what feeds the suite (shown in the header).
        rate: samples per second through the chain.
        stale_reason: the watchdog's reason while the input is stale (None: fresh).
        waiting: the reason shown before the first sample.
    """
    state = ViewState(source=source, rate=rate, samples=tally.samples)
    sample = tally.latest
    if sample is None:
        state.reason = waiting
        return state
    state.stamp = tally.since_start(tally.last_stamp)
    if sample.known:
        wheels = sample.wheels
        state.q = list(wheels.q)
        state.static_q = list(wheels.static_q)
        state.y = list(wheels.y)
        state.y_over_q = list(wheels.y_over_q)
        state.unloading = list(wheels.unloading)
        state.margin = wheels.margin
    state.lift_off = bool(sample.lift_off)
    state.reason = sample.reason
    if state.lift_off and tally.alarm_stamps and sample.reason != tally.raised_reason:
        # Held (e.g. recovering): first what raised it, however briefly that lasted.
        state.reason = (f"{tally.raised_reason} (at "
                        f"{tally.since_start(tally.alarm_stamps[-1]):.2f} s; now "
                        f"{sample.reason})")
    if stale_reason is not None:
        state.lift_off, state.reason = True, stale_reason
    return state


class Screen:
    """Draws frames in place: home, the lines (each erased to its end), erase below."""

    def __init__(self, stream: TextIO, params: Any, nadal: float):
        self.stream = stream
        self.tty = bool(getattr(stream, "isatty", lambda: False)())
        self.limit = params.min_wheel_load
        self.nadal = nadal
        nominal = params.nominal_wheel_load
        self.full_scale = math.ceil(2.2 * nominal / 1e4) * 1e4
        self.started = False

    def width(self) -> int:
        columns = shutil.get_terminal_size(fallback=(100, 24)).columns
        return max(70, min(columns, 120))

    def draw(self, state: ViewState) -> None:
        lines = render(state, limit=self.limit, nadal=self.nadal, full_scale=self.full_scale,
                       width=self.width(), color=self.tty)
        head = HOME
        if not self.started:
            head = (HIDE_CURSOR if self.tty else "") + CLEAR + HOME
            self.started = True
        self.stream.write(head + "".join(line + ERASE_LINE + "\n" for line in lines)
                          + ERASE_BELOW)
        self.stream.flush()

    def close(self) -> None:
        if self.started and self.tty:
            self.stream.write(SHOW_CURSOR)
            self.stream.flush()
