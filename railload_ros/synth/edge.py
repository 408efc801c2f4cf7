"""Exact position, velocity and acceleration of the cutting edge in ``track_center``.

In the manipulator plane the edge is r = O3 + s3 E3 + s4 E4 + s5 E5 with
E_k = exp(i phi_k) (see :mod:`railload_ros.core.kinematics`), so

    r'  = sum s_k (i phi_k') E_k,     r'' = sum s_k (i phi_k'' - phi_k'^2) E_k

and, seen from track_center with the plane turning at psi' = theta2':

    u_d = rho'' - rho psi'^2,   u_e = 2 rho' psi' + rho psi'',   u_z = h''.

Used for the weight and d'Alembert force of the carried material, W = m (g - u_edge).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from railload_ros.core.kinematics import Geometry


class EdgeMotion(NamedTuple):
    """The cutting edge, arrays of shape (N, 3) in track_center [m, m/s, m/s^2]."""

    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


def edge_motion(geometry: Geometry, theta: np.ndarray, rate: np.ndarray,
                accel: np.ndarray) -> EdgeMotion:
    """Edge motion for joint angles, rates and accelerations of shape (N, 4)."""
    params = geometry.params
    psi = params.zero_yaw + theta[:, 0]
    w2, a2 = rate[:, 0], accel[:, 0]
    phi = np.cumsum(theta[:, 1:], axis=1)
    phi_rate = np.cumsum(rate[:, 1:], axis=1)
    phi_accel = np.cumsum(accel[:, 1:], axis=1)
    lengths = np.array([geometry.s3, geometry.s4, geometry.s5])
    unit = np.exp(1j * phi)
    point = geometry.O3 + (lengths * unit).sum(axis=1)
    velocity = (lengths * 1j * phi_rate * unit).sum(axis=1)
    acceleration = (lengths * (1j * phi_accel - phi_rate ** 2) * unit).sum(axis=1)
    rho, height = point.real, point.imag
    u_d = acceleration.real - rho * w2 * w2
    u_e = 2.0 * velocity.real * w2 + rho * a2
    cos_psi, sin_psi = np.cos(psi), np.sin(psi)

    def to_track(along, across, up):
        return np.stack([along * cos_psi - across * sin_psi,
                         along * sin_psi + across * cos_psi, up], axis=1)

    sx, sy, sz = params.swing_axis
    position = to_track(rho, np.zeros_like(rho), height) + np.array([sx, sy, sz])
    return EdgeMotion(position, to_track(velocity.real, rho * w2, velocity.imag),
                      to_track(u_d, u_e, acceleration.imag))
