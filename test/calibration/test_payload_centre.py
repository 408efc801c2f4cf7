# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Round trips through the fit on synthesized routines: the test load's centre and the
swing drive's efficiency by the direction of the power flow come back."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.analysis.sensor_arrays import SensorArrays
from railload_ros.calibration.fit import fit
from railload_ros.calibration.output import fitted_values
from railload_ros.calibration.recordings import Samples, samples_from_arrays
from railload_ros.core.params import load_params
from railload_ros.synth import synthesize
from railload_ros.synth.truth.effects import LoadBody, TruthEffects

from support.machines import as_built

CENTRE = (0.60, 0.25)


def _routine(machine, nominal, effects):
    parts = []
    for scenario, seed in (("calibration_empty", 1), ("calibration_half", 2)):
        run = synthesize(machine, scenario=scenario, rate=50.0, seed=seed, effects=effects)
        parts.append(samples_from_arrays(SensorArrays(run.stamps, run.strokes, run.pressures),
                                         nominal, name=scenario, test_load=run.task.payload))
    return Samples.join(parts)


@pytest.fixture(scope="module")
def fitted():
    nominal = load_params()
    effects = TruthEffects(load_body=True, load=LoadBody(com=CENTRE, gyration=(0.3, 0.3, 0.35)),
                           swing_power_flow=True)
    result = fit(nominal, _routine(as_built(), nominal, effects))
    return nominal, result, fitted_values(nominal, result, None)


def test_the_test_loads_centre_comes_back(fitted):
    _, result, values = fitted
    for name, truth in zip(("bucket.payload_u", "bucket.payload_w"), CENTRE):
        index = result.names.index(name)
        assert result.excited[index], name
        # 2 cm: the routine's noise and the heap's rotational inertia the fit leaves out.
        assert abs(result.fitted[index] - truth) < 0.02, (name, result.fitted[index])
    assert np.allclose(values.values["bucket.payload_com"], CENTRE, atol=0.02)


def test_the_braking_efficiency_comes_back(fitted):
    """The truth's drive: eta = 0.90 both ways, losses taken from the power that flows
    (braking eta_b = 0.90); the file's one factor both ways is eta_b = 1 / 0.90."""
    nominal, result, values = fitted
    assert nominal.swing_braking_efficiency == pytest.approx(1.0 / 0.9)
    for name in ("swing.motoring_gain", "swing.braking_gain"):
        assert result.excited[result.names.index(name)], name
    assert abs(values.values["swing.efficiency"] - 0.90) < 0.04 * 0.90
    # The gains take what the swing friction, fitted before them, left: here the friction
    # took most of the braking loss (docs/calibration.md: measured 1.085 for 0.90).  What
    # holds: the braking efficiency moves from the file's toward the truth, not past it.
    braking = values.values["swing.braking_efficiency"]
    assert 0.90 < braking < nominal.swing_braking_efficiency - 0.01
