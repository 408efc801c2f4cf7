"""The terminal view of ``railload monitor``: pure text rendering, no ROS, no curses.

:func:`render` turns a :class:`ViewState` into lines: a header, the alarm and its reason,
one bar per wheel (vertical load Q against its static load and the alarm limit), the
lateral load, Y/Q against Nadal's limit, dQ/Q, and the stability margin.  The monitor
redraws it in place with ANSI escapes; tests read the same lines from a pseudo-terminal
or a tmux pane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

WHEEL_NAMES = ("A", "B", "C", "D")
WHEEL_PLACES = ("rear left", "rear right", "front left", "front right")

RED = "\x1b[1;37;41m"
GREEN = "\x1b[1;30;42m"
YELLOW = "\x1b[1;30;43m"
RESET = "\x1b[0m"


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
