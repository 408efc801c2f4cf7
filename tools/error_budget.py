# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The error budget of the calibrated harsher machine's live Q and W.

    PYTHONPATH=. python tools/error_budget.py [--scenarios paper,safe] [--seeds 0]
        [--effects all|none|NAME,...] [--phases] [--worst 8]

For the machine of config/excavator_17t_as_built_harsher.yaml: the calibration routine
and weighbridge file are synthesized on it (synth/calibration_recordings.py), ``railload
calibrate``'s fit runs on them, and the task runs through the chain with the fitted file
(calibration/accuracy_table.py ``evaluate``).  Rows:

* every effect, live (the causal rates the nodes use): the reference;
* the same, offline (``causal=False``, the Savitzky-Golay filter of ``railload analyze``);
* the same, live, with the task's sensors ideal (``noise=False``: no white noise,
  quantisation, jitter; the truth's sensor errors and timing stay, they are the machine);
* each effect of the harsher file switched off (everything else on), re-calibrated on
  recordings of that machine: what that effect costs in the live figure;
* no effect at all (the harsher file's parameters only), re-calibrated.

Q: each wheel's error against the truth's contacts, RMS over the four wheels pooled and
worst, in % of the nominal wheel load (41.6 kN); W: the vector error's RMS and worst in %
of the truth's peak.  ``--phases``: the reference's error by the task's phase
(analysis/phases.py on the estimate's joint states) and its worst samples.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

import numpy as np

from railload_ros.analysis.phases import detect_phases, PHASES
from railload_ros.calibration.accuracy_table import (evaluate_series, harsher_cases,
                                                     synthesized_calibration, TABLE_EFFECTS)
from railload_ros.core.names import WHEELS
from railload_ros.core.params import load_params, MachineParams
from railload_ros.synth.truth import TruthEffects

#: The fields of TruthEffects each effect switches (the seals' Coulomb and viscous base
#: stays with the cylinder friction).
EFFECT_FIELDS = {"cylinder_friction": ("cylinder_friction",),
                 "swing_friction": ("swing_friction",),
                 "cylinder_inertia": ("cylinder_inertia", "cylinder_bodies"),
                 "linkage_inertia": ("linkage_inertia", "rocker_mass", "link_mass"),
                 "pressure_errors": ("pressure_offset", "pressure_gain"),
                 "stroke_offsets": ("stroke_offset",),
                 "load_body": ("load_body", "load"),
                 "seals": ("seals",),
                 "line_loss": ("line_loss",),
                 "swing_power_flow": ("swing_power_flow",),
                 "pin_offsets": ("pin_offsets",),
                 "attachment": ("attachment",),
                 "support": ("support",),
                 "sensor_timing": ("sensor_timing",)}


def without(effects: TruthEffects, name: str) -> TruthEffects:
    """``effects`` with the effect ``name`` switched off."""
    off = TruthEffects()
    return dataclasses.replace(effects, **{f: getattr(off, f) for f in EFFECT_FIELDS[name]})


def is_on(effects: TruthEffects, name: str) -> bool:
    """True if ``effects`` switches ``name`` on."""
    off = TruthEffects()
    return any(getattr(effects, f) != getattr(off, f) for f in EFFECT_FIELDS[name])


@dataclasses.dataclass
class Figures:
    """Q pooled RMS / worst [% of the nominal wheel load], W RMS / worst [% of peak]."""

    q_rms: float
    q_worst: float
    w_rms: float
    w_worst: float


def figures(series, wheel_load: float) -> Figures:
    """The row's four figures from :func:`evaluate_series`'s samples."""
    result, truth = series.result, series.run.truth
    q_error = (result.q - series.q_truth)[series.standing]
    w_error = np.linalg.norm(result.digging_force - truth.digging_force, axis=1)[series.known]
    peak = float(np.linalg.norm(truth.digging_force[series.known], axis=1).max())
    return Figures(100.0 * float(np.sqrt(np.mean(q_error ** 2))) / wheel_load,
                   100.0 * float(np.abs(q_error).max()) / wheel_load,
                   100.0 * float(np.sqrt(np.mean(w_error ** 2))) / peak,
                   100.0 * float(w_error.max()) / peak)


def phase_report(series, wheel_load: float, worst: int) -> str:
    """The reference's error by phase, and its ``worst`` samples (Q and W)."""
    result, truth, run = series.result, series.run.truth, series.run
    t = run.stamps - run.stamps[0]
    labels = detect_phases(t, result.theta, result.edge).labels
    q_error = result.q - series.q_truth
    w_error = result.digging_force - truth.digging_force
    peak = float(np.linalg.norm(truth.digging_force[series.known], axis=1).max())
    f_error = result.force - truth.force
    m_error = result.moment - truth.moment
    lines = ["| phase | time [s] | Q RMS [%] | Q worst [%] | Q mean error A, B, C, D [%] | "
             "W RMS [% of peak] | F_I,z RMS [kN] | M_I,x / M_I,y RMS [kN*m] |",
             "|---|---|---|---|---|---|---|---|"]
    for index, phase in enumerate(PHASES):
        here = series.standing & (labels == index)
        w_here = series.known & (labels == index)
        if not here.any():
            continue
        q = q_error[here]
        mean = ", ".join(f"{100 * v / wheel_load:+.1f}" for v in q.mean(axis=0))
        lines.append(
            f"| {phase} | {here.sum() * np.median(np.diff(t)):.1f} | "
            f"{100 * np.sqrt(np.mean(q ** 2)) / wheel_load:.2f} | "
            f"{100 * np.abs(q).max() / wheel_load:.1f} | {mean} | "
            f"{100 * np.sqrt(np.mean(np.sum(w_error[w_here] ** 2, axis=1))) / peak:.2f} | "
            f"{np.sqrt(np.mean(f_error[w_here, 2] ** 2)) / 1e3:.2f} | "
            f"{np.sqrt(np.mean(m_error[w_here, 0] ** 2)) / 1e3:.1f} / "
            f"{np.sqrt(np.mean(m_error[w_here, 1] ** 2)) / 1e3:.1f} |")
    lines += ["", "| t [s] | phase | wheel | Q truth / estimate [kN] | |W| truth / error [kN] "
              "| F_I,z error [kN] | M_I,x / M_I,y error [kN*m] | |accel| [rad/s^2] |",
              "|---|---|---|---|---|---|---|---|"]
    score = np.where(series.standing, np.abs(q_error).max(axis=1), -np.inf)
    taken: list[int] = []
    for k in np.argsort(score)[::-1]:
        if len(taken) >= worst or not np.isfinite(score[k]):
            break
        if any(abs(t[k] - t[j]) < 0.3 for j in taken):   # one line per event
            continue
        taken.append(int(k))
        wheel = int(np.argmax(np.abs(q_error[k])))
        lines.append(
            f"| {t[k]:.2f} | {PHASES[labels[k]] if labels[k] >= 0 else '-'} | "
            f"{WHEELS[wheel].upper()} | {series.q_truth[k, wheel] / 1e3:.1f} / "
            f"{result.q[k, wheel] / 1e3:.1f} | "
            f"{np.linalg.norm(truth.digging_force[k]) / 1e3:.1f} / "
            f"{np.linalg.norm(w_error[k]) / 1e3:.1f} | {f_error[k, 2] / 1e3:+.1f} | "
            f"{m_error[k, 0] / 1e3:+.1f} / {m_error[k, 1] / 1e3:+.1f} | "
            f"{np.linalg.norm(result.accel[k]):.2f} |")
    return "\n".join(lines)


def budget(scenarios: tuple[str, ...], seeds: tuple[int, ...], effect_names: tuple[str, ...],
           phases: bool, worst: int, out=sys.stdout) -> None:
    """Print the budget's table (module docstring) and, with ``phases``, the phase
    tables of the reference."""
    nominal = load_params()
    wheel_load = nominal.nominal_wheel_load
    base = {c.scenario: c for c in harsher_cases(scenarios=scenarios)}
    effects = base[scenarios[0]].effects
    variants: list[tuple[str, TruthEffects, dict]] = [
        ("every effect, live", effects, {}),
        ("every effect, offline", effects, {"causal": False}),
        ("every effect, live, ideal sensors", effects, {"noise": False})]
    for name in effect_names:
        if is_on(effects, name):
            variants.append((f"without {name}", without(effects, name), {}))
    if effect_names:
        variants.append(("no effect (the file's parameters only)", TruthEffects(), {}))
    fitted: list[tuple[TruthEffects, MachineParams]] = []   # one fit per machine
    header = ("| truth, chain | " + " | ".join(
        f"{s} seed {n}: Q RMS / worst [%], W RMS / worst [%]" for s in scenarios
        for n in seeds) + " |")
    print(header, file=out)
    print("|---" * (1 + len(scenarios) * len(seeds)) + "|", file=out)
    reference = {}
    for label, truth_effects, options in variants:
        cells = []
        for scenario in scenarios:
            case = dataclasses.replace(base[scenario], effects=truth_effects)
            file = next((p for e, p in fitted if e == truth_effects), None)
            if file is None:
                file = synthesized_calibration(case, nominal)
                fitted.append((truth_effects, file))
            for seed in seeds:
                series = evaluate_series(case, file, seed=seed, **options)
                f = figures(series, wheel_load)
                cells.append(f"{f.q_rms:.2f} / {f.q_worst:.1f}, {f.w_rms:.2f} / {f.w_worst:.1f}")
                if not reference.get(scenario) and label == variants[0][0]:
                    reference[scenario] = series
        print(f"| {label} | " + " | ".join(cells) + " |", file=out, flush=True)
    if phases:
        for scenario, series in reference.items():
            print(f"\n{scenario} task, every effect, live, seed {seeds[0]}:\n", file=out)
            print(phase_report(series, wheel_load, worst), file=out, flush=True)


def main(argv: list[str] | None = None) -> int:
    """Command line (module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", default="paper,safe")
    parser.add_argument("--seeds", default="0")
    parser.add_argument("--effects", default="all",
                        help="the effects to switch off one at a time: all, none or a list")
    parser.add_argument("--phases", action="store_true")
    parser.add_argument("--worst", type=int, default=8)
    args = parser.parse_args(argv)
    names = (TABLE_EFFECTS if args.effects == "all" else () if args.effects == "none"
             else tuple(args.effects.split(",")))
    unknown = [n for n in names if n not in EFFECT_FIELDS]
    if unknown:
        parser.error(f"unknown effect {unknown[0]!r}; choose from {', '.join(EFFECT_FIELDS)}")
    budget(tuple(args.scenarios.split(",")), tuple(int(s) for s in args.seeds.split(",")),
           names, args.phases, args.worst)
    return 0


if __name__ == "__main__":
    sys.exit(main())
