# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""How right the analysis of a synthesized cycle is with one parameter file: the figures
the calibration must meet (docs/calibration.md), for the truth issue's accuracy table.

:func:`cycle_accuracy` analyses a bag that carries the ground truth (``truth/*``) with
a parameter file and gives W's RMS error as a share of its peak, each wheel's Q RMS
error as a share of the nominal wheel load (a quarter of the weight of the nominal
config/excavator_17t.yaml, the same scale for every file), the alarm's start and end
against the truth's with every missed interval, false alarm and merge counted
(:func:`~railload_ros.analysis.truth.match_intervals`), and the per-cycle payload.
:func:`bundled_calibration` is the machine ``railload calibrate`` fits to the bundled
calibration bags: the "calibrated" column of the truth issue's accuracy table is
``calibration.accuracy_table.evaluate(case, bundled_calibration())``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from os import PathLike

import numpy as np

from railload_ros.analysis import analyze, compare, IntervalMatch, match_intervals
from railload_ros.core.params import default_params_path, load_params, MachineParams

#: The bundled calibration recordings (bags/README.md): (folder, test load [kg]).
BUNDLED = (("empty", 0.0), ("loaded", 450.0))


@dataclass
class CycleAccuracy:
    """:func:`cycle_accuracy`'s figures (fractions, not percent; seconds)."""

    w_rms_of_peak: float
    q_rms_of_nominal: tuple[float, float, float, float]   # wheels A..D
    alarms: IntervalMatch                                  # estimate against truth
    payload: float                                         # per-cycle estimate [kg]

    @property
    def alarm_offsets(self) -> list[tuple[float, float]]:
        """(start, end) offset [s] per truth interval (NaN: missed)."""
        return self.alarms.offsets

    @property
    def worst_q(self) -> float:
        """The largest of the four wheels' Q errors."""
        return max(self.q_rms_of_nominal)

    @property
    def worst_alarm_offset(self) -> float:
        """The largest |start| or |end| offset [s] (inf: an interval missed or a false
        alarm raised)."""
        return self.alarms.worst_offset


def cycle_accuracy(bag: str | PathLike[str], params: MachineParams, *,
                   causal: bool = False) -> CycleAccuracy:
    """Analyse a synthesized bag with ``params`` against its ground truth.

    Raises:
        ValueError: the bag has no ground truth.
    """
    analysis = analyze(bag, params, causal=causal)
    truth = compare(analysis)
    result = analysis.result
    both = (result.valid & result.primed & np.isfinite(truth.truth_q).all(axis=1)
            & np.isfinite(result.q).all(axis=1))
    error = result.q[both] - truth.truth_q[both]
    q_rms = np.sqrt(np.mean(error ** 2, axis=0)) / load_params().nominal_wheel_load
    alarms = match_intervals(analysis.summary.lift_off, truth.truth_lift_off)
    return CycleAccuracy(truth.digging_force.relative, tuple(float(v) for v in q_rms),
                         alarms, float(analysis.summary.payload))


def format_accuracy(columns: dict[str, CycleAccuracy]) -> str:
    """A small table, one column per parameter file (e.g. nominal, calibrated)."""
    names = list(columns)
    lines = [f"{'figure':28s}" + "".join(f"{n:>14s}" for n in names)]
    rows = [("W RMS, % of peak", lambda a: f"{100 * a.w_rms_of_peak:.2f}")]
    for k, wheel in enumerate("ABCD"):
        rows.append((f"Q_{wheel} RMS, % of nominal", lambda a, k=k:
                     f"{100 * a.q_rms_of_nominal[k]:.2f}"))
    rows.append(("alarm start/end, ms", lambda a: " ".join(
        "missed" if math.isnan(s) else f"{1e3 * s:+.0f}/{1e3 * e:+.0f}"
        for s, e in a.alarm_offsets) or "-"))
    rows.append(("false alarms", lambda a: f"{len(a.alarms.false_alarms)}"))
    rows.append(("merged true intervals", lambda a: f"{len(a.alarms.merged)}"))
    rows.append(("payload per cycle, kg", lambda a: f"{a.payload:.0f}"))
    for label, cell in rows:
        lines.append(f"{label:28s}" + "".join(f"{cell(columns[n]):>14s}" for n in names))
    return "\n".join(lines)


def bundled_calibration(nominal: MachineParams | None = None) -> MachineParams:
    """The machine fitted by ``railload calibrate`` to bags/calibration (both recordings
    and the weighbridge file), starting from ``nominal`` (default: the bundled file)."""
    from railload_ros.calibration.run import calibrate
    nominal = nominal or load_params()
    folder = default_params_path().parents[1] / "bags" / "calibration"
    result = calibrate(nominal, [(str(folder / name), load) for name, load in BUNDLED],
                       weighbridge=folder / "weighbridge.csv")
    return result.params(nominal)
