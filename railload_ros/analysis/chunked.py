# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A bag through the chain in pieces, so that memory does not grow ~3.5 kB per sample.

:func:`analyze_in_chunks` gives the rows :func:`railload_ros.analysis.analyze` gives,
piece by piece, to a ``sink`` (the fleet writes them to Parquet), holding at a time one
piece of the chain's output and a few columns of the whole bag.  Three passes:

1. The bag is read in batches (:func:`railload_ros.bagio.stream.iter_sensor_batches`)
   and joined by the live rule (:func:`railload_ros.core.join.join_nearest`); the
   joined inputs go to a scratch file (13 floats a sample), and the indices of the
   valid samples are kept.
2. The sampling period of every stretch of valid samples is measured on the whole
   stretch (``rates.offline_period``, ``rates.causal_period``), as the whole-bag
   analysis does.
3. The scratch file is run through :meth:`Chain.batch` in pieces of ``chunk`` samples,
   each widened by an overlap of the rate filter's length (in valid samples) on both
   sides, with the stretches' periods passed in: the rates of the piece's own rows are
   then those of the whole bag (the centred filter sees its half window beyond the
   piece, the causal one its window before it).  The alarm's latch and clear delay are
   carried from piece to piece (:class:`AlarmCarry`).

Kept for the whole bag (:data:`KEPT_BYTES` a sample; the rest is bounded by ``chunk`` x
:data:`PIECE_BYTES`):
the valid samples' indices and the columns the task's phases and the summary rows look
at as a whole (t, the joint states and rates, the cutting edge, W and the sample's
payload mass, Q, margin, W residual, the flags).  The
phases (:func:`railload_ros.analysis.detect_phases`) need the whole bag (the digging
plane is where the edge is lowest over the bag), so the sink gets the ``phase`` column
at the end, from :attr:`StreamedAnalysis.phases`.

The join holds a batch until every pressure line has a reading stamped
:data:`ARRIVAL_LAG` beyond it (or the bag ends, or a silent line has held back
:data:`HELD_SECONDS` of samples): it equals the whole-bag join when the readings of a line
arrive at most that far out of stamp order and the ``strokes`` stamps increase.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
import os
from pathlib import Path
import tempfile
from typing import Callable, Iterator, NamedTuple
import uuid

import numpy as np

from railload_ros.bagio.stream import iter_sensor_batches
from railload_ros.core import alarm as alarm_rule
from railload_ros.core.chain import BatchResult, Chain
from railload_ros.core.join import join_nearest
from railload_ros.core.params import MachineParams
from railload_ros.core.rates import (
    causal_period, offline_period, PERIOD_SAMPLES, segment_starts, window_samples)

from .phases import detect_phases, Phases
from .sensor_arrays import AnalysisError, SensorArrays
from .summary import Interval, result_intervals

#: Samples per piece of the chain's output.
CHUNK = 16_384
#: Bound of the memory [bytes] a sample of the piece in work takes (the bag's batch of
#: messages, the joined inputs, the chain's output, its table): 2.5 kB measured with
#: tracemalloc (``test/fleet``), Arrow's buffers besides.
PIECE_BYTES = 4096
#: Bound of the memory [bytes] kept per sample of the whole bag (:data:`KEPT`, the
#: valid samples' indices and stamps, the phases' and summary rows' temporaries):
#: about 300 B measured.
KEPT_BYTES = 500
#: How far [s] a pressure reading may arrive out of stamp order and still be joined.
ARRIVAL_LAG = 1.0
#: A line that has gone silent holds the join back for at most this long [s] of strokes.
HELD_SECONDS = 10.0
#: Columns of a scratch row: stamp, 4 strokes, 8 pressures.
_WIDTH = 13
#: BatchResult fields kept for the whole bag (the phases and the summary rows).
KEPT = ('stamps', 'valid', 'primed', 'theta', 'rate', 'accel', 'edge', 'digging_force',
        'payload_sample', 'payload_weight', 'w_residual', 'q', 'margin', 'tipping', 'lift_off')
#: Kept too when the core provides it (the summary rows' ``utilisation_max``).
UTILISATION = 'utilisation'


def sliced_result(result: BatchResult, part: slice) -> BatchResult:
    """The rows ``part`` of a result (arrays of another length, ``None`` as they are)."""
    count = len(result.stamps)

    def cut(value):
        return value[part] if isinstance(value, np.ndarray) and len(value) == count else value

    changes = {item.name: cut(getattr(result, item.name)) for item in fields(result)
               if item.name != 'extra'}
    changes['extra'] = {key: cut(value) for key, value in result.extra.items()}
    return replace(result, **changes)


def result_utilisation(result: BatchResult) -> np.ndarray | None:
    """The core's utilisation per sample (a field or ``extra``), None if it has none."""
    values = getattr(result, UTILISATION, None)
    if values is None:
        values = result.extra.get(UTILISATION)
    return None if values is None else np.asarray(values, dtype=float)


class AlarmCarry:
    """:func:`railload_ros.core.alarm.alarm_series` over consecutive pieces: the state
    of :class:`~railload_ros.core.alarm.AlarmState` (raised, start of the good run)
    carried from the end of one piece to the next."""

    def __init__(self, limits: alarm_rule.AlarmLimits):
        self.limits = limits
        self.raised = True
        self.good_since: float | None = None

    def series(self, stamps: np.ndarray, bad: np.ndarray, good: np.ndarray) -> np.ndarray:
        """The alarm of every sample of the next piece."""
        count = len(stamps)
        if not count:
            return np.zeros(0, dtype=bool)
        index = np.arange(count)
        run_start = np.maximum.accumulate(np.where(good, 0, index + 1))
        run_stamp = stamps[np.minimum(run_start, count - 1)]
        if self.good_since is not None:   # the good run the last piece ended in goes on
            run_stamp = np.where(run_start == 0, self.good_since, run_stamp)
        cleared = good & (stamps - run_stamp >= self.limits.clear_delay)
        last_clear = np.maximum.accumulate(np.where(cleared, index, -1))
        last_bad = np.maximum.accumulate(np.where(bad, index, -1))
        raised = np.where((last_clear < 0) & (last_bad < 0), self.raised,
                          last_clear <= last_bad)
        self.raised = bool(raised[-1])
        self.good_since = float(run_stamp[-1]) if good[-1] else None
        return raised


class Stretches(NamedTuple):
    """The stretches of valid samples of a bag and their sampling periods."""

    starts: np.ndarray
    """Index (among the valid samples) of each stretch's first sample."""
    periods: np.ndarray
    """[s] per stretch (NaN where too short to have one)."""
    overlap: int
    """Valid samples a piece must see beyond its own rows on each side."""


def measure_stretches(stamps: np.ndarray, params: MachineParams, causal: bool) -> Stretches:
    """The stretches of the valid samples' ``stamps`` with their periods (module doc)."""
    starts = segment_starts(stamps, params.max_gap)
    ends = np.append(starts[1:], len(stamps))
    periods = np.full(len(starts), np.nan)
    for number, (begin, end) in enumerate(zip(starts, ends)):
        if causal and end - begin >= PERIOD_SAMPLES:
            periods[number] = causal_period(stamps[begin:begin + PERIOD_SAMPLES])
        elif not causal and end - begin >= 3:
            periods[number] = offline_period(stamps[begin:end])
    shortest = np.nanmin(periods) if np.isfinite(periods).any() else 1.0
    window = params.causal_window if causal else params.offline_window
    length = window_samples((), window, float(shortest)) if causal else (
        max(5, int(round(window / shortest)) | 1))
    return Stretches(starts, periods, length + 2)


@dataclass
class StreamedAnalysis:
    """What :func:`analyze_in_chunks` keeps of a bag (duck-types ``Analysis`` for the
    summary rows: ``result`` holds only the :data:`KEPT` fields)."""

    path: str
    params: MachineParams
    causal: bool
    result: BatchResult
    t: np.ndarray
    phases: Phases
    priming: Interval | None
    lift_off: list[Interval]
    rows: list[dict] = field(default_factory=list)
    """The summary rows, once the fleet has made them."""

    @property
    def summary(self) -> StreamedAnalysis:
        """The alarm intervals (``summary.lift_off``) as ``Analysis.summary`` has them."""
        return self


def joined_batches(path: str, params: MachineParams, *, namespace: str | None = None,
                   batch: int = CHUNK) -> Iterator[SensorArrays]:
    """The bag's samples joined (the rule of :mod:`railload_ros.analysis.sensor_arrays`), in
    batches of about ``batch`` samples (module docstring: :data:`ARRIVAL_LAG`)."""
    age = params.max_pressure_age
    held: list[tuple[np.ndarray, np.ndarray]] = []
    line_stamps: list[np.ndarray] = []
    line_values: list[np.ndarray] = []

    def join(count: int | None) -> SensorArrays:
        """Join the first ``count`` held samples (all if None); hold the rest."""
        all_stamps = np.concatenate([stamp for stamp, _ in held])
        all_strokes = np.concatenate([rows for _, rows in held])
        count = len(all_stamps) if count is None else count
        stamps, strokes = all_stamps[:count], all_strokes[:count]
        held[:] = [(all_stamps[count:], all_strokes[count:])] if count < len(all_stamps) else []
        pressures = np.column_stack([join_nearest(stamps, s - params.pressure_delay, v, age)
                                     for s, v in zip(line_stamps, line_values)])
        oldest = np.max(stamps) - age - ARRIVAL_LAG
        for line, (s, v) in enumerate(zip(line_stamps, line_values)):
            keep = s >= oldest
            line_stamps[line], line_values[line] = s[keep], v[keep]
        return SensorArrays(stamps, strokes, pressures)

    for piece in iter_sensor_batches(path, namespace=namespace, batch=batch):
        if not line_stamps:
            line_stamps[:] = [np.zeros(0)] * len(piece.pressure)
            line_values[:] = [np.zeros(0)] * len(piece.pressure)
        for line, (s, v) in enumerate(zip(piece.pressure_stamp, piece.pressure)):
            line_stamps[line] = np.concatenate([line_stamps[line], s])
            line_values[line] = np.concatenate([line_values[line], v])
        if len(piece.stroke_stamp):
            held.append((piece.stroke_stamp, piece.strokes))
        if not held or not all(len(s) for s in line_stamps):
            continue
        # Samples every line has readings well beyond: a prefix (in bag order).
        # A line gone silent holds back no more than HELD_SECONDS of samples.
        stamps = np.concatenate([stamp for stamp, _ in held])
        horizon = max(min(float(s.max()) for s in line_stamps) - age - ARRIVAL_LAG,
                      float(stamps.max()) - HELD_SECONDS)
        beyond = np.flatnonzero(stamps > horizon)
        ready = int(beyond[0]) if beyond.size else len(stamps)
        if ready:
            yield join(ready)
    if held:
        yield join(None)


def analyze_in_chunks(path: str, params: MachineParams, sink: Callable[[np.ndarray,
                      BatchResult], None], *, causal: bool = False,
                      namespace: str | None = None, chunk: int = CHUNK,
                      scratch: str | os.PathLike[str] | None = None) -> StreamedAnalysis:
    """Analyse a bag piece by piece (module docstring).

    Args:
        path: a rosbag2 folder.
        params: the machine.
        sink: called with (t, result) of consecutive pieces (t [s] from the first
            sample): together every row of the bag, in order, equal to ``analyze``'s.
        causal: as for :func:`railload_ros.analysis.analyze`.
        namespace: of the machine's topics.
        chunk: samples per piece.
        scratch: the scratch file to make and remove (None: one in the system's
            temporary folder).

    Returns:
        :class:`StreamedAnalysis` (the phases, the alarm intervals, the kept columns).

    Raises:
        BagError, AnalysisError, KinematicsError: as ``analyze``; AnalysisError also
            for a file that reads an IMU (``imu.input``), which this path does not.
    """
    if params.imu_input != 'none':
        # Refused rather than the file's cant taken in silence: analyze() reads the IMU.
        raise AnalysisError(f"bag '{path}': imu.input is '{params.imu_input}': the "
                            "chunked analysis of long bags does not read the IMU "
                            "(railload analyze of one bag does)")
    chain = Chain(params)
    inputs = Path(scratch) if scratch is not None else (
        Path(tempfile.gettempdir()) / f'railload-{uuid.uuid4().hex}.inputs')
    try:
        valid_parts, stamp_parts = [], []
        count = 0
        with inputs.open('wb') as out:
            for piece in joined_batches(path, params, namespace=namespace, batch=chunk):
                out.write(np.column_stack(piece).astype(float).tobytes())
                valid = chain.ingest.check_batch(piece.strokes, piece.pressures)
                valid_parts.append(np.flatnonzero(valid) + count)
                stamp_parts.append(piece.stamps[valid])
                count += len(piece.stamps)
        if not count:
            raise AnalysisError(f"bag '{path}' has no strokes messages")
        valid_rows = np.concatenate(valid_parts)
        if not len(valid_rows):
            raise AnalysisError(f"bag '{path}': none of the {count} strokes samples is valid")
        stretches = measure_stretches(np.concatenate(stamp_parts), params, causal)
        del stamp_parts
        with inputs.open('rb') as scratch_file:
            return _run(path, params, chain, scratch_file, count, valid_rows, stretches,
                        sink, causal, chunk)
    finally:
        inputs.unlink(missing_ok=True)


def _rows(scratch, lo: int, hi: int) -> np.ndarray:
    """Rows lo..hi of the scratch file (read, not mapped: the pages are not kept)."""
    scratch.seek(lo * _WIDTH * 8)
    return np.fromfile(scratch, dtype=float, count=(hi - lo) * _WIDTH).reshape(-1, _WIDTH)


def _run(path, params, chain, scratch, count, valid_rows, stretches, sink, causal,
         chunk) -> StreamedAnalysis:
    """Pass 3 of the module docstring over the ``scratch`` file of ``count`` rows."""
    carry = AlarmCarry(chain.wheel_model.limits)
    first = float(_rows(scratch, 0, 1)[0, 0])
    kept: dict[str, list[np.ndarray]] = {name: [] for name in KEPT}
    extra: list[np.ndarray] = []
    for lo in range(0, count, chunk):
        hi = min(lo + chunk, count)
        at_lo, at_hi = np.searchsorted(valid_rows, (lo, hi))
        wide_lo = int(valid_rows[max(0, at_lo - stretches.overlap)]) if at_lo else 0
        wide_lo = min(wide_lo, lo)
        last = min(len(valid_rows) - 1, at_hi + stretches.overlap - 1)
        wide_hi = max(hi, int(valid_rows[last]) + 1)
        rows = _rows(scratch, wide_lo, wide_hi)
        periods = np.full(len(rows), np.nan)
        inside = valid_rows[(valid_rows >= wide_lo) & (valid_rows < wide_hi)]
        which = np.searchsorted(stretches.starts, np.searchsorted(valid_rows, inside),
                                side='right') - 1
        periods[inside - wide_lo] = stretches.periods[which]
        whole = chain.batch(rows[:, 0], rows[:, 1:5], rows[:, 5:], causal=causal,
                            periods=periods)
        result = sliced_result(whole, slice(lo - wide_lo, hi - wide_lo))
        min_q = result.q.min(axis=1)
        known = result.valid & result.primed & np.isfinite(min_q)
        bad, good = alarm_rule.conditions(carry.limits, min_q, result.tipping, known)
        result.lift_off[:] = carry.series(result.stamps, bad, good)
        t = result.stamps - first
        sink(t, result)
        for name in KEPT:
            kept[name].append(np.array(getattr(result, name)))   # not views of the piece
        used = result_utilisation(result)
        if used is not None:
            extra.append(np.array(used))
    columns = {name: np.concatenate(parts) for name, parts in kept.items()}
    t = columns['stamps'] - first
    nothing = {item.name: None for item in fields(BatchResult) if item.name not in KEPT}
    used = {UTILISATION: np.concatenate(extra)} if extra else {}
    result = BatchResult(**{**nothing, **columns, 'extra': used})
    phases = detect_phases(t, result.theta, result.edge)
    priming, intervals = result_intervals(result, t, params)
    return StreamedAnalysis(str(path), params, causal, result, t, phases, priming, intervals)
