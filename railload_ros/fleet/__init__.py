# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A fleet's recordings analysed on a Dask cluster: one task per bag.

Public API:

* :func:`find_bags` (a folder tree, a glob, a list file or bag folders) ->
  :class:`BagSource`; :func:`content_key` (what makes a result reusable);
* :func:`analyse_bag` (the task a worker runs: one bag -> its Parquet table and its
  summary rows) -> :class:`BagOutcome`;
* :func:`run_fleet` (the whole archive on a local or a running cluster) ->
  :class:`FleetResult`, :func:`format_fleet`;
* :func:`cycle_rows` (per bag and per work cycle);
* :func:`write_archive` (a test archive: machines x shifts from ``railload synth``).

Modules: :mod:`.archive`, :mod:`.task`, :mod:`.cycles`, :mod:`.archive_run`, :mod:`.synth_archive`
(``make bench``'s figure: :mod:`railload_ros.bench.fleet`).
"""

from .archive import BagSource, content_key, find_bags, FleetInputError
from .cycles import cycle_rows, SUMMARY_COLUMNS
from .archive_run import format_fleet, FleetResult, run_fleet
from .synth_archive import write_archive
from .task import analyse_bag, BagJob, BagOutcome

__all__ = [
    'BagJob', 'BagOutcome', 'BagSource', 'FleetInputError', 'FleetResult', 'SUMMARY_COLUMNS',
    'analyse_bag', 'content_key', 'cycle_rows', 'find_bags', 'format_fleet', 'run_fleet',
    'write_archive',
]
