# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The forward model against the core chain run backwards, and against physics.

The synthesizer goes theta(t), W(t) -> inverse dynamics -> hydraulics -> strokes and
pressures; the core goes back.  With ideal sensors the two must meet: exactly where
the chain is given the exact rates, and to the rate filter's accuracy where it
differentiates the strokes itself.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from railload_ros.core.hydraulics import swing_torque_per_pascal
from railload_ros.core.params import G
from railload_ros.core.math_namespace import NUMPY
from railload_ros.synth import ArmKey, PAPER, SAFE, SoilKey, Swing, synthesize, SynthesisError
from railload_ros.synth.model import back_pressures

from support.synthesis import relative_time


def _stage2_with_exact_rates(chain, synthesis):
    """The chain's first two stages on the recorded strokes and pressures, with the
    truth's rates instead of the filtered ones."""
    theta, torque, linkage = chain.ingest.convert(tuple(synthesis.strokes.T),
                                                  tuple(synthesis.pressures.T), NUMPY)
    loads = chain.load_model.evaluate(theta, tuple(synthesis.truth.rate.T),
                                      tuple(synthesis.truth.accel.T), torque, NUMPY,
                                      linkage=linkage)
    return np.stack(theta, axis=1), np.stack(torque, axis=1), loads


@pytest.mark.parametrize('name', ['paper_ideal', 'safe_ideal'])
def test_chain_with_exact_rates_gives_back_the_truth(request, chain, name):
    """Strokes -> angles, pressures -> torques -> W and F_I, M_I: the truth to rounding."""
    synthesis = request.getfixturevalue(name)
    truth = synthesis.truth
    theta, torque, loads = _stage2_with_exact_rates(chain, synthesis)
    assert np.abs(theta - truth.theta).max() < 1e-9
    assert np.abs(torque - truth.torque).max() < 1e-6 * np.abs(truth.torque).max()
    w_peak = np.linalg.norm(truth.digging_force, axis=1).max()
    assert np.abs(np.stack(loads.digging_force, axis=1) - truth.digging_force).max() \
        < 1e-8 * w_peak
    assert np.abs(np.stack(loads.force, axis=1) - truth.force).max() < 1e-6
    assert np.abs(np.stack(loads.moment, axis=1) - truth.moment).max() < 1e-5
    assert np.abs(np.stack(loads.w_residual, axis=0)).max() < 1e-6


def test_truth_load_is_chain_batch_on_ideal_input(paper_ideal, chain):
    """truth/load/total is what Chain.batch (offline filter) computes from ideal strokes
    and pressures, up to the filter's smoothing of the abrupt moments."""
    result = chain.batch(paper_ideal.stamps, paper_ideal.strokes, paper_ideal.pressures)
    t = relative_time(paper_ideal)
    inside = (t > 0.15) & (t < t[-1] - 0.15)
    error = np.linalg.norm(result.force - paper_ideal.truth.force, axis=1)[inside]
    peak = np.linalg.norm(paper_ideal.truth.force, axis=1).max()
    assert np.median(error) < 5.0           # N, where the motion is smooth
    assert error.max() < 0.005 * peak       # the abrupt lift, swing start and stop
    assert np.abs(result.theta - paper_ideal.truth.theta).max() < 1e-9


def test_known_w_round_trip_through_the_offline_filter(chain, params):
    """A known W (every component changing size and sign) applied while the arm moves
    smoothly comes back from the ideal pressures through Chain.batch within 0.1 % of
    its peak, away from the filter's edges."""
    slow = PAPER.__class__(
        name='round_trip', description='slow motion, rich W', period=20.0,
        dig_planes=(0.0,), unload_plane=20.0,
        arm=(ArmKey(0.0, 0.0, -80.0, -30.0), ArmKey(7.0, 10.0, -95.0, -70.0),
             ArmKey(13.0, 4.0, -85.0, -40.0), ArmKey(20.0, 0.0, -80.0, -30.0)),
        swing_out=Swing(2.0, 9.0, 3.0, 3.0), swing_back=Swing(11.0, 18.0, 3.0, 3.0),
        soil=(SoilKey(0.0, 0.0, 0.0), SoilKey(3.0, 20e3, -8e3, 2e3),
              SoilKey(7.0, 5e3, 15e3, -3e3), SoilKey(11.0, -6e3, 4e3, 1e3),
              SoilKey(15.0, 12e3, -5e3, -2e3), SoilKey(20.0, 0.0, 0.0)),
        fill=(4.0, 6.0), dump=(12.0, 14.0), fill_fraction=0.5)
    synthesis = synthesize(params, scenario=slow, noise=False)
    result = chain.batch(synthesis.stamps, synthesis.strokes, synthesis.pressures)
    t = relative_time(synthesis)
    inside = (t > 0.15) & (t < t[-1] - 0.15)
    truth = synthesis.truth.digging_force
    peak = np.linalg.norm(truth, axis=1).max()
    error = np.linalg.norm(result.digging_force - truth, axis=1)[inside]
    assert error.max() < 1e-3 * peak, (error.max(), peak)
    assert (truth[:, 2].min() < -5e3) and (truth[:, 2].max() > 5e3)


def test_paper_digging_w_round_trip_within_0_1_percent(paper_ideal, chain):
    """While digging (0.15-5.6 s) the motion is smooth enough that the offline filter
    recovers the paper cycle's W within 0.1 % of its peak.  (At the abrupt lift, swing
    start and stop the 0.21 s quadratic Savitzky-Golay filter of the core smooths the
    accelerations, and W's error grows to a few per cent there.)"""
    result = chain.batch(paper_ideal.stamps, paper_ideal.strokes, paper_ideal.pressures)
    t = relative_time(paper_ideal)
    truth = paper_ideal.truth.digging_force
    peak = np.linalg.norm(truth, axis=1).max()
    digging = (t > 0.15) & (t < 5.6)
    error = np.linalg.norm(result.digging_force - truth, axis=1)[digging]
    assert error.max() < 1e-3 * peak, (error.max(), peak)


def test_edge_acceleration_is_the_derivative_of_its_position(paper_ideal):
    """The payload's d'Alembert force uses the exact edge acceleration (Pinocchio's
    classical acceleration of the truth model's edge frame)."""
    task = paper_ideal.task
    t = np.linspace(6.0, 15.0, 9001)
    theta, rate, accel = task.motion(t)
    motion = task.model.kinematics(theta, rate, accel)
    step = t[1] - t[0]
    velocity = np.gradient(motion.edge, step, axis=0)
    acceleration = np.gradient(motion.edge_velocity, step, axis=0)
    assert np.abs(velocity - motion.edge_velocity)[1:-1].max() < 1e-4
    # O(step^2) everywhere but at the knots, where the jerk jumps (C2, not C3).
    difference = np.abs(acceleration - motion.edge_accel)[1:-1]
    assert np.median(difference) < 1e-4 and difference.max() < 5e-2


def test_w_is_the_soil_plus_the_payloads_weight_and_inertia(paper_ideal, params):
    truth = paper_ideal.truth
    gravity = np.array(params.gravity)
    expected = truth.soil_force + truth.payload_mass[:, None] * (gravity - truth.edge_accel)
    assert np.allclose(truth.digging_force, expected, atol=1e-9)
    t = relative_time(paper_ideal)
    carried = (t >= 5.8) & (t <= 14.9)
    assert np.allclose(truth.payload_mass[carried], params.payload_capacity)
    assert params.payload_capacity == pytest.approx(900.0)
    assert truth.payload_mass[t <= 4.0].max() == 0.0 and truth.payload_mass[-1] == 0.0
    assert np.all(truth.soil_force[(t > 6.3) & (t < 24.4)] == 0.0)


def test_at_rest_the_track_carries_the_machine_and_the_payload(paper_ideal, params):
    """Holding still before unloading (14.5-14.9 s): F_I = F_Is = -(M + m) g z and the
    centre of pressure is that of the weights (no inertia)."""
    t = relative_time(paper_ideal)
    hold = (t > 14.55) & (t < 14.85)
    truth = paper_ideal.truth
    assert np.abs(truth.rate[hold]).max() < 1e-12
    weight = (params.total_mass + params.payload_capacity) * G
    assert np.allclose(truth.force[hold], [0.0, 0.0, -weight], atol=1e-6)
    assert np.allclose(truth.force[hold], truth.static_force[hold], atol=1e-9)
    assert np.allclose(truth.moment[hold], truth.static_moment[hold], atol=1e-6)


@pytest.mark.parametrize('name', ['paper_ideal', 'safe_ideal'])
def test_ranges_pressures_and_swing_torque(request, params, name):
    """Strokes and joints stay inside their ranges with margin, every line pressure in
    0..max_pressure, the back pressure 1.5-2.5 MPa, the swing torque within what the
    75 cm^3 motor gives at 25 MPa (about 48 kN*m)."""
    synthesis = request.getfixturevalue(name)
    truth = synthesis.truth
    for column, cylinder in ((1, params.boom_cylinder), (2, params.stick_cylinder),
                             (3, params.bucket_cylinder)):
        assert truth.strokes[:, column].min() >= cylinder.min_length + 0.01
        assert truth.strokes[:, column].max() <= cylinder.max_length - 0.01
    for column, member in ((1, params.boom), (2, params.stick), (3, params.bucket)):
        assert truth.theta[:, column].min() > member.angle_min + math.radians(1)
        assert truth.theta[:, column].max() < member.angle_max - math.radians(1)
    pressures = truth.pressures
    assert pressures.min() >= 0.0 and pressures.max() < 0.9 * params.max_pressure
    # The unloaded side of each drive holds the slowly varying back pressure.
    back = back_pressures(relative_time(synthesis))
    assert back.min() >= 1.5e6 and back.max() <= 2.5e6
    unloaded = np.minimum(np.abs(pressures[:, 0::2] - back), np.abs(pressures[:, 1::2] - back))
    assert unloaded.max() < 1e-6
    assert np.abs(truth.torque[:, 0]).max() < 25e6 * swing_torque_per_pascal(params)


def test_paper_task_shape(paper_ideal, params, chain):
    """The paper's section 4 on the truth: depth and height of the cutting edge, W while
    digging, near-tipping at 2.5 s (calibrated), the alarm fires."""
    truth = paper_ideal.truth
    t = relative_time(paper_ideal)
    theta2 = np.degrees(truth.theta[:, 0])
    digging = t <= 5.8
    assert np.all(theta2[digging] == 0.0)
    assert -1.6 <= truth.edge[digging, 2].min() <= -1.4
    top = int(np.argmax(truth.edge[:, 2]))
    assert 3.7 <= truth.edge[top, 2] <= 4.3 and 24.0 <= theta2[top] <= 38.0
    assert 30.0 <= theta2.max() <= 36.0 and -10.0 <= theta2[-1] <= -5.0
    w = truth.digging_force
    assert np.all(w[digging, 1] > 0.0)                                  # outward
    assert w[digging & (t < 1.2), 2].min() < 0.0 < w[digging, 2].max()  # both signs
    assert np.abs(w[digging, 0]).max() < 0.05 * np.abs(w[digging]).max()
    at = int(np.argmin(np.abs(t - 2.5)))
    q = paper_ideal.contacts.q[at]                      # the truth's own wheel contacts
    assert min(q[0], q[2]) == pytest.approx(0.025 * params.nominal_wheel_load, rel=1e-6)
    result = chain.batch(paper_ideal.stamps, paper_ideal.strokes, paper_ideal.pressures)
    assert result.lift_off[(t > 2.0) & (t < 3.0)].any()


def test_safe_task_never_comes_near_lift_off(safe_ideal, params, chain):
    for synthesis in (safe_ideal, *(synthesize(params, scenario='safe', seed=seed)
                                    for seed in range(3))):
        result = chain.batch(synthesis.stamps, synthesis.strokes, synthesis.pressures)
        t = relative_time(synthesis)
        primed = t > 0.6  # start raised; clears after alarm.clear_delay of good samples
        assert not result.lift_off[primed].any()
        assert np.nanmin(result.q[primed]) > 0.29 * params.nominal_wheel_load
    ideal = chain.batch(safe_ideal.stamps, safe_ideal.strokes, safe_ideal.pressures)
    assert np.nanmin(ideal.q[relative_time(safe_ideal) > 0.15]) \
        > 0.30 * params.nominal_wheel_load
    assert relative_time(safe_ideal)[-1] == pytest.approx(25.0)
    assert -1.0 < safe_ideal.truth.edge[:, 2].min() < -0.5       # a shallower cut


def test_cycles_repeat_back_to_back(params):
    one = synthesize(params, scenario='paper', noise=False)
    three = synthesize(params, scenario='paper', cycles=3, noise=False)
    assert three.count == 3 * (one.count - 1) + 1
    assert np.all(np.diff(three.stamps) > 0)
    period = one.count - 1
    arm = three.truth.theta[:, 1:]
    assert np.allclose(arm[:period + 1], one.truth.theta[:, 1:], atol=1e-9)
    assert np.allclose(arm[period:2 * period + 1], arm[:period + 1], atol=1e-9)
    # The next cycle digs in the plane the previous return swing went to (-7 deg).
    swing = np.degrees(three.truth.theta[:, 0])
    assert swing[period + 100] == pytest.approx(-7.0)
    assert swing[2 * period + 100] == pytest.approx(0.0)
    assert np.abs(three.truth.pressures).max() < params.max_pressure


def test_bad_requests_raise_synthesis_errors(params):
    with pytest.raises(SynthesisError, match='unknown scenario'):
        synthesize(params, scenario='gentle')
    with pytest.raises(SynthesisError, match='rate'):
        synthesize(params, rate=0.0)
    with pytest.raises(SynthesisError, match='cycles'):
        synthesize(params, cycles=0)
    with pytest.raises(SynthesisError, match='seed'):
        synthesize(params, seed=-1)
    reach_too_far = SAFE.__class__(**{**SAFE.__dict__, 'arm': (
        ArmKey(0.0, 12.0, -86.0, 0.0), ArmKey(10.0, 55.0, -86.0, 0.0),
        ArmKey(25.0, 12.0, -86.0, 0.0))})
    with pytest.raises(SynthesisError, match='boom'):
        synthesize(params, scenario=reach_too_far)
