# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The wheel loads on canted and graded track: the parameters left at 0 against the IMU.

    PYTHONPATH=. python tools/tilt_accuracy.py [--scenario paper] [--seed 0] [--harsher]

For each site (cant 0-6 deg, gradient 0-3 %), the machine synthesized standing there
(synth/imu.py ``at_site``: the truth's gravity tilted) with its undercarriage IMU
(``undercarriage_imu``, on the truth's own chassis motion, with the IMU's bias, noise
and mounting error), then the live chain (causal rates, what the nodes publish) with
the monitor's file (``support.cant`` = ``support.gradient`` = 0) three ways: the
parameters left at 0; the IMU (core.track_tilt, live, sample by sample); the true
cant and gradient as parameters (the reference).  Each wheel's Q error against the
truth's contacts, RMS and worst over the four wheels, in % of the nominal wheel load.
``--harsher``: the harsher machine with every effect, the monitor's file calibrated on
its own routine (as tools/support_accuracy.py), in place of the nominal machine.
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from railload_ros.calibration.accuracy_table import harsher_cases, synthesized_calibration
from railload_ros.core.chain import Chain
from railload_ros.core.params import load_params, params_from_flat
from railload_ros.core.track_tilt import tilt_series, TiltSettings
from railload_ros.synth.imu import at_site, undercarriage_imu
from railload_ros.synth.synthesis import synthesize
from railload_ros.synth.truth import TruthEffects

#: (cant [deg], gradient [%]) of the sites.
SITES = ((0.0, 0.0), (2.0, 1.0), (4.0, 0.0), (6.0, 0.0), (0.0, 3.0), (6.0, 3.0),
         (-6.0, -3.0))


def _errors(result, truth_q, known):
    error = np.abs(result.q - truth_q)[known]
    return float(np.sqrt(np.mean(error ** 2))), float(error.max())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="paper")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--harsher", action="store_true")
    args = parser.parse_args(argv)
    nominal = load_params()
    if args.harsher:   # the harsher machine and the file calibrate fits to its routine
        case = harsher_cases(scenarios=("paper",))[0]
        machine, effects = case.params, case.effects
        monitor = synthesized_calibration(case, nominal)
    else:
        machine, effects, monitor = nominal, TruthEffects(), nominal
    flat = dict(monitor.flat)
    flat["imu.input"] = "undercarriage"
    monitor = params_from_flat(flat)
    scale = nominal.nominal_wheel_load
    print(f"{args.scenario} task, {'harsher, calibrated' if args.harsher else 'nominal'}; "
          f"Q error RMS / worst over the wheels, % of {scale / 1e3:.1f} kN")
    print("| cant [deg] | gradient [%] | parameters at 0 | IMU | true parameters | "
          "IMU's cant, gradient (end) |")
    print("|---|---|---|---|---|---|")
    for cant_deg, grade in SITES:
        cant, gradient = math.radians(cant_deg), grade / 100.0
        site = at_site(machine, cant, gradient)
        run = synthesize(site, scenario=args.scenario, rate=100.0, seed=args.seed,
                         effects=effects)
        imu = undercarriage_imu(run.truth.t, run.start, site, run.contacts.deflection,
                                seed=args.seed + 7)
        gravity, _ = tilt_series(TiltSettings.from_params(monitor), imu.stamps, imu.accel,
                                 imu.rate, run.stamps)
        gravity = np.asarray(gravity)
        truth_q = run.contacts.q
        chain = Chain(monitor)
        level = chain.batch(run.stamps, run.strokes, run.pressures, causal=True)
        measured = chain.batch(run.stamps, run.strokes, run.pressures, causal=True,
                               gravity=gravity)
        exact = Chain(at_site(monitor, cant, gradient)).batch(
            run.stamps, run.strokes, run.pressures, causal=True)
        standing = np.isfinite(truth_q).all(axis=1)
        # One set of samples for all three: where each is known and the truth stands.
        known = standing
        for result in (level, measured, exact):
            known = known & result.valid & result.primed & np.isfinite(result.q).all(axis=1)
        cells = []
        for result in (level, measured, exact):
            rms, worst = _errors(result, truth_q, known)
            cells.append(f"{100 * rms / scale:.2f} / {100 * worst / scale:.2f}")
        from railload_ros.core.track_tilt import tilt_of
        last = -gravity[np.isfinite(gravity).all(axis=1)][-1]
        seen = tilt_of(tuple(last))
        print(f"| {cant_deg:g} | {grade:g} | " + " | ".join(cells)
              + f" | {math.degrees(seen[0]):.2f} deg, {100 * seen[1]:.2f} % |")
        print(f"  (samples compared {int(known.sum())} of {len(known)}; unknown with the "
              f"IMU {int((~np.isfinite(gravity).all(axis=1)).sum())}; chassis tilt on its "
              f"springs up to {np.degrees(np.abs(imu.chassis_tilt).max()):.3f} deg)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
