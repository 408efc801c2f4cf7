# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Bags for the tests: the bundled ones, one synthesized hard cycle and broken bags.

``bundled_bag(name)`` is ``bags/<name>`` (or ``$RAILLOAD_TEST_BAGS/<name>``); a missing
one fails the test.  ``write_cycle_bag`` and ``write_broken_bags`` make what
the ``cycle_bag`` and ``broken_bags`` fixtures (test/conftest.py) hand out.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
BAGS = Path(os.environ.get("RAILLOAD_TEST_BAGS") or REPO_ROOT / "bags")


def bundled_bag(name: str) -> Path:
    """``bags/<name>``; a bundled bag that is missing fails the test (bags/README.md
    gives the command that makes each)."""
    path = BAGS / name
    if not (path / "metadata.yaml").is_file():
        pytest.fail(f"{path} is missing (bags/README.md: the railload synth command "
                    "that makes it)")
    return path


def write_cycle_bag(path: Path) -> Path:
    """One synthesized hard cycle (``paper``, seed 1) at 100 Hz with truth (a wheel lifts)."""
    from railload_ros.core.params import load_params
    from railload_ros.synth import synthesize, write_bag

    write_bag(synthesize(load_params(), scenario='paper', rate=100.0, seed=1), path)
    return path


def _storage_file(bag: Path) -> Path:
    return next(p for p in bag.iterdir() if p.suffix in ('.mcap', '.db3'))


def write_broken_bags(base: Path, cycle_bag: Path) -> dict[str, Path]:
    """Bags that must be refused, made under ``base``: name -> path (missing, truncated,
    corrupt, not_a_bag, missing_topics, unknown_type)."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import get_types_from_msg, get_typestore, Stores

    from railload_ros.cdr.typestore import FLUID_PRESSURE
    from railload_ros.bagio.writer import BagWriter
    from railload_ros.core.names import PRESSURE_LINES, pressure_topic, STROKE_NAMES

    bags = {'missing': base / 'no_such_bag'}

    truncated = base / 'truncated'
    shutil.copytree(cycle_bag, truncated)
    data = _storage_file(truncated)
    data.write_bytes(data.read_bytes()[:data.stat().st_size // 2])
    bags['truncated'] = truncated

    garbage = base / 'garbage'
    shutil.copytree(cycle_bag, garbage)
    data = _storage_file(garbage)
    data.write_bytes(np.random.default_rng(3).bytes(data.stat().st_size))
    bags['corrupt'] = garbage

    no_metadata = base / 'not_a_bag'
    no_metadata.mkdir()
    (no_metadata / 'notes.txt').write_text('hello')
    bags['not_a_bag'] = no_metadata

    partial = base / 'no_pressures'
    with BagWriter(partial) as bag:
        bag.write_joint_states_bulk('strokes', [1.0, 1.01], STROKE_NAMES,
                                    np.tile([0.0, 2.0, 2.0, 1.8], (2, 1)))
        bag.write_fluid_pressures_bulk(pressure_topic('boom_head'), [1.0], [1e6])
    bags['missing_topics'] = partial

    store = get_typestore(Stores.ROS2_JAZZY)
    store.register(get_types_from_msg('float64 x\n', 'foo_msgs/msg/Bar'))
    unknown = base / 'unknown_type'
    with Writer(unknown, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conn = writer.add_connection('/strokes', 'foo_msgs/msg/Bar', typestore=store)
        writer.write(conn, 1, b'\x00\x01\x00\x00' + bytes(8))
        for line in PRESSURE_LINES:
            pconn = writer.add_connection('/' + pressure_topic(line), FLUID_PRESSURE,
                                          typestore=store)
            writer.write(pconn, 2, b'\x00\x01\x00\x00' + bytes(32))
    bags['unknown_type'] = unknown
    return bags
