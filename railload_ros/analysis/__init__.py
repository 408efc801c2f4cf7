# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Offline analysis of a recorded cycle: bag -> input arrays -> the core chain -> summary.

Pure numpy (no rclpy): the ``railload analyze`` and ``railload plot`` commands and the
tests use it.  The public API:

* :func:`load_recording` / :func:`arrays_from_recording` -> :class:`SensorArrays`
  (stamps, strokes (N, 4), pressures (N, 8)), joined by the live ingest's rule;
* :func:`analyze` (a bag) / :func:`analyze_arrays` -> :class:`Analysis` (the
  ``BatchResult``, ``t`` from the first sample, the phases and the :class:`Summary`);
* :func:`summarize`, :func:`format_report`, :func:`alarm_intervals`,
  :func:`estimate_payload`; :func:`detect_phases`, :data:`PHASES`;
* :func:`write_csv`, :func:`table`, :data:`CONTRACT_COLUMNS`, :data:`COLUMNS`;
* :func:`compare` (against a synthesized bag's ground truth), :func:`match_intervals`
  (its lift-off intervals against the estimate's: missed, false, merged).
"""

from .bag_analysis import Analysis, analyze, analyze_arrays
from .cycle_payload import estimate_payload, PayloadEstimate
from .phases import detect_phases, PhaseInterval, Phases, PHASES
from .sensor_arrays import AnalysisError, arrays_from_recording, load_recording, SensorArrays
from .report import format_report
from .summary import (
    alarm_intervals,
    Interval,
    summarize,
    Summary,
    WheelSummary,
)
from .table import COLUMNS, CONTRACT_COLUMNS, EXTRA_COLUMNS, table, write_csv
from .truth import (compare, has_truth, IntervalMatch, match_intervals, TruthComparison,
                    VectorError)

__all__ = [
    'Analysis', 'AnalysisError', 'COLUMNS', 'CONTRACT_COLUMNS', 'EXTRA_COLUMNS', 'Interval',
    'IntervalMatch', 'PHASES', 'PayloadEstimate', 'PhaseInterval', 'Phases', 'SensorArrays',
    'Summary', 'TruthComparison', 'VectorError', 'WheelSummary', 'alarm_intervals', 'analyze',
    'analyze_arrays', 'arrays_from_recording', 'compare', 'detect_phases', 'estimate_payload',
    'format_report', 'has_truth', 'load_recording', 'match_intervals', 'summarize', 'table',
    'write_csv',
]
