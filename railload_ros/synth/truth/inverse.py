# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Inverse dynamics of the closed-loop machine: actuator forces and the load on the track.

For each sample (the closed tree of :mod:`.closure` and the digging force W at the
cutting edge), Pinocchio's RNEA on the cut tree gives the generalized forces the
motion needs, with W and (when the cylinders' inertia is off) the cylinders' point
weights as external forces.  They are made by the actuators and by the constraint
forces lambda at the four cuts:

    tau_rnea = S^T u + J_c^T lambda

with S selecting the actuated coordinates (the swing and the three rods).  The twelve
equations give the four actuator forces u (net of friction) and the eight lambda; the
hydraulic forces, u plus the friction against the drives' motion, are
:mod:`.hydraulic_drives`' business.

The carried material, with ``load_body`` on, is a body of its own: at each sample its
inertia (:meth:`.Machine.load_inertia`, of that sample's mass) is added to the bucket's
in the model, so RNEA computes its gravity and inertia.  Its wrench on the bucket,
``-(Y a_gf + v x* Y v)`` (Y its spatial inertia, a_gf the bucket's spatial acceleration
less gravity, v its spatial velocity: gravity and d'Alembert force together), is what
the truth reports in W: W's force is the soil's plus this wrench's resultant; the
wrench's moment about the edge is left out of W (the contract places W at the edge),
and the static load carries the wrench whole, as it carries W.

The load on the track is what the machine puts on it: the wrench the swing joint
passes from the undercarriage to the platform (RNEA's ``data.f`` of the swing joint,
gravity and W included), turned into track_center about O, with the sign flipped
and the undercarriage's own weight added.  The static load drops every velocity and
acceleration and keeps gravity and W (paper eq. 4-14: F_Is, M_Is).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from railload_ros.synth.truth.machine import ACTUATED, Machine

#: Largest residual of the actuator / constraint-force solve, relative to tau_rnea.
SOLVE_TOLERANCE = 1e-9
_ACTUATED = list(ACTUATED)


@dataclass
class Forces:
    """Forces of N samples (+ extends a cylinder / turns the platform to +theta2).

    Attributes:
        net: swing torque [N*m], boom, stick, bucket cylinder forces [N] that move the
            machine (N, 4), friction excluded.
        hydraulic: what the oil gives (N, 4): net plus friction.
        levers: d(actuated coordinate)/d(theta_j) (N, 4): 1, then dc/dtheta [m/rad].
        constraint: the constraint forces lambda at the cuts (N, 8) [N].
        dynamic, static: the load on the track, F [N] and M about O [N*m] (N, 6).
        load: the carried material's force on the bucket, gravity and d'Alembert, in
            track_center (N, 3) [N] (zeros without ``load_body``).
    """

    net: np.ndarray
    hydraulic: np.ndarray
    levers: np.ndarray
    constraint: np.ndarray
    dynamic: np.ndarray
    static: np.ndarray
    load: np.ndarray

    @property
    def torque(self) -> np.ndarray:
        """Hydraulic torques tau2..tau5 about the joints [N*m] (virtual work)."""
        return self.hydraulic * self.levers


class InverseDynamics:
    """Actuator forces and loads on the track of one :class:`Machine`."""

    def __init__(self, machine: Machine):
        self.machine = machine
        model = machine.model
        self.data = model.createData()
        self.bucket = model.getJointId("bucket")
        self.swing = model.getJointId("swing")
        edge = machine.frame("edge")
        self.edge_point = model.frames[edge].placement.translation.copy()
        if model.frames[edge].parentJoint != self.bucket:
            raise ValueError("the edge frame must sit on the bucket")
        joints = [weight.joint for weight in machine.point_weights]
        if any(np.any(weight.point) for weight in machine.point_weights) or \
                len(set(joints)) < len(joints) or self.bucket in joints:
            raise ValueError("point weights must sit at the origins of joints of their own")
        self.selection = np.zeros((model.nv, len(ACTUATED)))
        self.selection[_ACTUATED, range(len(ACTUATED))] = 1.0
        gravity = np.array(machine.params.gravity)
        self.gravity = gravity
        under = machine.params.undercarriage_mass * gravity
        self.undercarriage = np.concatenate(
            [under, np.cross(machine.params.undercarriage_com, under)])

    def _track_load(self, swing_wrench: np.ndarray, q: np.ndarray) -> np.ndarray:
        """(F, M about O) the machine puts on the track (N, 6), from the wrenches the
        swing joint passes to the platform (N, 6, in the swing joint's frame) at q.

        RNEA leaves ``data.oMi`` as it was, so the swing frame is placed here: the
        joint's fixed placement, then the turn q[0] about its z axis.
        """
        placement = self.machine.model.jointPlacements[self.swing]
        angle = q[:, 0]
        cos, sin = np.cos(angle), np.sin(angle)
        turn = np.zeros((len(q), 3, 3))
        turn[:, 0, 0], turn[:, 0, 1], turn[:, 1, 0], turn[:, 1, 1] = cos, -sin, sin, cos
        turn[:, 2, 2] = 1.0
        rotation = np.einsum("ij,njk->nik", placement.rotation, turn)
        force = np.einsum("nij,nj->ni", rotation, swing_wrench[:, :3])
        moment = (np.einsum("nij,nj->ni", rotation, swing_wrench[:, 3:])
                  + np.cross(placement.translation, force))
        return -np.concatenate([force, moment], axis=1) + self.undercarriage

    def solve(self, q: np.ndarray, v: np.ndarray, a: np.ndarray, jacobian: np.ndarray,
              rates_of: np.ndarray, bucket_rotation: np.ndarray,
              weight_forces: np.ndarray, digging_force: np.ndarray,
              load_mass: np.ndarray | None = None) -> Forces:
        """Forces of N samples.

        Args:
            q, v, a: the tree's coordinates, rates, accelerations (N, 12).
            jacobian: J_c (N, 8, 12); rates_of: dq/dtheta (N, 12, 4).
            bucket_rotation: world-from-bucket-joint rotations (N, 3, 3).
            weight_forces: the point weights in their joints' frames (N, W, 3).
            digging_force: the external force at the cutting edge in track_center
                (N, 3): W, or the soil's part of it with ``load_body``.
            load_mass: the carried material [kg] (N,), a body in the bucket with
                ``load_body`` (ignored without it).
        """
        model, data = self.machine.model, self.data
        count = len(q)
        w_local = np.einsum("nji,nj->ni", bucket_rotation, digging_force)
        w_moment = np.cross(self.edge_point, w_local)
        weight_joints = [weight.joint for weight in self.machine.point_weights]
        tau = np.empty((count, model.nv))
        dynamic, static = np.empty((count, 6)), np.empty((count, 6))
        zero = np.zeros(model.nv)
        fext = pin.StdVec_Force()
        for _ in range(model.njoints):
            fext.append(pin.Force.Zero())
        no_moment = np.zeros(3)
        carried = load_mass is not None and self.machine.effects.load_body
        load = np.zeros((count, 6))
        bucket_inertia = model.inertias[self.bucket].copy()
        try:
            for k in range(count):
                # Every joint carries at most one external force: W on the bucket, a point
                # weight on a cylinder's barrel or rod (the others stay zero).
                fext[self.bucket] = pin.Force(w_local[k], w_moment[k])
                for index, joint in enumerate(weight_joints):
                    fext[joint] = pin.Force(weight_forces[k, index], no_moment)
                if carried:
                    body = self.machine.load_inertia(float(load_mass[k]))
                    model.inertias[self.bucket] = bucket_inertia + body
                tau[k] = pin.rnea(model, data, q[k], v[k], a[k], fext)
                dynamic[k] = data.f[self.swing].vector
                if carried:
                    motion = data.v[self.bucket]
                    wrench = -(body * data.a_gf[self.bucket] + motion.cross(body * motion))
                    load[k] = wrench.vector
                    model.inertias[self.bucket] = bucket_inertia
                    fext[self.bucket] = fext[self.bucket] + wrench
                pin.rnea(model, data, q[k], zero, zero, fext)
                static[k] = data.f[self.swing].vector
        finally:
            model.inertias[self.bucket] = bucket_inertia
        dynamic, static = self._track_load(dynamic, q), self._track_load(static, q)
        load_force = np.einsum("nij,nj->ni", bucket_rotation, load[:, :3])
        system = np.concatenate([np.broadcast_to(self.selection, (count,) + self.selection.shape),
                                 np.transpose(jacobian, (0, 2, 1))], axis=2)
        solution = np.linalg.solve(system, tau[..., None])[..., 0]
        left = np.einsum("nij,nj->ni", system, solution) - tau
        scale = np.maximum(1.0, np.abs(tau).max(axis=1))
        if np.any(np.abs(left).max(axis=1) > SOLVE_TOLERANCE * scale):
            raise ArithmeticError("actuator / constraint forces do not balance the RNEA")
        net = solution[:, :len(ACTUATED)]
        levers = rates_of[:, _ACTUATED, range(len(ACTUATED))]
        return Forces(net, net.copy(), levers, solution[:, len(ACTUATED):], dynamic, static,
                      load_force)
