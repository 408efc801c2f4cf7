"""A small forward model of a paper-like manipulation cycle, written to a bag.

For the analysis tests and the reading benchmark when the project's synthesizer
(``railload_ros.synth``) is not at hand: joint angles from keyframes -> digging
resistance W (soil while digging, the payload's weight and inertia while carrying) ->
actuator torques by the core's inverse dynamics (``Dynamics.actuator_torques``) ->
line pressures (``core.hydraulics``) and cylinder lengths
(``Geometry.strokes_from_angles``), with sensor noise; plus the ground truth topics
``truth/joint_states``, ``truth/digging_force`` and ``truth/load/total`` that the
synthesizer writes.  It is the same arithmetic as the analysis run backwards, so it
checks the analysis' plumbing (join, filters, intervals, CSV) rather than the physics.

Timeline of one cycle (s, after the paper's section 4): digging at theta2 = 0 until
5.2, the lift out of the channel 5.2-6.6, the swing out 5.6-14.5 to ``unload_angle``
with an abrupt stop, unloading 15-17, the swing back 18-23, the approach to the next
cut until ``CYCLE_S``.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from os import PathLike
from pathlib import Path

import numpy as np

from railload_ros.bagio.messages import FLUID_PRESSURE, JOINT_STATE, WRENCH_STAMPED
from railload_ros.bagio.reader import (
    STROKES_TOPIC,
    TRUTH_DIGGING_FORCE_TOPIC,
    TRUTH_JOINT_STATES_TOPIC,
    TRUTH_LOAD_TOTAL_TOPIC,
)
from railload_ros.bagio.writer import (
    BagWriter,
    fluid_pressure_batch,
    joint_state_batch,
    wrench_batch,
)
from railload_ros.core.dynamics import Dynamics
from railload_ros.core.hydraulics import pressures_for_force, swing_pressures_for_torque
from railload_ros.core.kinematics import Geometry
from railload_ros.core.names import (
    JOINT_NAMES,
    PRESSURE_LINES,
    pressure_topic,
    STROKE_NAMES,
    TRACK_FRAME,
)
from railload_ros.core.params import MachineParams
from railload_ros.core.xp import NUMPY

#: Length of one cycle [s].
CYCLE_S = 25.0

#: Keyframes (t [s], theta3, theta4, theta5 [rad]) of the boom, stick and bucket.
_ARM_KEYS = (
    (0.0, 0.15, -1.49, 0.07),     # bucket at the far end of the cut, tip ~ -0.3 m
    (2.5, -0.116, -1.289, -0.732),  # deepest, tip ~ -1.5 m
    (4.6, -0.078, -1.80, -0.75),  # dragged in
    (5.2, -0.078, -1.93, -1.30),  # curled: full bucket
    (6.6, 0.42, -1.83, -1.90),    # lifted out of the channel (abrupt)
    (14.5, 0.682, -0.797, -2.25),  # raised to the unloading height ~ 4 m
    (15.0, 0.682, -0.797, -2.25),
    (17.0, 0.682, -0.797, -0.60),  # bucket opened: empty
    (18.0, 0.682, -0.797, -0.60),
    (23.0, 0.15, -1.40, -0.20),   # swung back and lowered
    (25.0, 0.15, -1.49, 0.07),
)


@dataclass
class DemoCycle:
    """What :func:`simulate` computed (arrays of N samples)."""

    stamps: np.ndarray            # (N,) [s]
    theta: np.ndarray             # (N, 4) truth
    rate: np.ndarray
    accel: np.ndarray
    torque: np.ndarray            # (N, 4) actuator torques [N*m]
    digging_force: np.ndarray     # (N, 3) truth W [N]
    force: np.ndarray             # (N, 3) truth F_I [N]
    moment: np.ndarray            # (N, 3) truth M_I [N*m]
    strokes: np.ndarray           # (N, 4) measured
    pressures: np.ndarray         # (N, 8) measured [Pa]


def _arm_keys(hard: bool) -> tuple:
    """The keyframes; the gentle cycle curls and lifts over twice the time."""
    if hard:
        return _ARM_KEYS
    gentle = {4.6: 4.2, 5.2: 5.4, 6.6: 8.0}
    return tuple((gentle.get(key[0], key[0]),) + key[1:] for key in _ARM_KEYS)


def _smooth(u: np.ndarray) -> np.ndarray:
    """Quintic smoothstep 0 -> 1 with zero slope and curvature at both ends."""
    u = np.clip(u, 0.0, 1.0)
    return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)


def _keyframed(t: np.ndarray, keys: tuple) -> np.ndarray:
    """Values (N, k) through keyframes (t, v1..vk) with quintic blends between them."""
    times = np.array([key[0] for key in keys])
    values = np.array([key[1:] for key in keys])
    index = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
    u = (t - times[index]) / (times[index + 1] - times[index])
    blend = _smooth(u)[:, None]
    return values[index] + blend * (values[index + 1] - values[index])


def _swing(t: np.ndarray, unload_angle: float, *, abrupt: float) -> np.ndarray:
    """theta2: out 5.6-14.5 s, back 18-23 s; ``abrupt`` = length of the stop ramp [s]."""
    out = _ramp_profile(t, 5.6, 14.5, accel_time=0.9, stop_time=abrupt)
    back = _ramp_profile(t, 18.0, 23.0, accel_time=1.2, stop_time=1.2)
    return unload_angle * (out - back)


def _ramp_profile(t: np.ndarray, begin: float, end: float, *, accel_time: float,
                  stop_time: float) -> np.ndarray:
    """0 -> 1 between begin and end with a smooth trapezoidal speed profile (t within
    one cycle)."""
    grid = np.linspace(0.0, CYCLE_S, 20001)
    speed = (_smooth((grid - begin) / accel_time)
             - _smooth((grid - (end - stop_time)) / stop_time))
    area = np.concatenate(([0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(grid))))
    return np.interp(t, grid, np.clip(area / area[-1], 0.0, 1.0))


def simulate(params: MachineParams, *, rate_hz: float = 100.0, cycles: int = 1,
             scenario: str = "paper", seed: int = 1, start_s: float = 1_700_000_000.0
             ) -> DemoCycle:
    """The cycle's truth and its sensor readings.

    Args:
        params: the machine.
        rate_hz: sample rate of every sensor.
        cycles: repetitions of the cycle.
        scenario: ``paper`` (hard digging and an abrupt stop: a wheel lifts) or ``safe``
            (the same motion with gentle digging and a soft stop).
        seed: of the sensor noise.
        start_s: stamp of the first sample.
    """
    if scenario not in ("paper", "safe"):
        raise ValueError(f"unknown scenario {scenario!r}")
    hard = scenario == "paper"
    count = int(round(CYCLE_S * cycles * rate_hz))
    t = np.arange(count) / rate_hz
    local = np.mod(t, CYCLE_S)
    arm = _keyframed(local, _arm_keys(hard))
    theta2 = _swing(local, math.radians(30.0), abrupt=0.5 if hard else 1.5)
    theta = np.column_stack([theta2, arm])
    rate = np.gradient(theta, t, axis=0)
    accel = np.gradient(rate, t, axis=0)

    geometry = Geometry(params)
    dynamics = Dynamics(params, geometry)
    edge = geometry.edge_position(*theta[:, 1:].T, NUMPY)
    psi = params.zero_yaw + theta2
    edge_xyz = np.column_stack([
        params.swing_axis[0] + edge.real * np.cos(psi),
        params.swing_axis[1] + edge.real * np.sin(psi),
        params.swing_axis[2] + edge.imag])
    edge_accel = np.gradient(np.gradient(edge_xyz, t, axis=0), t, axis=0)

    # Soil while digging (0.3-5.2 s): resistance outward along the plane and a vertical
    # push that turns from up (the bucket forced in) to down (the bucket tearing out).
    strength = 1.0 if hard else 0.35
    digging = _smooth((local - 0.3) / 0.8) * (1.0 - _smooth((local - 4.6) / 0.6))
    w_out = strength * 30e3 * digging
    w_up = strength * (30e3 * np.exp(-((local - 2.5) / 0.9) ** 2)
                       - 25e3 * np.exp(-((local - 4.3) / 0.5) ** 2)) * digging
    w_side = 1.5e3 * strength * np.sin(local) * digging
    cos_psi, sin_psi = np.cos(psi), np.sin(psi)
    soil = np.column_stack([w_out * cos_psi - w_side * sin_psi,
                            w_out * sin_psi + w_side * cos_psi, w_up])
    # Payload: filled while curling, carried, dumped while the bucket opens.
    payload = params.payload_capacity * (_smooth((local - 4.2) / 1.0)
                                         - _smooth((local - 15.2) / 1.6))
    gravity = np.array(params.gravity)
    digging_force = soil + payload[:, None] * (gravity[None, :] - edge_accel)

    torques, loads = dynamics.actuator_torques(tuple(theta.T), tuple(rate.T), tuple(accel.T),
                                               tuple(digging_force.T), NUMPY)
    c3, c4, c5 = geometry.strokes_from_angles(*theta[:, 1:].T, NUMPY)
    lever3, lever4, lever5, _, _ = geometry.levers(*theta[:, 1:].T, c3, c4, c5, NUMPY)
    back = 1.2e6
    p21, p22 = swing_pressures_for_torque(params, torques[0], back, NUMPY)
    p31, p32 = pressures_for_force(params.boom_cylinder, torques[1] / lever3, back, NUMPY)
    p41, p42 = pressures_for_force(params.stick_cylinder, torques[2] / lever4, back, NUMPY)
    p51, p52 = pressures_for_force(params.bucket_cylinder, torques[3] / lever5, back, NUMPY)

    rng = np.random.default_rng(seed)
    strokes = np.column_stack([theta2, c3, c4, c5])
    strokes = strokes + rng.normal(0.0, [2e-4, 1e-4, 1e-4, 1e-4], strokes.shape)
    pressures = np.column_stack([p21, p22, p31, p32, p41, p42, p51, p52])
    pressures = np.clip(pressures + rng.normal(0.0, 2e4, pressures.shape), 0.0, None)
    return DemoCycle(stamps=start_s + t, theta=theta, rate=rate, accel=accel,
                     torque=np.column_stack(torques), digging_force=digging_force,
                     force=np.column_stack(loads.force), moment=np.column_stack(loads.moment),
                     strokes=strokes, pressures=pressures)


def write_bag(path: str | PathLike[str], params: MachineParams, *, rate_hz: float = 100.0,
              cycles: int = 1, scenario: str = "paper", seed: int = 1,
              storage: str = "mcap", truth: bool = True, namespace: str = ""
              ) -> DemoCycle:
    """Simulate (:func:`simulate`) and write a rosbag2 folder of the sensors and truth.

    Args:
        path: the new bag folder.
        namespace: prefix of every topic (``excavator_7``), '' for the root.
        truth: also write the ``truth/*`` topics.
        others: as :func:`simulate`.

    Returns:
        The simulated cycle.
    """
    cycle = simulate(params, rate_hz=rate_hz, cycles=cycles, scenario=scenario, seed=seed)
    prefix = f"/{namespace.strip('/')}/" if namespace.strip("/") else "/"
    stamps = cycle.stamps
    recv = np.round(stamps * 1e9).astype(np.int64)
    batches = [joint_state_batch(prefix + STROKES_TOPIC, stamps, STROKE_NAMES, cycle.strokes,
                                 frame_id="excavator", recv_ns=recv + 150_000)]
    for index, line in enumerate(PRESSURE_LINES):
        batches.append(fluid_pressure_batch(prefix + pressure_topic(line), stamps,
                                            cycle.pressures[:, index], frame_id=line,
                                            recv_ns=recv + 200_000 + 1000 * index))
    if truth:
        batches.append(joint_state_batch(prefix + TRUTH_JOINT_STATES_TOPIC, stamps,
                                         JOINT_NAMES, cycle.theta, velocity=cycle.rate,
                                         effort=cycle.torque, recv_ns=recv + 100_000))
        batches.append(wrench_batch(prefix + TRUTH_DIGGING_FORCE_TOPIC, stamps, TRACK_FRAME,
                                    cycle.digging_force, recv_ns=recv + 100_000))
        batches.append(wrench_batch(prefix + TRUTH_LOAD_TOTAL_TOPIC, stamps, TRACK_FRAME,
                                    cycle.force, cycle.moment, recv_ns=recv + 100_000))
    with BagWriter(Path(path), storage=storage) as bag:  # type: ignore[arg-type]
        bag.add_topic(prefix + STROKES_TOPIC, JOINT_STATE, "sensor")
        for line in PRESSURE_LINES:
            bag.add_topic(prefix + pressure_topic(line), FLUID_PRESSURE, "sensor")
        if truth:
            bag.add_topic(prefix + TRUTH_JOINT_STATES_TOPIC, JOINT_STATE, "reliable")
            bag.add_topic(prefix + TRUTH_DIGGING_FORCE_TOPIC, WRENCH_STAMPED, "reliable")
            bag.add_topic(prefix + TRUTH_LOAD_TOTAL_TOPIC, WRENCH_STAMPED, "reliable")
        bag.write_batches(*batches)
    return cycle
