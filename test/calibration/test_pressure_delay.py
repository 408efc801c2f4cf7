# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The pressures' delay against the strokes, identified from the free-air calibration
routine (calibration.pressure_delay) synthesized on the nominal machine with a known
timing of the transducers; and what railload calibrate writes of it."""

from __future__ import annotations

from pathlib import Path

import pytest

from railload_ros.calibration.pressure_delay import identify_pressure_delay, STEP
from railload_ros.core.params import load_params

pytest.importorskip('pinocchio', reason='the synthesizer needs Pinocchio (pin)')

from railload_ros.synth.calibration_recordings import (RECORDINGS,  # noqa: E402
                                                       write_calibration_recordings)
from railload_ros.synth.sensors import SensorTiming  # noqa: E402
from railload_ros.synth.truth import TruthEffects  # noqa: E402


def recordings(folder: Path, timing: SensorTiming) -> list[tuple[str, float]]:
    write_calibration_recordings(folder, load_params(), TruthEffects(sensor_timing=timing))
    return [(str(folder / name), load) for name, _, load, _ in RECORDINGS]


@pytest.mark.parametrize('skew', [0.0, 0.03])
def test_a_skew_of_every_line_is_found_to_a_step_of_the_grid(tmp_path, skew):
    """Every transducer sampled ``skew`` before the strokes (no lag, no bus): the delay
    found is that skew, finer than the routine's 20 ms period."""
    found = identify_pressure_delay(load_params(),
                                    recordings(tmp_path / 'cal', SensorTiming(
                                        pressure_skew=(skew,) * 8)))
    assert found.recordings == 1                       # the routine without a test load
    assert abs(found.delay - skew) <= STEP, found.delay
    # The criterion has its least at the delay and grows away from it.
    assert found.rms[0] > found.rms.min() or skew == 0.0
    assert found.rms[-1] > 2.0 * found.rms.min()


def test_a_first_order_lag_and_bus_frames_add_to_the_skews(tmp_path):
    """The harsher file's transducers (15 ms lag; skews 5-20 ms; 10 ms frames, held): one
    delay between the lag plus the smallest skew and the lag, the largest skew and a
    frame."""
    timing = SensorTiming(pressure_lag=0.015,
                          pressure_skew=(0.008, 0.012, 0.005, 0.015, 0.010, 0.018, 0.007,
                                         0.020),
                          bus_period=0.01, bus_offset=0.0043)
    found = identify_pressure_delay(load_params(), recordings(tmp_path / 'cal', timing))
    assert 0.015 + 0.005 <= found.delay <= 0.015 + 0.020 + 0.01, found.delay


def test_no_recording_without_a_test_load_identifies_nothing(tmp_path):
    paths = recordings(tmp_path / 'cal', SensorTiming())
    found = identify_pressure_delay(load_params(), [p for p in paths if p[1] > 0.0])
    assert found.recordings == 0 and found.delay == 0.0


def test_railload_calibrate_writes_the_delay_it_finds(tmp_path):
    """calibrate() searches after the fit, with the fitted file, and puts the delay into
    the file's values (fitted) and its report.  The fit, done first on the pressures as
    stamped, takes up part of the delay (docs/calibration.md), so what it writes lies
    between none and the skew."""
    from railload_ros.calibration.run import calibrate
    from railload_ros.synth.calibration_recordings import WEIGHBRIDGE
    folder = tmp_path / 'cal'
    paths = recordings(folder, SensorTiming(pressure_skew=(0.03,) * 8))
    result = calibrate(load_params(), paths, weighbridge=folder / WEIGHBRIDGE)
    delay = result.fitted.values['ingest.pressure_delay']
    assert 0.0 < delay <= 0.03 + STEP, delay
    assert result.fitted.excited['ingest.pressure_delay']
    assert any('ingest.pressure_delay' in line for line in result.messages)
    assert result.params(load_params()).pressure_delay == delay
