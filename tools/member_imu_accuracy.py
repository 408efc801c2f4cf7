# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The wheel loads and the live rates with member IMUs instead of stroke sensors.

    PYTHONPATH=. python tools/member_imu_accuracy.py [--scenario paper] [--seed 0]
        [--harsher]

The machine synthesized (paper task, 100 Hz) with its member IMUs (synth/member_imu.py:
frames of the truth's own tree; bias, noise, a mounting error of 1 deg / -0.6 deg /
1.5 deg in the plane, 0.3 deg out of it) and its swing encoder.  The mounting angles and
gyro biases are fitted (calibration/member_imu_mounting.py) on the calibration routine
recorded with strokes and IMUs (``calibration_empty``, another seed).  Then the live
chain (causal rates, what the nodes publish) with the monitor's file on the same
pressures two ways: the strokes (the reference path), and theta3..theta5 from the member
IMUs (core.member_angles, live, sample by sample) turned into strokes
(``MemberAngles.strokes_at``) with the swing encoder's theta2.  Each wheel's Q error
against the truth's contacts, RMS and worst over the four wheels, in % of the nominal
wheel load; the joint angles' error; the live rates' error against the truth's rates:
the strokes' causal fit (core.rates) and the IMUs' gyros.  ``--harsher``: the harsher
machine with every effect, the monitor's file calibrated on its own routine (as
tools/tilt_accuracy.py).
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from railload_ros.calibration.accuracy_table import harsher_cases, synthesized_calibration
from railload_ros.calibration.member_imu_mounting import describe, fit_mounting
from railload_ros.core.chain import Chain
from railload_ros.core.member_angles import MemberAngles, member_angle_series
from railload_ros.core.params import load_params, params_from_flat
from railload_ros.synth.member_imu import member_imus
from railload_ros.synth.synthesis import synthesize
from railload_ros.synth.truth import TruthEffects


def _readings(recording):
    return [(recording.stamps, recording.accel[i], recording.rate[i]) for i in range(3)]


def _q_errors(result, truth_q, known):
    error = np.abs(result.q - truth_q)[known]
    return float(np.sqrt(np.mean(error ** 2))), float(error.max())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="paper")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--harsher", action="store_true")
    args = parser.parse_args(argv)
    began = time.monotonic()
    nominal = load_params()
    if args.harsher:   # the harsher machine and the file calibrate fits to its routine
        case = harsher_cases(scenarios=("paper",))[0]
        machine, effects = case.params, case.effects
        monitor = synthesized_calibration(case, nominal)
    else:
        machine, effects, monitor = nominal, TruthEffects(), nominal
    flat = dict(monitor.flat)
    flat["member_imu.input"] = "members"
    monitor = params_from_flat(flat)
    routine = synthesize(machine, scenario="calibration_empty", rate=100.0,
                         seed=args.seed + 1, effects=effects)
    fit = fit_mounting(monitor, routine.stamps, routine.strokes,
                       _readings(member_imus(routine, seed=args.seed + 12)))
    print(describe(fit))
    fitted = fit.params(monitor)
    run = synthesize(machine, scenario=args.scenario, rate=100.0, seed=args.seed,
                     effects=effects)
    readings = _readings(member_imus(run, seed=args.seed + 11))
    swing = run.strokes[:, 0]
    estimator = MemberAngles(fitted)
    rows = {}
    for name, params in (("uncalibrated", monitor), ("calibrated", fitted)):
        theta, rates, reasons = member_angle_series(params, readings, run.stamps, swing)
        theta, rates = np.asarray(theta), np.asarray(rates)
        known = np.array([not r for r in reasons])
        strokes = np.full_like(run.strokes, np.nan)
        for k in np.flatnonzero(known):
            strokes[k] = estimator.strokes_at(float(swing[k]), tuple(theta[k]))
        rows[name] = (theta, rates, known, strokes)
    chain = Chain(fitted)
    reference = chain.batch(run.stamps, run.strokes, run.pressures, causal=True)
    truth_q = run.contacts.q
    scale = nominal.nominal_wheel_load
    print(f"{args.scenario} task, {'harsher, calibrated' if args.harsher else 'nominal'}, "
          f"seed {args.seed}; Q error RMS / worst over the wheels, % of "
          f"{scale / 1e3:.1f} kN")
    print("| path | Q RMS / worst [%] | theta3, theta4, theta5 RMS error [mrad] | "
          "rates RMS error [rad/s] | samples compared |")
    print("|---|---|---|---|---|")
    results = {"strokes": (reference, None)}
    for name, (theta, rates, known, strokes) in rows.items():
        results[name] = (chain.batch(run.stamps, strokes, run.pressures, causal=True),
                         (theta, rates, known))
    standing = np.isfinite(truth_q).all(axis=1)
    known = standing.copy()
    for result, _ in results.values():
        known &= result.valid & result.primed & np.isfinite(result.q).all(axis=1)
    for name, (result, member) in results.items():
        rms, worst = _q_errors(result, truth_q, known)
        if member is None:
            angle_error = result.theta[known, 1:] - run.truth.theta[known, 1:]
            rate_error = result.rate[known, 1:] - run.truth.rate[known, 1:]
        else:
            theta, rates, _ = member
            angle_error = theta[known] - run.truth.theta[known, 1:]
            rate_error = rates[known] - run.truth.rate[known, 1:]
        angles = ", ".join(f"{1e3 * v:.1f}" for v in np.sqrt(np.mean(angle_error ** 2,
                                                                      axis=0)))
        speeds = ", ".join(f"{v:.4f}" for v in np.sqrt(np.mean(rate_error ** 2, axis=0)))
        label = "strokes" if member is None else f"member IMUs, {name}"
        print(f"| {label} | {100 * rms / scale:.2f} / {100 * worst / scale:.2f} | "
              f"{angles} | {speeds} | {int(known.sum())} of {len(known)} |")
    print(f"({time.monotonic() - began:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
