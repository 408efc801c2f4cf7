# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Draw docs/rviz_markers.png: what markers_node shows in RViz, drawn with matplotlib.

RViz is not available where the docs are built, so this draws the very shapes that
markers_node publishes (core.markers.scene: the support rectangle, the centre of
pressure, each wheel's load as an arrow coloured by its margin, the labels) for two
samples of bags/paper_cycle, through the same offline chain as ``railload analyze``:
the moment of the largest stability margin and the moment of the smallest wheel load
(the alarm). Same geometry and colours as in RViz; the perspective is matplotlib's.

    PYTHONPATH=. python tools/markers_figure.py [--bag bags/paper_cycle]
        [--out docs/rviz_markers.png]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from railload_ros.analysis.sensor_arrays import load_recording  # noqa: E402
from railload_ros.core.chain import Chain  # noqa: E402
from railload_ros.core.markers import scene  # noqa: E402
from railload_ros.core.params import MachineParams, load_params  # noqa: E402

REPO_ROOT = Path(__file__).resolve().parent.parent
#: Background Color of rviz/railload.rviz (48; 48; 48).
BACKGROUND = (48 / 255, 48 / 255, 48 / 255, 1.0)


def batch(bag: Path, params: MachineParams):
    """The live (causal) chain over the whole bag, as the nodes compute it."""
    stamps, strokes, pressures = load_recording(bag, params)
    return Chain(params).batch(stamps, strokes, pressures, causal=True)


def draw(ax, params: MachineParams, force, moment, title: str) -> None:
    """The shapes of one total load on a 3-D axes (track_center, m)."""
    for shape in scene(params, force, moment):
        if not shape.visible:
            continue
        points = np.array(shape.points)
        if shape.kind == "line_strip":
            ax.plot(*points.T, color=shape.color, linewidth=2.5)
        elif shape.kind == "sphere":
            ax.scatter(*points.T, s=160, color=shape.color, depthshade=False,
                       edgecolor="black", label="centre of pressure")
        elif shape.kind == "arrow":
            tail, head = points
            ax.quiver(*tail, *(head - tail), color=shape.color, linewidth=3,
                      arrow_length_ratio=0.25)
        elif shape.kind == "text":
            ax.text(*points[0], shape.text, color="black", fontsize=9, ha="center",
                    bbox=dict(boxstyle="round,pad=0.2", facecolor=shape.color, alpha=0.8,
                              edgecolor="none"))
    half_l, half_h = params.wheelbase / 2, params.gauge / 2
    for y in (half_h, -half_h):   # the rails, for orientation
        ax.plot([-half_l - 1, half_l + 1], [y, y], [0, 0], color="#909090", linewidth=1)
    ax.set_xlim(-half_l - 1, half_l + 1)
    ax.set_ylim(-half_l - 1, half_l + 1)
    ax.set_zlim(0, 2.5)
    ax.set_xlabel("x [m] (front)")
    ax.set_ylabel("y [m] (left)")
    ax.set_zlabel("Q [arrow: 1 m per nominal wheel load]")
    ax.view_init(elev=28, azim=-125)
    ax.set_title(title, fontsize=10, color="white")
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):   # RViz's background (railload.rviz)
        axis.set_pane_color(BACKGROUND)
        axis.label.set_color("white")
        axis.set_tick_params(colors="white")
    ax.set_facecolor(BACKGROUND)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bag", type=Path, default=REPO_ROOT / "bags" / "paper_cycle")
    parser.add_argument("--out", type=Path, default=REPO_ROOT / "docs" / "rviz_markers.png")
    args = parser.parse_args()
    params = load_params()
    result = batch(args.bag, params)
    known = np.isfinite(result.force).all(axis=1) & result.primed
    min_q = np.where(known, result.q.min(axis=1), np.inf)
    calm = int(np.argmax(np.where(known, result.margin, -np.inf)))
    worst = int(np.argmin(min_q))
    figure = plt.figure(figsize=(13, 6), facecolor=BACKGROUND)
    t0 = result.stamps[0]
    for index, (row, what) in enumerate(((calm, "largest stability margin"),
                                         (worst, "smallest wheel load: lift-off alarm"))):
        ax = figure.add_subplot(1, 2, index + 1, projection="3d")
        draw(ax, params, result.force[row], result.moment[row],
             f"paper_cycle t = {result.stamps[row] - t0:.2f} s: {what}")
    figure.suptitle("markers_node in RViz, drawn with matplotlib (the same shapes and "
                    "colours; green OK, amber below the warning share, red at the alarm)",
                    fontsize=11, color="white")
    figure.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.out, dpi=90, facecolor=BACKGROUND)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
