# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The CSV: the contract's leading columns, one row per strokes sample, the values."""

from __future__ import annotations

import numpy as np

from railload_ros.analysis import COLUMNS, CONTRACT_COLUMNS, write_csv

#: docs/interfaces.md, `railload analyze BAG [--csv FILE]`, written out.
CONTRACT = (
    't theta2 theta3 theta4 theta5 dtheta2 dtheta3 dtheta4 dtheta5 ddtheta2 ddtheta3 '
    'ddtheta4 ddtheta5 tip_x tip_y tip_z W_x W_y W_z F_x F_y F_z M_x M_y M_z '
    'Fs_x Fs_y Fs_z Ms_x Ms_y Ms_z Q_a Q_b Q_c Q_d Y_a Y_b Y_c Y_d lift_off'
).split()


def test_contract_columns_lead():
    assert list(CONTRACT_COLUMNS) == CONTRACT
    assert list(COLUMNS[:len(CONTRACT)]) == CONTRACT
    assert len(set(COLUMNS)) == len(COLUMNS)


def test_csv_round_trip(tmp_path, demo_analysis):
    path = tmp_path / 'cycle.csv'
    rows = write_csv(path, demo_analysis)
    result = demo_analysis.result
    assert rows == len(result.stamps)
    header = path.read_text().splitlines()[0].split(',')
    assert header[:len(CONTRACT)] == CONTRACT and header == list(COLUMNS)
    data = np.loadtxt(path, delimiter=',', skiprows=1)
    assert data.shape == (len(result.stamps), len(COLUMNS))
    column = {name: data[:, index] for index, name in enumerate(header)}
    np.testing.assert_allclose(column['t'], result.stamps - result.stamps[0], atol=1e-6)
    assert column['t'][0] == 0.0
    for name, values in (('theta2', result.theta[:, 0]), ('ddtheta5', result.accel[:, 3]),
                         ('tip_z', result.edge[:, 2]), ('W_z', result.digging_force[:, 2]),
                         ('F_z', result.force[:, 2]), ('Ms_y', result.static_moment[:, 1]),
                         ('Q_c', result.q[:, 2]), ('Y_a', result.y[:, 0])):
        np.testing.assert_allclose(column[name], values, rtol=1e-6, atol=1e-3)
    np.testing.assert_array_equal(column['lift_off'], result.lift_off.astype(float))
    assert set(np.unique(column['lift_off'])) <= {0.0, 1.0}
    # Q is -force.z of each wheel and Y its force.y (the contract's signs).
    np.testing.assert_allclose(column['Q_b'], -result.wheel_force[:, 1, 2], rtol=1e-6, atol=1e-3)
    np.testing.assert_allclose(column['Y_d'], result.wheel_force[:, 3, 1], rtol=1e-6, atol=1e-3)
