# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A small Chain-consistent sensor bag for the node tests (until bags/ is filled).

The joints follow sines; the actuator torques are the inverse dynamics of that motion
with a known digging force W (core.dynamics.Dynamics.actuator_torques), turned into line
pressures by the hydraulics (core.hydraulics) and into cylinder strokes by the inverse
kinematics, so the chain run on the bag recovers the motion and W.  A strong upward W
in the middle of the bag lifts the right-hand wheels (the alarm must fire), before and
after it the machine stands safely.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from railload_ros.cdr.typestore import FLUID_PRESSURE, JOINT_STATE, WRENCH_STAMPED
from railload_ros.bagio.batches import fluid_pressure_batch, joint_state_batch, wrench_batch
from railload_ros.bagio.writer import BagWriter
from railload_ros.core.dynamics import Dynamics
from railload_ros.core.hydraulics import pressures_for_force, swing_pressures_for_torque
from railload_ros.core.kinematics import Geometry
from railload_ros.core.names import (
    JOINT_NAMES,
    PRESSURE_LINES,
    STROKE_NAMES,
    TRACK_FRAME,
    pressure_topic,
)
from railload_ros.core.params import MachineParams, load_params
from railload_ros.core.math_namespace import NUMPY

#: Stamps of the pressure lines relative to the strokes [s] (the join must cope).
LINE_OFFSETS = (0.0, 0.001, -0.002, 0.0, 0.003, -0.001, 0.002, 0.0)
BACK_PRESSURE = 1.0e6


def sensor_samples(params: MachineParams, *, rate: float = 100.0, duration: float = 6.0,
                   period: float = 6.0, start: float = 1000.0, lift_force: float = 40e3,
                   lift_window: tuple[float, float] = (2.0, 3.5)):
    """Stamps (N,), strokes (N, 4) in STROKE_NAMES order and pressures (N, 8)."""
    samples = motion(params, rate=rate, duration=duration, period=period, start=start,
                     lift_force=lift_force, lift_window=lift_window)
    return samples["stamps"], samples["strokes"], samples["pressures"]


def motion(params: MachineParams, *, rate: float = 100.0, duration: float = 6.0,
           period: float = 6.0, start: float = 1000.0, lift_force: float = 40e3,
           lift_window: tuple[float, float] = (2.0, 3.5)) -> dict[str, np.ndarray]:
    """The synthetic motion: stamps, strokes, pressures and the truth (theta, W)."""
    count = int(round(duration * rate))
    t = np.arange(count) / rate
    omega = 2.0 * np.pi / period
    centre = np.array([0.0, 0.15, -1.5, -1.0])
    amplitude = np.array([0.4, 0.25, 0.35, 0.5])
    phase = np.array([0.0, 0.7, 1.9, 0.3])
    arg = omega * t[:, None] * np.array([1.0, 1.0, 2.0, 1.5]) + phase
    speed = omega * np.array([1.0, 1.0, 2.0, 1.5])
    theta = centre + amplitude * np.sin(arg)
    rate_ = amplitude * speed * np.cos(arg)
    accel = -amplitude * speed ** 2 * np.sin(arg)
    # Upward digging force, smoothly switched on and off inside lift_window.
    a, b = lift_window
    ramp = np.clip((t - a) / 0.3, 0.0, 1.0) * np.clip((b - t) / 0.3, 0.0, 1.0)
    w_z = lift_force * np.sin(0.5 * np.pi * ramp) ** 2
    digging = (np.zeros(count), np.zeros(count), w_z)
    dynamics = Dynamics(params)
    torques, _ = dynamics.actuator_torques(tuple(theta.T), tuple(rate_.T), tuple(accel.T),
                                           digging, NUMPY)
    geometry = Geometry(params)
    c3, c4, c5 = geometry.strokes_from_angles(theta[:, 1], theta[:, 2], theta[:, 3], NUMPY)
    lever3, lever4, lever5, _, _ = geometry.levers(theta[:, 1], theta[:, 2], theta[:, 3],
                                                   c3, c4, c5, NUMPY)
    p21, p22 = swing_pressures_for_torque(params, torques[0], BACK_PRESSURE, NUMPY)
    p31, p32 = pressures_for_force(params.boom_cylinder, torques[1] / lever3,
                                   BACK_PRESSURE, NUMPY)
    p41, p42 = pressures_for_force(params.stick_cylinder, torques[2] / lever4,
                                   BACK_PRESSURE, NUMPY)
    p51, p52 = pressures_for_force(params.bucket_cylinder, torques[3] / lever5,
                                   BACK_PRESSURE, NUMPY)
    strokes = np.stack([theta[:, 0], c3, c4, c5], axis=1)
    pressures = np.stack([p21, p22, p31, p32, p41, p42, p51, p52], axis=1)
    return {"stamps": start + t, "strokes": strokes, "pressures": pressures,
            "theta": theta, "digging_force": np.stack(digging, axis=1)}


def write_sensor_bag(path: str | Path, params: MachineParams | None = None, *,
                     storage: str = "mcap", truth: bool = False, **kwargs) -> Path:
    """Write the synthetic sensor recording as a rosbag2 bag; return its path.

    The strokes list their names in a shuffled order; each pressure line is stamped a
    little off the strokes (LINE_OFFSETS) and received 1 ms after its stamp.  With
    ``truth`` the bag also holds ``truth/joint_states`` and ``truth/digging_force``.
    """
    params = params or load_params()
    samples = motion(params, **kwargs)
    stamps, strokes, pressures = samples["stamps"], samples["strokes"], samples["pressures"]
    order = [3, 0, 2, 1]
    names = [STROKE_NAMES[i] for i in order]
    batches = [joint_state_batch("strokes", stamps, names, strokes[:, order],
                                 recv_ns=np.rint((stamps + 0.0005) * 1e9).astype(np.int64))]
    for column, line in enumerate(PRESSURE_LINES):
        line_stamps = stamps + LINE_OFFSETS[column]
        batches.append(fluid_pressure_batch(
            pressure_topic(line), line_stamps, pressures[:, column],
            recv_ns=np.rint((line_stamps + 0.001) * 1e9).astype(np.int64)))
    path = Path(path)
    with BagWriter(path, storage=storage) as bag:
        bag.add_topic("strokes", JOINT_STATE, "sensor")
        for line in PRESSURE_LINES:
            bag.add_topic(pressure_topic(line), FLUID_PRESSURE, "sensor")
        if truth:
            bag.add_topic("truth/joint_states", JOINT_STATE, "reliable")
            bag.add_topic("truth/digging_force", WRENCH_STAMPED, "reliable")
            batches.append(joint_state_batch("truth/joint_states", stamps, JOINT_NAMES,
                                             samples["theta"]))
            batches.append(wrench_batch("truth/digging_force", stamps, TRACK_FRAME,
                                        samples["digging_force"]))
        bag.write_batches(*batches)
    return path
