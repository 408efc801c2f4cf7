# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A machine that is not its file, for the calibration tests.

:func:`as_built` perturbs the nominal file the way an as-built machine differs from
its data sheet (masses 10-18 %, centres of mass 5-15 cm, inertias 25-30 %), so that
what the fit finds is checked against values it was not given.  :func:`free_air`
synthesizes a calibration recording of that machine straight into the fit's samples.
"""

from __future__ import annotations

from railload_ros.calibration.recordings import Samples, samples_from_arrays
from railload_ros.analysis.sensor_arrays import SensorArrays
from railload_ros.core.params import load_params, MachineParams, params_from_flat
from railload_ros.synth import synthesize

AS_BUILT = {
    "boom.mass": 1270 * 1.15, "boom.com": [2.47, 0.22], "boom.inertia": [156, 3575, 3705],
    "stick.mass": 430 * 0.88, "stick.com": [0.55, 0.14], "stick.inertia": [11.25, 127.5, 135],
    "bucket.mass": 540 * 1.18, "bucket.com": [0.65, 0.33],
    "bucket.inertia": [75, 112.5, 137.5],
    "boom_cylinder.mass": 205 * 1.1, "stick_cylinder.mass": 280 * 0.9,
    "bucket_cylinder.mass": 190 * 1.15,
    "platform.mass": 6765 * 0.92, "platform.com": [-0.72, 0.04, 0.55],
    "platform.inertia": [4200, 6600, 10000],
    "undercarriage.mass": 7040 * 1.06, "undercarriage.com": [0.1, -0.05, 0.75],
}


def as_built(**changes) -> MachineParams:
    """The perturbed machine (module docstring), with further ``changes``."""
    flat = dict(load_params().flat)
    flat.update(AS_BUILT)
    flat.update({key.replace("__", "."): value for key, value in changes.items()})
    return params_from_flat(flat)


def free_air(machine: MachineParams, nominal: MachineParams, scenario: str, *,
             seed: int = 1, rate: float = 50.0, noise: bool = True) -> Samples:
    """A calibration recording of ``machine`` as the fit sees it with ``nominal``."""
    run = synthesize(machine, scenario=scenario, rate=rate, seed=seed, noise=noise)
    load = run.task.payload
    return samples_from_arrays(SensorArrays(run.stamps, run.strokes, run.pressures),
                               nominal, name=scenario, test_load=load)
