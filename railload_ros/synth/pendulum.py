# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A load on a rope from a moving hook point: the swing of a spherical pendulum.

The bundle is a point mass m on a massless, taut rope of length l from the hook point
p(t) (the lifting eye, at the cutting edge).  With s = r - p the bundle's position from
the eye, |s| = l, gravity g (tilted by the cant) and an air drag -m c ds/dt on the
bundle:

    m (p'' + s'') = m g - m c s' - lambda m s      (the rope pulls the bundle to the eye)
    s . s'' + s' . s' = 0                           (the rope's length is constant)
 => lambda = (s . (g - p'') + |s'|^2) / l^2,        s'' = g - p'' - c s' - lambda s.

The rope's force on the eye, what the bucket carries, is F = lambda m s (its weight and
the d'Alembert force of its swing).  While the bundle is picked up or set down the
ground carries the rest: F is multiplied by the rope's share (0..1,
:class:`.scenario.Hook`); before it leaves the ground the bundle hangs still under the
eye (s = l g/|g|).

:func:`swing` integrates the pendulum by classical Runge-Kutta of 4th order on the grid
of the eye's motion it is given (20 ms: some 100 steps per period of a 1.2 m rope), with
s and s' projected back onto the constraint after every step; :meth:`Swing.force` gives
F at any times, from s and s' interpolated on that grid and the eye's exact
acceleration at those times.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Swing:
    """The pendulum's state on a time grid (:func:`swing`)."""

    t: np.ndarray          # (K,) [s]
    s: np.ndarray          # (K, 3) bundle from the eye [m]
    velocity: np.ndarray   # (K, 3) ds/dt [m/s]
    mass: float
    rope: float
    gravity: np.ndarray    # (3,) [m/s^2]

    def force(self, t: np.ndarray, eye_accel: np.ndarray, share: np.ndarray) -> np.ndarray:
        """(N, 3) the rope's force on the eye [N] at the times ``t``, with the eye's
        acceleration (N, 3) there and the rope's share (N,) of the load."""
        s = np.stack([np.interp(t, self.t, self.s[:, k]) for k in range(3)], axis=1)
        v = np.stack([np.interp(t, self.t, self.velocity[:, k]) for k in range(3)], axis=1)
        s, v = _project(s, v, self.rope)
        tension = _tension(s, v, self.gravity - eye_accel, self.rope)
        return (share * tension * self.mass)[:, None] * s


def _tension(s: np.ndarray, v: np.ndarray, relative_gravity: np.ndarray, rope: float):
    """lambda (module docstring), per row."""
    return (np.einsum("ij,ij->i", s, relative_gravity) + np.einsum("ij,ij->i", v, v)) / rope ** 2


def _project(s: np.ndarray, v: np.ndarray, rope: float) -> tuple[np.ndarray, np.ndarray]:
    """s scaled to the rope's length, s' made normal to s."""
    s = s * (rope / np.linalg.norm(s, axis=1))[:, None]
    v = v - (np.einsum("ij,ij->i", v, s) / rope ** 2)[:, None] * s
    return s, v


def swing(t: np.ndarray, eye_accel: np.ndarray, hanging: np.ndarray, *, mass: float,
          rope: float, gravity: np.ndarray, drag: float) -> Swing:
    """Integrate the pendulum over the grid ``t`` (K,) with the eye's acceleration
    (K, 3); ``hanging`` (K,) True while the bundle still hangs still under the eye
    (before it leaves the ground): the state is held there."""
    gravity = np.asarray(gravity, dtype=float)
    down = gravity / np.linalg.norm(gravity)
    count = len(t)
    s = np.empty((count, 3))
    v = np.empty((count, 3))
    s[0], v[0] = rope * down, 0.0

    def rate(state_s, state_v, accel):
        relative = gravity - accel
        tension = (state_s @ relative + state_v @ state_v) / rope ** 2
        return state_v, relative - drag * state_v - tension * state_s

    for k in range(count - 1):
        if hanging[k + 1]:
            s[k + 1], v[k + 1] = rope * down, 0.0
            continue
        h = t[k + 1] - t[k]
        a0, a1 = eye_accel[k], eye_accel[k + 1]
        middle = 0.5 * (a0 + a1)
        k1 = rate(s[k], v[k], a0)
        k2 = rate(s[k] + 0.5 * h * k1[0], v[k] + 0.5 * h * k1[1], middle)
        k3 = rate(s[k] + 0.5 * h * k2[0], v[k] + 0.5 * h * k2[1], middle)
        k4 = rate(s[k] + h * k3[0], v[k] + h * k3[1], a1)
        new_s = s[k] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
        new_v = v[k] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
        projected = _project(new_s[None, :], new_v[None, :], rope)
        s[k + 1], v[k + 1] = projected[0][0], projected[1][0]
    return Swing(t=np.asarray(t, dtype=float), s=s, velocity=v, mass=mass, rope=rope,
                 gravity=gravity)
