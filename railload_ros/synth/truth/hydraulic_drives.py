# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The simulator's own hydraulics: forces -> chamber pressures -> transducer readings.

Nothing here comes from the core's hydraulics; the areas are computed from the
parameter file's diameters.  For each drive (swing, boom, stick, bucket):

* the force the oil must give is the force that moves the machine (RNEA, ``net``)
  plus the drive's friction against its motion: the tanh law of :class:`.Friction`,
  whose Coulomb level grows with the chamber pressures when a :class:`.Seal` has a
  ``pressure_area``; with a ``breakaway`` force the cylinders' friction is a LuGre
  bristle model (Canudas de Wit et al., IEEE Trans. Autom. Control 40(3), 1995) with
  a Stribeck curve, ``dz/dt = v - sigma0 |v| z / g(v, p)``, ``F = sigma0 z +
  viscous v``, ``g = C(p) + (S(p) - C(p)) exp(-(v / v_s)^2)``: at rest z stays, so the
  seal keeps holding the force it held when the rod stopped, up to S(p), on the side
  of the last motion.  The bristle state needs the history: :func:`seal_history`
  integrates it on a fixed time grid (the same for any sampling of the task);
* cylinders: the loaded chamber's pressure from the force with the back pressure on
  the other (per cylinder of the drive, ``count`` side by side); the swing motor:
  ``dp = tau / (k eta)`` when it drives the platform (motoring, tau * omega >= 0) and
  ``dp = tau eta / k`` when the platform drives it (braking), k = V i / (2 pi), with
  ``swing_power_flow``; without it ``dp = tau / (k eta)`` both ways;
* each transducer reads its chamber's pressure plus the line loss
  (:class:`.LineLoss`) at the flow into that chamber.

Every loss dissipates: friction * v, line loss * flow and the swing drive's
efficiency loss are each >= 0 at every sample (test/truth/test_hydraulics.py holds the
work balance over a cycle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from railload_ros.core.params import MachineParams
from railload_ros.synth.truth.effects import Friction, Seal, TruthEffects

#: Step of the seals' bristle integration [s] and of the grid the truth model is
#: evaluated on for it [s] (rates and forces between by monotone cubics, which keep a
#: hold at rest exactly at rest).
SEAL_STEP = 5.0e-4
SEAL_GRID = 1.0e-2
#: Fixed-point passes of a pressure-dependent friction level (it changes the pressures
#: it depends on by a few per cent of itself at most).
PRESSURE_PASSES = 8


@dataclass
class Actuation:
    """What the oil does at N samples (drives: swing, boom, stick, bucket).

    Attributes:
        hydraulic: torque [N*m] / force [N] the oil gives (N, 4): net plus friction.
        friction: the drives' friction against their motion (N, 4).
        chamber: chamber (motor port) pressures (N, 8), PRESSURE_LINES order [Pa].
        lines: what the transducers see, chamber plus line loss (N, 8) [Pa].
        flows: flow into each chamber / port (N, 8) [m^3/s].
        swing_loss: the swing drive's efficiency loss, oil power - torque * omega (N,) [W].
    """

    hydraulic: np.ndarray
    friction: np.ndarray
    chamber: np.ndarray
    lines: np.ndarray
    flows: np.ndarray
    swing_loss: np.ndarray


class Hydraulics:
    """The drives of one machine with the truth's effects (module docstring)."""

    def __init__(self, params: MachineParams, effects: TruthEffects):
        self.effects = effects
        self.counts = np.array([c.count for c in params.cylinders], dtype=float)
        piston = np.array([c.piston_diameter for c in params.cylinders])
        rod = np.array([c.rod_diameter for c in params.cylinders])
        #: Per cylinder: piston (head) and annulus (rod side) areas [m^2].
        self.head_area = math.pi / 4.0 * piston ** 2
        self.rod_area = math.pi / 4.0 * (piston ** 2 - rod ** 2)
        #: Swing: platform torque per pascal before the efficiency, and oil flow per
        #: rad/s of the platform (both V i / (2 pi)).
        self.swing_k = params.motor_displacement * params.gear_ratio / (2.0 * math.pi)
        self.efficiency = params.swing_efficiency
        self.stateful = any(seal.breakaway > 0.0 for seal in effects.seals)

    # ------------------------------------------------------------ pressures
    def cylinder_chambers(self, force: np.ndarray, back: np.ndarray) -> tuple[np.ndarray,
                                                                              np.ndarray]:
        """Head and rod pressures (N, 3) for the drives' forces (N, 3) with the back
        pressures (N, 3) on the unloaded side."""
        per_cylinder = force / self.counts
        pushing = per_cylinder >= 0.0
        head = np.where(pushing, (per_cylinder + back * self.rod_area) / self.head_area, back)
        rod = np.where(pushing, back, (back * self.head_area - per_cylinder) / self.rod_area)
        return head, rod

    def swing_ports(self, torque: np.ndarray, rate: np.ndarray,
                    back: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Swing-motor port pressures (a, b) for the platform torque and rate (N,)."""
        motoring = torque * rate >= 0.0
        if self.effects.swing_power_flow:
            per_pascal = np.where(motoring, self.swing_k * self.efficiency,
                                  self.swing_k / self.efficiency)
        else:
            per_pascal = self.swing_k * self.efficiency
        difference = torque / per_pascal
        positive = difference >= 0.0
        return (np.where(positive, back + difference, back),
                np.where(positive, back, back - difference))

    def flows(self, velocity: np.ndarray) -> np.ndarray:
        """Flow into every chamber / port (N, 8) [m^3/s] at the drives' rates (N, 4)
        (swing rad/s, rods m/s)."""
        motor = self.swing_k * velocity[:, 0]
        columns = [motor, -motor]
        for index in range(3):
            rod_speed = velocity[:, index + 1] * self.counts[index]
            columns += [self.head_area[index] * rod_speed, -self.rod_area[index] * rod_speed]
        return np.stack(columns, axis=1)

    # ------------------------------------------------------------ friction
    def tanh_friction(self, velocity: np.ndarray, pressure_sum: np.ndarray | None = None
                      ) -> np.ndarray:
        """Friction (N, 4) by the tanh law, the cylinders' Coulomb level raised by
        pressure_area * (p_head + p_rod) when ``pressure_sum`` (N, 3) is given."""
        fx = self.effects
        drives: tuple[Friction, ...] = (fx.swing_friction, *fx.cylinder_friction)
        columns = [drive.force(velocity[:, index]) for index, drive in enumerate(drives)]
        if pressure_sum is not None:
            for index, (drive, seal) in enumerate(zip(fx.cylinder_friction, fx.seals)):
                columns[index + 1] = columns[index + 1] + seal.pressure_area * \
                    pressure_sum[:, index] * np.tanh(velocity[:, index + 1] / drive.smoothing)
        return np.stack(columns, axis=1)

    def _pressure_sum(self, force: np.ndarray, back: np.ndarray) -> np.ndarray:
        head, rod = self.cylinder_chambers(force, back)
        return head + rod

    def friction(self, velocity: np.ndarray, net: np.ndarray, back: np.ndarray,
                 seal_friction: np.ndarray | None = None) -> np.ndarray:
        """Friction of every drive (N, 4) at the drives' rates, for the net forces and
        back pressures (N, 4); ``seal_friction`` (N, 3): the cylinders' friction from
        :func:`seal_history` (stiction on)."""
        if seal_friction is not None:
            friction = self.tanh_friction(velocity, None)
            friction[:, 1:] = seal_friction
            return friction
        if not any(seal.pressure_area for seal in self.effects.seals):
            return self.tanh_friction(velocity, None)
        friction = self.tanh_friction(velocity, None)
        for _ in range(PRESSURE_PASSES):
            total = self._pressure_sum(net[:, 1:] + friction[:, 1:], back[:, 1:])
            friction = self.tanh_friction(velocity, total)
        return friction

    # ------------------------------------------------------------ together
    def actuation(self, velocity: np.ndarray, net: np.ndarray, back: np.ndarray,
                  seal_friction: np.ndarray | None = None) -> Actuation:
        """Pressures and forces of N samples from the drives' rates (N, 4), the forces
        that move the machine (N, 4) and the back pressures (N, 4)."""
        friction = self.friction(velocity, net, back, seal_friction)
        hydraulic = net + friction
        line_a, line_b = self.swing_ports(hydraulic[:, 0], velocity[:, 0], back[:, 0])
        head, rod = self.cylinder_chambers(hydraulic[:, 1:], back[:, 1:])
        columns = [line_a, line_b]
        for index in range(3):
            columns += [head[:, index], rod[:, index]]
        chamber = np.stack(columns, axis=1)
        flows = self.flows(velocity)
        lines = chamber + self.effects.line_loss.drop(flows) if self.effects.line_loss.any \
            else chamber
        oil_power = (line_a - line_b) * flows[:, 0]
        swing_loss = oil_power - hydraulic[:, 0] * velocity[:, 0]
        return Actuation(hydraulic, friction, chamber, lines, flows, swing_loss)

    def seal_history(self, t: np.ndarray, velocity: np.ndarray, net: np.ndarray,
                     back: np.ndarray) -> np.ndarray:
        """The cylinders' LuGre friction (M, 3) on an increasing grid ``t`` (M,) fine
        enough for the bristles (``SEAL_STEP``), from the rods' speeds, the net forces
        and the back pressures there (M, 3 each); the bristles start relaxed."""
        out = np.empty_like(velocity)
        steps = np.diff(t, append=t[-1]).tolist()
        for drive in range(3):
            out[:, drive] = self._seal_drive(drive, steps, velocity[:, drive].tolist(),
                                             net[:, drive].tolist(), back[:, drive].tolist())
        return out

    def _seal_drive(self, drive: int, steps: list[float], velocity: list[float],
                    net: list[float], back: list[float]) -> list[float]:
        """One drive's friction along the grid (floats: a step is a handful of
        operations, and there are tens of thousands of them)."""
        friction, seal = self.effects.cylinder_friction[drive], self.effects.seals[drive]
        coulomb, viscous, area = friction.coulomb, friction.viscous, seal.pressure_area
        breakaway = max(seal.breakaway, coulomb)
        stateful = seal.breakaway > 0.0
        stiffness = breakaway / seal.presliding if stateful else 1.0
        count = float(self.counts[drive])
        head_area, rod_area = float(self.head_area[drive]), float(self.rod_area[drive])
        out = []
        z = force = 0.0
        for v, step, moving, pressure in zip(velocity, steps, net, back):
            per_cylinder = (moving + force) / count
            if per_cylinder >= 0.0:
                total = (per_cylinder + pressure * rod_area) / head_area + pressure
            else:
                total = pressure + (pressure * head_area - per_cylinder) / rod_area
            low, high = coulomb + area * total, breakaway + area * total
            if not stateful:
                force = low * math.tanh(v / friction.smoothing) + viscous * v
                out.append(force)
                continue
            force = stiffness * z + viscous * v
            out.append(force)
            # The step to the next grid point, exact for v and the level held over it;
            # the seal cannot hold more than its breakaway force at this pressure.
            level = max(low + (high - low) * math.exp(-(v / seal.stribeck_velocity) ** 2),
                        1e-9)
            steady = math.copysign(level / stiffness, v) if v != 0.0 else 0.0
            z = steady + (z - steady) * math.exp(-stiffness * abs(v) * step / level)
            z = min(max(z, -high / stiffness), high / stiffness)
        return out


def seal_grid(duration: float) -> tuple[np.ndarray, np.ndarray]:
    """The coarse grid the truth is evaluated on and the fine grid of the bristles
    over [0, duration] [s]."""
    coarse = np.linspace(0.0, duration, int(math.ceil(duration / SEAL_GRID)) + 1)
    fine = np.linspace(0.0, duration, int(math.ceil(duration / SEAL_STEP)) + 1)
    return coarse, fine


__all__ = ["Actuation", "Hydraulics", "Seal", "seal_grid"]
