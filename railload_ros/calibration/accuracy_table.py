# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""How wrong the monitor is on a machine that is not its parameter file.

For the paper's task, :func:`evaluate` synthesizes what the sensors of a *truth*
machine record (its own parameters and truth effects, :mod:`railload_ros.synth.truth`),
runs the core chain on it with the *nominal* parameter file, as a monitor fitted to
that machine would, and holds the result against the truth at every sample:

* W, F_I, M_I: RMS and worst of the vector error |estimate - truth|, also in per cent
  of the truth's peak |.|;
* each wheel's load Q (the split that feeds the alarm): RMS and worst error in kN and
  in per cent of the nominal wheel load m*g/4 of the nominal file;
* the alarm: start and end of each lift-off interval of the truth, and of the
  estimate's nearest one.  The truth's wheel loads are the contact forces of the truth
  machine's own support (:mod:`railload_ros.synth.truth.contacts`), its alarm the rule
  of docs/interfaces.md on them (:func:`railload_ros.analysis.truth.truth_alarm`), not
  the core's split.

:func:`cases` lists the truth machines of the table: the nominal machine without any
effect (the setup of every earlier figure: it measures noise and filtering only),
the as-built machine with every effect, its parameters alone, and each effect the
file switches on, alone on the nominal machine.  For the bundled as-built machine one
more row runs the chain with the file ``railload calibrate`` fits to the bundled
calibration bags (recorded on that machine) instead of the nominal one: the
"calibrated" row.  The chain runs with the live causal rate filter, as the nodes
do, so the alarm is the one the monitor raises (``causal=False``: the offline filter of
``railload analyze``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from railload_ros.core.chain import Chain
from railload_ros.core.params import default_params_path, load_params, MachineParams
from railload_ros.synth import synthesize
from railload_ros.synth.truth import EFFECTS, load_effects, TruthEffects

from railload_ros.analysis.summary import alarm_intervals, Interval
from railload_ros.analysis.truth import truth_alarm

#: The as-built machine that ships with the package.
AS_BUILT_FILE = "excavator_17t_as_built.yaml"
EFFECT_LABELS = {
    "cylinder_friction": "cylinder friction alone",
    "swing_friction": "swing-drive friction alone",
    "cylinder_inertia": "cylinders' own inertia alone",
    "linkage_inertia": "rocker and link inertia alone",
    "pressure_errors": "pressure offsets and gains alone",
    "stroke_offsets": "stroke-sensor offsets alone",
    "load_body": "the load a body in the bucket alone",
    "seals": "seal friction with stiction and pressure alone",
    "line_loss": "line losses to the transducers alone",
    "swing_power_flow": "swing efficiency by power flow alone",
    "pin_offsets": "pin tolerances alone",
    "attachment": "the attachment on the bucket alone",
}


@dataclass(frozen=True)
class Case:
    """A truth machine: its parameters and effects, and a label for the table."""

    name: str
    label: str
    params: MachineParams
    effects: TruthEffects


@dataclass
class CaseAccuracy:
    """One row of the table (forces [N], moments [N*m], times [s])."""

    case: Case
    w: tuple[float, float, float]        # RMS, worst, peak |W|
    force: tuple[float, float, float]
    moment: tuple[float, float, float]
    q_rms: np.ndarray                    # (4,) per wheel
    q_worst: np.ndarray
    truth_lift_off: list[Interval]
    lift_off: list[Interval]
    smallest_q: tuple[float, float]      # smallest wheel load of the cycle: truth, estimate
    samples: int


def as_built_path() -> Path:
    """config/excavator_17t_as_built.yaml next to the nominal file."""
    return default_params_path().with_name(AS_BUILT_FILE)


def cases(as_built: str | Path | None = None) -> list[Case]:
    """The truth machines of the table (module docstring)."""
    path = Path(as_built) if as_built else as_built_path()
    nominal = load_params()
    built = load_params(path)
    effects = load_effects(path)
    rows = [Case("nominal", "nominal machine, no effect", nominal, TruthEffects()),
            Case("as_built", "as-built machine, every effect", built, effects),
            Case("as_built_params", "as-built masses, centres, inertias alone", built,
                 TruthEffects())]
    rows += [Case(name, EFFECT_LABELS[name], nominal, effects.only(name)) for name in EFFECTS
             if effects.only(name).any]
    return rows


def _vector_error(estimate: np.ndarray, truth: np.ndarray, known: np.ndarray
                  ) -> tuple[float, float, float]:
    error = np.linalg.norm(estimate[known] - truth[known], axis=1)
    return (float(np.sqrt(np.mean(error ** 2))), float(error.max()),
            float(np.linalg.norm(truth[known], axis=1).max()))


def evaluate(case: Case, nominal: MachineParams, *, seed: int = 0, rate: float = 100.0,
             causal: bool = True, scenario: str = "paper") -> CaseAccuracy:
    """The chain on ``nominal`` against the truth of ``case`` (module docstring), on the
    task ``scenario``.  Q is compared where the truth machine stands (not tipping)."""
    run = synthesize(case.params, scenario=scenario, rate=rate, seed=seed,
                     effects=case.effects)
    result = Chain(nominal).batch(run.stamps, run.strokes, run.pressures, causal=causal)
    truth = run.truth
    known = result.valid & result.primed
    q_truth, _, truth_intervals = truth_alarm(nominal, run.stamps, truth.force, truth.moment,
                                              start=run.stamps[0],
                                              support=case.effects.support)
    standing = known & np.isfinite(q_truth).all(axis=1)
    q_error = np.abs(result.q - q_truth)[standing]
    with np.errstate(invalid="ignore"):
        low = ~(result.q > nominal.min_wheel_load)
    _, intervals = alarm_intervals(run.stamps - run.stamps[0], result.lift_off, known=known,
                                   low=low, tipping=np.asarray(result.tipping, dtype=bool),
                                   q=result.q, valid=result.valid)
    return CaseAccuracy(
        case=case, w=_vector_error(result.digging_force, truth.digging_force, known),
        force=_vector_error(result.force, truth.force, known),
        moment=_vector_error(result.moment, truth.moment, known),
        q_rms=np.sqrt(np.mean(q_error ** 2, axis=0)), q_worst=q_error.max(axis=0),
        truth_lift_off=truth_intervals, lift_off=intervals,
        smallest_q=(float(q_truth[standing].min()), float(result.q[known].min())),
        samples=int(known.sum()))


def _percent(value: float, scale: float) -> str:
    return f"{100.0 * value / scale:.2f}" if scale > 0 else "-"


def _overlap(a: Interval, b: Interval) -> float:
    return min(a.end, b.end) - max(a.start, b.start)


def _alarm(row: CaseAccuracy) -> str:
    """Per truth interval 'start-end s: estimate start / end offset', or missed; then
    the estimated intervals that overlap no truth interval (false alarms)."""
    parts = []
    for item in row.truth_lift_off:
        found = [e for e in row.lift_off if _overlap(e, item) >= 0.0]
        if not found:
            parts.append(f"{item.start:.2f}-{item.end:.2f} s: **missed**")
            continue
        first, last = found[0], found[-1]
        parts.append(f"{item.start:.2f}-{item.end:.2f} s: {first.start - item.start:+.2f} / "
                     f"{last.end - item.end:+.2f} s")
    false = [e for e in row.lift_off
             if not any(_overlap(e, item) >= 0.0 for item in row.truth_lift_off)]
    parts += [f"false alarm {e.start:.2f}-{e.end:.2f} s" for e in false]
    return "; ".join(parts) if parts else "none"


def format_tables(rows: list[CaseAccuracy], nominal: MachineParams) -> str:
    """The two Markdown tables: W, F_I, M_I; wheel loads and the alarm."""
    wheel = nominal.nominal_wheel_load
    lines = ["| truth machine | W RMS / worst [% of peak] | F_I RMS / worst [%] | "
             "M_I RMS / worst [%] |", "|---|---|---|---|"]
    for row in rows:
        cells = [f"{_percent(v[0], v[2])} / {_percent(v[1], v[2])}"
                 for v in (row.w, row.force, row.moment)]
        lines.append(f"| {row.case.label} | " + " | ".join(cells) + " |")
    lines += ["", f"| truth machine | Q RMS [kN] A, B, C, D | Q worst [kN] A, B, C, D | "
              f"worst [% of {wheel / 1e3:.1f} kN] | smallest Q truth / estimate [kN] | "
              "lift-off alarm of the truth: the estimate's start / end offset |",
              "|---|---|---|---|---|---|"]
    for row in rows:
        rms = ", ".join(f"{v / 1e3:.2f}" for v in row.q_rms)
        worst = ", ".join(f"{v / 1e3:.2f}" for v in row.q_worst)
        lines.append(f"| {row.case.label} | {rms} | {worst} | "
                     f"{_percent(float(row.q_worst.max()), wheel)} | "
                     f"{row.smallest_q[0] / 1e3:.2f} / {row.smallest_q[1] / 1e3:.2f} | "
                     f"{_alarm(row)} |")
    return "\n".join(lines)


def calibrated_row(case: Case, nominal: MachineParams, **options) -> CaseAccuracy:
    """The as-built ``case`` analysed with the file fitted to bags/calibration (recorded
    on the bundled as-built machine) in place of the nominal one."""
    from railload_ros.calibration.cycle_accuracy import bundled_calibration
    row = evaluate(case, bundled_calibration(nominal), **options)
    row.case = replace(case, name=f"{case.name}_calibrated",
                       label=f"{case.label}, **calibrated** file")
    return row


def accuracy_table(as_built: str | Path | None = None, *, seed: int = 0,
                   rate: float = 100.0, causal: bool = True
                   ) -> tuple[list[CaseAccuracy], str]:
    """Every case evaluated, and the tables as Markdown.  The calibrated row only for
    the bundled as-built machine: the bundled calibration bags were recorded on it."""
    nominal = load_params()
    options = dict(seed=seed, rate=rate, causal=causal)
    table_cases = cases(as_built)
    rows = [evaluate(case, nominal, **options) for case in table_cases]
    if as_built is None or Path(as_built).resolve() == as_built_path().resolve():
        built = next(case for case in table_cases if case.name == "as_built")
        rows.insert(2, calibrated_row(built, nominal, **options))
    return rows, format_tables(rows, nominal)
