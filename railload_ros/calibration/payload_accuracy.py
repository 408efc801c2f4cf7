# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""How right the weighed payload is after calibration: per cycle and live, by centre.

The done-when of the carried load as a body (docs/accuracy.md): on a truth machine
(by default the harsher as-built one, config/excavator_17t_as_built_harsher.yaml) whose
material is a body in the bucket (``truth.load_body``) with its centre at each of
:data:`CENTRES`, the calibration routine and weighbridge file are synthesized
(:mod:`railload_ros.synth.calibration_recordings`, the test load a body at the same
centre) and ``railload calibrate`` fits the nominal file to them; then the paper's
task with an empty, a half and a full bucket is synthesized on that machine and run
through the chain with the fitted file:

* per cycle: ``railload analyze``'s payload of the cycle (offline chain,
  :mod:`railload_ros.analysis.cycle_payload`) against the true mass;
* live: the live rule (the causal filter, as dynamics_node publishes ``payload``)
  from one second after the carry starts (the bucket full, its edge above
  ``payload.clearance``) to the start of unloading; the worst error there.

``python -m railload_ros.calibration.payload_accuracy [--seed S]`` prints the table.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from railload_ros.analysis.bag_analysis import analyze_arrays
from railload_ros.analysis.sensor_arrays import SensorArrays
from railload_ros.calibration.run import calibrate
from railload_ros.core.chain import Chain
from railload_ros.core.params import load_params, MachineParams, package_file
from railload_ros.synth import PAPER, synthesize
from railload_ros.synth.calibration_recordings import (RECORDINGS, WEIGHBRIDGE,
                                                       write_calibration_recordings)
from railload_ros.synth.truth import load_effects
from railload_ros.synth.truth.effects import TruthEffects

#: Centres [u, w] of the material from O5 in the bucket frame [m]: the harsher file's
#: (0.60 m along, 0.25 m in), one deeper in the bucket and one nearer the edge.
CENTRES = ((0.60, 0.25), (0.45, 0.35), (0.85, 0.15))
#: The bucket's fill: empty, half, full.
FILLS = (0.0, 0.5, 1.0)
#: The live payload is judged from this long after the carry starts [s].
SETTLE = 1.0


@dataclass
class PayloadRow:
    """One centre and fill: the true mass, the per-cycle and the worst live error [kg]."""

    centre: tuple[float, float]
    fitted_centre: tuple[float, float]
    fill: float
    true_mass: float
    cycle: float
    live_worst: float
    live_samples: int


def harsher_path() -> Path:
    """config/excavator_17t_as_built_harsher.yaml of the package."""
    return Path(package_file("config/excavator_17t_as_built_harsher.yaml"))


def calibrated_file(params: MachineParams, effects: TruthEffects,
                    nominal: MachineParams) -> MachineParams:
    """The file ``railload calibrate`` fits from ``nominal`` to the routine synthesized
    on the machine (params, effects)."""
    with tempfile.TemporaryDirectory(prefix="railload_payload_") as folder:
        out = Path(folder) / "calibration"
        write_calibration_recordings(out, params, effects)
        result = calibrate(nominal, [(str(out / name), load) for name, _, load, _ in RECORDINGS],
                           weighbridge=out / WEIGHBRIDGE)
    return result.params(nominal)


def live_window(run, result, params: MachineParams) -> np.ndarray:
    """Samples of the carries from SETTLE after each starts to the start of unloading."""
    spec = run.spec
    t = run.stamps - run.stamps[0]
    phase = np.mod(t, spec.period)
    with np.errstate(invalid="ignore"):
        out = result.edge[:, 2] > params.payload_clearance
    carrying = (phase >= spec.fill[1]) & (phase < spec.dump[0]) & out
    cycle = np.floor(t / spec.period)
    chosen = np.zeros(len(t), dtype=bool)
    for index in np.unique(cycle[carrying]):
        rows = np.flatnonzero(carrying & (cycle == index))
        chosen[rows] = t[rows] >= t[rows[0]] + SETTLE
    return chosen


def measure(path: str | Path | None = None, *, centres=CENTRES, fills=FILLS, seed: int = 3,
            rate: float = 100.0, load_body_only: bool = False) -> list[PayloadRow]:
    """The table of the module docstring (``load_body_only``: the machine of the file
    with no truth effect but the load body)."""
    path = Path(path) if path else harsher_path()
    params, effects = load_params(path), load_effects(path)
    if load_body_only:
        effects = TruthEffects(load_body=True, load=effects.load)
    nominal = load_params()
    rows = []
    for centre in centres:
        truth = dataclasses.replace(effects, load_body=True,
                                    load=dataclasses.replace(effects.load, com=tuple(centre)))
        fitted = calibrated_file(params, truth, nominal)
        chain = Chain(fitted)
        for fill in fills:
            run = synthesize(params, scenario=dataclasses.replace(PAPER, fill_fraction=fill),
                             rate=rate, seed=seed, effects=truth)
            true_mass = fill * params.payload_capacity
            inputs = SensorArrays(run.stamps, run.strokes, run.pressures)
            analysis = analyze_arrays(inputs, fitted)
            (cycle,) = analysis.summary.cycle_payloads
            live = chain.batch(run.stamps, run.strokes, run.pressures, causal=True)
            window = live_window(run, live, fitted)
            error = np.abs(live.payload[window] - true_mass)
            rows.append(PayloadRow(tuple(centre), (fitted.payload_com.real,
                                                   fitted.payload_com.imag),
                                   fill, true_mass, float(cycle - true_mass),
                                   float(error.max()) if error.size else float("nan"),
                                   int(window.sum())))
    return rows


def format_rows(rows: list[PayloadRow], rated: float) -> str:
    """The table for the terminal and docs/accuracy.md."""
    lines = ["| centre [u, w] m | fitted centre | fill | true kg | per cycle error kg (% rated)"
             " | live worst error kg (% rated) |", "|---|---|---|---|---|---|"]
    for row in rows:
        lines.append(f"| [{row.centre[0]:.2f}, {row.centre[1]:.2f}] | "
                     f"[{row.fitted_centre[0]:.3f}, {row.fitted_centre[1]:.3f}] | "
                     f"{row.fill:g} | {row.true_mass:.0f} | {row.cycle:+.1f} "
                     f"({100 * row.cycle / rated:+.2f} %) | {row.live_worst:.1f} "
                     f"({100 * row.live_worst / rated:.2f} %) |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Print the table (module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--machine", help="a truth machine's parameter file (default: the "
                        "harsher as-built file)")
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--load-body-only", action="store_true", help="no truth effect but "
                        "the load body")
    args = parser.parse_args(argv)
    rows = measure(args.machine, seed=args.seed, load_body_only=args.load_body_only)
    print(format_rows(rows, load_params().payload_capacity))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
