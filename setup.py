# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Build and install railload_ros (ament_python)."""

from __future__ import annotations

import os
from glob import glob

from setuptools import find_packages, setup

package_name = 'railload_ros'
share = os.path.join('share', package_name)


def bag_data_files(root: str = 'bags') -> list[tuple[str, list[str]]]:
    """Install every bag folder under ``root`` recursively into share/<pkg>/bags/.

    Walks the tree at setup time, so a new recording is picked up by the next build.
    Empty folders are kept out of the list (setuptools installs files only).
    """
    entries = []
    for directory, subdirs, files in os.walk(root):
        subdirs.sort()
        paths = sorted(os.path.join(directory, name) for name in files)
        if paths:
            entries.append((os.path.join(share, directory), paths))
    return entries


setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        (share, ['package.xml']),
        (os.path.join(share, 'config'), sorted(glob('config/*.yaml'))),
        (os.path.join(share, 'launch'), sorted(glob('launch/*.launch.py'))),
        (os.path.join(share, 'rviz'), sorted(glob('rviz/*.rviz'))),
        (os.path.join(share, 'plotjuggler'), sorted(glob('plotjuggler/*.xml'))),
        (os.path.join(share, 'web'), sorted(glob('web/*'))),
        *bag_data_files(),
    ],
    # The oldest versions supported: Ubuntu 24.04's (package.xml's version_gte), which
    # `make test-min` tests; rosbags as its pip rule installs it.
    python_requires='>=3.11',
    install_requires=['setuptools', 'numpy>=1.26.4', 'scipy>=1.11.4', 'PyYAML>=6.0.1',
                      'rosbags>=0.11.9'],
    zip_safe=True,
    maintainer='railload_ros developers',
    maintainer_email='railload@example.com',
    description='Wheel-rail loads of a rail-mounted excavator from strokes and pressures.',
    license='Apache-2.0',
    extras_require={
        'test': ['pytest'],
        # railload plot and the analysis' progress bars
        'plot': ['matplotlib>=3.6.3', 'tqdm>=4.66.2'],
        # the fleet analysis (railload analyze --out): no rosdep key exists for these
        'fleet': ['dask', 'distributed', 'pyarrow'],
        # the independent simulator of railload synth / accuracy (or the rosdep key pinocchio)
        'sim': ['pin'],
    },
    entry_points={
        'console_scripts': [
            'ingest_node = railload_ros.nodes.ingest:main',
            'dynamics_node = railload_ros.nodes.dynamics:main',
            'wheel_load_node = railload_ros.nodes.wheel_load:main',
            'permit_node = railload_ros.nodes.permit_node:main',
            'markers_node = railload_ros.nodes.markers:main',
            'bag_replay = railload_ros.nodes.replay:main',
            'logbook_node = railload_ros.nodes.logbook_node:main',
            'cab_display_node = railload_ros.nodes.cab_display:main',
            'railload = railload_ros.cli.main:main',
        ],
    },
)
