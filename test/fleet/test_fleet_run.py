# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload analyze --out`` on a local Dask cluster: the tables, resuming, bad bags.

The Parquet table of each bag must hold what ``railload analyze BAG --csv`` writes for
it: the same columns and rows, each value equal to the CSV's to the CSV's printed
precision (7 significant digits; t to the microsecond; the flags and the phase exact).
"""

from __future__ import annotations

import gc
import json
import math
from pathlib import Path
import shutil
import tracemalloc

import numpy as np
import pyarrow.parquet as pq
import pytest

from railload_ros.analysis import COLUMNS
from railload_ros.analysis.table import INTEGER_COLUMNS
from railload_ros.fleet import find_bags
from railload_ros.fleet.archive_run import SUMMARY_NAME

#: Dask workers and the analysis of whole bags keep both cores busy.
pytestmark = pytest.mark.cpu_heavy


def _printed_tolerance(name: str, csv_values: np.ndarray) -> np.ndarray:
    """Half a unit in the last printed digit of each CSV value (and a hair of slack)."""
    if name == 't':
        return np.full(csv_values.shape, 0.5e-6 * 1.001)
    with np.errstate(divide='ignore'):
        exponent = np.floor(np.log10(np.abs(csv_values)))
    exponent[~np.isfinite(exponent)] = -300
    return 0.5 * 10.0 ** (exponent - 6) * 1.001


def assert_table_equals_csv(parquet_path: Path, csv_path: Path) -> int:
    """Same columns, rows and (to the printed precision) values; returns the rows."""
    data = pq.read_table(parquet_path)
    header = csv_path.read_text().splitlines()[0].split(',')
    assert data.column_names == header == list(COLUMNS)
    printed = np.loadtxt(csv_path, delimiter=',', skiprows=1, ndmin=2)
    assert data.num_rows == printed.shape[0] > 0
    for index, name in enumerate(COLUMNS):
        stored = data.column(name).to_numpy().astype(float)
        expected = printed[:, index]
        assert np.array_equal(np.isnan(stored), np.isnan(expected)), name
        infinite = np.isinf(expected)           # Y/Q of an unloaded wheel
        assert np.array_equal(stored[infinite], expected[infinite]), name
        known = np.isfinite(expected)
        if name in INTEGER_COLUMNS:
            assert np.array_equal(stored[known], expected[known]), name
            continue
        error = np.abs(stored[known] - expected[known])
        assert (error <= _printed_tolerance(name, expected[known])).all(), (
            name, float(error.max()))
    return data.num_rows


def _bag_rows(summary: Path) -> dict[str, dict]:
    rows = pq.read_table(summary).to_pylist()
    whole = [row for row in rows if row['cycle'] is None]
    assert len({row['bag'] for row in whole}) == len(whole)
    return {row['bag']: row for row in whole}


def test_tables_equal_the_csv_a_rerun_skips_and_a_corrupt_bag_is_reported(
        archive, railload, tmp_path):
    corrupt = tmp_path / 'damaged' / 'shift_99'
    shutil.copytree(archive / 'machine_02' / 'shift_01', corrupt)
    data = next(corrupt.glob('*.mcap'))
    data.write_bytes(data.read_bytes()[:data.stat().st_size // 3])
    listing = tmp_path / 'bags.txt'
    listing.write_text(f'{archive}/machine_01\n{archive}/machine_02/shift_02\n{corrupt}\n')
    out = tmp_path / 'out'

    names = {bag.path: bag.name for bag in find_bags([str(listing)])}
    damaged = names[corrupt.resolve()]

    first = railload('analyze', listing, '--out', out, '--workers', '2')
    assert first.returncode == 1, first.stderr      # one bag failed, the others are done
    bags = _bag_rows(out / SUMMARY_NAME)
    good = [name for name in bags if name != damaged]
    assert len(bags) == 6 and sorted(bags) == sorted(names.values())
    failed = bags[damaged]
    assert failed['status'] == 'failed' and 'corrupt or truncated' in failed['error']
    assert damaged in first.stdout and 'FAILED' in first.stdout
    assert not (out / f'{damaged}.parquet').exists()
    assert all(bags[name]['status'] == 'analysed' for name in good)

    # Each table against the CSV of the one-bag command, for a lifting and a safe bag.
    manifest = (archive / 'manifest.csv').read_text()
    checked = {}
    for relative in ('machine_01/shift_01', 'machine_01/shift_02'):
        name = names[(archive / relative).resolve()]
        csv_path = tmp_path / (relative.replace('/', '_') + '.csv')
        done = railload('analyze', archive / relative, '--csv', csv_path)
        assert done.returncode == 0, done.stderr
        rows = assert_table_equals_csv(out / f'{name}.parquet', csv_path)
        assert rows == bags[name]['samples']
        scenario = next(line.split(',')[3] for line in manifest.splitlines()
                        if f',{relative},' in line)
        checked[name] = scenario
        assert (bags[name]['alarm_count'] > 0) == (scenario == 'paper')
    assert len(set(checked.values())) == 2, checked   # both scenarios compared

    # Again: nothing is analysed again, the tables are not rewritten; the damaged bag
    # is reported again.
    times = {path: path.stat().st_mtime_ns for path in out.rglob('*.parquet')
             if path.name != SUMMARY_NAME}
    second = railload('analyze', listing, '--out', out, '--workers', '1', '--json')
    assert second.returncode == 1
    report = json.loads(second.stdout)
    statuses = {row['bag']: row['status'] for row in report['rows'] if row['cycle'] is None}
    assert statuses == {**{name: 'skipped' for name in good}, damaged: 'failed'}
    assert {path: path.stat().st_mtime_ns for path in times} == times
    again = _bag_rows(out / SUMMARY_NAME)
    for name in good:
        for key, value in bags[name].items():
            if key != 'status':
                assert again[name][key] == value or (
                    isinstance(value, float) and math.isnan(value)
                    and math.isnan(again[name][key])), (name, key)

    assert not list(out.rglob('.*.tmp'))


def test_one_bag_without_out_is_the_one_bag_command_and_several_need_out(
        archive, railload):
    single = railload('analyze', archive / 'machine_01' / 'shift_01')
    assert single.returncode == 0 and single.stdout.startswith('railload analyze ')
    assert 'wheel loads' in single.stdout
    several = railload('analyze', archive / 'machine_01' / 'shift_01',
                           archive / 'machine_01' / 'shift_02')
    assert several.returncode == 2 and '--out' in several.stderr


def _traced_peak(run) -> tuple[object, int]:
    gc.collect()
    tracemalloc.start()
    try:
        return run(), tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_a_task_holds_a_piece_of_its_bag_not_the_bag(tmp_path):
    """Peak memory (tracemalloc) of one task: bounded by chunk x PIECE_BYTES + samples x
    KEPT_BYTES, so a 4x longer bag needs far less than 4x; the whole-bag analysis of the
    long bag exceeds that bound (the measurement sees the difference)."""
    from railload_ros.analysis import analyze, table
    from railload_ros.analysis.chunked import KEPT_BYTES, PIECE_BYTES
    from railload_ros.core.params import default_params_path, load_params
    from railload_ros.fleet import BagJob
    from railload_ros.fleet.task import write_streamed
    from railload_ros.synth import synthesize, write_bag

    params = load_params()
    jobs = {}
    for cycles in (1, 4):
        bag = tmp_path / f'cycles_{cycles}'
        write_bag(synthesize(params, scenario='paper', cycles=cycles, seed=4), bag,
                  truth=False)
        jobs[cycles] = BagJob(str(bag), bag.name, str(tmp_path / 'out'),
                              str(default_params_path()), 'digest')
    chunk = 1024
    write_streamed(jobs[1], 'warm-up', chunk=chunk)     # caches and imports not counted
    peaks, samples = {}, {}
    for cycles, job in jobs.items():
        analysis, peaks[cycles] = _traced_peak(lambda: write_streamed(job, 'k', chunk=chunk))
        samples[cycles] = len(analysis.t)
        assert pq.read_metadata(job.target).num_rows == samples[cycles]
    assert samples[4] > 3.9 * samples[1] > 3.9 * 2 * chunk
    assert peaks[4] < 2.0 * peaks[1]
    bound = 4e6 + chunk * PIECE_BYTES + samples[4] * KEPT_BYTES
    assert peaks[4] < bound
    _, whole = _traced_peak(lambda: table(analyze(jobs[4].bag, params)))
    assert whole > bound > peaks[4]


def test_a_task_reuses_its_table_until_the_bag_or_the_parameter_file_changes(
        archive, tmp_path, params_file_with):
    from railload_ros.core.params import default_params_path
    from railload_ros.fleet import analyse_bag, BagJob
    from railload_ros.fleet.archive import file_digest

    bag = tmp_path / 'bag'
    shutil.copytree(archive / 'machine_02' / 'shift_02', bag)
    bundled = default_params_path()
    job = BagJob(str(bag), 'bag', str(tmp_path / 'out'), str(bundled), file_digest(bundled))
    first = analyse_bag(job)
    assert first.status == 'analysed'
    written = job.target.stat().st_mtime_ns
    assert analyse_bag(job).status == 'skipped' and job.target.stat().st_mtime_ns == written
    changed = params_file_with(alarm__clear_delay=0.7)
    other = BagJob(str(bag), 'bag', job.out, str(changed), file_digest(changed))
    again = analyse_bag(other)
    assert again.status == 'analysed' and again.key != first.key
    # The longer clear delay keeps the alarm raised longer.
    assert again.rows[0]['alarm_time'] > first.rows[0]['alarm_time']
    (bag / 'metadata.yaml').write_text((bag / 'metadata.yaml').read_text() + '\n')
    assert analyse_bag(other).status == 'analysed'
