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

from __future__ import annotations

import importlib

#: Public name -> the module that defines it, imported on first use (PEP 562): a Dask
#: worker unpickling a task imports railload_ros.fleet.task, and this package's
#: ``__init__`` with it; imported here eagerly, synth_archive alone would pull in the
#: synthesizer (scipy.interpolate, Pinocchio: seconds) into every worker.
_EXPORTS = {
    'BagSource': 'archive', 'content_key': 'archive', 'find_bags': 'archive',
    'FleetInputError': 'archive', 'cycle_rows': 'cycles', 'SUMMARY_COLUMNS': 'cycles',
    'format_fleet': 'archive_run', 'FleetResult': 'archive_run', 'run_fleet': 'archive_run',
    'write_archive': 'synth_archive', 'analyse_bag': 'task', 'BagJob': 'task',
    'BagOutcome': 'task',
}

__all__ = sorted(_EXPORTS, key=str.lower)


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value
