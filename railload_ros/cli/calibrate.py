# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload calibrate``: fit the parameter file to the machine from its own motion.

Free-air recordings (no digging) of the calibration routine (docs/calibration.md),
each with its known test load, give the first moments, the excited inertias and the
drives' friction by least squares on the model's regressor with a prior toward the
nominal file; a weighbridge file (or the total mass) gives the undercarriage and the
platform.  Prints the table and writes a parameter file every node loads.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from railload_ros.cli.main import CommandError
from railload_ros.cli.options import add_namespace, add_params

EXAMPLES = """\
examples:
  railload calibrate --out /tmp/fitted.yaml bags/calibration/empty bags/calibration/loaded=450 \\
      --weighbridge bags/calibration/weighbridge.csv
  railload analyze bags/paper_cycle --params /tmp/fitted.yaml

A bag is BAG or BAG=KG (KG: the known test load in the bucket, default 0).
The weighbridge CSV has a header and one row per rest pose: stamp (a header stamp
of one of the bags, s) or swing,boom,stick,bucket (rad); q_a,q_b,q_c,q_d (N);
optionally load (kg)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``railload calibrate``."""
    parser.add_argument("bags", nargs="+", metavar="BAG[=KG]",
                        help="free-air recording, with its known test load [kg]")
    parser.add_argument("--out", required=True, metavar="FILE",
                        help="the fitted parameter file to write (must not exist)")
    add_params(parser, what="nominal parameter file")
    parser.add_argument("--weighbridge", default=None, metavar="CSV",
                        help="wheel loads at rest poses (undercarriage and platform)")
    parser.add_argument("--total-mass", type=float, default=None, metavar="KG",
                        help="the machine's weighed total mass, if no weighbridge file")
    parser.add_argument("--ground-height", type=float, default=0.0, metavar="M",
                        help="samples with the edge below this may touch the soil: dropped "
                        "(default: 0, the top of rail)")
    add_namespace(parser)


def _recording(text: str) -> tuple[str, float]:
    path, sep, load = text.rpartition("=")
    if not sep or not path:
        return text, 0.0
    try:
        return path, float(load)
    except ValueError:
        raise CommandError(f"'{text}': the test load after '=' must be a number of kg"
                           ) from None


def run(args: argparse.Namespace) -> int:
    """Calibrate, print the report, write the file."""
    from railload_ros.calibration.recordings import CalibrationError
    from railload_ros.calibration.run import calibrate, write
    from railload_ros.core.params import ParameterError
    from railload_ros.core.params import default_params_path, load_params

    out = Path(args.out)
    if out.exists():
        raise CommandError(f"'{out}' exists already; not overwriting it")
    nominal_path = args.params or default_params_path()
    params = load_params(nominal_path)
    try:
        result = calibrate(params, [_recording(text) for text in args.bags],
                           weighbridge=args.weighbridge, total_mass=args.total_mass,
                           ground_height=args.ground_height, namespace=args.namespace)
        write(result, nominal_path, out)
    except (CalibrationError, ParameterError) as error:
        raise CommandError(str(error)) from None
    print(result.report())
    print(f"railload calibrate: wrote {out}")
    return 0
