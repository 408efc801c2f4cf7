# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The paper's findings (section 4, Figures 6-9) on the bundled bags/paper_cycle.

Names are the contract's: Q_a..Q_d vertical, Y_a..Y_d lateral; the paper's F_Ay is Q_a
and its F_Ax is Y_a.  Times are those of the paper's cycle (the first cycle of the bag,
t from its first sample): capture 0-5.8 s, lift from the channel ~6 s, swing to the
unloading plane with an abrupt stop ~14.5 s, unloading, return 18-23 s.  Everything is
the analysis of the recorded sensors (strokes and pressures), never the bag's truth.
The vertical loads are the model that feeds the alarm (``alarm.split``, rigid) unless a
finding names the paper's split (eq. 13-14, ``q_paper``).
"""

from __future__ import annotations

import numpy as np
import pytest

#: "5 % of a quarter of the machine's weight".
UNLOADED = 0.05


@pytest.fixture(scope='module')
def cycle(paper_analysis):
    """Arrays of the first cycle of bags/paper_cycle."""
    a = paper_analysis
    r = a.result
    first = a.t < 25.0
    known = first & r.valid & r.primed

    class Cycle:
        t = a.t[known]
        theta2 = np.degrees(r.theta[known, 0])
        tip_z = r.edge[known, 2]
        w = r.digging_force[known]
        inertial = np.linalg.norm(r.force[known] - r.static_force[known], axis=1)
        q = r.q[known]
        q_paper = r.q_paper[known]
        y = r.y[known]
        quarter = a.params.nominal_wheel_load
        swing_out = next(i for i in a.phases.intervals if i.phase == 'swing_out')

        @classmethod
        def window(cls, start, end):
            return (cls.t >= start) & (cls.t <= end)

        @classmethod
        def at(cls, values, time):
            return values[int(np.argmin(np.abs(cls.t - time)))]

        @classmethod
        def mean_near(cls, values, time, half=0.25):
            return float(np.mean(values[cls.window(time - half, time + half)], axis=0))

    return Cycle


def test_1_cutting_edge_depth_and_height(cycle):
    """Deepest -1.5 m while theta2 = 0 (capture), highest about 4 m near theta2 = 30 deg
    (unloading), Figure 6a."""
    digging_plane = np.abs(cycle.theta2) < 1.0
    deepest = cycle.tip_z[digging_plane].min()
    assert -1.6 <= deepest <= -1.4, deepest
    top = int(np.argmax(cycle.tip_z))
    assert 3.7 <= cycle.tip_z[top] <= 4.3, cycle.tip_z[top]
    assert 24.0 <= cycle.theta2[top] <= 38.0, cycle.theta2[top]


def _peaks(values, t, *, separation=0.5):
    """Local maxima, largest first, at least ``separation`` s apart."""
    order = np.argsort(values)[::-1]
    chosen = []
    for index in order:
        if all(abs(t[index] - t[other]) >= separation for other in chosen):
            if 0 < index < len(values) - 1:
                chosen.append(index)
        if len(chosen) == 8:
            break
    return chosen


def test_2_largest_inertial_force_at_the_lift_then_swing_start_and_stop(cycle):
    """|F_I - F_Is| is largest at the abrupt lift from the digging channel (5.5-7 s); the
    next peaks are at the start of the swing and at its abrupt stop (Figure 7a).  The
    swing start and stop are those of the analysis' swing-out phase (theta2's smoothed
    rate above a tenth of its peak)."""
    swing_start, swing_stop = cycle.swing_out.start, cycle.swing_out.end
    peaks = _peaks(cycle.inertial, cycle.t)
    times = [cycle.t[index] for index in peaks]
    assert 5.5 <= times[0] <= 7.0, times
    near_start = [abs(time - swing_start) <= 0.6 for time in times[1:3]]
    near_stop = [abs(time - swing_stop) <= 0.6 for time in times[1:3]]
    assert any(near_start) and any(near_stop), (times[:3], swing_start, swing_stop)
    # Digging is the quietest stretch: its inertia below every one of the three.
    digging = cycle.window(0.0, 5.5)
    assert cycle.inertial[digging].max() < cycle.inertial[peaks[2]]


def test_3_digging_loads_a_and_c_laterally_only_a_and_c(cycle):
    """While digging (0-5.8 s) the track is loaded most at A and C (mean Q), and only A
    and C carry lateral load: the axle forces push to the left (+y), so Y_b = Y_d = 0
    (on all but a few noisy samples, and then negligibly)."""
    digging = cycle.window(0.0, 5.8)
    mean_q = cycle.q[digging].mean(axis=0)
    assert min(mean_q[0], mean_q[2]) > max(mean_q[1], mean_q[3]), mean_q
    lateral = cycle.y[digging]
    largest = np.abs(lateral[:, [0, 2]]).max()
    assert lateral[:, 0].mean() > 0 and lateral[:, 2].mean() > 0
    for column in (1, 3):
        assert np.mean(lateral[:, column] == 0.0) > 0.98
        assert np.abs(lateral[:, column]).max() < 0.02 * largest


def test_4_a_and_c_unload_at_2_5_s_as_w_z_grows(cycle):
    """Around 2.5 s the paper's Q_a and Q_c (eq. 13-14) fall to <= 5 % of a quarter
    weight while W_z > 0 grows, and Q_b, Q_d reach their digging maximum (Fig. 8-9)."""
    around = cycle.window(2.0, 3.0)
    digging = cycle.window(0.0, 5.8)
    limit = UNLOADED * cycle.quarter
    for column in (0, 2):
        lowest = int(np.flatnonzero(around)[np.argmin(cycle.q_paper[around, column])])
        assert cycle.q_paper[lowest, column] <= limit, cycle.q_paper[lowest, column]
        assert cycle.w[lowest, 2] > 0.0
        assert cycle.w[lowest, 2] > cycle.mean_near(cycle.w[:, 2], 1.0) + 10e3
    for column in (1, 3):
        peak = cycle.t[np.flatnonzero(digging)[np.argmax(cycle.q_paper[digging, column])]]
        assert 2.0 <= peak <= 3.0, peak


def test_5_largest_q_a_at_the_end_of_the_transfer(cycle):
    """The largest Q_a of the cycle comes with the abrupt stop in the unloading plane
    (paper: 14 s; here within 12-15.5 s)."""
    peak = cycle.t[int(np.argmax(cycle.q[:, 0]))]
    assert 12.0 <= peak <= 15.5, peak


def test_6_c_unloads_while_b_rises_during_the_transfer(cycle):
    """Paper: in 10-15 s Q_c decreases "to unload the railway track (F_Cy = 0)" while
    Q_b increases.

    With the arm on the left and turned towards the rear (theta2 > 0 turns it towards
    A), the centre of pressure stays left of the track centre and moves to the rear: C
    (front left) loses load to A and B, but Q_c -> 0 would need the centre of pressure
    behind-right of the rectangle's diagonal B-C, i.e. on the right rail's side, which
    the equilibrium of a machine with its arm and payload on the left cannot give (in
    bags/paper_cycle the centre of pressure at the stop, 14.3 s, is at (-0.44, +0.53) m).
    So this asserts what the model gives: Q_c falls and Q_b rises over 10-15.5 s, the
    fall of Q_c being at least 10 % of a quarter weight.  bags/paper_cycle: Q_c 74.4 ->
    64.2 kN (its smallest, 56.3 kN at 15.2 s, is 135 % of a quarter weight of 41.6 kN,
    nowhere near 5 %), Q_b 13.1 -> 22.9 kN.
    """
    window = cycle.window(10.0, 15.5)
    q_c, q_b = cycle.q[:, 2], cycle.q[:, 1]
    start_c, end_c = cycle.mean_near(q_c, 10.0), cycle.mean_near(q_c, 15.25)
    start_b, end_b = cycle.mean_near(q_b, 10.0), cycle.mean_near(q_b, 15.25)
    assert end_c < start_c - 0.1 * cycle.quarter, (start_c, end_c)
    assert end_b > start_b, (start_b, end_b)
    lowest = q_c[window].min() / cycle.quarter
    assert lowest > UNLOADED, 'C unloaded after all: update the docstring and assert it'
    print(f'Q_c min in 10-15.5 s: {100 * lowest:.0f} % of a quarter weight')


def test_7_c_and_d_rise_during_the_return_swing(cycle):
    """Q_c and Q_d increase while the platform swings back to the digging plane
    (18-23 s), Figure 9."""
    for column in (2, 3):
        values = cycle.q[:, column]
        assert cycle.mean_near(values, 22.75) > cycle.mean_near(values, 18.25), column


def test_8_lateral_loads_below_half_the_vertical(cycle):
    """The largest lateral wheel load is below half the largest vertical one."""
    assert np.abs(cycle.y).max() < 0.5 * cycle.q.max()


def test_9_d_is_the_least_loaded_wheel(paper_analysis):
    """Over the recording D carries the smallest mean vertical load (Figures 8-9)."""
    r = paper_analysis.result
    known = r.valid & r.primed
    mean_q = r.q[known].mean(axis=0)
    assert int(np.argmin(mean_q)) == 3, mean_q
