# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The truth model over many samples: motion -> closed tree -> edge, strokes -> forces.

:class:`TruthModel` works in two passes, because the digging force W depends on the
cutting edge's acceleration (the carried material's d'Alembert force):

1. :meth:`TruthModel.kinematics`: the closed tree at every sample, the cutting edge's
   position, velocity and classical acceleration (Pinocchio frame ``edge``) and the
   sensor strokes (theta2, then each cylinder's pin-to-pin distance between the frames
   of its base and rod pins);
2. :meth:`TruthModel.forces`: for W at every sample (its soil part and the carried
   material's mass, with ``load_body``), the actuator forces, the load on the track
   with inertia and the static one; :meth:`TruthModel.actuation` then the pressures
   (:mod:`.hydraulic_drives`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from railload_ros.core.params import MachineParams
from railload_ros.synth.truth.closure import Closure
from railload_ros.synth.truth.effects import CYLINDER_DRIVES, TruthEffects
from railload_ros.synth.truth.hydraulic_drives import Actuation, Hydraulics
from railload_ros.synth.truth.inverse import Forces, InverseDynamics
from railload_ros.synth.truth.machine import Machine

_WORLD = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass
class Kinematics:
    """The closed tree at N samples and what the sensors, W and the forces need of it."""

    q: np.ndarray               # (N, 12) coordinates of the tree
    v: np.ndarray               # (N, 12)
    a: np.ndarray               # (N, 12)
    jacobian: np.ndarray        # (N, 8, 12) constraint Jacobian
    rates_of: np.ndarray        # (N, 12, 4) dq/dtheta
    edge: np.ndarray            # (N, 3) cutting edge in track_center [m]
    edge_velocity: np.ndarray   # (N, 3) [m/s]
    edge_accel: np.ndarray      # (N, 3) [m/s^2]
    strokes: np.ndarray         # (N, 4) theta2 [rad], cylinder pin-to-pin lengths [m]
    bucket_rotation: np.ndarray  # (N, 3, 3) world from the bucket joint's frame
    weight_forces: np.ndarray   # (N, W, 3) the point weights in their joints' frames [N]


class TruthModel:
    """The machine in a parameter file, with the truth effects, as Pinocchio sees it."""

    def __init__(self, params: MachineParams, effects: TruthEffects | None = None):
        self.params = params
        self.effects = effects or TruthEffects()
        self.machine = Machine(params, self.effects)
        self.closure = Closure(self.machine)
        self.inverse = InverseDynamics(self.machine)
        self.hydraulics = Hydraulics(params, self.effects)
        machine = self.machine
        self._pins = [(machine.frame(f"{drive}_base_pin"), machine.frame(f"{drive}_rod_pin"))
                      for drive in CYLINDER_DRIVES]

    @property
    def total_mass(self) -> float:
        """Mass of the machine [kg]."""
        return self.machine.total_mass

    def kinematics(self, theta: np.ndarray, rate: np.ndarray,
                   accel: np.ndarray) -> Kinematics:
        """The closed tree at theta, rate, accel of shape (N, 4) (theta2..theta5).

        Raises:
            ClosureError: a pose the linkage cannot reach.
        """
        model, closure = self.machine.model, self.closure
        data = closure.data
        theta, rate, accel = (np.atleast_2d(np.asarray(x, dtype=float))
                              for x in (theta, rate, accel))
        positions = closure.close(theta)
        v = closure.velocities(positions, rate)
        count = len(theta)
        weights = self.machine.point_weights
        drift = np.empty((count, 2 * len(closure.pairs)))
        edge, velocity, edge_drift = (np.empty((count, 3)) for _ in range(3))
        strokes = np.empty((count, 4))
        strokes[:, 0] = theta[:, 0]
        bucket_rotation = np.empty((count, 3, 3))
        weight_rotation = np.empty((count, len(weights), 3, 3))
        zero = np.zeros(model.nv)
        for k in range(count):
            pin.forwardKinematics(model, data, positions.q[k], v[k], zero)
            pin.updateFramePlacements(model, data)
            drift[k] = closure.drift()
            edge[k] = data.oMf[closure.edge].translation
            velocity[k] = pin.getFrameVelocity(model, data, closure.edge, _WORLD).linear
            edge_drift[k] = pin.getFrameClassicalAcceleration(model, data, closure.edge,
                                                              _WORLD).linear
            for column, (base, rod) in enumerate(self._pins, start=1):
                span = data.oMf[rod].translation - data.oMf[base].translation
                strokes[k, column] = math.sqrt(span @ span)
            bucket_rotation[k] = data.oMi[self.inverse.bucket].rotation
            for index, weight in enumerate(weights):
                weight_rotation[k, index] = data.oMi[weight.joint].rotation
        a = closure.accelerations(positions, accel, drift)
        masses = np.array([weight.mass for weight in weights])
        weight_forces = (np.einsum("nwji,j->nwi", weight_rotation, self.inverse.gravity)
                         * masses[None, :, None])
        return Kinematics(
            q=positions.q, v=v, a=a, jacobian=positions.jacobian,
            rates_of=positions.rates_of(), edge=edge, edge_velocity=velocity,
            edge_accel=edge_drift + np.einsum("nij,nj->ni", positions.edge_jacobian, a),
            strokes=strokes, bucket_rotation=bucket_rotation, weight_forces=weight_forces)

    def forces(self, kinematics: Kinematics, digging_force: np.ndarray,
               load_mass: np.ndarray | None = None) -> Forces:
        """Forces for the states of ``kinematics`` and the external force at the edge
        (N, 3) in track_center: W, or its soil part when ``load_mass`` (N,) [kg] is
        carried as a body (``load_body``).  ``hydraulic`` holds net plus the tanh-law
        friction (no pressure-dependent or stateful seal: :meth:`actuation`)."""
        k = kinematics
        forces = self.inverse.solve(k.q, k.v, k.a, k.jacobian, k.rates_of, k.bucket_rotation,
                                    k.weight_forces, np.atleast_2d(digging_force), load_mass)
        forces.hydraulic = forces.net + self.hydraulics.tanh_friction(
            self.drive_rates(kinematics))
        return forces

    def drive_rates(self, kinematics: Kinematics) -> np.ndarray:
        """Swing rate [rad/s] and the rods' speeds [m/s] (N, 4)."""
        return kinematics.v[:, list(self.inverse.selection.argmax(axis=0))]

    def actuation(self, kinematics: Kinematics, forces: Forces, back: np.ndarray,
                  seal_friction: np.ndarray | None = None) -> Actuation:
        """Friction, pressures and flows of every drive (:mod:`.hydraulic_drives`) with the back
        pressures (N, 4) on the unloaded sides; ``seal_friction`` (N, 3) from
        :meth:`.Hydraulics.seal_history` when the seals have stiction."""
        return self.hydraulics.actuation(self.drive_rates(kinematics), forces.net, back,
                                         seal_friction)

    def power(self, kinematics: Kinematics, forces: Forces,
              digging_force: np.ndarray) -> np.ndarray:
        """Power the actuators (net of friction) and W put into the machine (N,) [W]."""
        rods = self.drive_rates(kinematics)
        return (np.einsum("ni,ni->n", forces.net, rods)
                + np.einsum("ni,ni->n", np.atleast_2d(digging_force), kinematics.edge_velocity))
