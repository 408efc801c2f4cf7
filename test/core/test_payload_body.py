# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The carried material as a body at bucket.payload_com: lever arm, weighing, the edge case."""

from __future__ import annotations

import numpy as np
import pytest

from railload_ros.core.dynamics import Dynamics
from railload_ros.core.params import G, load_params, params_from_flat
from railload_ros.core.payload import bucket_point_acceleration
from railload_ros.core.math_namespace import NUMPY, SCALAR

from support.reference_kinematics import bodies_at

NOMINAL = load_params()
CENTRE = (0.60, 0.25)
INSIDE = params_from_flat({**NOMINAL.flat, "bucket.payload_com": list(CENTRE)})
ZERO = (0.0, 0.0, 0.0, 0.0)
#: Poses with the cutting edge well above the top of rail (out of the soil).
HIGH = [(0.0, 0.6, -1.4, -1.2), (0.55, 0.8, -1.9, -2.4), (-0.3, 0.5, -1.0, 0.3)]


def _centre_in_world(params, theta) -> np.ndarray:
    """The material's centre in track_center by the tests' own kinematics."""
    bodies, _, _ = bodies_at(params, np.asarray(theta, dtype=float))
    _, _, com, rotation, _ = bodies[-1]                       # the bucket
    offset = np.array([CENTRE[0] - params.bucket.com.real, CENTRE[1] - params.bucket.com.imag,
                       0.0])
    return com + rotation @ offset


def _edge_height(dynamics, theta) -> float:
    loads = dynamics.evaluate(theta, ZERO, ZERO, SCALAR, digging_force=(0.0, 0.0, 0.0))
    return loads.edge[2]


@pytest.mark.parametrize("pose", HIGH)
def test_a_static_load_at_a_known_centre_gives_the_lever_arm_moment(pose):
    dynamics = Dynamics(INSIDE)
    mass = 700.0
    loaded = dynamics.evaluate(pose, ZERO, ZERO, SCALAR, digging_force=(0.0, 0.0, 0.0),
                               carried=mass)
    empty = dynamics.evaluate(pose, ZERO, ZERO, SCALAR, digging_force=(0.0, 0.0, 0.0))
    weight = mass * np.asarray(INSIDE.gravity)
    arm = _centre_in_world(INSIDE, pose)
    for force, moment in (("force", "moment"), ("static_force", "static_moment")):
        assert np.allclose(np.subtract(getattr(loaded, force), getattr(empty, force)), weight,
                           rtol=0, atol=1e-9 * mass * G)
        assert np.allclose(np.subtract(getattr(loaded, moment), getattr(empty, moment)),
                           np.cross(arm, weight), rtol=0, atol=1e-9 * mass * G)
    # The published W is the material's resultant (docs/interfaces.md), at rest its weight.
    assert np.allclose(loaded.digging_force, weight, rtol=0, atol=1e-9 * mass * G)


def test_the_mass_of_a_moving_body_comes_back_from_its_torques():
    dynamics = Dynamics(INSIDE)
    rng = np.random.default_rng(4)
    for pose in HIGH:
        theta = np.array(pose)
        rate, accel = rng.normal(0.0, 0.4, 4), rng.normal(0.0, 1.2, 4)
        mass = 850.0
        torques, forward = dynamics.actuator_torques(tuple(theta), tuple(rate), tuple(accel),
                                                     (0.0, 0.0, 0.0), SCALAR, carried=mass)
        assert _edge_height(dynamics, tuple(theta)) > INSIDE.payload_clearance
        loads = dynamics.evaluate(tuple(theta), tuple(rate), tuple(accel), SCALAR,
                                  torques=torques)
        assert loads.payload_sample == pytest.approx(mass, rel=1e-9)
        assert np.allclose(loads.force, forward.force, rtol=0, atol=1e-6)
        assert np.allclose(loads.moment, forward.moment, rtol=0, atol=1e-5)
        assert loads.w_residual == pytest.approx(0.0, abs=1e-6)
        # W = m (g - a_c), a_c by finite differences of the centre's own position.
        step = 1e-4
        path = [_centre_in_world(INSIDE, theta + rate * t + 0.5 * accel * t * t)
                for t in (-step, 0.0, step)]
        a_c = (path[2] - 2.0 * path[1] + path[0]) / step ** 2
        expected = mass * (np.asarray(INSIDE.gravity) - a_c)
        assert np.allclose(loads.digging_force, expected, rtol=0,
                           atol=1e-4 * np.abs(expected).max())
        formula = bucket_point_acceleration(dynamics.geometry, complex(*CENTRE), tuple(theta),
                                            tuple(rate), tuple(accel), SCALAR)
        assert np.allclose(formula, a_c, rtol=0, atol=1e-4 * np.abs(a_c).max())


@pytest.mark.parametrize("seed", [0, 1])
def test_a_body_at_the_edge_is_the_papers_w_at_the_edge(seed):
    """With the centre at the edge the loads are those of the estimated W put at the edge
    (the paper's model), whatever the torques; with it inside the bucket they differ by
    the moment of the body's force carried from the edge to its centre."""
    rng = np.random.default_rng(seed)
    count = 40
    theta = np.array(HIGH[seed]) + rng.normal(0.0, 0.05, (count, 4))
    rate, accel = rng.normal(0.0, 0.3, (count, 4)), rng.normal(0.0, 1.0, (count, 4))
    torques = tuple(rng.normal(0.0, 5e4, count) + base for base in (0.0, 1.5e5, 6e4, 1.5e4))
    args = (tuple(theta.T), tuple(rate.T), tuple(accel.T), NUMPY)
    edge = Dynamics(NOMINAL)
    at_edge = edge.evaluate(*args, torques=torques)
    assert np.all(np.abs(at_edge.payload_sample) > 1.0)     # a body is carried
    paper = edge.evaluate(*args, digging_force=at_edge.digging_force)
    for name in ("force", "moment", "static_force", "static_moment", "digging_force"):
        scale = np.abs(np.stack(getattr(paper, name))).max()
        assert np.allclose(np.stack(getattr(at_edge, name)), np.stack(getattr(paper, name)),
                           rtol=0, atol=1e-9 * scale)
    inside = Dynamics(INSIDE)
    loads = inside.evaluate(*args, torques=torques)
    lumped = inside.evaluate(*args, digging_force=loads.digging_force)
    body = np.stack([loads.payload_sample * (g - a) for g, a in zip(
        INSIDE.gravity, bucket_point_acceleration(inside.geometry, complex(*CENTRE),
                                                  *args))], axis=1)
    lever = np.stack([_centre_in_world(INSIDE, row) for row in theta]) - np.stack(loads.edge, 1)
    scale = np.abs(np.stack(loads.moment)).max()
    assert np.allclose(np.stack(loads.force), np.stack(lumped.force), rtol=0,
                       atol=1e-9 * scale)
    assert np.allclose(np.stack(loads.moment, 1) - np.stack(lumped.moment, 1),
                       np.cross(lever, body), rtol=0, atol=1e-9 * scale)


def test_in_the_soil_the_soil_force_and_the_material_come_back_apart():
    # The torques of a known soil force at the edge and a known mass at c (this model's
    # inverse dynamics): the three in-plane rows give both back, and the loads with them.
    low = (0.0, -0.35, -1.3, -1.6)
    inside = Dynamics(INSIDE)
    assert _edge_height(inside, low) < INSIDE.payload_clearance
    soil, carried = (0.0, 2.0e4, -6.0e3), 500.0
    assert carried < INSIDE.payload_capacity
    torques, truth = inside.actuator_torques(low, ZERO, ZERO, soil, SCALAR, carried=carried)
    estimate = inside.evaluate(low, ZERO, ZERO, SCALAR, torques=torques)
    scale = 9.81 * INSIDE.payload_capacity
    for name in ("force", "moment", "static_force", "static_moment", "digging_force"):
        assert np.allclose(getattr(estimate, name), getattr(truth, name), rtol=0,
                           atol=1e-6 * scale)


def test_batch_and_live_agree_with_the_body_inside():
    dynamics = Dynamics(INSIDE)
    rng = np.random.default_rng(7)
    theta = np.array(HIGH[0]) + rng.normal(0.0, 0.3, (12, 4))
    rate, accel = rng.normal(0.0, 0.3, (12, 4)), rng.normal(0.0, 1.0, (12, 4))
    torques = rng.normal(0.0, 1e5, (12, 4))
    batch = dynamics.evaluate(tuple(theta.T), tuple(rate.T), tuple(accel.T), NUMPY,
                              torques=tuple(torques.T))
    for k in range(12):
        live = dynamics.evaluate(tuple(theta[k]), tuple(rate[k]), tuple(accel[k]), SCALAR,
                                 torques=tuple(torques[k]))
        assert live.payload_sample == pytest.approx(batch.payload_sample[k], rel=1e-9, abs=1e-9)
        for name in ("force", "moment", "static_moment", "digging_force"):
            assert np.allclose(getattr(live, name), np.stack(getattr(batch, name))[:, k],
                               rtol=1e-9, atol=1e-6)


def test_batch_and_live_agree_in_the_soil():
    # Random torques put the joint solve's mass below 0, inside and above the bound.
    dynamics = Dynamics(INSIDE)
    rng = np.random.default_rng(11)
    low = np.array((0.0, -0.35, -1.3, -1.6))
    theta = low + rng.normal(0.0, 0.05, (40, 4))
    rate, accel = rng.normal(0.0, 0.3, (40, 4)), rng.normal(0.0, 1.0, (40, 4))
    torques = np.array((3e3, 2.1e5, 9e4, 2.5e4)) + rng.normal(0.0, 3e4, (40, 4))
    batch = dynamics.evaluate(tuple(theta.T), tuple(rate.T), tuple(accel.T), NUMPY,
                              torques=tuple(torques.T))
    for k in range(40):
        assert _edge_height(dynamics, tuple(theta[k])) < INSIDE.payload_clearance
        live = dynamics.evaluate(tuple(theta[k]), tuple(rate[k]), tuple(accel[k]), SCALAR,
                                 torques=tuple(torques[k]))
        for name in ("force", "moment", "static_moment", "digging_force"):
            assert np.allclose(getattr(live, name), np.stack(getattr(batch, name))[:, k],
                               rtol=1e-9, atol=1e-6)


def test_a_centre_far_outside_the_bucket_is_refused():
    with pytest.raises(ValueError, match="bucket.payload_com"):
        params_from_flat({**NOMINAL.flat, "bucket.payload_com": [4.0, 0.0]})
