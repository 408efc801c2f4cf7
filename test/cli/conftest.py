"""Fixtures of the command tests: bags (good and broken) and a way to run ``railload``.

``railload(*args)`` runs ``python -m railload_ros.cli.main <args>`` in a subprocess, the
way a user does, with this source tree first on PYTHONPATH, and returns the completed
process (text output).
"""

from __future__ import annotations

import os
from pathlib import Path
import shutil
import subprocess
import sys

import numpy as np
import pytest
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_types_from_msg, get_typestore, Stores

from railload_ros.bagio.messages import FLUID_PRESSURE
from railload_ros.bagio.writer import BagWriter
from railload_ros.core.names import PRESSURE_LINES, pressure_topic, STROKE_NAMES
from railload_ros.core.params import load_params
from railload_ros.synth import synthesize, write_bag

SOURCE = Path(__file__).resolve().parents[2]


@pytest.fixture(scope='session')
def railload():
    def run(*args: str, timeout: float = 300.0) -> subprocess.CompletedProcess:
        env = dict(os.environ)
        env['PYTHONPATH'] = os.pathsep.join(
            [str(SOURCE)] + [p for p in env.get('PYTHONPATH', '').split(os.pathsep) if p])
        env['MPLBACKEND'] = 'Agg'
        return subprocess.run([sys.executable, '-m', 'railload_ros.cli.main', *map(str, args)],
                              capture_output=True, text=True, env=env, timeout=timeout,
                              stdin=subprocess.DEVNULL, check=False)
    return run


@pytest.fixture(scope='session')
def cycle_bag(tmp_path_factory) -> Path:
    """One synthesized hard cycle (``paper``, seed 1) at 100 Hz with truth (a wheel lifts)."""
    path = tmp_path_factory.mktemp('cli') / 'cycle'
    write_bag(synthesize(load_params(), scenario='paper', rate=100.0, seed=1), path)
    return path


def _storage_file(bag: Path) -> Path:
    return next(p for p in bag.iterdir() if p.suffix in ('.mcap', '.db3'))


@pytest.fixture(scope='session')
def broken_bags(tmp_path_factory, cycle_bag) -> dict[str, Path]:
    """Bags that must be refused: name -> path."""
    base = tmp_path_factory.mktemp('broken')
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
