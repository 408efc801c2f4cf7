# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Whether the lift_off series of two computations of the chain may be compared exactly.

Two computations of the same input (the live nodes and ``Chain.batch``, two processes)
compute the loads along their own paths and agree within a tolerance, not bit for bit.
Their alarm decisions (a threshold on the smallest wheel load, the centre of pressure
inside the support rectangle) are the same wherever the decided value is clear of its
threshold by more than that tolerance; a value closer could go either way on another
CPU.  A test that compares lift_off exactly first calls :func:`assert_decisions_clear`
on the reference result, so that such an input is a clear failure, not a coin toss.
"""

from __future__ import annotations

import numpy as np

#: Distances from the thresholds that the tests' tolerances on the loads stay far below:
#: live and batch wheel loads agree within 1e-6 of ~1e5 N (0.1 N), the centre of pressure
#: within 1e-6 of ~1 m.
Q_CLEARANCE = 1.0        # [N]
MARGIN_CLEARANCE = 1e-5  # [m]


def assert_decisions_clear(result, limits, q_clearance: float = Q_CLEARANCE,
                           margin_clearance: float = MARGIN_CLEARANCE) -> None:
    """No known sample of a chain result (``Chain.batch``) has its smallest wheel load
    within ``q_clearance`` [N] of ``alarm.min_wheel_load`` or of that plus
    ``alarm.hysteresis``, nor its stability margin within ``margin_clearance`` [m] of 0.

    ``limits``: the :class:`~railload_ros.core.alarm.AlarmLimits` of the result's chain.
    """
    known = (np.asarray(result.valid) & np.asarray(result.primed)
             & np.isfinite(result.q).all(axis=1))
    min_q = np.asarray(result.q)[known].min(axis=1)
    for threshold in (limits.min_wheel_load, limits.min_wheel_load + limits.hysteresis):
        close = np.flatnonzero(np.abs(min_q - threshold) <= q_clearance)
        assert close.size == 0, (f"{close.size} samples with the smallest Q within "
                                 f"{q_clearance} N of {threshold} N: their alarm decision "
                                 "is not the same on every CPU")
    margin = np.asarray(result.margin)[known]
    close = np.flatnonzero(np.isfinite(margin) & (np.abs(margin) <= margin_clearance))
    assert close.size == 0, (f"{close.size} samples with a stability margin within "
                             f"{margin_clearance} m of 0")
