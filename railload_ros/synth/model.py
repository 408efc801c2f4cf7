# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The forward model: task -> joint motion, W -> actuator torques -> strokes and pressures.

For every sample time t (the jittered stamps of the sensors):

1. the prescribed motion theta2..theta5(t) with its exact rates and accelerations
   (piecewise quintic profiles through the task's key poses, :mod:`.trajectory`);
2. the external force on the bucket at the cutting edge, in track_center,
   W = W_soil + m(t) (g - u_edge): the soil's resistance while digging plus the weight
   and d'Alembert force of the carried material (docs/interfaces.md), plus the rope's
   force of a load on a hook at the edge (:mod:`.pendulum`).  With the truth's
   ``load_body`` the material is a body in the bucket instead (Pinocchio computes its
   gravity and inertia) and W = W_soil + the resultant of its wrench on the bucket; the
   wrench's moment about the edge is not in W;
3. the synthesizer's own inverse dynamics (:mod:`.truth`, Pinocchio; no code shared
   with the core's model): the swing torque and the cylinder forces that move the
   machine and the load on the track (F_I, M_I, the ground truth);
4. the synthesizer's own hydraulics (:mod:`.truth.hydraulic_drives`): friction, chamber
   pressures with a slowly varying back pressure on the unloaded side, line losses to
   the transducers; strokes as the pin-to-pin distances of the truth model (the swing
   "stroke" is theta2 itself).

:mod:`.sensors` then adds transducer noise, quantisation and clock jitter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from scipy.interpolate import PchipInterpolator

from railload_ros.core.params import MachineParams
from railload_ros.synth import pendulum
from railload_ros.synth.scenario import TaskSpec
from railload_ros.synth.trajectory import Knot, Profile, ramp_knots
from railload_ros.synth.truth import ClosureError, TruthEffects, TruthModel
from railload_ros.synth.truth.contacts import linear_wheel_loads
from railload_ros.synth.truth.hydraulic_drives import seal_grid

#: Margin kept from the ends of every cylinder's stroke [m] and every joint range [rad].
STROKE_MARGIN = 0.010
ANGLE_MARGIN = math.radians(1.0)
#: Time step of the hook load's pendulum [s].
HOOK_STEP = 0.02
#: Back pressure on the unloaded side of each drive: mean, amplitude [Pa], period [s],
#: phase [rad] (drives: swing, boom, stick, bucket).
BACK_PRESSURE_MEAN = 2.0e6
BACK_PRESSURE_WAVES = ((0.35e6, 9.7, 0.4), (0.40e6, 13.1, 1.9), (0.30e6, 11.3, 3.1),
                       (0.35e6, 7.9, 5.0))


class SynthesisError(ValueError):
    """The task cannot be carried out by this machine (range, reach or pressure)."""


@dataclass
class Truth:
    """The noiseless state of the machine at N sample times (arrays with N rows)."""

    t: np.ndarray              # (N,) s from the start of the task
    theta: np.ndarray          # (N, 4) theta2..theta5 [rad]
    rate: np.ndarray           # (N, 4) [rad/s]
    accel: np.ndarray          # (N, 4) [rad/s^2]
    torque: np.ndarray         # (N, 4) hydraulic torques tau2..tau5 [N*m] (with friction)
    edge: np.ndarray           # (N, 3) cutting edge in track_center [m]
    edge_accel: np.ndarray     # (N, 3) [m/s^2]
    soil_force: np.ndarray     # (N, 3) the soil's part of W [N]
    payload_mass: np.ndarray   # (N,) material in the bucket [kg]
    digging_force: np.ndarray  # (N, 3) W in track_center [N]
    force: np.ndarray          # (N, 3) F_I [N]
    moment: np.ndarray         # (N, 3) M_I about O [N*m]
    static_force: np.ndarray   # (N, 3) F_Is
    static_moment: np.ndarray  # (N, 3) M_Is
    strokes: np.ndarray        # (N, 4) ideal sensor readings (STROKE_NAMES order)
    pressures: np.ndarray      # (N, 8) ideal line pressures [Pa] (PRESSURE_LINES order)
    cylinder_force: np.ndarray  # (N, 3) boom, stick, bucket drive forces [N] (hydraulic)
    net_force: np.ndarray | None = None         # (N, 4) what moves the machine (no friction)
    friction: np.ndarray | None = None          # (N, 4) the drives' friction
    chamber_pressures: np.ndarray | None = None  # (N, 8) before the line losses [Pa]
    flows: np.ndarray | None = None             # (N, 8) into each chamber [m^3/s]
    swing_loss: np.ndarray | None = None        # (N,) the swing drive's efficiency loss [W]


class Task:
    """A task (:class:`TaskSpec`) laid out over ``cycles`` back-to-back cycles.

    Builds the joint profiles, the soil and payload profiles, and calibrates the
    near-tipping soil force of each cycle (``TaskSpec.tip_time``) on the machine that
    carries the task out: ``params`` with the truth ``effects``.
    """

    def __init__(self, params: MachineParams, spec: TaskSpec, cycles: int = 1,
                 effects: TruthEffects | None = None):
        if cycles < 1:
            raise SynthesisError(f"cycles = {cycles}: at least one cycle")
        self.params = params
        self.spec = spec
        self.cycles = cycles
        self.model = TruthModel(params, effects)
        self.duration = cycles * spec.period
        self.payload = params.payload_capacity * spec.fill_fraction
        self._build_motion()
        self.swing_of_hook = self._build_hook()
        self.tip_up_forces = [self._calibrate(k) for k in range(cycles)]
        self._build_soil()
        self._seals = None

    # ------------------------------------------------------------------ motion
    def dig_plane(self, cycle: int) -> float:
        """Swing angle theta2 of the digging plane of a cycle [rad]."""
        planes = self.spec.dig_planes
        return math.radians(planes[cycle % len(planes)])

    def _arm_poses(self) -> list[tuple[float, tuple[float, float, float], tuple]]:
        poses = []
        previous = None
        for key in self.spec.arm:
            angles = tuple(math.radians(a) for a in (key.boom, key.stick, key.bucket))
            if key.delta:
                if previous is None:
                    raise SynthesisError(f"task '{self.spec.name}': the first arm key "
                                         "cannot be relative")
                angles = tuple(a + b for a, b in zip(previous, angles))
            rates = tuple(None if r is None else math.radians(r)
                          for r in (key.rates or (None, None, None)))
            poses.append((key.t, angles, rates))
            previous = angles
        first, last = poses[0], poses[-1]
        period = self.spec.period
        if abs(first[0]) > 1e-12 or abs(last[0] - period) > 1e-12:
            raise SynthesisError(f"task '{self.spec.name}': the arm keys must run from 0 to "
                                 f"{period} s")
        if max(abs(a - b) for a, b in zip(first[1], last[1])) > 1e-9:
            raise SynthesisError(f"task '{self.spec.name}': the last arm key must repeat the "
                                 "first (cycles join)")
        return poses

    def _build_motion(self) -> None:
        spec, period = self.spec, self.spec.period
        poses = self._arm_poses()
        joint_knots: list[list[Knot]] = [[], [], []]
        swing_knots: list[Knot] = []
        for cycle in range(self.cycles):
            offset = cycle * period
            for index, (t, pose, rates) in enumerate(poses):
                if cycle > 0 and index == 0:
                    continue  # the previous cycle's last key
                boundary = index in (0, len(poses) - 1)
                for joint in range(3):
                    rate = 0.0 if boundary else rates[joint]
                    joint_knots[joint].append(Knot(offset + t, pose[joint], rate))
            dig = self.dig_plane(cycle)
            unload = math.radians(spec.unload_plane)
            following = self.dig_plane(cycle + 1)
            out, back = spec.swing_out, spec.swing_back
            cycle_knots = [Knot(offset, dig, 0.0)]
            for swing, start, stop in ((out, dig, unload), (back, unload, following)):
                cycle_knots += ramp_knots(
                    offset + swing.start, start, offset + swing.stop, stop,
                    accel_time=swing.accel_time, decel_time=swing.decel_time,
                    start_rate=_radians(swing.start_rate), stop_rate=_radians(swing.stop_rate))
            cycle_knots.append(Knot(offset + period, following, 0.0))
            if cycle > 0:
                cycle_knots = cycle_knots[1:]
            swing_knots += _dedupe(cycle_knots)
        self.swing = Profile.from_knots(swing_knots, method="monotone")
        self.joints = [Profile.from_knots(knots) for knots in joint_knots]
        mass_knots: list[Knot] = []
        fill0, fill1 = spec.fill
        dump0, dump1 = spec.dump
        # A load that leaves only after the next cycle's begins to fill (the calibration
        # routine's, held across its ends) stays in the bucket from cycle to cycle.
        held = dump1 >= fill0 + period
        for cycle in range(self.cycles):
            offset = cycle * period
            if cycle == 0 or not held:
                mass_knots += [Knot(offset + fill0, 0.0, 0.0),
                               Knot(offset + fill1, self.payload, 0.0)]
            if cycle == self.cycles - 1 or not held:
                mass_knots += [Knot(offset + dump0, self.payload, 0.0),
                               Knot(offset + dump1, 0.0, 0.0)]
        self.mass = Profile.from_knots(mass_knots, method="monotone")

    # ------------------------------------------------------------------ hook
    def hook_share(self, t: np.ndarray) -> np.ndarray:
        """The rope's share of the hook load (0 on the ground, 1 hanging) at ``t``."""
        hook = self.spec.hook
        phase = np.asarray(t, dtype=float) - self.spec.period * np.floor(
            np.asarray(t, dtype=float) / self.spec.period)
        times = (hook.pick[0], hook.pick[1], hook.release[0], hook.release[1])
        return np.interp(phase, times, (0.0, 1.0, 1.0, 0.0))

    def _build_hook(self) -> pendulum.Swing | None:
        """The hook load's swing over the whole task (:mod:`.pendulum`), from the eye's
        (cutting edge's) motion on a grid of HOOK_STEP."""
        hook = self.spec.hook
        if hook is None:
            return None
        grid = np.linspace(0.0, self.duration, int(round(self.duration / HOOK_STEP)) + 1)
        motion = self._kinematics(*self.motion(grid))
        phase = grid - self.spec.period * np.floor(grid / self.spec.period)
        hanging = (phase <= hook.pick[1]) | (phase >= hook.release[1])
        return pendulum.swing(grid, motion.edge_accel, hanging, mass=hook.mass,
                              rope=hook.rope, gravity=np.array(self.params.gravity),
                              drag=hook.drag)

    def hook_force(self, t: np.ndarray, edge_accel: np.ndarray) -> np.ndarray:
        """(N, 3) the rope's force on the bucket at the edge [N] (zero without a hook)."""
        if self.swing_of_hook is None:
            return np.zeros((len(t), 3))
        return self.swing_of_hook.force(np.asarray(t, dtype=float), edge_accel,
                                        self.hook_share(t))

    def motion(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """theta, rate, accel (N, 4) at the times ``t`` [s]."""
        t = np.asarray(t, dtype=float)
        columns = [self.swing(t)] + [profile(t) for profile in self.joints]
        theta = np.stack([c[0] for c in columns], axis=1)
        rate = np.stack([c[1] for c in columns], axis=1)
        accel = np.stack([c[2] for c in columns], axis=1)
        return theta, rate, accel

    # ------------------------------------------------------------------ soil
    def _soil_knots(self, cycle: int, tip_up: float | None) -> list[list[Knot]]:
        spec = self.spec
        offset = cycle * spec.period
        knots: list[list[Knot]] = [[], [], []]
        last = len(spec.soil) - 1
        for index, key in enumerate(spec.soil):
            if cycle > 0 and index == 0:
                continue
            up = key.up
            if tip_up is not None and _is_tip_key(spec, key.t):
                up = tip_up
            rate = 0.0 if index in (0, last) else None
            for component, value in enumerate((key.along, key.across, up)):
                knots[component].append(Knot(offset + key.t, value, rate))
        return knots

    def _build_soil(self) -> None:
        knots: list[list[Knot]] = [[], [], []]
        for cycle in range(self.cycles):
            for component, extra in enumerate(self._soil_knots(cycle,
                                                               self.tip_up_forces[cycle])):
                knots[component] += extra
        self.soil = [Profile.from_knots(component, method="monotone") for component in knots]

    def soil_force(self, t: np.ndarray, theta2: np.ndarray) -> np.ndarray:
        """The soil's resistance on the bucket in track_center (N, 3) [N]."""
        along, across, up = (profile(t)[0] for profile in self.soil)
        psi = self.params.zero_yaw + theta2
        cos_psi, sin_psi = np.cos(psi), np.sin(psi)
        return np.stack([along * cos_psi - across * sin_psi,
                         along * sin_psi + across * cos_psi, up], axis=1)

    def _calibrate(self, cycle: int) -> float | None:
        """Upward soil force at ``tip_time`` that leaves the lightest wheel the force
        unloads at ``tip_fraction`` of the nominal wheel load, by the truth's own
        contacts (:mod:`.truth.contacts`, every wheel still on its rail)."""
        spec = self.spec
        if spec.tip_time is None:
            return None
        t = np.array([cycle * spec.period + spec.tip_time])
        theta, rate, accel = self.motion(t)
        mass = self.mass(t)[0]
        motion = self._kinematics(theta, rate, accel)
        key = next((k for k in spec.soil if _is_tip_key(spec, k.t)), None)
        if key is None:
            raise SynthesisError(f"task '{spec.name}': no soil key at tip_time "
                                 f"{spec.tip_time} s")
        psi = self.params.zero_yaw + theta[0, 0]
        base = np.array([key.along * math.cos(psi) - key.across * math.sin(psi),
                         key.along * math.sin(psi) + key.across * math.cos(psi), 0.0])
        loads = []
        for up in (0.0, 1.0e4):
            soil = (base + np.array([0.0, 0.0, up]))[None, :]
            total = self._forces(motion, soil, np.atleast_1d(mass))[0].dynamic
            loads.append(linear_wheel_loads(self.params.wheelbase, self.params.gauge,
                                            total[:, :3], total[:, 3:],
                                            self.model.effects.support)[0])
        target = spec.tip_fraction * self.params.nominal_wheel_load
        candidates = []
        for wheel in range(4):  # the wheels the upward force unloads
            q0, q1 = loads[0][wheel], loads[1][wheel]
            slope = (q1 - q0) / 1.0e4
            if slope < 0.0:
                candidates.append((target - q0) / slope)
        if not candidates or min(candidates) <= 0.0:
            raise SynthesisError(f"task '{spec.name}': cannot calibrate the near-tipping "
                                 "soil force")
        return float(min(candidates))

    # ------------------------------------------------------------------ evaluation
    def _kinematics(self, theta, rate, accel):
        try:
            return self.model.kinematics(theta, rate, accel)
        except ClosureError as error:
            raise SynthesisError(str(error)) from None

    def _forces(self, motion, soil: np.ndarray, mass: np.ndarray):
        """The truth's forces and W (N, 3) for the soil's force and the carried mass."""
        if self.model.effects.load_body:
            forces = self.model.forces(motion, soil, mass)
            return forces, soil + forces.load
        gravity = np.array(self.params.gravity)
        digging = soil + mass[:, None] * (gravity - motion.edge_accel)
        return self.model.forces(motion, digging), digging

    def _state(self, t: np.ndarray):
        theta, rate, accel = self.motion(t)
        motion = self._kinematics(theta, rate, accel)
        soil = self.soil_force(t, theta[:, 0]) + self.hook_force(t, motion.edge_accel)
        forces, digging = self._forces(motion, soil, self.mass(t)[0])
        return theta, motion, forces, digging

    def seal_friction(self, t: np.ndarray) -> np.ndarray | None:
        """The cylinders' friction (N, 3) at ``t`` when the seals have stiction (their
        bristles integrated once over the whole task, :meth:`.Hydraulics.seal_history`),
        else None."""
        hydraulics = self.model.hydraulics
        if not hydraulics.stateful:
            return None
        if self._seals is None:
            coarse, fine = seal_grid(self.duration)
            _, motion, forces, _ = self._state(coarse)
            rates = self.model.drive_rates(motion)[:, 1:]
            velocity = PchipInterpolator(coarse, rates)(fine)
            net = PchipInterpolator(coarse, forces.net[:, 1:])(fine)
            history = hydraulics.seal_history(fine, velocity, net, back_pressures(fine)[:, 1:])
            self._seals = (fine, history)
        fine, history = self._seals
        return np.stack([np.interp(t, fine, history[:, j]) for j in range(3)], axis=1)

    def evaluate(self, t: np.ndarray) -> Truth:
        """The noiseless machine state at the times ``t`` [s] (array of N)."""
        p = self.params
        t = np.asarray(t, dtype=float)
        theta, rate, accel = self.motion(t)
        _check_angles(p, theta)
        mass = self.mass(t)[0]
        motion = self._kinematics(theta, rate, accel)
        strokes = motion.strokes
        _check_strokes(p, strokes)
        soil = self.soil_force(t, theta[:, 0])
        forces, digging = self._forces(motion, soil + self.hook_force(t, motion.edge_accel),
                                       mass)
        actuation = self.model.actuation(motion, forces, back_pressures(t),
                                         self.seal_friction(t))
        pressures = actuation.lines
        _check_pressures(p, pressures)
        hydraulic = actuation.hydraulic
        return Truth(
            t=t, theta=theta, rate=rate, accel=accel, torque=hydraulic * forces.levers,
            edge=motion.edge, edge_accel=motion.edge_accel, soil_force=soil,
            payload_mass=mass, digging_force=digging, force=forces.dynamic[:, :3],
            moment=forces.dynamic[:, 3:], static_force=forces.static[:, :3],
            static_moment=forces.static[:, 3:], strokes=strokes, pressures=pressures,
            cylinder_force=hydraulic[:, 1:], net_force=forces.net,
            friction=actuation.friction, chamber_pressures=actuation.chamber,
            flows=actuation.flows, swing_loss=actuation.swing_loss)


def back_pressures(t: np.ndarray) -> np.ndarray:
    """Back pressure on the unloaded side of the swing, boom, stick and bucket drives
    (N, 4) [Pa]: 2 MPa +- 0.3..0.4 MPa, varying slowly (periods of 8-13 s)."""
    t = np.asarray(t, dtype=float)
    return np.stack([BACK_PRESSURE_MEAN + amplitude * np.sin(2.0 * math.pi * t / period + phase)
                     for amplitude, period, phase in BACK_PRESSURE_WAVES], axis=1)


def _is_tip_key(spec: TaskSpec, t: float) -> bool:
    return spec.tip_time is not None and abs(t - spec.tip_time) < 1e-9


def _radians(degrees: float | None) -> float | None:
    return None if degrees is None else math.radians(degrees)


def _dedupe(knots: list[Knot]) -> list[Knot]:
    """Merge knots at the same time (a hold of zero length) keeping the first."""
    out: list[Knot] = []
    for knot in knots:
        if out and abs(knot.t - out[-1].t) < 1e-12:
            continue
        out.append(knot)
    return out


def _check_angles(params: MachineParams, theta: np.ndarray) -> None:
    for column, name, member in ((1, "boom", params.boom), (2, "stick", params.stick),
                                 (3, "bucket", params.bucket)):
        low, high = member.angle_min + ANGLE_MARGIN, member.angle_max - ANGLE_MARGIN
        values = theta[:, column]
        if values.min() < low or values.max() > high:
            raise SynthesisError(
                f"the task moves the {name} joint to {math.degrees(values.min()):.1f}.."
                f"{math.degrees(values.max()):.1f} deg, outside its range "
                f"{math.degrees(member.angle_min):.1f}..{math.degrees(member.angle_max):.1f}"
                " deg (less a 1 deg margin)")


def _check_strokes(params: MachineParams, strokes: np.ndarray) -> None:
    for column, name, cylinder in ((1, "boom_cylinder", params.boom_cylinder),
                                   (2, "stick_cylinder", params.stick_cylinder),
                                   (3, "bucket_cylinder", params.bucket_cylinder)):
        low = cylinder.min_length + STROKE_MARGIN
        high = cylinder.max_length - STROKE_MARGIN
        values = strokes[:, column]
        if values.min() < low or values.max() > high:
            raise SynthesisError(
                f"the task moves the {name} to {values.min():.3f}..{values.max():.3f} m, "
                f"outside {cylinder.min_length}..{cylinder.max_length} m less a "
                f"{STROKE_MARGIN * 1e3:.0f} mm margin")


def _check_pressures(params: MachineParams, pressures: np.ndarray) -> None:
    high = pressures.max()
    if pressures.min() < 0.0 or high >= params.max_pressure:
        raise SynthesisError(
            f"the task needs line pressures of {pressures.min() / 1e6:.2f}.."
            f"{high / 1e6:.2f} MPa, outside 0..{params.max_pressure / 1e6:g} MPa")
