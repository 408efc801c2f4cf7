# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Whether two synthesized bags hold physically the same recording.

Two runs of ``railload synth`` with the same arguments draw the same random numbers
(one seeded PCG64 generator, basic arithmetic only), so everything made of them and of
integers is the same exactly: the topics, their types, the message counts, the bag
times, the header stamps, names and frame ids.  The float values go through the
forward model (numpy's transcendental functions and SIMD reductions, which are not
bit-identical across CPUs, or another implementation of the same physics), so they are
compared with a tolerance, :data:`RTOL` of each quantity's scale:

* A ground-truth value may differ by ``RTOL x scale``, the scale being the largest
  magnitude of that quantity over the reference bag (per joint for joint states; over
  the three components for a force or torque, so that a component that is zero up to
  rounding, such as cos(pi/2) x 10^5 N, is judged against the force it belongs to).
* A sensor reading is quantised: the recorded value is ``round(x / step) x step`` of an
  underlying value ``x`` (truth plus noise).  If ``x`` moves by a little, the reading
  stays on its level unless ``x`` sits that little from the boundary between two levels;
  then it moves by one whole step.  So a reading passes when it is on the same level,
  or on a neighbouring level while the remade run's underlying value lies within
  ``RTOL x scale`` of the boundary between the two (the reference's underlying value,
  within the same distance of it, may then have rounded the other way).  Anything else
  (two steps, one step far from a boundary) fails.

RTOL = 1e-6: below quantisation and noise by a wide margin for every quantity, so a
model that passes records the same as the reference wherever a sensor can see it: for a
20 MPa pressure 20 Pa (the step is 10 kPa, the noise 50 kPa), for a 2 m stroke 2 um
(step 50 um, noise 100 um), for a 0.6 rad swing 0.6 urad (step 50 urad), for a 32 kN m
torque 0.03 N m.  It is not bit-tight: it leaves room for the last bits (1e-16 relative)
and for an independent implementation of the same dynamics (1e-12 .. 1e-9 relative).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from railload_ros.cdr.typestore import typestore
from railload_ros.bagio.reader import iter_raw
from railload_ros.core.names import PRESSURE_LINES, pressure_topic
from railload_ros.synth import SENSORS

#: Tolerance on every float, as a fraction of the quantity's scale (see the module).
RTOL = 1e-6

#: Quantised readings: (topic, field) -> quantisation step of each element.
STEPS: dict[tuple[str, str], np.ndarray] = {
    ('/strokes', 'position'): np.array([SENSORS.swing_step] + [SENSORS.stroke_step] * 3),
    **{('/' + pressure_topic(line), 'fluid_pressure'): np.array([SENSORS.pressure_step])
       for line in PRESSURE_LINES},
}

#: Underlying (unquantised) readings of the remade run: (topic, field) -> (N, k) array.
Underlying = dict[tuple[str, str], np.ndarray]


@dataclasses.dataclass
class Topic:
    """One topic of a bag, decoded: exact parts and float fields (one row a message)."""

    msgtype: str
    bag_ns: list[int]
    exact: list[tuple]
    floats: dict[str, list[np.ndarray]]


def _leaves(value: object, path: str = '') -> Iterator[tuple[str, object]]:
    """(dotted path, value) of every leaf of a decoded message."""
    if dataclasses.is_dataclass(value):
        for field in dataclasses.fields(value):
            if field.name != '__msgtype__':
                yield from _leaves(getattr(value, field.name), f'{path}.{field.name}')
    elif isinstance(value, list):
        yield path, tuple(value)
    else:
        yield path, value


def decode_bag(path: Path) -> dict[str, Topic]:
    """Every message of a bag, decoded and split into exact and float parts."""
    store = typestore()
    topics: dict[str, Topic] = {}
    for message in iter_raw(path):
        topic = topics.setdefault(message.topic, Topic(message.msgtype, [], [], {}))
        topic.bag_ns.append(int(message.timestamp_ns))
        exact = []
        for leaf, value in _leaves(store.deserialize_cdr(message.raw, message.msgtype)):
            if isinstance(value, (float, np.ndarray)):
                topic.floats.setdefault(leaf[1:], []).append(np.atleast_1d(value))
            else:
                exact.append((leaf[1:], value))
        topic.exact.append(tuple(exact))
    return topics


def _scales(fields: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The scale of each float field: per element, over the three of a vector."""
    scales = {}
    for name, values in fields.items():
        scale = np.max(np.abs(values), axis=0)
        head, _, last = name.rpartition('.')
        if last in ('x', 'y', 'z') and all(f'{head}.{c}' in fields for c in 'xyz'):
            scale = np.max([np.max(np.abs(fields[f'{head}.{c}'])) for c in 'xyz'])
        scales[name] = np.broadcast_to(scale, values.shape[1:])
    return scales


def _quantised_problems(where: str, remade: np.ndarray, reference: np.ndarray,
                        step: np.ndarray, allowed: np.ndarray,
                        underlying: Callable[[], np.ndarray | None]) -> list[str]:
    """The readings that are neither on the reference's level nor one step off at a
    rounding boundary of the remade run's underlying value (see the module)."""
    levels = (remade - reference) / step
    if np.all(np.abs(levels) < 1e-6):
        return []
    one_step = np.abs(np.abs(levels) - 1.0) < 1e-6
    problems = [f'{where}[{i}, {j}]: {remade[i, j]!r} against {reference[i, j]!r}, '
                f'{levels[i, j]:.3g} steps' for i, j in zip(*np.nonzero(
                    (np.abs(levels) >= 1e-6) & ~one_step))]
    rows, columns = np.nonzero(one_step)
    values = underlying() if rows.size else None
    if rows.size and values is None:
        problems.append(f'{where}: {rows.size} readings one step off, no underlying values '
                        'to judge them')
    elif rows.size:
        x = values[rows, columns]
        boundary = (remade[rows, columns] + reference[rows, columns]) / 2
        off = np.abs(x - boundary)
        for i, j, distance in zip(rows, columns, off):
            if distance > allowed[j]:
                problems.append(f'{where}[{i}, {j}]: one step off, the underlying value '
                                f'{distance:.3g} from the rounding boundary '
                                f'(allowed {allowed[j]:.3g})')
    return problems


def bag_differences(remade: dict[str, Topic], reference: dict[str, Topic],
                    underlying: Callable[[], Underlying] | None = None) -> list[str]:
    """What makes ``remade`` another recording than ``reference`` (empty: the same).

    ``underlying`` gives the remade run's unquantised readings; it is called only if a
    reading is one step off (without it, such a reading is a difference).
    """
    if set(remade) != set(reference):
        return [f'topics {sorted(remade)} against {sorted(reference)}']
    cache: dict[str, Underlying] = {}

    def underlying_of(key: tuple[str, str]) -> np.ndarray | None:
        if underlying is None:
            return None
        if 'values' not in cache:
            cache['values'] = underlying()
        return cache['values'][key]

    problems = []
    for name, ref in reference.items():
        new = remade[name]
        if (new.msgtype, len(new.bag_ns)) != (ref.msgtype, len(ref.bag_ns)):
            problems.append(f'{name}: {len(new.bag_ns)} {new.msgtype} messages against '
                            f'{len(ref.bag_ns)} {ref.msgtype}')
            continue
        if new.bag_ns != ref.bag_ns:
            problems.append(f'{name}: other bag times')
        changed = [i for i, (a, b) in enumerate(zip(new.exact, ref.exact)) if a != b]
        if changed:
            problems.append(f'{name}: stamps, names or frame ids differ in message '
                            f'{changed[0]}: {new.exact[changed[0]]} against '
                            f'{ref.exact[changed[0]]}')
        ref_floats = {k: np.array(v) for k, v in ref.floats.items()}
        new_floats = {k: np.array(v) for k, v in new.floats.items()}
        if {k: v.shape for k, v in new_floats.items()} != \
                {k: v.shape for k, v in ref_floats.items()}:
            problems.append(f'{name}: other fields or array lengths')
            continue
        for field, scale in _scales(ref_floats).items():
            a, b = new_floats[field], ref_floats[field]
            allowed = RTOL * scale
            step = STEPS.get((name, field))
            if step is not None:
                problems += _quantised_problems(
                    f'{name} {field}', a, b, step, allowed,
                    lambda key=(name, field): underlying_of(key))
                continue
            rows, columns = np.nonzero(np.abs(a - b) > allowed)
            problems += [f'{name} {field}[{i}, {j}]: {a[i, j]!r} against {b[i, j]!r} '
                         f'(allowed {allowed[j]:.3g})' for i, j in zip(rows, columns)]
    return problems


def unquantised_readings(words: list[str]) -> Underlying:
    """The underlying readings of ``railload synth`` with these arguments (``synth
    --out ... --seed ...``): the same run with quantisation steps of 1e-12 m (rad) and
    1e-6 Pa, which change no random draw."""
    import argparse

    from railload_ros.cli.synth import add_arguments
    from railload_ros.core.params import load_params
    from railload_ros.synth import synthesize
    from railload_ros.synth.truth import load_effects

    parser = argparse.ArgumentParser()
    add_arguments(parser)
    args = parser.parse_args(words[1:])
    fine = dataclasses.replace(SENSORS, stroke_step=1e-12, swing_step=1e-12,
                               pressure_step=1e-6)
    run = synthesize(load_params(args.truth or args.params), scenario=args.scenario,
                     rate=args.rate, cycles=args.cycles, seed=args.seed, sensors=fine,
                     effects=load_effects(args.truth) if args.truth else None)
    return {('/strokes', 'position'): run.strokes,
            **{('/' + pressure_topic(line), 'fluid_pressure'): run.pressures[:, [column]]
               for column, line in enumerate(PRESSURE_LINES)}}
