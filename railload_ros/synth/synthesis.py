# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""One call from a task to a recording: :func:`synthesize`.

The result, :class:`Synthesis`, holds what the sensors recorded (stamps, strokes,
pressures, receive times) next to the ground truth at the same stamps; it goes to a
bag with :func:`railload_ros.synth.bag.write_bag` or straight into the core chain::

    from railload_ros.core.chain import Chain
    from railload_ros.synth import synthesize
    run = synthesize(scenario="paper", rate=100.0, cycles=1, seed=0)
    result = Chain(run.params).batch(run.stamps, run.strokes, run.pressures)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from railload_ros.core.params import MachineParams, load_params
from railload_ros.cdr.typestore import stamp_ns
from railload_ros.synth.model import SynthesisError, Task, Truth
from railload_ros.synth.scenario import SCENARIOS, TaskSpec
from railload_ros.synth.sensors import (
    hold_frames,
    measure,
    receive_delays,
    sample_times,
    SENSORS,
    SensorModel,
    transducer_pressures,
)
from railload_ros.synth.truth import TruthEffects
from railload_ros.synth.truth.contacts import ContactForces, contact_forces

#: Header stamp of t = 0 [s since the epoch]: 2024-06-01T00:00:00Z (a fixed value, so
#: that a bag is a pure function of its arguments).
START_TIME = 1_717_200_000.0
#: Sampling rates accepted [Hz].
RATE_RANGE = (1.0, 10_000.0)


@dataclass
class Synthesis:
    """A synthesized recording (arrays with one row per sample)."""

    params: MachineParams
    spec: TaskSpec
    rate: float
    cycles: int
    seed: int
    noise: bool
    start: float                  # header stamp of t = 0 [s]
    stamps: np.ndarray            # (N,) header stamps [s since the epoch]
    strokes: np.ndarray           # (N, 4) recorded, STROKE_NAMES order
    pressures: np.ndarray         # (N, 8) recorded [Pa], PRESSURE_LINES order
    stroke_recv_ns: np.ndarray    # (N,) bag receive times of the strokes [ns]
    pressure_recv_ns: np.ndarray  # (N, 8) bag receive times of the pressures [ns]
    truth: Truth                  # the noiseless state at the same stamps
    task: Task
    sensors: SensorModel
    effects: TruthEffects          # what the truth adds to the core's model
    contacts: ContactForces        # the truth's wheel loads at the same stamps

    @property
    def count(self) -> int:
        """Number of samples."""
        return int(self.stamps.size)

    @property
    def stamp_ns(self) -> np.ndarray:
        """Header stamps as integer nanoseconds (what the messages carry)."""
        return stamp_ns(self.stamps)


def synthesize(params: MachineParams | None = None, *, scenario: str | TaskSpec = "paper",
               rate: float = 100.0, cycles: int = 1, seed: int = 0, noise: bool = True,
               start: float = START_TIME, sensors: SensorModel = SENSORS,
               effects: TruthEffects | None = None) -> Synthesis:
    """Synthesize what the sensors of the machine record during a task.

    Args:
        params: the machine (default: the bundled ``config/excavator_17t.yaml``).
        scenario: ``paper``, ``safe`` (see :mod:`.scenario`) or a :class:`TaskSpec`.
        rate: sampling rate of every sensor [Hz].
        cycles: number of back-to-back cycles.
        seed: seed of the noise, jitter and delays (same seed, same numbers).
        noise: False for ideal sensors: exact values, no quantisation, a uniform clock,
            no transport delay (for checking the chain against the truth).
        start: header stamp of t = 0 [s since the epoch].
        sensors: the transducer model.
        effects: what the truth adds to the core's model (friction, the cylinders' and
            the linkage's inertia, transducer offsets and gain errors); default none.
            The transducer errors are part of the machine: they apply with
            ``noise=False`` too.

    Returns:
        The recording with its ground truth.

    Raises:
        SynthesisError: an unknown scenario, a bad rate, cycle count or seed, or a task
            the machine cannot carry out (joint or stroke range, pressure).
    """
    params = params or load_params()
    spec = _spec(scenario)
    if not (isinstance(rate, (int, float)) and math.isfinite(rate)
            and RATE_RANGE[0] <= rate <= RATE_RANGE[1]):
        raise SynthesisError(f"rate {rate!r} Hz: must be within {RATE_RANGE[0]:g}.."
                             f"{RATE_RANGE[1]:g} Hz")
    if isinstance(cycles, bool) or not isinstance(cycles, int) or cycles < 1:
        raise SynthesisError(f"cycles {cycles!r}: must be a whole number >= 1")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise SynthesisError(f"seed {seed!r}: must be a whole number >= 0")
    effects = effects or TruthEffects()
    task = Task(params, spec, cycles, effects)
    count = int(math.floor(task.duration * rate + 1e-9)) + 1
    rng = np.random.default_rng(seed) if noise else None
    relative = sample_times(rng, count, float(rate), sensors)
    stamps = start + relative
    # The truth at the stamps as the messages carry them (t = stamp - start exactly).
    truth = task.evaluate(stamps - start)
    read_strokes = truth.strokes + np.array(effects.stroke_offset)
    true_pressures, frames = truth.pressures, None
    timing = effects.sensor_timing
    if timing.any:
        coloured = np.random.default_rng([seed, 20]) if rng is not None else None
        true_pressures, frames = transducer_pressures(truth.t, truth.pressures, timing,
                                                      coloured)
    read_pressures = (true_pressures * (1.0 + np.array(effects.pressure_gain))
                      + np.array(effects.pressure_offset))
    if rng is not None:
        strokes, pressures = measure(rng, read_strokes, read_pressures, sensors)
    else:
        strokes, pressures = read_strokes, read_pressures
    if frames is not None:
        pressures = hold_frames(pressures, frames)
    stroke_delay, pressure_delay = receive_delays(rng, count, float(rate), sensors)
    header_ns = stamp_ns(stamps)
    return Synthesis(
        params=params, spec=spec, rate=float(rate), cycles=cycles, seed=seed, noise=noise,
        start=start, stamps=stamps, strokes=strokes, pressures=pressures,
        stroke_recv_ns=header_ns + stroke_delay,
        pressure_recv_ns=header_ns[:, None] + pressure_delay,
        truth=truth, task=task, sensors=sensors, effects=effects,
        contacts=contact_forces(params.wheelbase, params.gauge, truth.force, truth.moment,
                                effects.support))


def _spec(scenario: str | TaskSpec) -> TaskSpec:
    if isinstance(scenario, TaskSpec):
        return scenario
    try:
        return SCENARIOS[scenario]
    except (KeyError, TypeError):
        raise SynthesisError(f"unknown scenario {scenario!r}; choose one of "
                             f"{', '.join(SCENARIOS)}") from None
