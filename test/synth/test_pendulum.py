# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The hook load's pendulum (railload_ros/synth/pendulum.py) against mechanics: at rest
it weighs m g; swinging under a still eye it keeps its energy (no drag) and its period
is the pendulum's; the rope's force on the eye is m (g - r'') of the bundle (Newton's
second law, r'' by finite differences of its path); the hook_lift task's force
converges with the grid."""

from __future__ import annotations

import math

import numpy as np

from railload_ros.synth import model, synthesize
from railload_ros.synth.pendulum import swing

G = np.array([0.0, 0.0, -9.81])


def _kick(t: np.ndarray) -> np.ndarray:
    """An eye moved to +x and stopped within the first second: a smooth acceleration
    pulse (one period of a sine, 1 m/s^2), then still."""
    accel = np.zeros((len(t), 3))
    on = t < 1.0
    accel[on, 0] = np.sin(2.0 * math.pi * t[on])
    return accel


def test_a_still_bundle_weighs_m_g():
    t = np.linspace(0.0, 5.0, 251)
    result = swing(t, np.zeros((251, 3)), np.zeros(251, dtype=bool), mass=1200.0, rope=1.2,
                   gravity=G, drag=0.05)
    force = result.force(t, np.zeros((251, 3)), np.ones(251))
    np.testing.assert_allclose(force, np.tile(1200.0 * G, (251, 1)), rtol=0, atol=1e-9 * 1.2e4)
    share = np.linspace(0.0, 1.0, 251)
    np.testing.assert_allclose(result.force(t, np.zeros((251, 3)), share)[:, 2],
                               share * 1200.0 * G[2], rtol=0, atol=1e-6)


def test_a_free_swing_keeps_its_energy_and_has_the_pendulums_period():
    rope, step = 1.2, 0.002
    t = np.arange(0.0, 20.0 + step / 2, step)
    result = swing(t, _kick(t), np.zeros(len(t), dtype=bool), mass=1.0, rope=rope,
                   gravity=G, drag=0.0)
    free = t > 1.0
    # Kinetic + potential energy per unit mass, zero at rest hanging.
    energy = 0.5 * (result.velocity[free] ** 2).sum(axis=1) + 9.81 * (result.s[free, 2] + rope)
    amplitude = math.asin(np.abs(result.s[free, 0]).max() / rope)
    assert 0.02 < amplitude < 0.3
    assert np.ptp(energy) < 1e-6 * energy.mean()
    x = result.s[free, 0]
    crossings = t[free][1:][np.diff(np.sign(x)) > 0]
    period = np.diff(crossings).mean()
    # Large-amplitude period, to 2nd order in the amplitude.
    expected = 2.0 * math.pi * math.sqrt(rope / 9.81) * (1.0 + amplitude ** 2 / 16.0)
    assert abs(period - expected) < 1e-3 * expected


def test_the_rope_force_is_newtons_second_law_of_the_bundle():
    step = 0.001
    t = np.arange(0.0, 6.0 + step / 2, step)
    accel = _kick(t)
    result = swing(t, accel, np.zeros(len(t), dtype=bool), mass=1200.0, rope=1.2,
                   gravity=G, drag=0.0)
    # The eye's path from its acceleration (at rest at 0), the bundle's as eye + s.
    velocity = np.concatenate([[0.0], np.cumsum(0.5 * (accel[1:, 0] + accel[:-1, 0]) * step)])
    position = np.concatenate([[0.0], np.cumsum(0.5 * (velocity[1:] + velocity[:-1]) * step)])
    bundle = result.s.copy()
    bundle[:, 0] += position
    second = (bundle[2:] - 2.0 * bundle[1:-1] + bundle[:-2]) / step ** 2
    force = result.force(t[1:-1], accel[1:-1], np.ones(len(t) - 2))
    expected = 1200.0 * (G - second)
    assert np.abs(force - expected).max() < 1e-3 * 1200.0 * 9.81


def test_the_hook_task_force_converges_with_the_grid(monkeypatch):
    coarse = synthesize(scenario='hook_lift', rate=20.0, noise=False)
    monkeypatch.setattr(model, 'HOOK_STEP', 0.004)
    fine = synthesize(scenario='hook_lift', rate=20.0, noise=False)
    w = fine.truth.digging_force
    hanging = np.linalg.norm(w, axis=1) > 0.99 * 1200.0 * 9.81
    assert hanging.sum() > 100
    swing_part = np.abs(w[hanging, :2]).max()
    assert swing_part > 500.0                          # the bundle swings: kN sideways
    assert np.abs(coarse.truth.digging_force - w).max() < 0.02 * swing_part
