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
* the alarm: start and end of each lift-off interval of the truth against the first
  and last estimated interval overlapping it, every true interval missed, every
  estimated one with no true one (a false alarm) and every estimated one that merges
  true ones.  The truth's wheel loads are the contact forces of the truth
  machine's own support (:mod:`railload_ros.synth.truth.contacts`), its alarm the rule
  of docs/interfaces.md on them (:func:`railload_ros.analysis.truth.truth_alarm`), not
  the core's split.

The table's rows come in four parts (:data:`PARTS`), each a list of :class:`Case`:

* ``machines`` (:func:`machine_cases`): the nominal machine without any effect (the
  setup of every earlier figure: it measures noise and filtering only), the as-built
  machine with every effect, its parameters alone; for the bundled as-built machine one
  more row runs the chain with the file ``railload calibrate`` fits to the bundled
  calibration bags (recorded on that machine) instead of the nominal one;
* ``effects`` (:func:`effect_cases`): each effect the as-built or the harsher file
  switches on, alone on the nominal machine;
* ``scenarios`` (:func:`scenario_cases`): each task of :data:`TABLE_SCENARIOS` on the
  nominal machine without effects (what the task's shape alone does to the chain);
* ``harsher`` (:func:`harsher_cases`): the harsher machine with every effect, on the
  paper's and the safe task, analysed with the nominal file and with the file
  ``railload calibrate`` fits to recordings of that same machine, synthesized here
  (:func:`synthesized_calibration`, :mod:`railload_ros.synth.calibration_recordings`).

The chain runs with the live causal rate filter, as the nodes do, so the alarm is the
one the monitor raises (``causal=False``: the offline filter of ``railload analyze``).
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from railload_ros.core.chain import Chain
from railload_ros.core.join import joined_later
from railload_ros.core.params import default_params_path, load_params, MachineParams
from railload_ros.synth import SCENARIOS, synthesize
from railload_ros.synth.calibration_recordings import (RECORDINGS, WEIGHBRIDGE,
                                                       write_calibration_recordings)
from railload_ros.synth.truth import EFFECTS, load_effects, TruthEffects

from railload_ros.analysis.summary import alarm_intervals, Interval
from railload_ros.analysis.truth import match_intervals, truth_alarm

#: The as-built machine that ships with the package.
AS_BUILT_FILE = "excavator_17t_as_built.yaml"
#: The as-built machine with every effect of the truth on.
HARSHER_FILE = "excavator_17t_as_built_harsher.yaml"
#: The parts of the table, in their order (module docstring).
PARTS = ("machines", "effects", "scenarios", "harsher")
#: The tasks of the scenario rows: the paper's, the safe one and the four beyond them.
TABLE_SCENARIOS = ("paper", "safe", "right_rail", "wagon_ahead", "wagon_behind", "hook_lift")
#: The tasks of the harsher machine's rows by default.
HARSHER_SCENARIOS = ("paper", "safe")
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
    "support": "unequal wheel springs, chassis torsion alone",
    "sensor_timing": "transducer lag, skew, coloured noise, CAN frames alone",
}
#: What :meth:`TruthEffects.only` takes: EFFECTS and the support and sensors' timing.
TABLE_EFFECTS = (*EFFECTS, "support", "sensor_timing")


@dataclass(frozen=True)
class Case:
    """A truth machine on a task: its parameters and effects, a label for the table."""

    name: str
    label: str
    params: MachineParams
    effects: TruthEffects
    scenario: str = "paper"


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


def harsher_path() -> Path:
    """config/excavator_17t_as_built_harsher.yaml next to the nominal file."""
    return default_params_path().with_name(HARSHER_FILE)


def machine_cases(as_built: str | Path | None = None) -> list[Case]:
    """The nominal machine, the as-built one with every effect, its parameters alone."""
    path = Path(as_built) if as_built else as_built_path()
    built = load_params(path)
    return [Case("nominal", "nominal machine, no effect", load_params(), TruthEffects()),
            Case("as_built", "as-built machine, every effect", built, load_effects(path)),
            Case("as_built_params", "as-built masses, centres, inertias alone", built,
                 TruthEffects())]


def effect_cases(as_built: str | Path | None = None,
                 harsher: str | Path | None = None) -> list[Case]:
    """Each effect alone on the nominal machine, at the as-built file's magnitude, or
    the harsher file's if the as-built file leaves it off."""
    nominal = load_params()
    sources = [load_effects(Path(as_built) if as_built else as_built_path()),
               load_effects(Path(harsher) if harsher else harsher_path())]
    rows = []
    for name in TABLE_EFFECTS:
        alone = next((e.only(name) for e in sources if e.only(name).any), None)
        if alone is not None:
            rows.append(Case(name, EFFECT_LABELS[name], nominal, alone))
    return rows


def cases(as_built: str | Path | None = None) -> list[Case]:
    """The machine rows and each effect the as-built file alone switches on."""
    path = Path(as_built) if as_built else as_built_path()
    return machine_cases(path) + effect_cases(path, path)


def scenario_cases(scenarios: tuple[str, ...] = TABLE_SCENARIOS) -> list[Case]:
    """Each task on the nominal machine without effects."""
    _check_scenarios(scenarios)
    nominal = load_params()
    return [Case(f"scenario_{name}", f"nominal machine, no effect, {name} task", nominal,
                 TruthEffects(), scenario=name) for name in scenarios]


def harsher_cases(harsher: str | Path | None = None,
                  scenarios: tuple[str, ...] = HARSHER_SCENARIOS) -> list[Case]:
    """The harsher machine with every effect, on each task of ``scenarios``."""
    _check_scenarios(scenarios)
    path = Path(harsher) if harsher else harsher_path()
    params, effects = load_params(path), load_effects(path)
    return [Case(f"harsher_{name}", f"harsher machine, every effect, {name} task", params,
                 effects, scenario=name) for name in scenarios]


def _check_scenarios(scenarios: tuple[str, ...]) -> None:
    unknown = [name for name in scenarios if name not in SCENARIOS]
    if unknown:
        raise ValueError(f"unknown scenario {unknown[0]!r}; choose from "
                         f"{', '.join(TABLE_SCENARIOS)}")


def _vector_error(estimate: np.ndarray, truth: np.ndarray, known: np.ndarray
                  ) -> tuple[float, float, float]:
    error = np.linalg.norm(estimate[known] - truth[known], axis=1)
    return (float(np.sqrt(np.mean(error ** 2))), float(error.max()),
            float(np.linalg.norm(truth[known], axis=1).max()))


@dataclass
class CaseSeries:
    """The samples behind one row: the synthesis, the chain's result on the monitor's
    file, the truth's wheel loads, and which samples are compared."""

    run: object                          # synth.Synthesis
    result: object                       # core.chain.BatchResult
    q_truth: np.ndarray                  # (N, 4) the truth support's contact forces [N]
    truth_intervals: list[Interval]
    known: np.ndarray                    # (N,) valid and primed
    standing: np.ndarray                 # (N,) known and every true wheel load finite


def evaluate_series(case: Case, nominal: MachineParams, *, seed: int = 0,
                    rate: float = 100.0, causal: bool = True,
                    noise: bool = True) -> CaseSeries:
    """The chain on ``nominal`` over the truth of ``case`` (:func:`evaluate`), sample by
    sample; ``noise=False``: the task's sensors ideal (synth.synthesize)."""
    run = synthesize(case.params, scenario=case.scenario, rate=rate, seed=seed,
                     effects=case.effects, noise=noise)
    # The synthesized pressures share the strokes' stamps: joined as the monitor's file
    # says (ingest.pressure_delay), as a bag of them would be.
    pressures = joined_later(run.stamps, run.pressures, nominal.pressure_delay,
                             nominal.max_pressure_age)
    result = Chain(nominal).batch(run.stamps, run.strokes, pressures, causal=causal)
    known = result.valid & result.primed
    q_truth, _, truth_intervals = truth_alarm(nominal, run.stamps, run.truth.force,
                                              run.truth.moment, start=run.stamps[0],
                                              support=case.effects.support)
    standing = known & np.isfinite(q_truth).all(axis=1)
    return CaseSeries(run, result, q_truth, truth_intervals, known, standing)


def evaluate(case: Case, nominal: MachineParams, *, seed: int = 0, rate: float = 100.0,
             causal: bool = True, noise: bool = True) -> CaseAccuracy:
    """The chain on ``nominal`` (the monitor's file) against the truth of ``case``
    (module docstring), on the case's task.  Q is compared where the truth machine
    stands (not tipping)."""
    series = evaluate_series(case, nominal, seed=seed, rate=rate, causal=causal,
                             noise=noise)
    run, result, known, standing = series.run, series.result, series.known, series.standing
    truth, q_truth = run.truth, series.q_truth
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
        truth_lift_off=series.truth_intervals, lift_off=intervals,
        smallest_q=(float(q_truth[standing].min()) if standing.any() else float("nan"),
                    float(result.q[known].min())),
        samples=int(known.sum()))


def _percent(value: float, scale: float) -> str:
    return f"{100.0 * value / scale:.2f}" if scale > 0 else "-"


def _alarm(row: CaseAccuracy) -> str:
    """Per truth interval 'start-end s: estimate start / end offset', or missed; then
    every false alarm and every estimated interval that merges true ones
    (:func:`~railload_ros.analysis.truth.match_intervals`)."""
    parts = match_intervals(row.lift_off, row.truth_lift_off).describe(row.truth_lift_off)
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


def with_file(case: Case, estimator: MachineParams, label: str, **options) -> CaseAccuracy:
    """``case`` analysed with the parameter file ``estimator``; ``label`` names the file
    in the row's name and label."""
    row = evaluate(case, estimator, **options)
    row.case = replace(case, name=f"{case.name}_calibrated",
                       label=f"{case.label}, **{label}** file")
    return row


def calibrated_row(case: Case, nominal: MachineParams, **options) -> CaseAccuracy:
    """The as-built ``case`` analysed with the file fitted to bags/calibration (recorded
    on the bundled as-built machine) in place of the nominal one."""
    from railload_ros.calibration.cycle_accuracy import bundled_calibration
    return with_file(case, bundled_calibration(nominal), "calibrated", **options)


def synthesized_calibration(case: Case, nominal: MachineParams) -> MachineParams:
    """The file ``railload calibrate`` fits, starting from ``nominal``, to the
    calibration routine and the weighbridge file synthesized on the machine of ``case``
    (:mod:`railload_ros.synth.calibration_recordings`, in a temporary folder).

    Raises:
        SynthesisError: the machine tips at a rest pose of the routine.
        CalibrationError: the recordings cannot be used.
    """
    from railload_ros.calibration.run import calibrate
    with tempfile.TemporaryDirectory(prefix="railload_calibration_") as folder:
        out = Path(folder) / "calibration"
        write_calibration_recordings(out, case.params, case.effects)
        result = calibrate(nominal, [(str(out / name), load) for name, _, load, _ in RECORDINGS],
                           weighbridge=out / WEIGHBRIDGE)
    return result.params(nominal)


def accuracy_table(as_built: str | Path | None = None, *, seed: int = 0,
                   rate: float = 100.0, causal: bool = True, parts: tuple[str, ...] = PARTS,
                   scenarios: tuple[str, ...] = TABLE_SCENARIOS,
                   harsher: str | Path | None = None,
                   harsher_scenarios: tuple[str, ...] = HARSHER_SCENARIOS
                   ) -> tuple[list[CaseAccuracy], str]:
    """The rows of ``parts`` evaluated, and the tables as Markdown.  The calibrated
    as-built row only for the bundled as-built machine (the bundled calibration bags
    were recorded on it); the harsher machine's calibrated rows use a calibration on
    recordings of the harsher machine itself (the routine at its own 50 Hz, whatever
    ``rate``).

    Raises:
        ValueError: an unknown part or scenario.
    """
    unknown = [part for part in parts if part not in PARTS]
    if unknown:
        raise ValueError(f"unknown part {unknown[0]!r}; choose from {', '.join(PARTS)}")
    _check_scenarios(tuple(scenarios) + tuple(harsher_scenarios))
    nominal = load_params()
    options = dict(seed=seed, rate=rate, causal=causal)
    rows: list[CaseAccuracy] = []
    if "machines" in parts:
        machines = machine_cases(as_built)
        rows += [evaluate(case, nominal, **options) for case in machines]
        if as_built is None or Path(as_built).resolve() == as_built_path().resolve():
            rows.insert(2, calibrated_row(machines[1], nominal, **options))
    if "effects" in parts:
        rows += [evaluate(case, nominal, **options) for case in effect_cases(as_built, harsher)]
    if "scenarios" in parts:
        rows += [evaluate(case, nominal, **options) for case in scenario_cases(scenarios)]
    if "harsher" in parts and harsher_scenarios:
        harsher_rows = harsher_cases(harsher, harsher_scenarios)
        fitted = synthesized_calibration(harsher_rows[0], nominal)
        for case in harsher_rows:
            rows.append(evaluate(case, nominal, **options))
            rows.append(with_file(case, fitted, "calibrated", **options))
    return rows, format_tables(rows, nominal)
