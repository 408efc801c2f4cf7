# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The summary of a recorded cycle as the text ``railload analyze`` prints.

Forces in kN, moments in kN*m, times in s; an unknown value is shown as ``-``.
"""

from __future__ import annotations

import math

from .summary import Summary


def _num(value: float, fmt: str, unit: str = "") -> str:
    """A number with its unit, or '-' if unknown."""
    text = format(value, fmt) if math.isfinite(value) else "-"
    return f"{text} {unit}".rstrip()


def _kn(value: float) -> str:
    return f"{value / 1e3:8.1f} kN" if math.isfinite(value) else "       - kN"


def _at(value: float) -> str:
    return f"at {value:7.2f} s" if math.isfinite(value) else "at       - s"


def format_report(summary: Summary, *, title: str = "") -> str:
    """The human-readable report: forces in kN, moments in kN*m, times in s."""
    s = summary
    lines = []
    if title:
        lines.append(title)
    lines.append(f"samples      {s.samples} ({s.valid_samples} valid), {s.duration:.2f} s "
                 f"at {s.rate_hz:.0f} Hz; rates: "
                 f"{'causal (live) filter' if s.causal else 'centred Savitzky-Golay'}")
    lines.append(f"wheel loads  model '{s.split}' feeds the alarm; limit "
                 f"{s.min_wheel_load / 1e3:.1f} kN, quarter weight "
                 f"{s.nominal_wheel_load / 1e3:.1f} kN")
    lines.append("  wheel   Q max                  Q min                  Q mean"
                 "        |Y| max                Y/Q max")
    for w in s.wheels:
        ratio = (f"{w.y_over_q_max:5.3f} {_at(w.t_y_over_q_max)}"
                 if math.isfinite(w.y_over_q_max) else "    -")
        lines.append(f"  {w.wheel}    {_kn(w.q_max)} {_at(w.t_q_max)}  {_kn(w.q_min)} "
                     f"{_at(w.t_q_min)}  {_kn(w.q_mean)}  {_kn(w.y_max)} {_at(w.t_y_max)}  "
                     f"{ratio}")
    worst = max((w.y_over_q_max for w in s.wheels if math.isfinite(w.y_over_q_max)),
                default=math.nan)
    verdict = ("-" if not math.isfinite(worst) else
               "below" if worst < s.nadal_limit else "ABOVE")
    lines.append(f"Y/Q          max {_num(worst, '.3f')} ({verdict} Nadal's limit "
                 f"{s.nadal_limit:.3f}; over samples with Q above the alarm limit)")
    if s.priming is not None and s.priming.open_end:
        lines.append(f"priming      alarm raised throughout ({', '.join(s.priming.causes)}"
                     "): the load never became known")
    elif s.priming is not None:
        lines.append(f"priming      alarm raised {s.priming.start:.2f}-{s.priming.end:.2f} s "
                     f"until primed ({', '.join(s.priming.causes) or 'clear delay'}); "
                     "not a lift-off")
    if s.lift_off:
        lines.append(f"lift-off     {len(s.lift_off)} interval(s), {s.lift_off_time:.2f} s "
                     "in all:")
        for item in s.lift_off:
            end = "end of recording" if item.open_end else f"{item.end:7.2f} s"
            min_q = f"min Q {item.min_q / 1e3:.1f} kN" if math.isfinite(item.min_q) else ""
            lines.append(f"  {item.start:7.2f} s - {end}  ({item.duration:5.2f} s)  "
                         f"{', '.join(item.causes)}  {min_q}".rstrip())
    else:
        lines.append("lift-off     none (after priming)")
    lines.append(f"stability    min margin {_num(s.margin_min, '.3f', 'm')} "
                 f"{_at(s.t_margin_min)} (centre of pressure to the support rectangle's "
                 "edge; < 0 outside)")
    lines.append(f"digging      max |W| {_kn(s.w_max).strip()} {_at(s.t_w_max)}; "
                 f"W residual median {_num(s.w_residual_median / 1e3, '.2f', 'kN*m')}, "
                 f"max {_num(s.w_residual_max / 1e3, '.2f', 'kN*m')}")
    lines.append(f"inertia      max |F_I - F_Is| {_kn(s.inertial_force_max).strip()} "
                 f"{_at(s.t_inertial_force_max)}; max |M_I - M_Is| "
                 f"{_num(s.inertial_moment_max / 1e3, '.1f', 'kN*m')} "
                 f"{_at(s.t_inertial_moment_max)}")
    if math.isfinite(s.payload):
        lines.append(f"payload      {s.payload:.0f} kg +- {s.payload_spread:.0f} kg "
                     f"(mean of {s.payload_samples} carrying samples; a full bucket is "
                     f"{s.payload_capacity:.0f} kg)")
        lines.append(f"per cycle    {', '.join(f'{m:.0f}' for m in s.cycle_payloads)} kg; "
                     f"total {s.payload_total:.0f} kg in {len(s.cycle_payloads)} cycle(s)")
    else:
        lines.append("payload      - (no carrying samples)")
    if s.phases:
        parts = [f"{p.phase} {p.start:.1f}-{p.end:.1f}" for p in s.phases]
        for first in range(0, len(parts), 5):
            lines.append(("phases [s]   " if first == 0 else " " * 13)
                         + ", ".join(parts[first:first + 5]))
    return "\n".join(lines)
