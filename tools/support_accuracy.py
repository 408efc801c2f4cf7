# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The wheel loads of the harsher machine with the least-norm split and with its support.

    PYTHONPATH=. python tools/support_accuracy.py [--scenarios paper,safe] [--seed 0]

Synthesizes the calibration routine and weighbridge file on the machine of
config/excavator_17t_as_built_harsher.yaml (synth/calibration_recordings.py), runs
``railload calibrate``'s fit on them, and compares two files: the calibrated one with
the support's parameters at the nominal file's (the least-norm split, "before") and the
calibrated one as written (the support identified from the weighbridge's warp,
"after").  For each task: each wheel's Q error against the truth's contacts, RMS and
worst, in % of the nominal wheel load, (a) of the split alone (the core's split of the
truth's own F_I, M_I) and (b) of the live chain (causal rates, what the nodes publish).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

from railload_ros.calibration.accuracy_table import evaluate, harsher_cases
from railload_ros.calibration.run import calibrate
from railload_ros.core.math_namespace import NUMPY
from railload_ros.core.params import load_params, params_from_flat
from railload_ros.core.wheel_split import wheel_loads
from railload_ros.synth.calibration_recordings import (RECORDINGS, WEIGHBRIDGE,
                                                       write_calibration_recordings)
from railload_ros.synth.synthesis import synthesize
from railload_ros.synth.truth.contacts import contact_forces

SUPPORT_KEYS = ("support.wheel_stiffness", "support.chassis_compliance",
                "support.oscillating_axle")


def _row(error: np.ndarray, scale: float) -> str:
    rms = np.sqrt(np.mean(error ** 2, axis=0)) / scale * 100.0
    worst = error.max(axis=0) / scale * 100.0
    return ", ".join(f"{v:.2f}" for v in rms) + " | " + ", ".join(f"{v:.2f}" for v in worst)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", default="paper,safe")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    nominal = load_params()
    cases = harsher_cases(None, tuple(args.scenarios.split(",")))
    with tempfile.TemporaryDirectory(prefix="railload_support_") as folder:
        out = Path(folder) / "calibration"
        write_calibration_recordings(out, cases[0].params, cases[0].effects)
        result = calibrate(nominal, [(str(out / name), load) for name, _, load, _ in RECORDINGS],
                           weighbridge=out / WEIGHBRIDGE)
    after = result.params(nominal)
    flat = dict(after.flat)
    flat.update({key: nominal.flat[key] for key in SUPPORT_KEYS})
    before = params_from_flat(flat)
    (w_0, w_xi, w_eta), (s_0, s_xi, s_eta) = result.support.warp
    print(f"identified: {', '.join(f'{k} = {after.flat[k]}' for k in SUPPORT_KEYS)}")
    print(f"warp w_0 {w_0:+.4f} +- {s_0:.4f}, w_xi {w_xi:+.4f} +- {s_xi:.4f}, "
          f"w_eta {w_eta:+.4f} +- {s_eta:.4f}")
    scale = nominal.nominal_wheel_load
    print(f"Q error in % of the nominal wheel load {scale / 1e3:.1f} kN: RMS A, B, C, D | "
          "worst A, B, C, D")
    for case in cases:
        run = synthesize(case.params, scenario=case.scenario, rate=100.0, seed=args.seed,
                         effects=case.effects)
        truth = contact_forces(case.params.wheelbase, case.params.gauge, run.truth.force,
                               run.truth.moment, case.effects.support).q
        standing = np.isfinite(truth).all(axis=1)
        for label, params in (("least-norm split", before), ("identified support", after)):
            split = np.stack(wheel_loads(params, tuple(run.truth.force.T),
                                         tuple(run.truth.moment.T), NUMPY).q, 1)
            error = np.abs(split - truth)[standing]
            print(f"{case.scenario}, {label}, split of the true load: {_row(error, scale)}")
        for label, params in (("least-norm split", before), ("identified support", after)):
            row = evaluate(case, params, seed=args.seed, causal=True)
            cells = (", ".join(f"{100 * v / scale:.2f}" for v in row.q_rms) + " | "
                     + ", ".join(f"{100 * v / scale:.2f}" for v in row.q_worst))
            alarms = [f"{i.start:.2f}-{i.end:.2f}" for i in row.lift_off]
            truth_alarms = [f"{i.start:.2f}-{i.end:.2f}" for i in row.truth_lift_off]
            print(f"{case.scenario}, {label}, live chain: {cells}; lift-off truth "
                  f"{', '.join(truth_alarms) or 'none'} s, estimate "
                  f"{', '.join(alarms) or 'none'} s; F_I, M_I RMS "
                  f"{100 * row.force[0] / row.force[2]:.2f}, "
                  f"{100 * row.moment[0] / row.moment[2]:.2f} % of peak")
    return 0


if __name__ == "__main__":
    sys.exit(main())
