# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The summary rows of one analysed bag: one for the whole bag, one per work cycle.

A work cycle begins where the task enters ``digging`` after any other phase (the
phases of :mod:`railload_ros.analysis.phases`) and lasts until the next such start or
the end of the recording; what comes before the first start is cycle 0 as well, so
every sample belongs to exactly one cycle.  Each row holds, over its samples with the
load known (valid input, rates primed):

* ``q_max_a..d``, ``q_min_a..d`` the largest and smallest vertical wheel load [N];
* ``margin_min`` the smallest stability margin [m];
* ``alarm_count`` the lift-off intervals that begin in it (priming not counted),
  ``alarm_time`` the time they are raised within it, ``alarm_longest`` the longest [s];
* ``payload``, ``payload_spread`` the mass carried and half its interquartile range
  [kg] (:func:`railload_ros.analysis.estimate_payload` over the cycle's samples);
* ``w_residual_max``, ``w_residual_median`` the RMS residual of the joint equations
  behind W [N*m], how well W explains the four torques;
* ``utilisation_max`` the largest utilisation of the unloading limit [-], only once
  the core's :class:`~railload_ros.core.chain.BatchResult` carries a ``utilisation``
  array (per sample, or per sample and wheel): until then the column is absent rather
  than filled with a made-up number.
"""

from __future__ import annotations

import math

import numpy as np

from railload_ros.analysis import Analysis, estimate_payload, Phases
from railload_ros.analysis.chunked import (
    result_utilisation, sliced_result, StreamedAnalysis)
from railload_ros.core.names import WHEELS

#: Columns of the summary table, in order (``utilisation_max`` only when provided).
SUMMARY_COLUMNS: tuple[str, ...] = (
    ('bag', 'status', 'error', 'cycle', 'start', 'end', 'samples')
    + tuple(f'q_max_{w}' for w in WHEELS) + tuple(f'q_min_{w}' for w in WHEELS)
    + ('margin_min', 'alarm_count', 'alarm_time', 'alarm_longest', 'utilisation_max',
       'payload', 'payload_spread', 'w_residual_max', 'w_residual_median')
)


def cycle_bounds(analysis: Analysis | StreamedAnalysis) -> list[tuple[int, int]]:
    """Sample ranges [begin, end) of the work cycles (module docstring)."""
    count = len(analysis.t)
    starts = [interval.start for previous, interval in
              zip(analysis.phases.intervals, analysis.phases.intervals[1:])
              if interval.phase == 'digging' and previous.phase != 'digging']
    cuts = [int(index) for index in np.searchsorted(analysis.t, starts, side='left')
            if 0 < index < count]
    edges = [0] + sorted(set(cuts)) + [count]
    return list(zip(edges[:-1], edges[1:]))


def _extreme(values: np.ndarray, largest: bool) -> float:
    finite = values[np.isfinite(values)]
    if not finite.size:
        return math.nan
    return float(finite.max() if largest else finite.min())


def _row(analysis: Analysis | StreamedAnalysis, begin: int, end: int) -> dict:
    part = slice(begin, end)
    result = sliced_result(analysis.result, part)
    t = analysis.t[part]
    known = result.valid & result.primed & np.isfinite(result.q).all(axis=1)
    row: dict = {'start': float(t[0]), 'end': float(t[-1]), 'samples': end - begin}
    for column, wheel in enumerate(WHEELS):
        q = np.where(known, result.q[:, column], np.nan)
        row[f'q_max_{wheel}'] = _extreme(q, True)
        row[f'q_min_{wheel}'] = _extreme(q, False)
    row['margin_min'] = _extreme(np.where(known, result.margin, np.nan), False)
    closes = analysis.t[end] if end < len(analysis.t) else math.inf
    inside = [item for item in analysis.summary.lift_off if row['start'] <= item.start < closes]
    overlap = [max(0.0, min(item.end, closes) - max(item.start, row['start']))
               for item in analysis.summary.lift_off]
    row['alarm_count'] = len(inside)
    row['alarm_time'] = float(sum(overlap))
    row['alarm_longest'] = max((item.duration for item in inside), default=0.0)
    used = result_utilisation(result)
    if used is not None:
        row['utilisation_max'] = _extreme(np.where(
            known.reshape((-1,) + (1,) * (used.ndim - 1)), used, np.nan), True)
    phases = Phases(analysis.phases.labels[part], [], analysis.phases.dig_angle,
                    analysis.phases.unload_angle)
    estimate = estimate_payload(
        result, t, phases, analysis.params)
    row['payload'], row['payload_spread'] = estimate.payload, estimate.spread
    residual = np.where(known, result.w_residual, np.nan)
    row['w_residual_max'] = _extreme(residual, True)
    row['w_residual_median'] = (float(np.nanmedian(residual)) if np.isfinite(residual).any()
                                else math.nan)
    return row


def cycle_rows(analysis: Analysis | StreamedAnalysis, bag: str) -> list[dict]:
    """The bag's row (``cycle`` None) followed by one row per work cycle (0, 1, ...)."""
    head = {'bag': bag, 'status': 'analysed', 'error': None}
    rows = [{**head, 'cycle': None, **_row(analysis, 0, len(analysis.t))}]
    for number, (begin, end) in enumerate(cycle_bounds(analysis)):
        rows.append({**head, 'cycle': number, **_row(analysis, begin, end)})
    return rows
