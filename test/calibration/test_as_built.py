# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The calibration's "done when", on the as-built machine simulated by the synthesizer's
own model (config/excavator_17t_as_built.yaml with its truth: block), with sensor
noise: ``railload calibrate`` on the bundled calibration bags, then the paper's task."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from railload_ros.analysis import analyze_arrays, SensorArrays
from railload_ros.calibration.cycle_accuracy import cycle_accuracy
from railload_ros.cli.main import main
from railload_ros.core.chain import Chain
from railload_ros.core.params import load_params
from railload_ros.synth import PAPER, synthesize
from railload_ros.synth.truth import load_effects


REPO_ROOT = Path(__file__).resolve().parents[2]
AS_BUILT = REPO_ROOT / "config" / "excavator_17t_as_built.yaml"
BAGS = REPO_ROOT / "bags" / "calibration"
RATED = 900.0                        # [kg] a full bucket (0.6 m^3 of 1500 kg/m^3)


@pytest.fixture(scope="module")
def fitted(tmp_path_factory):
    out = tmp_path_factory.mktemp("calibrate") / "fitted.yaml"
    assert main(["calibrate", "--out", str(out), str(BAGS / "empty"),
                 f"{BAGS / 'loaded'}=450", "--weighbridge", str(BAGS / "weighbridge.csv")]) == 0
    return load_params(out)


@pytest.fixture(scope="module")
def machine():
    return load_params(AS_BUILT), load_effects(AS_BUILT)


@pytest.fixture(scope="module")
def paper_bag():
    """The paper's task on the as-built machine (bags/README.md)."""
    return REPO_ROOT / "bags" / "paper_cycle_as_built"


def test_the_calibrated_file_meets_the_accuracy_the_nominal_file_misses(fitted, paper_bag,
                                                                         machine):
    """railload analyze of the bundled as-built cycle with the fitted file."""
    nominal = cycle_accuracy(paper_bag, load_params())
    calibrated = cycle_accuracy(paper_bag, fitted)
    as_built_file = cycle_accuracy(paper_bag, machine[0])
    assert calibrated.w_rms_of_peak < 0.05 < nominal.w_rms_of_peak
    assert calibrated.worst_q < 0.02 < nominal.worst_q
    assert abs(calibrated.payload - RATED) <= 0.02 * RATED
    # Every lift-off of the truth is found, its start and end within 50 ms, and no
    # estimated interval is a false alarm or merges two true ones.
    offsets = np.abs(np.array(calibrated.alarm_offsets))
    assert offsets.size and np.all(offsets <= 0.05), calibrated.alarm_offsets
    assert calibrated.alarms.exact, calibrated.alarms
    assert as_built_file.alarm_offsets


@pytest.mark.parametrize("fill", [0.0, 0.5, 1.0])
def test_the_payload_per_cycle_is_within_2_percent_of_the_rated_load(fill, fitted, machine):
    params, effects = machine
    run = synthesize(params, scenario=dataclasses.replace(PAPER, fill_fraction=fill),
                     effects=effects, seed=3)
    analysis = analyze_arrays(SensorArrays(run.stamps, run.strokes, run.pressures), fitted)
    (payload,) = analysis.summary.cycle_payloads
    assert abs(payload - fill * RATED) <= 0.02 * RATED


@pytest.mark.parametrize("scenario,mass", [("calibration_empty", 0.0),
                                           ("calibration_half", 450.0),
                                           ("calibration_full", 900.0)])
def test_the_live_payload_after_a_second_at_rest_and_swinging(scenario, mass, fitted, machine):
    """The live rule (causal filter, as the nodes) within 5 % of the rated load."""
    params, effects = machine
    run = synthesize(params, scenario=scenario, effects=effects, seed=4)
    result = Chain(fitted).batch(run.stamps, run.strokes, run.pressures, causal=True)
    t = run.stamps - run.stamps[0]
    assert np.all(run.truth.payload_mass == mass)
    # The routine's swing out (28.5-34 s) a second after it starts, and two rest poses
    # a second after the arm stopped (34-36 s, 45-48 s).
    for low, high in ((29.5, 34.0), (35.0, 36.0), (46.0, 48.0)):
        chosen = (t >= low) & (t <= high)
        error = np.abs(result.payload[chosen] - mass)
        assert np.all(error <= 0.05 * RATED), (low, high, error.max())
