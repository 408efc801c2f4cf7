# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Draw docs/frames.png: the frames and sign conventions of railload_ros.

Left: the track seen from above, to scale from the parameter file (rails, wheels A-D
at their contact points, the track_center frame, the swing axis, the manipulator
direction at theta2 = 0 and the positive sense of theta2).  Right: the manipulator
plane seen from the side at a digging pose, drawn with the core's Geometry (boom,
stick, bucket, cylinders and bucket linkage; theta3..theta5 marked).

    PYTHONPATH=. python tools/frames_figure.py [--params FILE] [--out docs/frames.png]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Arc, Circle, FancyArrowPatch, Rectangle  # noqa: E402

from railload_ros.core.kinematics import Geometry  # noqa: E402
from railload_ros.core.params import load_params, MachineParams  # noqa: E402
from railload_ros.core.math_namespace import SCALAR  # noqa: E402

REPO_ROOT = Path(__file__).resolve().parent.parent
#: The digging pose of the side view [rad]: boom a little down, stick and bucket in.
POSE = (-0.15, -1.0, -1.2)
#: theta2 drawn to show the positive sense [rad].
SWING_EXAMPLE = math.radians(30.0)

RED, GREEN, BLUE = "#d62728", "#2ca02c", "#1f77b4"
STEEL, RAIL, YELLOW, DARK = "#8c8c8c", "#505050", "#f2b705", "#333333"
LABEL_BOX = dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor="none", alpha=0.85)


def arrow(ax, start, end, color, width=2.0, style="-|>", scale=18, **kw) -> None:
    ax.add_patch(FancyArrowPatch(start, end, arrowstyle=style, mutation_scale=scale,
                                 color=color, linewidth=width, shrinkA=0, shrinkB=0, **kw))


def out_of_page(ax, centre, radius, color) -> None:
    """The symbol of an axis pointing at the reader (a circled dot)."""
    ax.add_patch(Circle(centre, radius, fill=False, edgecolor=color, linewidth=1.8,
                        zorder=6))
    ax.add_patch(Circle(centre, radius * 0.28, color=color, zorder=6))


def top_view(ax, params: MachineParams) -> None:
    L, H = params.wheelbase, params.gauge
    half_l, half_h = L / 2.0, H / 2.0
    x_end = half_l + 1.3
    # Ballast, sleepers and rails.
    band = half_h + 0.35
    ax.add_patch(Rectangle((-x_end, -band), 2 * x_end, 2 * band, color="#f1ece2", zorder=0))
    x = -x_end + 0.3
    while x < x_end:
        ax.add_patch(Rectangle((x - 0.11, -band + 0.05), 0.22, 2 * band - 0.1,
                               color="#e0d3b8", zorder=0))
        x += 0.6
    for y in (half_h, -half_h):
        ax.add_patch(Rectangle((-x_end, y - 0.04), 2 * x_end, 0.08, color=RAIL, zorder=1))
    ax.text(x_end - 0.05, half_h + 0.08, "left rail (A-C)", ha="right", va="bottom",
            fontsize=9, color=RAIL, bbox=LABEL_BOX)
    ax.text(x_end - 0.05, -half_h - 0.08, "right rail (B-D)", ha="right", va="top",
            fontsize=9, color=RAIL, bbox=LABEL_BOX)

    # Wheels at their contact points.
    wheels = {"A": (-half_l, half_h, "rear left"), "B": (-half_l, -half_h, "rear right"),
              "C": (half_l, half_h, "front left"), "D": (half_l, -half_h, "front right")}
    for name, (wx, wy, where) in wheels.items():
        ax.add_patch(Rectangle((wx - 0.23, wy - 0.065), 0.46, 0.13, color="black", zorder=3))
        ax.plot(wx, wy, "o", color="white", markersize=3, zorder=4)
        sign = 1 if wy > 0 else -1
        ax.text(wx, wy + sign * 0.42, f"{name}: wheel_{name.lower()}", ha="center",
                va="bottom" if sign > 0 else "top", fontsize=10.5, fontweight="bold")
        ax.text(wx, wy + sign * 0.72, f"{where}  ({'-' if wx < 0 else '+'}L/2, "
                f"{'+' if wy > 0 else '-'}H/2, 0)", ha="center",
                va="bottom" if sign > 0 else "top", fontsize=9, color=DARK)

    # Dimensions L and H.
    y_dim = -half_h - 1.3
    arrow(ax, (-half_l, y_dim), (half_l, y_dim), DARK, width=1.0, style="<|-|>", scale=10)
    for wx in (-half_l, half_l):
        ax.plot([wx, wx], [-half_h - 0.1, y_dim - 0.1], color=DARK, linewidth=0.6, ls=":")
    ax.text(0.0, y_dim - 0.1, f"wheelbase L = {L:.3f} m", ha="center", va="top", fontsize=10)
    x_dim = half_l + 0.75
    arrow(ax, (x_dim, -half_h), (x_dim, half_h), DARK, width=1.0, style="<|-|>", scale=10)
    ax.text(x_dim + 0.1, 0.0, f"gauge\nH = {H:.3f} m", ha="left", va="center", fontsize=10)

    # The slewing ring and the swing axis P_s.
    sx, sy, sz = params.swing_axis
    ax.add_patch(Circle((sx, sy), 0.8, fill=False, edgecolor=STEEL, linestyle="--",
                        linewidth=1.2, zorder=2))
    ax.annotate(f"swing axis P_s ({sz:.2f} m above O)\nand the slewing ring",
                (sx - 0.8 * math.cos(0.6), sy - 0.8 * math.sin(0.6)), (-3.45, -0.3),
                fontsize=9, color="#555555", ha="left", va="center", bbox=LABEL_BOX,
                arrowprops=dict(arrowstyle="-", color=STEEL, linewidth=0.8))

    # Manipulator direction d at theta2 = 0, and at theta2 = +30 deg.
    reach = H / 2.0 + 1.9
    psi0 = params.zero_yaw
    tip0 = (sx + reach * math.cos(psi0), sy + reach * math.sin(psi0))
    arrow(ax, (sx, sy), tip0, YELLOW, width=4.0, scale=24, zorder=5)
    ax.text(tip0[0] + 0.12, tip0[1] - 0.05,
            "d at \u03b8\u2082 = 0\n(yaw = swing.zero_yaw\n= +90\u00b0): digging side,\n"
            "over rail A-C", ha="left", va="top", fontsize=9.5, color="#8a6a00")
    psi1 = psi0 + SWING_EXAMPLE
    tip1 = (sx + reach * math.cos(psi1), sy + reach * math.sin(psi1))
    arrow(ax, (sx, sy), tip1, YELLOW, width=1.6, scale=14, linestyle="--", alpha=0.9,
          zorder=5)
    angle_mark(ax, (sx, sy), psi0, SWING_EXAMPLE, reach * 0.72, "", "#8a6a00")
    ax.text(tip1[0] - 0.1, tip1[1] + 0.05,
            "+\u03b8\u2082 (counter-clockwise\nabout +z): towards\nthe rear, A",
            ha="right", va="bottom", fontsize=9.5, color="#8a6a00")

    # track_center frame at O.
    arrow(ax, (0, 0), (1.3, 0), RED, width=2.4, zorder=7)
    arrow(ax, (0, 0), (0, 1.0), GREEN, width=2.4, zorder=7)
    ax.text(1.36, 0.0, "x (to the front axle)", color=RED, fontsize=10, va="center",
            fontweight="bold", bbox=LABEL_BOX)
    ax.text(-0.1, 0.9, "y (left)", color=GREEN, fontsize=10, ha="right", fontweight="bold",
            bbox=LABEL_BOX)
    out_of_page(ax, (0, 0), 0.13, BLUE)
    ax.text(-0.2, 0.12, "z (up, out of\nthe page)", color=BLUE, fontsize=9.5, ha="right",
            va="bottom", bbox=LABEL_BOX)
    ax.text(0.25, -0.12, "track_center (O)", fontsize=10.5, fontweight="bold", va="top",
            bbox=LABEL_BOX)

    ax.text(-x_end, y_dim, "\u2190 rear", fontsize=10, color=DARK, va="center")
    ax.text(x_end, y_dim, "front \u2192", fontsize=10, color=DARK, va="center", ha="right")
    ax.set_xlim(-x_end - 0.1, x_end + 1.3)
    ax.set_ylim(y_dim - 0.45, half_h + reach + 0.45)
    ax.set_aspect("equal")
    ax.set_title("Track from above (to scale): track_center and the wheel frames",
                 fontsize=12)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, linewidth=0.3, alpha=0.5)


def angle_mark(ax, centre, start, sweep, radius, label, color, label_radius=None,
               label_angle=None) -> None:
    """An arc from direction ``start`` through ``sweep`` [rad] with an arrowhead."""
    lo, hi = sorted((start, start + sweep))
    ax.add_patch(Arc(centre, 2 * radius, 2 * radius, theta1=math.degrees(lo),
                     theta2=math.degrees(hi), color=color, linewidth=1.6, zorder=8))
    end = start + sweep
    tip = (centre[0] + radius * math.cos(end), centre[1] + radius * math.sin(end))
    back = end - math.copysign(0.12, sweep)
    tail = (centre[0] + radius * math.cos(back), centre[1] + radius * math.sin(back))
    arrow(ax, tail, tip, color, width=1.4, scale=12, zorder=8)
    if not label:
        return
    middle = start + 0.5 * sweep if label_angle is None else label_angle
    r = label_radius or radius + 0.25
    ax.text(centre[0] + r * math.cos(middle), centre[1] + r * math.sin(middle), label,
            color=color, fontsize=11, ha="center", va="center", fontweight="bold", zorder=9,
            bbox=LABEL_BOX)


def _signed(symbol: str, angle: float) -> str:
    return f"{symbol} {'>' if angle > 0 else '<'} 0"


def side_view(ax, params: MachineParams) -> None:
    geometry = Geometry(params)
    theta3, theta4, theta5 = POSE
    e3 = complex(math.cos(theta3), math.sin(theta3))
    e4 = e3 * complex(math.cos(theta4), math.sin(theta4))
    e5 = e4 * complex(math.cos(theta5), math.sin(theta5))
    o3 = geometry.O3
    o4 = o3 + geometry.s3 * e3
    o5 = o4 + geometry.s4 * e4
    edge = geometry.edge_position(theta3, theta4, theta5, SCALAR)
    assert abs(edge - (o5 + geometry.s5 * e5)) < 1e-12
    rail_h = -params.swing_axis[2]
    assert edge.imag < rail_h, "the digging pose should reach below the rail"

    # Ground, rails (cross-sections at rho = +-H/2 at theta2 = 0), undercarriage, platform.
    ax.axhline(rail_h, color=RAIL, linewidth=1.0)
    ax.fill_between([-3.0, 8.0], rail_h - 0.15, rail_h - 5.0, color="#efe6d6", zorder=0)
    ax.text(-2.9, rail_h + 0.05, "top of rail (z = 0)", fontsize=9, color=RAIL, va="bottom")
    for rho, name in ((params.gauge / 2, "A-C"), (-params.gauge / 2, "B-D")):
        ax.add_patch(Rectangle((rho - 0.04, rail_h - 0.15), 0.08, 0.15, color=RAIL, zorder=2))
        ax.text(rho, rail_h - 0.2, f"rail\n{name}", fontsize=8, ha="center", va="top",
                color=RAIL)
    ax.add_patch(Rectangle((-1.4, rail_h + 0.46), 2.8, params.swing_axis[2] - 0.5,
                           color="#7f7f7f", alpha=0.6, zorder=1))
    rho_c, _, h_c = params.platform_com
    ax.add_patch(Rectangle((rho_c - 1.6, h_c - 0.63), 3.2, 1.26, color=YELLOW, alpha=0.45,
                           zorder=1))
    ax.text(rho_c - 1.5, h_c - 0.5, "platform", fontsize=9, color="#8a6a00")
    ax.plot([0, 0], [rail_h, 2.3], color=STEEL, linestyle="-.", linewidth=1.0)
    ax.text(0.05, 2.25, "swing axis", fontsize=9, color=STEEL, va="top")
    ax.plot(0, 0, "o", color=STEEL, markersize=5)
    ax.text(0.08, -0.2, "P_s", fontsize=9, color=STEEL)

    # Cylinders and the bucket linkage (thin), then the members.
    c3, c4, c5 = params.boom_cylinder, params.stick_cylinder, params.bucket_cylinder
    k_local, f_local = geometry.linkage_from_angle(theta5, SCALAR)
    k_point, f_point = o4 + k_local * e4, o4 + f_local * e4
    e_point = o4 + geometry.E * e4
    lines = [(c3.base_pin, o3 + c3.rod_pin * e3, 5.0), (o3 + c4.base_pin * e3,
                                                        o4 + c4.rod_pin * e4, 5.0),
             (o4 + c5.base_pin * e4, k_point, 4.0), (e_point, k_point, 2.0),
             (k_point, f_point, 2.0)]
    for a, b, width in lines:
        ax.plot([a.real, b.real], [a.imag, b.imag], color=STEEL, linewidth=width,
                solid_capstyle="round", zorder=3)
    members = [(o3, o4, 9.0, "boom", 1), (o4, o5, 7.0, "stick", -1),
               (o5, edge, 6.0, "bucket", -1)]
    for a, b, width, name, side in members:
        ax.plot([a.real, b.real], [a.imag, b.imag], color="#c98f00", linewidth=width,
                solid_capstyle="round", zorder=4)
        middle = 0.5 * (a + b)
        normal = 1j * (b - a) / abs(b - a)
        label = middle + side * 0.4 * normal
        ax.text(label.real, label.imag, name, fontsize=10, ha="center", va="center",
                fontweight="bold", color="#6b4f00", zorder=9, bbox=LABEL_BOX)
    for point, name in ((o3, "O3"), (o4, "O4"), (o5, "O5")):
        ax.plot(point.real, point.imag, "o", color="white", markeredgecolor="black",
                markersize=7, zorder=6)
        ax.text(point.real - 0.15, point.imag + 0.18, name, fontsize=10, ha="right",
                zorder=9)
    ax.plot(edge.real, edge.imag, "v", color=RED, markersize=9, zorder=7)
    ax.text(edge.real - 0.25, edge.imag,
            f"cutting edge r_w: {edge.real:.2f} m out,\n{edge.imag - rail_h:+.2f} m from the "
            "top of rail", fontsize=9, color=RED, ha="right", va="center", bbox=LABEL_BOX)

    # Joint angles: each from the previous member's line (dashed) to the member.
    phi3, phi4 = theta3, theta3 + theta4
    for centre, direction in ((o3, 0.0), (o4, phi3), (o5, phi4)):
        far = centre + 1.1 * complex(math.cos(direction), math.sin(direction))
        ax.plot([centre.real, far.real], [centre.imag, far.imag], color=DARK,
                linestyle="--", linewidth=1.0, zorder=5)
    angle_mark(ax, (o3.real, o3.imag), 0.0, theta3, 1.4, _signed("\u03b8\u2083", theta3),
               BLUE, 1.75, label_angle=0.5 * theta3 + 0.12)
    angle_mark(ax, (o4.real, o4.imag), phi3, theta4, 0.6, _signed("\u03b8\u2084", theta4),
               BLUE, 1.0)
    angle_mark(ax, (o5.real, o5.imag), phi4, theta5, 0.55, _signed("\u03b8\u2085", theta5),
               BLUE, 0.95)

    # Plane axes: d outward, z up, n = d x z at the reader.
    base = complex(-2.6, 2.1)
    arrow(ax, (base.real, base.imag), (base.real + 0.8, base.imag), DARK, width=2.0)
    arrow(ax, (base.real, base.imag), (base.real, base.imag + 0.8), BLUE, width=2.0)
    ax.text(base.real + 0.85, base.imag, "d (out)", fontsize=9.5, va="center")
    ax.text(base.real, base.imag + 0.85, "z", fontsize=9.5, ha="center", color=BLUE)
    out_of_page(ax, (base.real, base.imag), 0.1, DARK)
    ax.text(base.real + 1.55, base.imag + 0.85,
            "n = d \u00d7 z points at the reader:\na positive \u03b8\u2083, \u03b8\u2084, "
            "\u03b8\u2085 turns its member\ncounter-clockwise here (outer end up)",
            fontsize=9, va="top")

    ax.set_xlim(-3.0, 8.0)
    ax.set_ylim(min(rail_h - 1.6, edge.imag - 0.5), 3.2)
    ax.set_aspect("equal")
    ax.set_title(f"Manipulator plane, seen from the front (+x) at \u03b8\u2082 = 0: "
                 f"\u03b8\u2083 = {math.degrees(theta3):.0f}\u00b0, "
                 f"\u03b8\u2084 = {math.degrees(theta4):.0f}\u00b0, "
                 f"\u03b8\u2085 = {math.degrees(theta5):.0f}\u00b0", fontsize=12)
    ax.set_xlabel("\u03c1 along d from the swing axis [m]   (at \u03b8\u2082 = 0, d = +y)")
    ax.set_ylabel("h above P_s [m]")
    ax.grid(True, linewidth=0.3, alpha=0.5)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", help="parameter file (default: the bundled 17 t machine)")
    parser.add_argument("--out", default=str(REPO_ROOT / "docs" / "frames.png"))
    args = parser.parse_args(argv)
    params = load_params(args.params)
    figure, (left, right) = plt.subplots(1, 2, figsize=(17, 7.2),
                                         gridspec_kw={"width_ratios": [1.0, 1.05]})
    top_view(left, params)
    side_view(right, params)
    figure.suptitle("railload_ros frames and signs (docs/interfaces.md)", fontsize=14,
                    fontweight="bold")
    figure.tight_layout()
    figure.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
