# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Fixtures of the bagio tests: a small synthetic sensor recording written to a bag.

``small_bag(path, storage=..., namespace=...)`` writes 300 samples at 100 Hz of strokes
(names shuffled in some messages, a few broken messages, varying frame ids), the eight
pressures (one line at half rate) and the synthesizer's ground truth, and returns what
was written, so a test can hold what it reads against it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import pytest

from railload_ros.cdr.typestore import (
    FLUID_PRESSURE,
    fluid_pressure_msg,
    JOINT_STATE,
    joint_state_msg,
    stamp_ns,
    WRENCH_STAMPED,
    wrench_stamped_msg,
)
from railload_ros.bagio.batches import fluid_pressure_batch, wrench_batch
from railload_ros.bagio.writer import BagWriter
from railload_ros.core.names import JOINT_NAMES, PRESSURE_LINES, pressure_topic, STROKE_NAMES

RATE_HZ = 100.0
SAMPLES = 300
START_S = 1_700_000_000.123456789
#: strokes messages that must be read as invalid, and why.
BAD_STROKES = {
    50: 'duplicate name',
    51: 'position shorter than names',
    52: 'unknown name',
    53: 'missing name',
}
#: A pressure line recorded at half rate.
HALF_RATE_LINE = 'boom_rod'


@dataclass
class Written:
    """What ``small_bag`` wrote."""

    path: Path
    namespace: str
    stamps: np.ndarray
    """Float stamps given to the writer, (N,)."""
    stroke_recv_ns: np.ndarray
    strokes: np.ndarray
    """(N, 4) in STROKE_NAMES order, NaN in the bad rows."""
    stroke_valid: np.ndarray
    shuffled: np.ndarray
    """Rows whose names were written in another order."""
    pressures: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]
    """line -> (float stamps, recv_ns, Pa)."""
    truth_position: np.ndarray
    truth_velocity: np.ndarray
    truth_effort: np.ndarray
    digging_force: np.ndarray
    load_force: np.ndarray
    load_torque: np.ndarray


def _stroke_message(i: int, t: float, values: np.ndarray, rng: np.random.Generator,
                    shuffled: list[int]) -> object:
    names = list(STROKE_NAMES)
    position = list(values)
    frame_id = ('', 'base', 'excavator_frame_long')[i % 3]
    velocity: list[float] = []
    if i % 11 == 0:
        velocity = [0.1 * k for k in range(4)]
    if i in BAD_STROKES:
        reason = BAD_STROKES[i]
        if reason == 'duplicate name':
            names[1] = names[0]
        elif reason == 'position shorter than names':
            position = position[:3]
        elif reason == 'unknown name':
            names[3] = 'arm_cylinder'
        elif reason == 'missing name':
            names, position = names[:3], position[:3]
    elif i % 7 == 3:
        order = rng.permutation(4)
        if np.all(order == np.arange(4)):
            order = order[::-1]
        names = [names[k] for k in order]
        position = [position[k] for k in order]
        velocity = [velocity[k] for k in order] if velocity else velocity
        shuffled.append(i)
    return joint_state_msg(t, names, position, velocity=velocity, frame_id=frame_id)


def write_small_bag(path: Path, *, storage: str = 'mcap', namespace: str = '',
                    truth: bool = True) -> Written:
    """Write the small recording (see the module docstring)."""
    rng = np.random.default_rng(7)
    prefix = f'{namespace.strip("/")}/' if namespace.strip('/') else ''
    stamps = START_S + np.arange(SAMPLES) / RATE_HZ
    stamp_ns_all = stamp_ns(stamps)
    strokes_true = np.column_stack([
        0.4 * np.sin(np.arange(SAMPLES) * 0.05),
        2.0 + 0.001 * np.arange(SAMPLES),
        2.5 - 0.0005 * np.arange(SAMPLES),
        1.5 + 0.2 * np.cos(np.arange(SAMPLES) * 0.03),
    ])
    stroke_recv_ns = stamp_ns_all + 250_000 + np.arange(SAMPLES)
    valid = np.ones(SAMPLES, dtype=bool)
    valid[list(BAD_STROKES)] = False
    expected_strokes = np.where(valid[:, None], strokes_true, np.nan)

    shuffled: list[int] = []
    items: list[tuple[int, int, str, object]] = []  # (recv_ns, seq, topic, msg)
    for i, t in enumerate(stamps):
        items.append((int(stroke_recv_ns[i]), 0, prefix + 'strokes',
                      _stroke_message(i, float(t), strokes_true[i], rng, shuffled)))

    pressures = {}
    batches = []
    for k, line in enumerate(PRESSURE_LINES):
        rows = np.arange(0, SAMPLES, 2) if line == HALF_RATE_LINE else np.arange(SAMPLES)
        pa = 1e6 * (k + 1) + 1e3 * rows + 0.25
        recv = stamp_ns_all[rows] + 400_000 + k
        pressures[line] = (stamps[rows], recv, pa)
        topic = prefix + pressure_topic(line)
        if k % 2:  # half of the lines through the numpy encoder, half message by message
            batches.append(fluid_pressure_batch(topic, stamps[rows], pa, frame_id=line,
                                                recv_ns=recv))
        else:
            for j, row in enumerate(rows):
                items.append((int(recv[j]), 1 + k, topic,
                              fluid_pressure_msg(float(stamps[row]), pa[j], frame_id=line)))

    angles = np.column_stack([np.sin(stamps - START_S + k) for k in range(4)])
    rates = np.cos(angles)
    torques = 1e4 * angles
    digging = np.column_stack([1e3 * np.arange(SAMPLES), -5.0 * np.ones(SAMPLES),
                               2e2 * np.ones(SAMPLES)])
    load_force = np.column_stack([np.ones(SAMPLES), 2 * np.ones(SAMPLES),
                                  -1.7e5 + np.arange(SAMPLES)])
    load_torque = np.column_stack([3e3 * np.ones(SAMPLES), -np.arange(SAMPLES) * 1.0,
                                   np.zeros(SAMPLES)])
    if truth:
        for i, t in enumerate(stamps):
            items.append((int(stamp_ns_all[i]) + 100, 20, prefix + 'truth/joint_states',
                          joint_state_msg(float(t), JOINT_NAMES, angles[i], rates[i],
                                          torques[i])))
            items.append((int(stamp_ns_all[i]) + 100, 21, prefix + 'truth/digging_force',
                          wrench_stamped_msg(float(t), 'track_center', digging[i])))
        batches.append(wrench_batch(prefix + 'truth/load/total', stamps, 'track_center',
                                    load_force, load_torque, recv_ns=stamp_ns_all + 100))

    with BagWriter(path, storage=storage) as bag:  # type: ignore[arg-type]
        bag.add_topic(prefix + 'strokes', JOINT_STATE, 'sensor')
        for line in PRESSURE_LINES:
            bag.add_topic(prefix + pressure_topic(line), FLUID_PRESSURE, 'sensor')
        if truth:
            bag.add_topic(prefix + 'truth/joint_states', JOINT_STATE, 'reliable')
            bag.add_topic(prefix + 'truth/digging_force', WRENCH_STAMPED, 'reliable')
            bag.add_topic(prefix + 'truth/load/total', WRENCH_STAMPED, 'reliable')
        for recv, _seq, topic, msg in sorted(items, key=lambda x: (x[0], x[1])):
            bag.write(topic, recv, msg)
        bag.write_batches(*batches)

    return Written(
        path=path, namespace=prefix, stamps=stamps, stroke_recv_ns=stroke_recv_ns,
        strokes=expected_strokes, stroke_valid=valid, shuffled=np.array(shuffled),
        pressures=pressures, truth_position=angles, truth_velocity=rates,
        truth_effort=torques, digging_force=digging, load_force=load_force,
        load_torque=load_torque,
    )


@pytest.fixture
def small_bag(tmp_path: Path) -> Callable[..., Written]:
    """A function writing the small recording into the test's tmp folder."""
    def make(name: str = 'small', **kwargs: object) -> Written:
        return write_small_bag(tmp_path / name, **kwargs)  # type: ignore[arg-type]
    return make
