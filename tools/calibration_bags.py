# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Synthesize the bundled calibration recordings and their weighbridge file.

    PYTHONPATH=. python tools/calibration_bags.py --out bags/calibration \
        --truth config/excavator_17t_as_built.yaml

Writes, for the machine in FILE (the 'real' machine, simulated by the synthesizer's own
model with the effects of FILE's ``truth:`` block; default the nominal file):
``empty/`` and ``loaded/`` (the calibration routine of docs/calibration.md at 50 Hz,
without and with a known load of half a bucket, 450 kg; sensor topics only) and
``weighbridge.csv`` (the four wheel loads at the routine's rest poses, read from the
synthesized truth: the contact forces of the machine's own support under its static
load, railload_ros/synth/truth/contacts.py, each wheel with the weighbridge's scatter
and rounded to 10 kg, as such a scale shows it).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from railload_ros.core.params import G, load_params
from railload_ros.synth import START_TIME, synthesize, write_bag
from railload_ros.synth.truth import load_effects, TruthEffects
from railload_ros.synth.truth.contacts import contact_forces

RATE = 50.0
#: (folder, scenario, test load [kg], seed); the second starts 60 s after the first
#: ends, so that a stamp names one bag.
RECORDINGS = (("empty", "calibration_empty", 0.0, 1), ("loaded", "calibration_half", 450.0, 2))
#: One wheel's scatter on the weighbridge [N] (0.3 % of a quarter of a 17 t machine).
WHEEL_SCATTER = 120.0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--truth", default=None, metavar="FILE")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=False)
    params = load_params(args.truth)
    effects = load_effects(args.truth) if args.truth else TruthEffects()
    rng = np.random.default_rng(11)
    rows = []
    for index, (folder, scenario, load, seed) in enumerate(RECORDINGS):
        run = synthesize(params, scenario=scenario, rate=RATE, seed=seed,
                         start=START_TIME + 120.0 * index, effects=effects)
        write_bag(run, out / folder, truth=False)
        for begin, end in run.spec.notes["rest_poses"]:
            middle = 0.5 * (begin + end)
            near = np.abs(run.truth.t - middle) <= 0.25 * (end - begin)
            force = run.truth.static_force[near].mean(axis=0)
            moment = run.truth.static_moment[near].mean(axis=0)
            wheels = contact_forces(params.wheelbase, params.gauge, force[None, :],
                                    moment[None, :], effects.support).q[0]
            if not np.isfinite(wheels).all():
                raise SystemExit(f"{scenario}: the machine tips at the rest pose "
                                 f"{begin:g}-{end:g} s; no weighbridge reading")
            wheels += rng.normal(0.0, WHEEL_SCATTER, 4)
            wheels = np.round(wheels / (10.0 * G)) * 10.0 * G
            stamp = run.start + middle
            rows.append(f"{stamp:.3f},{','.join(f'{q:.1f}' for q in wheels)},{load:g}")
    (out / "weighbridge.csv").write_text(
        "# wheel loads [N] at the calibration routine's rest poses (stamp: header stamp [s]"
        " of the bags)\nstamp,q_a,q_b,q_c,q_d,load\n" + "\n".join(rows) + "\n")
    print(f"wrote {out}: {', '.join(f for f, *_ in RECORDINGS)}, weighbridge.csv "
          f"({len(rows)} rest poses)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
