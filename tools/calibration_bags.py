# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Synthesize the bundled calibration recordings and their weighbridge file.

    PYTHONPATH=. python tools/calibration_bags.py --out bags/calibration \
        --truth config/excavator_17t_as_built.yaml

Writes, for the machine in FILE (the 'real' machine, simulated by the synthesizer's own
model with the effects of FILE's ``truth:`` block; default the nominal file), what
:func:`railload_ros.synth.calibration_recordings.write_calibration_recordings` makes:
``empty/`` and ``loaded/`` (the calibration routine of docs/calibration.md at 50 Hz,
without and with a known load of half a bucket, 450 kg; sensor topics only) and
``weighbridge.csv`` (the four wheel loads at the routine's rest poses, the contact forces
of the machine's own support, railload_ros/synth/truth/contacts.py).
"""

from __future__ import annotations

import argparse
import sys

from railload_ros.core.params import load_params
from railload_ros.synth.calibration_recordings import (RATE, RECORDINGS,  # noqa: F401
                                                       write_calibration_recordings)
from railload_ros.synth.model import SynthesisError
from railload_ros.synth.truth import load_effects, TruthEffects


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--truth", default=None, metavar="FILE")
    args = parser.parse_args(argv)
    params = load_params(args.truth)
    effects = load_effects(args.truth) if args.truth else TruthEffects()
    try:
        poses = write_calibration_recordings(args.out, params, effects)
    except SynthesisError as error:
        raise SystemExit(str(error)) from None
    print(f"wrote {args.out}: {', '.join(f for f, *_ in RECORDINGS)}, weighbridge.csv "
          f"({poses} rest poses)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
