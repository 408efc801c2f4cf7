# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The closed loops of the linkage: dependent coordinates, velocities, accelerations.

The tree of :mod:`.machine` has twelve coordinates; theta2..theta5 are independent and
the other eight (each cylinder's barrel angle and pin-to-pin length, the rocker's and
the link's angle) follow from four loop closures.  At each cut two frames must meet:
``c(q) = R_swing^T (p_a - p_b)``, rows along d and z (the components in the plane;
the one along e vanishes identically because every loop lies in the plane), eight
equations in all.  Then, with the constraint Jacobian ``J_c = [J_i  J_d]``:

    positions       Newton on c(q_d; theta) = 0 from a planar construction
    velocities      q_d'  = -J_d^-1 J_i theta'
    accelerations   q_d'' = -J_d^-1 (J_i theta'' + drift),
                    drift = R_swing^T (a_a - a_b) with the classical accelerations of
                    the two frames at q'' = 0 (p_a' = p_b' at a closed cut, so the
                    rotating projection adds nothing).

The planar construction (circles of the four-bar, directions of the cylinders) only
seeds Newton; the closure is Pinocchio's placements to ``CLOSURE_TOLERANCE``.  Every
function works on N samples at once: Pinocchio sample by sample, the linear algebra
on stacks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from railload_ros.synth.truth.machine import DEPENDENT, INDEPENDENT, LOOPS, Machine

#: Largest loop-closure residual accepted [m].
CLOSURE_TOLERANCE = 1e-11
NEWTON_STEPS = 8
_WORLD = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_PLANE_ROWS = [0, 2]
_DEPENDENT = list(DEPENDENT)
_INDEPENDENT = list(INDEPENDENT)


class ClosureError(ValueError):
    """The linkage cannot be closed at this pose (out of reach)."""


@dataclass
class Positions:
    """The closed tree at N samples."""

    q: np.ndarray           # (N, 12) coordinates
    jacobian: np.ndarray    # (N, 8, 12) constraint Jacobian J_c
    edge_jacobian: np.ndarray  # (N, 3, 12) linear Jacobian of the cutting edge (world)

    def rates_of(self) -> np.ndarray:
        """dq/dtheta (N, 12, 4): how every coordinate moves with theta2..theta5."""
        count = len(self.q)
        g = np.zeros((count, self.q.shape[1], len(_INDEPENDENT)))
        g[:, _INDEPENDENT, :] = np.eye(len(_INDEPENDENT))
        g[:, _DEPENDENT, :] = -np.linalg.solve(self.jacobian[:, :, _DEPENDENT],
                                               self.jacobian[:, :, _INDEPENDENT])
        return g


def _solve(matrix: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """Stacked solve of (N, n, n) x = (N, n)."""
    return np.linalg.solve(matrix, vectors[..., None])[..., 0]


class Closure:
    """Closes the loops of one :class:`Machine` (module docstring)."""

    def __init__(self, machine: Machine):
        self.machine = machine
        self.data = machine.model.createData()
        self.pairs = [(machine.frame(a), machine.frame(b)) for a, b in LOOPS]
        self.swing = machine.model.getJointId("swing")
        self.edge = machine.frame("edge")

    # ------------------------------------------------------------ positions
    def seed(self, theta: np.ndarray) -> np.ndarray:
        """Coordinates (N, 12) from the planar construction (the start of Newton).

        Raises:
            ClosureError: the bucket linkage cannot close at some sample.
        """
        p = self.machine.params
        theta = np.atleast_2d(theta)
        q = np.zeros((len(theta), self.machine.model.nq))
        q[:, _INDEPENDENT] = theta
        boom_rod = p.boom_pivot + p.boom_cylinder.rod_pin * np.exp(1j * theta[:, 1])
        boom_span = boom_rod - p.boom_cylinder.base_pin
        stick_rod = p.boom.length + p.stick_cylinder.rod_pin * np.exp(1j * theta[:, 2])
        stick_span = stick_rod - p.stick_cylinder.base_pin
        link = p.linkage
        bucket_pin = p.stick.length + link.bucket_pin * np.exp(1j * theta[:, 3])
        chord = bucket_pin - link.rocker_pivot
        span = np.abs(chord)
        along = (link.rocker_length ** 2 - link.link_length ** 2 + span ** 2) / (2.0 * span)
        across_sq = link.rocker_length ** 2 - along ** 2
        if np.any(across_sq < 0.0):
            bad = int(np.flatnonzero(across_sq < 0.0)[0])
            raise ClosureError(f"bucket angle {np.degrees(theta[bad, 3]):.1f} deg (sample "
                               f"{bad}): the bucket linkage cannot close")
        k = link.rocker_pivot + chord / span * (along + link.assembly * 1j
                                                * np.sqrt(across_sq))
        rocker = np.angle(k - link.rocker_pivot)
        bucket_span = k - p.bucket_cylinder.base_pin
        q[:, 4:] = np.stack([np.angle(boom_span), np.abs(boom_span),
                             np.angle(stick_span), np.abs(stick_span),
                             rocker, np.angle(bucket_pin - k) - rocker,
                             np.angle(bucket_span), np.abs(bucket_span)], axis=1)
        return q

    def _constraints(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Residual (N, 8), J_c (N, 8, 12) and the edge's Jacobian (N, 3, 12) at q."""
        model, data = self.machine.model, self.data
        count, loops = len(q), len(self.pairs)
        residual = np.empty((count, 2 * loops))
        jacobian = np.empty((count, 2 * loops, model.nv))
        edge = np.empty((count, 3, model.nv))
        for k in range(count):
            pin.computeJointJacobians(model, data, q[k])
            pin.updateFramePlacements(model, data)
            back = data.oMi[self.swing].rotation.T[_PLANE_ROWS, :]
            for index, (a, b) in enumerate(self.pairs):
                rows = slice(2 * index, 2 * index + 2)
                residual[k, rows] = back @ (data.oMf[a].translation - data.oMf[b].translation)
                jacobian[k, rows] = back @ (pin.getFrameJacobian(model, data, a, _WORLD)[:3]
                                            - pin.getFrameJacobian(model, data, b, _WORLD)[:3])
            edge[k] = pin.getFrameJacobian(model, data, self.edge, _WORLD)[:3]
        return residual, jacobian, edge

    def close(self, theta: np.ndarray) -> Positions:
        """The closed tree for theta2..theta5 (N, 4).

        Raises:
            ClosureError: Newton does not close the loops.
        """
        q = self.seed(theta)
        for _ in range(NEWTON_STEPS):
            residual, jacobian, edge = self._constraints(q)
            worst = np.max(np.abs(residual))
            if worst <= CLOSURE_TOLERANCE:
                return Positions(q, jacobian, edge)
            q[:, _DEPENDENT] -= _solve(jacobian[:, :, _DEPENDENT], residual)
        raise ClosureError(f"the loops do not close (residual {worst:.2e} m)")

    # ------------------------------------------------------------ motion
    def velocities(self, positions: Positions, rate: np.ndarray) -> np.ndarray:
        """Rates of every coordinate (N, 12) for theta2'..theta5' (N, 4)."""
        jacobian = positions.jacobian
        v = np.zeros_like(positions.q)
        v[:, _INDEPENDENT] = rate
        v[:, _DEPENDENT] = -_solve(jacobian[:, :, _DEPENDENT],
                                   np.einsum("nij,nj->ni", jacobian[:, :, _INDEPENDENT], rate))
        return v

    def accelerations(self, positions: Positions, accel: np.ndarray,
                      drift: np.ndarray) -> np.ndarray:
        """Accelerations of every coordinate (N, 12) for theta2''..theta5'' (N, 4) and
        the constraints' drift (N, 8) from :meth:`drift`."""
        jacobian = positions.jacobian
        a = np.zeros_like(positions.q)
        a[:, _INDEPENDENT] = accel
        a[:, _DEPENDENT] = -_solve(
            jacobian[:, :, _DEPENDENT],
            np.einsum("nij,nj->ni", jacobian[:, :, _INDEPENDENT], accel) + drift)
        return a

    def drift(self) -> np.ndarray:
        """The constraints' drift (8) of ``self.data`` after forwardKinematics(q, v, 0)."""
        model, data = self.machine.model, self.data
        back = data.oMi[self.swing].rotation.T[_PLANE_ROWS, :]
        return np.concatenate([
            back @ (pin.getFrameClassicalAcceleration(model, data, a, _WORLD).linear
                    - pin.getFrameClassicalAcceleration(model, data, b, _WORLD).linear)
            for a, b in self.pairs])
