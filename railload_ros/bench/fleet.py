# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""How the archive analysis scales: 2 Dask workers against 1 on the same archive.

``archive_speedup_2_workers`` (``make bench``): a synthesized archive of 40 bags (8
machines x 5 shifts, one 25 s cycle at 100 Hz each, ``railload synth-archive``) is
analysed by a local cluster of one worker and by one of two workers, alternating,
best of ``repeat`` each, into a fresh output folder every time (nothing skipped).  The
clusters are started and their workers warmed up (imports, one bag each) before the
clock starts, so the figure is the analysis itself plus Dask's scheduling and the
summary table, not the start-up of processes.  Aim: the time with 2 workers at most
1/1.7 of the time with 1 (a speedup >= 1.7) on the 2-core machine.

``python -m railload_ros.bench.fleet [BAGS]`` prints the result as JSON.
"""

from __future__ import annotations

import json
from pathlib import Path
import sys
import tempfile
import time

from railload_ros.fleet.archive import find_bags
from railload_ros.fleet.archive_run import local_client, run_fleet
from railload_ros.fleet.synth_archive import write_archive
from railload_ros.fleet.task import analyse_bag, BagJob

#: The issue's aim on time(1 worker) / time(2 workers).
SPEEDUP_AIM = 1.7


def _warm(client, folder: Path, archive: Path) -> None:
    """Import the analysis on every worker and analyse one bag there."""
    bag = find_bags([str(archive)])[0]
    for address in client.scheduler_info(n_workers=-1)['workers']:
        job = BagJob(str(bag.path), f'warm_{abs(hash(address))}', str(folder / 'warm'),
                     str(_params_path()), 'warm-up')
        client.submit(analyse_bag, job, workers=[address], pure=False).result()


def _params_path() -> Path:
    from railload_ros.core.params import default_params_path
    return default_params_path()


def _timed_run(workers: int, archive: Path, folder: Path, runs: int) -> float:
    best = float('inf')
    with local_client(workers) as client:
        client.wait_for_workers(workers)
        _warm(client, folder, archive)
        for run in range(runs):
            out = Path(tempfile.mkdtemp(prefix=f'out_{workers}_', dir=folder))
            start = time.perf_counter()
            result = run_fleet([str(archive)], out, client=client, progress=False)
            best = min(best, time.perf_counter() - start)
            assert result.count('analysed') == len(result.outcomes)
    return best


def measure(bags: int = 40, *, repeat: int = 2) -> dict:
    """Time the archive with 1 and with 2 workers (module docstring).

    Returns:
        ``bags``, ``one_worker_s``, ``two_workers_s``, ``speedup``, ``aim``, ``ok``.
    """
    shifts = 5
    machines = -(-bags // shifts)
    with tempfile.TemporaryDirectory(prefix='railload_fleet_bench_') as folder:
        base = Path(folder)
        archive = base / 'archive'
        write_archive(archive, machines, shifts, seed=0)
        one = two = float('inf')
        for _ in range(repeat):
            one = min(one, _timed_run(1, archive, base, 1))
            two = min(two, _timed_run(2, archive, base, 1))
    speedup = one / two
    return {'bags': machines * shifts, 'one_worker_s': one, 'two_workers_s': two,
            'speedup': speedup, 'aim': SPEEDUP_AIM, 'ok': speedup >= SPEEDUP_AIM}


def figures() -> list[tuple[str, float, str, str]]:
    """The (name, value, unit, note) row of ``railload bench``."""
    fleet = measure()
    return [("archive_speedup_2_workers", fleet["speedup"], "",
             f"aim >= {SPEEDUP_AIM}; {fleet['bags']} bags (25 s at 100 Hz): 1 worker "
             f"{fleet['one_worker_s']:.2f} s, 2 workers {fleet['two_workers_s']:.2f} s")]


def main(argv: list[str] | None = None) -> int:
    """Print :func:`measure` as JSON."""
    args = sys.argv[1:] if argv is None else argv
    print(json.dumps(measure(int(args[0]) if args else 40), indent=2))
    return 0


if __name__ == '__main__':
    sys.exit(main())
