# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The calibration routine synthesized on a truth machine: two bags and a weighbridge file.

What ``railload calibrate`` needs from a machine (docs/calibration.md), made by the
synthesizer for the machine of a parameter file and its truth effects (the 'real'
machine): ``empty/`` and ``loaded/`` (the calibration routine at 50 Hz, without and with
a known load of half a bucket, 450 kg; sensor topics only) and ``weighbridge.csv`` (the
four wheel loads at the routine's rest poses, read from the synthesized truth: the
contact forces of the machine's own support under its static load,
:mod:`railload_ros.synth.truth.contacts`, each wheel with the weighbridge's scatter and
rounded to 10 kg, as such a scale shows it).  tools/calibration_bags.py writes the
bundled ones (bags/calibration); ``railload accuracy`` writes them for the harsher
machine into a temporary folder and calibrates on them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from railload_ros.core.params import G, MachineParams
from railload_ros.synth.bag import write_bag
from railload_ros.synth.model import SynthesisError
from railload_ros.synth.synthesis import START_TIME, synthesize
from railload_ros.synth.truth.contacts import contact_forces
from railload_ros.synth.truth.effects import TruthEffects

RATE = 50.0
#: (folder, scenario, test load [kg], seed); the second starts 60 s after the first
#: ends, so that a stamp names one bag.
RECORDINGS = (("empty", "calibration_empty", 0.0, 1), ("loaded", "calibration_half", 450.0, 2))
#: One wheel's scatter on the weighbridge [N] (0.3 % of a quarter of a 17 t machine).
WHEEL_SCATTER = 120.0
#: The weighbridge file's name in the output folder.
WEIGHBRIDGE = "weighbridge.csv"


def write_calibration_recordings(out: str | Path, params: MachineParams,
                                 effects: TruthEffects = TruthEffects()) -> int:
    """Write the two recordings and the weighbridge file into the new folder ``out``.

    Returns:
        The number of rest poses in the weighbridge file.

    Raises:
        SynthesisError: the machine tips at a rest pose (no weighbridge reading).
        FileExistsError: ``out`` exists.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=False)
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
                raise SynthesisError(f"{scenario}: the machine tips at the rest pose "
                                     f"{begin:g}-{end:g} s; no weighbridge reading")
            wheels += rng.normal(0.0, WHEEL_SCATTER, 4)
            wheels = np.round(wheels / (10.0 * G)) * 10.0 * G
            stamp = run.start + middle
            rows.append(f"{stamp:.3f},{','.join(f'{q:.1f}' for q in wheels)},{load:g}")
    (out / WEIGHBRIDGE).write_text(
        "# wheel loads [N] at the calibration routine's rest poses (stamp: header stamp [s]"
        " of the bags)\nstamp,q_a,q_b,q_c,q_d,load\n" + "\n".join(rows) + "\n")
    return len(rows)
