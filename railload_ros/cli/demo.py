# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload demo``: what ``make demo`` shows.

1. The load model on a built-in example: the machine at its digging pose, at rest and
   with a digging force, and the four wheel loads it gives.
2. ``railload monitor bags/paper_cycle``: the whole suite replays the paper's cycle in
   one process with the live terminal view, to the end of the bag.
3. ``railload analyze`` and ``railload plot`` of the same bag: the summary and the
   paper's figures 6-9 in ``--out`` (default ``out/``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from railload_ros.cli.options import add_params
from railload_ros.core.chain import Chain
from railload_ros.core.names import WHEELS
from railload_ros.core.params import G, load_params
from railload_ros.core.wheel_split import wheel_loads
from railload_ros.core.math_namespace import SCALAR

EXAMPLES = """examples:
  railload demo                      # example, monitor replay, summary, figures in out/
  railload demo --out /tmp/figures --no-monitor
"""

#: Digging pose of the example: theta2..theta5 [rad] (cutting edge ~1.5 m below the rail).
EXAMPLE_POSE = (0.0, -0.17, -1.57, -0.7)
#: Digging resistance of the example in track_center [N]: outward and upward.
EXAMPLE_DIGGING_FORCE = (0.0, 15.0e3, 25.0e3)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``railload demo``."""
    parser.add_argument("--bag", default=None, help="recording to replay (default: the "
                        "bundled bags/paper_cycle)")
    parser.add_argument("--out", default="out", help="folder for the figures (default out/)")
    add_params(parser)
    parser.add_argument("--no-monitor", action="store_true", help="skip the live replay")


def example_wheel_loads(params) -> list[str]:
    """The model on the built-in example, as printable lines."""
    chain = Chain(params)
    zero = (0.0, 0.0, 0.0, 0.0)
    lines = [f"Model example: {params.total_mass:.0f} kg machine at its digging pose "
             f"(theta2..theta5 = {', '.join(f'{a:+.2f}' for a in EXAMPLE_POSE)} rad)"]
    for label, force in (("at rest, W = 0", (0.0, 0.0, 0.0)),
                         (f"digging, W = {tuple(round(w / 1e3, 1) for w in EXAMPLE_DIGGING_FORCE)}"
                          " kN", EXAMPLE_DIGGING_FORCE)):
        loads = chain.load_model.dynamics.evaluate(EXAMPLE_POSE, zero, zero, SCALAR,
                                                   digging_force=force)
        wheels = wheel_loads(params, loads.force, loads.moment, SCALAR)
        text = "  ".join(f"Q_{w} = {q / 1e3:6.1f} kN" for w, q in zip(WHEELS, wheels.q))
        lines.append(f"  {label:<32} {text}   sum = {sum(wheels.q) / 1e3:.1f} kN "
                     f"(weight {params.total_mass * G / 1e3:.1f} kN), margin "
                     f"{wheels.margin:+.3f} m")
    return lines


def run(args: argparse.Namespace) -> int:
    """Run the demo."""
    params = load_params(args.params)
    print("\n".join(example_wheel_loads(params)), flush=True)
    bag = Path(args.bag) if args.bag else _bundled_bag("paper_cycle")
    from railload_ros.cli.main import main as railload
    status = 0
    if not args.no_monitor:
        print(f"\nLive replay of {bag} through the whole suite (railload monitor):", flush=True)
        status = railload(["monitor", str(bag)] + (["--params", args.params] if args.params
                                                    else []))
        if status:
            return status
    print(f"\nAnalysis of {bag} (railload analyze):", flush=True)
    status = railload(["analyze", str(bag)] + (["--params", args.params] if args.params
                                               else []))
    if status:
        return status
    print(f"\nFigures (railload plot --out {args.out}):", flush=True)
    return railload(["plot", str(bag), "--out", args.out]
                    + (["--params", args.params] if args.params else []))


def _bundled_bag(name: str) -> Path:
    here = Path(__file__).resolve().parents[2] / "bags" / name
    if here.is_dir():
        return here
    try:
        from ament_index_python.packages import get_package_share_directory
        return Path(get_package_share_directory("railload_ros")) / "bags" / name
    except Exception:  # noqa: BLE001 - report the source-tree path
        print(f"railload demo: no bundled bag {name}", file=sys.stderr)
        return here
