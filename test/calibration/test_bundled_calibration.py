# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""bags/calibration is what tools/calibration_bags.py makes on the as-built machine."""

from __future__ import annotations

import csv
import dataclasses
import sys
from pathlib import Path

from railload_ros.core.names import PRESSURE_LINES, pressure_topic
from railload_ros.core.params import G, load_params
from railload_ros.synth import SENSORS, START_TIME, synthesize
from railload_ros.synth.truth import load_effects

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "tools"))
import calibration_bags  # noqa: E402
from support.same_bag import bag_differences, decode_bag  # noqa: E402

BAGS = REPO_ROOT / "bags" / "calibration"
AS_BUILT = REPO_ROOT / "config" / "excavator_17t_as_built.yaml"


def _underlying(index: int):
    """The remade recording's readings before quantisation (as test_bundled_bags)."""
    _, scenario, _, seed = calibration_bags.RECORDINGS[index]
    fine = dataclasses.replace(SENSORS, stroke_step=1e-12, swing_step=1e-12,
                               pressure_step=1e-6)
    run = synthesize(load_params(AS_BUILT), scenario=scenario, rate=calibration_bags.RATE,
                     seed=seed, start=START_TIME + 120.0 * index, sensors=fine,
                     effects=load_effects(AS_BUILT))
    return {("/strokes", "position"): run.strokes,
            **{("/" + pressure_topic(line), "fluid_pressure"): run.pressures[:, [column]]
               for column, line in enumerate(PRESSURE_LINES)}}


def test_the_bundled_calibration_was_made_by_the_documented_command(tmp_path):
    assert "tools/calibration_bags.py --out bags/calibration" in (
        REPO_ROOT / "bags" / "README.md").read_text()
    out = tmp_path / "calibration"
    assert calibration_bags.main(["--out", str(out), "--truth", str(AS_BUILT)]) == 0
    for index, (folder, *_) in enumerate(calibration_bags.RECORDINGS):
        differences = bag_differences(decode_bag(out / folder), decode_bag(BAGS / folder),
                                      lambda index=index: _underlying(index))
        assert not differences, "\n".join(differences[:20])
    size = sum(f.stat().st_size for f in BAGS.rglob("*") if f.is_file())
    assert size < 5e6

    def rows(path):
        with path.open() as handle:
            return list(csv.DictReader(line for line in handle if not line.startswith("#")))

    remade, bundled = rows(out / "weighbridge.csv"), rows(BAGS / "weighbridge.csv")
    assert len(remade) == len(bundled) == 8
    for a, b in zip(remade, bundled):
        assert a["stamp"] == b["stamp"] and a["load"] == b["load"]
        # Rounded to 10 kg: a load at a rounding boundary may land one step over.
        for k in "abcd":
            assert abs(float(a[f"q_{k}"]) - float(b[f"q_{k}"])) <= 10.0 * G + 1e-6
