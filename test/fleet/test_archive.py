# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Which bags an archive holds, the content key, the test archive and the work cycles."""

from __future__ import annotations

import csv
import os
from pathlib import Path
import shutil

import numpy as np
import pytest

from railload_ros.analysis import analyze
from railload_ros.bagio.info import bag_info
from railload_ros.core.params import load_params
from railload_ros.fleet import content_key, cycle_rows, find_bags, FleetInputError
from railload_ros.fleet.cycles import cycle_bounds
from railload_ros.fleet.synth_archive import MANIFEST, plan_archive
from railload_ros.synth import synthesize, write_bag

#: Dask workers and the analysis of whole bags keep both cores busy.
pytestmark = pytest.mark.cpu_heavy


def test_a_tree_a_glob_and_a_list_file_name_the_same_bags(archive, tmp_path):
    tree = find_bags([str(archive)])
    assert [bag.name for bag in tree] == [f'machine_{m:02d}/shift_{s:02d}'
                                          for m in (1, 2, 3) for s in (1, 2, 3, 4)]
    globbed = find_bags([str(archive / 'machine_0[12]' / 'shift_*')])
    assert [bag.path for bag in globbed] == [bag.path for bag in tree[:8]]
    listing = tmp_path / 'bags.txt'
    relative = os.path.relpath(archive, tmp_path)
    listing.write_text(f'# two machines\n{relative}/machine_03/shift_02\n\n'
                       f'{archive}/machine_03/shift_02  # the same bag again\n'
                       f'{relative}/machine_01\n')
    listed = find_bags([str(listing)])
    assert sorted(bag.path for bag in listed) == sorted(
        [tree[9].path] + [bag.path for bag in tree[:4]])
    assert {bag.name for bag in listed} >= {'machine_03/shift_02', 'machine_01/shift_01'}


def test_sources_that_are_no_bags_are_refused(tmp_path):
    (tmp_path / 'empty').mkdir()
    for source in (tmp_path / 'missing', tmp_path / 'empty', tmp_path / 'nothing_*'):
        with pytest.raises(FleetInputError):
            find_bags([str(source)])


def test_the_content_key_follows_the_bytes_not_the_file_times(archive, tmp_path):
    bag = tmp_path / 'bag'
    shutil.copytree(archive / 'machine_01' / 'shift_01', bag)
    key = content_key(bag, 'params-a', 'causal=False')
    data = next(bag.glob('*.mcap'))
    os.utime(data, (1_000_000, 1_000_000))
    assert content_key(bag, 'params-a', 'causal=False') == key
    assert content_key(bag, 'params-b', 'causal=False') != key
    assert content_key(bag, 'params-a', 'causal=True') != key
    raw = bytearray(data.read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    data.write_bytes(bytes(raw))
    assert content_key(bag, 'params-a', 'causal=False') != key


def test_the_test_archive_varies_scenarios_and_seeds_per_machine_and_shift(archive):
    with (archive / MANIFEST).open() as stream:
        manifest = list(csv.DictReader(stream))
    assert len(manifest) == 12
    assert {row['scenario'] for row in manifest} == {'paper', 'safe'}
    assert len({row['seed'] for row in manifest}) == 12
    assert plan_archive(archive, 3, 4, seed=5) == plan_archive(archive, 3, 4, seed=5)
    for row in manifest[::5]:
        topics = bag_info(archive / row['bag']).topics
        assert f'/excavator_{int(row["machine"]):02d}/strokes' in topics


def test_cycles_partition_the_bag_and_a_lift_off_lands_in_one(tmp_path):
    params = load_params()
    bag = tmp_path / 'three_cycles'
    write_bag(synthesize(params, scenario='paper', cycles=3, seed=2), bag)
    analysis = analyze(bag, params)
    rows = cycle_rows(analysis, 'three_cycles')
    whole, cycles = rows[0], rows[1:]
    bounds = cycle_bounds(analysis)
    # The paper task digs three times in three 25 s cycles (plus the stub of a fourth
    # dig at the end), and the cycles cover every sample once.
    assert len(cycles) in (3, 4)
    assert bounds[0][0] == 0 and bounds[-1][1] == len(analysis.t)
    assert all(a[1] == b[0] for a, b in zip(bounds, bounds[1:]))
    assert sum(row['samples'] for row in cycles) == whole['samples'] == len(analysis.t)
    assert whole['cycle'] is None and [row['cycle'] for row in cycles] == list(
        range(len(cycles)))
    # The scenario lifts a wheel once per cycle (the paper's near-tip at 2.5 s).
    assert sum(row['alarm_count'] for row in cycles) == whole['alarm_count'] >= 3
    assert sum(row['alarm_time'] for row in cycles) == pytest.approx(whole['alarm_time'])
    for wheel in 'abcd':
        assert min(row[f'q_min_{wheel}'] for row in cycles) == whole[f'q_min_{wheel}']
        assert max(row[f'q_max_{wheel}'] for row in cycles) == whole[f'q_max_{wheel}']
    # A full cycle carries a bucket: its payload is that of the whole bag within the
    # spread of the estimate.
    full = [row for row in cycles if row['end'] - row['start'] > 20.0]
    assert full and all(abs(row['payload'] - whole['payload'])
                        <= 3 * whole['payload_spread'] + 1.0 for row in full)
    assert 'utilisation_max' not in whole or np.isfinite(whole['utilisation_max'])


def test_the_summary_columns_name_what_the_rows_hold(archive):
    from railload_ros.fleet import SUMMARY_COLUMNS
    params = load_params()
    analysis = analyze(Path(archive) / 'machine_01' / 'shift_01', params)
    for row in cycle_rows(analysis, 'x'):
        assert set(row) <= set(SUMMARY_COLUMNS)
        assert set(SUMMARY_COLUMNS) - set(row) <= {'utilisation_max'}
