# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload plot``: the paper's Figures 6-9 of a recorded cycle, and an overview.

PNG files (matplotlib, Agg) in ``--out``:

* ``fig6a_cutting_edge.png``  the cutting edge's path (height over reach) and its
  coordinates tip_x, tip_y, tip_z over time;
* ``fig6b_digging_force.png``  W_x, W_y, W_z;
* ``fig7a_force.png`` / ``fig7b_moment.png``  F_I and M_I about O, total (solid) against
  static (dashed), per component;
* ``fig8_wheels_ab.png`` / ``fig9_wheels_cd.png``  lateral Y and vertical Q of wheels A, B
  and C, D (the paper's F_kx and F_ky), total solid, static dashed;
* ``cycle.png``  wheel loads Q_a..Q_d with the alarm limit and the stability margin.

Every time axis is shaded by the task's phases; lift-off intervals are the red bars
along the top of each plot (the grey bar: the alarm priming at the start).
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

import numpy as np

from railload_ros.analysis import analyze, Analysis, AnalysisError, PHASES
from railload_ros.cli.main import CommandError
from railload_ros.cli.options import add_namespace, add_params
from railload_ros.core.params import load_params

EXAMPLES = """\
examples:
  railload plot bags/paper_cycle --out out/paper_cycle
  railload plot my_bag --out /tmp/figures --params config/excavator_17t.yaml

writes fig6a_cutting_edge.png fig6b_digging_force.png fig7a_force.png fig7b_moment.png
fig8_wheels_ab.png fig9_wheels_cd.png cycle.png and prints their paths.
"""

#: Phase colours: the path of Figure 6a in full, the shading of time axes light.
PHASE_COLORS = {
    "digging": "#9c6b30",
    "lift": "#d9a400",
    "swing_out": "#3a7dc2",
    "unload": "#3f9a3a",
    "swing_back": "#8a5cb8",
}
SHADE_ALPHA = 0.14
PHASE_LABELS = {
    "digging": "digging",
    "lift": "lift",
    "swing_out": "swing out",
    "unload": "unload",
    "swing_back": "swing back",
}
COMPONENT_COLORS = ("#1f77b4", "#2ca02c", "#d62728")
WHEEL_COLORS = {"a": "#1f77b4", "b": "#ff7f0e", "c": "#2ca02c", "d": "#9467bd"}
WHEEL_WHERE = {"a": "rear left", "b": "rear right", "c": "front left", "d": "front right"}
LIFT_OFF_COLOR = "#d62728"
MAX_POINTS = 20000


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``railload plot``."""
    parser.add_argument("bag", metavar="BAG", help="rosbag2 folder (MCAP or sqlite3) with "
                        "strokes and pressure/<line> topics")
    parser.add_argument("--out", metavar="DIR", required=True,
                        help="folder for the PNG files (created if missing)")
    add_params(parser)
    add_namespace(parser)
    parser.add_argument("--causal", action="store_true",
                        help="rates by the live causal filter (as the nodes)")


def run(args: argparse.Namespace) -> int:
    """Analyse the bag and write the figures; print the files written."""
    params = load_params(args.params)
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise CommandError(f"cannot create '{out}': {error.strerror or error}") from None
    if not os.access(out, os.W_OK):
        raise CommandError(f"cannot write into '{out}'")
    try:
        analysis = analyze(args.bag, params, causal=args.causal, namespace=args.namespace)
    except AnalysisError as error:
        raise CommandError(str(error)) from None
    try:
        written = write_figures(analysis, out, name=Path(args.bag).name)
    except OSError as error:
        raise CommandError(f"cannot write into '{out}': {error.strerror or error}") from None
    for path in written:
        print(path)
    return 0


# ----------------------------------------------------------------------------- helpers
class _Figures:
    """Shared data and decorations of one analysis' figures."""

    def __init__(self, analysis: Analysis, name: str):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        self.plt = plt
        self.analysis = analysis
        self.name = name
        count = len(analysis.t)
        self.step = max(1, math.ceil(count / MAX_POINTS))
        self.t = analysis.t[::self.step]
        self.result = analysis.result
        self.summary = analysis.summary

    def series(self, values: np.ndarray) -> np.ndarray:
        """Thinned to at most MAX_POINTS samples (the signals are smooth at that rate)."""
        return np.asarray(values)[::self.step]

    def figure(self, rows: int, columns: int = 1, *, height: float = 2.4, title: str,
               sharex: bool = True):
        fig, axes = self.plt.subplots(rows, columns, figsize=(11.0, 1.2 + height * rows),
                                      sharex=sharex, squeeze=False)
        fig.suptitle(f"{title}\n{self.name}", fontsize=12)
        return fig, axes

    def decorate(self, ax, *, lift_off: bool = True) -> None:
        """Phase shading and lift-off bars on a time axis."""
        for interval in self.analysis.phases.intervals:
            ax.axvspan(interval.start, interval.end, color=PHASE_COLORS[interval.phase],
                       alpha=SHADE_ALPHA, lw=0, zorder=0)
        if lift_off:
            priming = self.summary.priming
            if priming is not None:
                ax.axvspan(priming.start, priming.end, ymin=0.95, ymax=1.0, color="0.55",
                           lw=0, zorder=3)
            for item in self.summary.lift_off:
                ax.axvspan(item.start, item.end, ymin=0.95, ymax=1.0, color=LIFT_OFF_COLOR,
                           lw=0, zorder=3)
        ax.grid(True, color="0.85", lw=0.6)
        ax.set_axisbelow(True)
        ax.set_xlim(self.t[0], self.t[-1]) if len(self.t) > 1 else None

    def legend_below(self, fig, extra=(), *, lines=True) -> None:
        """One legend for the phases (and lift-off) under the plots."""
        from matplotlib.patches import Patch
        present = [p for p in PHASES if any(i.phase == p for i in self.analysis.phases.intervals)]
        handles = list(extra)
        handles += [Patch(color=PHASE_COLORS[p], alpha=SHADE_ALPHA * 2, label=PHASE_LABELS[p])
                    for p in present]
        if lines:
            handles.append(Patch(color=LIFT_OFF_COLOR, label="lift-off alarm"))
            if self.summary.priming is not None:
                handles.append(Patch(color="0.55", label="alarm priming"))
        columns = min(len(handles), 7)
        rows = math.ceil(len(handles) / columns)
        fig.legend(handles=handles, loc="lower center", ncol=columns, frameon=False,
                   fontsize=9)
        self.legend_inches = 0.1 + 0.27 * rows

    def save(self, fig, path: Path) -> Path:
        bottom = getattr(self, "legend_inches", 0.0) / fig.get_size_inches()[1]
        self.legend_inches = 0.0
        fig.tight_layout(rect=(0, bottom, 1, 1))
        fig.savefig(path, dpi=110)
        self.plt.close(fig)
        return path


def _line_handles(labels_colors, styles=()):
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color=color, lw=1.6, label=label)
               for label, color in labels_colors]
    handles += [Line2D([], [], color="0.2", lw=1.4, ls=style, label=label)
                for label, style in styles]
    return handles


# ----------------------------------------------------------------------------- figures
def write_figures(analysis: Analysis, out: Path, *, name: str = "") -> list[Path]:
    """Write every figure of the module docstring into ``out``; return the paths."""
    figures = _Figures(analysis, name or Path(analysis.path).name)
    return [
        _fig6a(figures, out / "fig6a_cutting_edge.png"),
        _fig6b(figures, out / "fig6b_digging_force.png"),
        _fig7(figures, out / "fig7a_force.png", moment=False),
        _fig7(figures, out / "fig7b_moment.png", moment=True),
        _fig_wheels(figures, out / "fig8_wheels_ab.png", ("a", "b"), number=8),
        _fig_wheels(figures, out / "fig9_wheels_cd.png", ("c", "d"), number=9),
        _cycle(figures, out / "cycle.png"),
    ]


def _fig6a(f: _Figures, path: Path) -> Path:
    r = f.result
    params = f.analysis.params
    fig = f.plt.figure(figsize=(11.0, 6.6))
    fig.suptitle(f"Figure 6a - path of the bucket's cutting edge\n{f.name}", fontsize=12)
    grid = fig.add_gridspec(2, 2, width_ratios=(1.0, 1.35))
    path_ax = fig.add_subplot(grid[:, 0])
    time_ax = fig.add_subplot(grid[0, 1])
    swing_ax = fig.add_subplot(grid[1, 1], sharex=time_ax)
    edge = f.series(r.edge)
    reach = np.hypot(edge[:, 0] - params.swing_axis[0], edge[:, 1] - params.swing_axis[1])
    labels = f.series(f.analysis.phases.labels)
    for index, phase in enumerate(PHASES):
        chosen = labels == index
        if chosen.any():
            path_ax.scatter(reach[chosen], edge[chosen, 2], s=2, color=PHASE_COLORS[phase],
                            label=PHASE_LABELS[phase], zorder=2)
    _mark_extremes(path_ax, reach, edge[:, 2], np.degrees(f.series(r.theta[:, 0])))
    path_ax.axhline(0.0, color="0.3", lw=0.8, ls=":")
    path_ax.text(0.98, 0.0, "top of rail ", va="bottom", ha="right", fontsize=8, color="0.3",
                 transform=path_ax.get_yaxis_transform())
    path_ax.set_xlabel("reach: horizontal distance from the swing axis [m]")
    path_ax.set_ylabel("height of the cutting edge tip_z [m]")
    path_ax.set_title("height over reach", fontsize=10)
    path_ax.set_aspect("equal", adjustable="datalim")
    path_ax.grid(True, color="0.85", lw=0.6)
    names = ("tip_x (along the track)", "tip_y (across, left +)", "tip_z (up)")
    for column, label in enumerate(names):
        time_ax.plot(f.t, edge[:, column], color=COMPONENT_COLORS[column], lw=1.3, label=label)
    f.decorate(time_ax)
    time_ax.set_ylabel("cutting edge [m]")
    time_ax.set_title("cutting edge in track_center", fontsize=10)
    swing_ax.plot(f.t, np.degrees(f.series(r.theta[:, 0])), color="0.15", lw=1.3)
    f.decorate(swing_ax)
    swing_ax.set_ylabel("swing angle theta2 [deg]")
    swing_ax.set_xlabel("time t [s]")
    f.plt.setp(time_ax.get_xticklabels(), visible=False)
    f.legend_below(fig, _line_handles(list(zip(names, COMPONENT_COLORS))
                                      + [("theta2", "0.15")]))
    return f.save(fig, path)


def _mark_extremes(ax, reach, height, swing_deg) -> None:
    finite = np.isfinite(height)
    if not finite.any():
        return
    for index, text, offset in ((int(np.nanargmin(height)), "deepest", (8, -4)),
                                (int(np.nanargmax(height)), "highest", (8, 4))):
        ax.plot(reach[index], height[index], "o", color="k", ms=4, zorder=3)
        ax.annotate(f"{text} {height[index]:.2f} m\ntheta2 = {int(round(swing_deg[index]))} deg",
                    (reach[index], height[index]), textcoords="offset points", xytext=offset,
                    fontsize=8, va="center")


def _fig6b(f: _Figures, path: Path) -> Path:
    fig, axes = f.figure(1, height=3.6, title="Figure 6b - digging resistance W at the "
                         "cutting edge (track_center axes)")
    ax = axes[0, 0]
    w = f.series(f.result.digging_force) / 1e3
    names = ("W_x (along the track)", "W_y (across, left +)", "W_z (up)")
    for column, label in enumerate(names):
        ax.plot(f.t, w[:, column], color=COMPONENT_COLORS[column], lw=1.3, label=label)
    ax.axhline(0.0, color="0.3", lw=0.7)
    f.decorate(ax)
    ax.set_ylabel("W [kN]")
    ax.set_xlabel("time t [s]")
    payload = f.summary.payload
    if math.isfinite(payload):
        ax.set_title(f"the soil's resistance while digging; the material's weight and "
                     f"inertia while carried (payload estimate {payload:.0f} kg)", fontsize=10)
    f.legend_below(fig, _line_handles(list(zip(names, COMPONENT_COLORS))))
    return f.save(fig, path)


def _fig7(f: _Figures, path: Path, *, moment: bool) -> Path:
    r = f.result
    total = f.series(r.moment if moment else r.force) / 1e3
    static = f.series(r.static_moment if moment else r.static_force) / 1e3
    symbol, unit = ("M", "kN·m") if moment else ("F", "kN")
    what = "moment M_I about O" if moment else "force F_I"
    fig, axes = f.figure(3, height=2.0, title=f"Figure 7{'b' if moment else 'a'} - {what} "
                         "on the track: total (with inertia) and static")
    for column, axis in enumerate("xyz"):
        ax = axes[column, 0]
        ax.plot(f.t, total[:, column], color=COMPONENT_COLORS[column], lw=1.3)
        ax.plot(f.t, static[:, column], color="0.15", lw=1.0, ls="--")
        f.decorate(ax)
        ax.set_ylabel(f"{symbol}_{axis} [{unit}]")
    axes[-1, 0].set_xlabel("time t [s]")
    index = (int(np.nanargmax(np.linalg.norm(total - static, axis=1)))
             if np.isfinite(total - static).any() else None)
    if index is not None:
        peak = (f.summary.inertial_moment_max if moment else f.summary.inertial_force_max) / 1e3
        axes[0, 0].set_title(f"largest inertial part |{symbol}_I - {symbol}_Is| = {peak:.1f} "
                             f"{unit} at {f.t[index]:.1f} s (dotted line)", fontsize=10)
        for row in range(3):
            axes[row, 0].axvline(f.t[index], color="0.3", lw=0.8, ls=":")
    handles = _line_handles([(f"{symbol}_{axis} total", COMPONENT_COLORS[i])
                             for i, axis in enumerate("xyz")],
                            [(f"{symbol}_Is static", "--")])
    f.legend_below(fig, handles)
    return f.save(fig, path)


def _fig_wheels(f: _Figures, path: Path, wheels: tuple[str, str], *, number: int) -> Path:
    r = f.result
    fig, axes = f.figure(2, 2, height=2.7, title=f"Figure {number} - forces of wheels "
                         f"{wheels[0].upper()} and {wheels[1].upper()} on the rail: lateral "
                         "Y (paper X) and vertical Q (paper Y)")
    limit = f.analysis.params.min_wheel_load / 1e3
    for row, wheel in enumerate(wheels):
        k = "abcd".index(wheel)
        color = WHEEL_COLORS[wheel]
        lateral = f.series(r.y[:, k]) / 1e3
        lateral_static = f.series(r.wheel_static_force[:, k, 1]) / 1e3
        vertical = f.series(r.q[:, k]) / 1e3
        vertical_static = f.series(r.static_q[:, k]) / 1e3
        ax = axes[row, 0]
        ax.plot(f.t, lateral, color=color, lw=1.3)
        ax.plot(f.t, lateral_static, color="0.15", lw=1.0, ls="--")
        ax.axhline(0.0, color="0.3", lw=0.7)
        f.decorate(ax)
        ax.set_ylabel(f"Y_{wheel} [kN]")
        ax.set_title(f"{wheel.upper()} ({WHEEL_WHERE[wheel]}): lateral Y_{wheel} "
                     f"(paper F_{wheel.upper()}x)", fontsize=10)
        ax = axes[row, 1]
        ax.plot(f.t, vertical, color=color, lw=1.3)
        ax.plot(f.t, vertical_static, color="0.15", lw=1.0, ls="--")
        ax.axhline(limit, color=LIFT_OFF_COLOR, lw=0.9, ls=":")
        f.decorate(ax)
        ax.set_ylim(bottom=min(-2.0, ax.get_ylim()[0]))
        ax.set_ylabel(f"Q_{wheel} [kN]")
        ax.set_title(f"{wheel.upper()} ({WHEEL_WHERE[wheel]}): vertical Q_{wheel} "
                     f"(paper F_{wheel.upper()}y)", fontsize=10)
    for column in range(2):
        axes[-1, column].set_xlabel("time t [s]")
    handles = _line_handles([("total", "0.45")], [("static", "--"), ("alarm limit", ":")])
    f.legend_below(fig, handles)
    return f.save(fig, path)


def _cycle(f: _Figures, path: Path) -> Path:
    r = f.result
    s = f.summary
    fig, axes = f.figure(2, height=2.9, title="Wheel loads and stability over the cycle")
    ax = axes[0, 0]
    for k, wheel in enumerate("abcd"):
        ax.plot(f.t, f.series(r.q[:, k]) / 1e3, color=WHEEL_COLORS[wheel], lw=1.3)
    ax.axhline(s.min_wheel_load / 1e3, color=LIFT_OFF_COLOR, lw=1.0, ls="--")
    ax.axhline(s.nominal_wheel_load / 1e3, color="0.35", lw=0.8, ls=":")
    f.decorate(ax)
    ax.set_ylim(bottom=-3.0)
    ax.set_ylabel("vertical wheel load Q [kN]")
    ax.set_title(f"vertical wheel loads ('{s.split}' split, which feeds the alarm)",
                 fontsize=10)
    ax = axes[1, 0]
    margin = f.series(r.margin)
    ax.plot(f.t, np.where(np.isfinite(margin), margin, np.nan), color="0.1", lw=1.3)
    ax.axhline(0.0, color=LIFT_OFF_COLOR, lw=1.0, ls="--")
    f.decorate(ax)
    ax.set_ylabel("stability margin [m]")
    ax.set_xlabel("time t [s]")
    ax.set_title("centre of pressure to the edge of the support rectangle (< 0: outside, "
                 "tipping)", fontsize=10)
    if math.isfinite(s.margin_min):
        ax.annotate(f"min {s.margin_min:.2f} m at {s.t_margin_min:.1f} s",
                    (s.t_margin_min, s.margin_min), textcoords="offset points",
                    xytext=(10, 6), fontsize=8,
                    bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none",
                          "alpha": 0.85})
    from matplotlib.lines import Line2D
    handles = _line_handles([(f"Q_{w} ({WHEEL_WHERE[w]})", WHEEL_COLORS[w]) for w in "abcd"])
    handles += [Line2D([], [], color=LIFT_OFF_COLOR, lw=1.0, ls="--",
                       label=f"alarm limit {s.min_wheel_load / 1e3:.1f} kN / margin 0"),
                Line2D([], [], color="0.35", lw=0.8, ls=":", label="quarter weight")]
    f.legend_below(fig, handles)
    return f.save(fig, path)
