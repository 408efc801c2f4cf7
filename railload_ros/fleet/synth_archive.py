# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A test archive: N machines x M shifts of synthesized recordings.

Each shift is one bag written by the synthesizer of ``railload synth``
(:mod:`railload_ros.synth`): ``<out>/machine_<m>/shift_<s>``, the topics under the
machine's namespace ``excavator_<m>`` (as a fleet records them), the scenario drawn per
shift from :data:`railload_ros.synth.SCENARIOS` (``paper`` lifts a wheel, ``safe`` does
not) and a seed of its own for the sensor noise, jitter and delays.  ``manifest.csv``
lists machine, shift, bag, scenario and seed.  The same arguments give the same bags.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Callable, NamedTuple

import numpy as np

from railload_ros.core.params import load_params
from railload_ros.synth import SCENARIOS, synthesize, write_bag

MANIFEST = 'manifest.csv'


class ShiftBag(NamedTuple):
    """One bag of the archive."""

    machine: int
    shift: int
    path: Path
    scenario: str
    seed: int


def plan_archive(out: Path, machines: int, shifts: int, *, seed: int = 0,
                 scenarios: tuple[str, ...] | None = None) -> list[ShiftBag]:
    """The bags :func:`write_archive` writes, without writing them."""
    names = scenarios or tuple(sorted(SCENARIOS))
    unknown = sorted(set(names) - set(SCENARIOS))
    if unknown:
        raise ValueError(f"unknown scenarios {', '.join(unknown)}")
    if machines < 1 or shifts < 1:
        raise ValueError('machines and shifts must be at least 1')
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f'seed {seed!r}: must be a whole number >= 0')
    draw = np.random.default_rng(seed)
    plan = []
    for machine in range(1, machines + 1):
        for shift in range(1, shifts + 1):
            scenario = names[int(draw.integers(len(names)))]
            bag_seed = int(draw.integers(2**31))
            plan.append(ShiftBag(machine, shift,
                                 out / f'machine_{machine:02d}' / f'shift_{shift:02d}',
                                 scenario, bag_seed))
    return plan


def write_archive(out: str | Path, machines: int, shifts: int, *, cycles: int = 1,
                  rate: float = 100.0, seed: int = 0, storage: str = 'mcap',
                  scenarios: tuple[str, ...] | None = None, params_path: str | None = None,
                  progress: Callable[[ShiftBag], None] | None = None) -> list[ShiftBag]:
    """Write the archive (module docstring); ``out`` must not exist or be empty.

    Raises:
        FileExistsError: ``out`` holds files already.
        ValueError: no machine or shift, or an unknown scenario.
        SynthesisError: the synthesizer cannot make a scenario on this machine.
    """
    out = Path(out)
    if out.exists() and any(out.iterdir()):
        raise FileExistsError(f"'{out}' is not empty; not writing an archive into it")
    plan = plan_archive(out, machines, shifts, seed=seed, scenarios=scenarios)
    params = load_params(params_path)
    # The first bag's synthesis checks rate and cycles before anything is written.
    first = synthesize(params, scenario=plan[0].scenario, rate=rate, cycles=cycles,
                       seed=plan[0].seed)
    out.mkdir(parents=True, exist_ok=True)
    for item in plan:
        synthesis = first if item is plan[0] else synthesize(
            params, scenario=item.scenario, rate=rate, cycles=cycles, seed=item.seed)
        item.path.parent.mkdir(parents=True, exist_ok=True)
        write_bag(synthesis, item.path, storage=storage,
                  namespace=f'excavator_{item.machine:02d}')
        if progress is not None:
            progress(item)
    with (out / MANIFEST).open('w', newline='', encoding='utf-8') as stream:
        writer = csv.writer(stream)
        writer.writerow(['machine', 'shift', 'bag', 'scenario', 'seed'])
        for item in plan:
            writer.writerow([item.machine, item.shift, item.path.relative_to(out).as_posix(),
                             item.scenario, item.seed])
    return plan
