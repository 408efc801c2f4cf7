# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Fixtures shared by all railload_ros tests.

Fixtures:
    repo_root: the source tree (the folder holding setup.py).
    install_space: the colcon install prefix of this package, ``<install>/railload_ros``,
        laid out the way ``ros2 run`` finds things (lib/railload_ros/<exe>,
        share/railload_ros/...).  Under ``make test`` that is ``install/railload_ros`` of the
        repository; if it is missing or older than the sources (plain ``pytest``), the package
        is built once per session into a temporary folder with ``colcon build``.
    package_share: ``<install_space>/share/railload_ros`` (package.xml, config/, launch/, bags/).
    install_env: a fresh copy of ``os.environ`` for starting installed executables as
        subprocesses: the install prefix on AMENT_PREFIX_PATH, its site-packages on
        PYTHONPATH and the venv's bin/ on PATH (LD_LIBRARY_PATH for the ROS wheels is
        inherited from this process).
    console_scripts: the executable names declared in setup.py.
    stale_install_files: files of install_space that are missing or differ from the sources.
    params_file_with: a factory, ``params_file_with(ingest__input_timeout=1.0)``: the
        bundled parameter file with those values changed, written to a temporary file.
    loaded_params_file, loaded_params: the bundled file with the watchdog and the join's
        wait of a loaded machine (support.failsafe_rig.LOADED_SUITE), and its machine.
    params, flat_params: the bundled 17 t machine (MachineParams; flat ``{"boom.mass": ...}``).
    harness: a fresh in-process ROS world for one test (support.ros_harness.Harness).
    processes: installed executables started in process groups of their own
        (railload_ros.bench.processes.Processes), all stopped by group at the end.
    synthetic_bag, synthetic_safe_bag: 6 s of the small Chain-consistent motion
        (support.synthetic) with and without the lifting digging force.
    railload: ``railload(*args)`` runs ``railload_ros.cli.main.main(args)`` in this
        process (support.cli): a CompletedProcess with the exit code and the output.
    cycle_bag, broken_bags: one synthesized hard cycle, and bags that must be refused
        (support.bags).

Plain helpers shared by several folders are in the package test/support (``from
support.bags import bundled_bag``), not in conftest files.

Markers: ``ros`` (needs rclpy), ``slow`` (deselect with ``-m "not slow"``), and for
pytest-xdist (``make test``: ``-n 2 --dist loadgroup``) ``timing`` and ``cpu_heavy``:
the tests of both run one after another on one worker, so that no test that keeps the
cores busy runs beside one that holds live processes to a latency or a rate (see
pytest_collection_modifyitems); and while a ``timing`` test runs, no ``ros`` test runs on
the other worker (machine_share: the other worker takes tests without live processes).

Every test session gets ROS_DOMAIN_ID (if unset: from the PID, 1..101),
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and the venv prefix on AMENT_PREFIX_PATH before the
first test is collected, so node tests of parallel runs never meet.  Under pytest-xdist
(``-n 2``) each worker is a session of its own with a domain of its own: worker gw0 keeps
the session's domain, worker gwK takes the first free domain from the session's + K on,
held with the lock files of .ci/env.sh (``/tmp/railload_ros_domain_<id>.lock``) for the
worker's life; domains 1..101 (those .ci/env.sh hands out) wrap around within 1..101.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent
PACKAGE = 'railload_ros'
#: Set by ``make check``: the run holds only the check tier (test/check_tier.txt), which
#: needs no rclpy and no install space; either is refused in it, so that a test that
#: needs them fails there instead of slowing the tier or passing by luck.
CHECK_TIER = os.environ.get('RAILLOAD_CHECK_TIER') == '1'

#: The domain lock of this xdist worker, held open (locked) while the worker lives.
_domain_lock = None
#: The domains .ci/env.sh hands out; the highest a ROS domain may be on Linux.
_SHELL_DOMAINS = 101
_MAX_DOMAIN = 232


def _worker_domain(base: int, worker: int) -> int:
    """The first domain from ``base + worker`` on that no other run holds (flock)."""
    import fcntl

    global _domain_lock
    top = _SHELL_DOMAINS if base <= _SHELL_DOMAINS else _MAX_DOMAIN
    low = 1 if base <= _SHELL_DOMAINS else base
    span = top - low + 1
    for step in range(span):
        domain = (base - low + worker + step) % span + low
        lock = open(f'/tmp/railload_ros_domain_{domain}.lock', 'a')
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            lock.close()
            continue
        _domain_lock = lock
        return domain
    raise RuntimeError(f'no free ROS domain for xdist worker {worker} (base {base})')


def _private_ros_environment() -> None:
    """Set the ROS variables that keep this test run to itself (unless already set)."""
    os.environ.setdefault('ROS_DOMAIN_ID', str(os.getpid() % 101 + 1))
    worker = os.environ.get('PYTEST_XDIST_WORKER', '')
    if worker.startswith('gw') and int(worker[2:]) > 0 and _domain_lock is None:
        os.environ['ROS_DOMAIN_ID'] = str(
            _worker_domain(int(os.environ['ROS_DOMAIN_ID']), int(worker[2:])))
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    os.environ.setdefault('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp')
    os.environ.setdefault('ROS_LOG_DIR', str(REPO_ROOT / 'log' / 'ros'))
    os.environ.setdefault('PYTHONUNBUFFERED', '1')
    os.environ.setdefault('MPLBACKEND', 'Agg')
    if sys.prefix not in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        ament = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
        os.environ['AMENT_PREFIX_PATH'] = os.pathsep.join([*ament, sys.prefix])


def pytest_configure(config: pytest.Config) -> None:
    """Register the markers and set the private ROS environment before collection."""
    if CHECK_TIER:
        sys.modules['rclpy'] = None     # `import rclpy` raises ImportError in the tier
    config.addinivalue_line('markers', 'ros: needs rclpy (the ROS 2 Jazzy wheels)')
    config.addinivalue_line(
        'markers', 'slow: takes more than a few seconds (deselect with -m "not slow")')
    config.addinivalue_line(
        'markers', 'timing: asserts a latency, a rate or "no sample lost" of live '
        'processes; under xdist these and the cpu_heavy ones run one after another on one '
        'worker')
    config.addinivalue_line(
        'markers', 'cpu_heavy: keeps the cores busy for long (several processes flat '
        'out); under xdist these and the timing ones run one after another on one worker')
    _private_ros_environment()


#: The markers whose tests share one xdist group (``--dist loadgroup``), in the order
#: they run in it: the timing tests first, while the other worker runs light tests.
ONE_AT_A_TIME = ('timing', 'cpu_heavy')


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """On an xdist worker under ``--dist loadgroup``: the tests of the markers of
    :data:`ONE_AT_A_TIME` in one group, so that no two of them run at once, and every
    other test in the group of its file, so that a module-scoped fixture is made once.

    That group goes first (with ``--no-loadscope-reorder`` the first worker takes it):
    it is the longest chain of one worker (about half of the suite's test time), and it
    should not start last."""
    if not getattr(config.option, 'loadgroup', False):   # set by xdist on its workers
        return

    def rank(item: pytest.Item) -> int:
        return next((rank for rank, name in enumerate(ONE_AT_A_TIME)
                     if item.get_closest_marker(name)), len(ONE_AT_A_TIME))

    files_with_ros = {item.nodeid.split('::')[0] for item in items
                      if item.get_closest_marker('ros') and rank(item) == len(ONE_AT_A_TIME)}
    for item in items:
        if item.get_closest_marker('xdist_group') is None:
            group = 'one_at_a_time' if rank(item) < len(ONE_AT_A_TIME) else None
            item.add_marker(pytest.mark.xdist_group(group or item.nodeid.split('::')[0]))
    # The files without live processes next: the other worker takes them while the
    # timing tests run, when a ros test would wait (machine_share).
    items.sort(key=lambda item: (rank(item), item.nodeid.split('::')[0] in files_with_ros))


def _share_mode(item: pytest.Item) -> int | None:
    """How a test shares the machine with the other xdist worker: a ``timing`` test
    alone among live tests (LOCK_EX), a ``ros`` test beside others (LOCK_SH), any other
    test freely (None)."""
    if item.get_closest_marker('timing'):
        return fcntl.LOCK_EX
    if item.get_closest_marker('ros'):
        return fcntl.LOCK_SH
    return None


@contextlib.contextmanager
def machine_share(run_id: str, mode: int):
    """Hold the session's share lock in ``mode``; yields the seconds waited for it.

    Why: a timing test asserts that live processes lose no sample, and a second suite
    of live processes on the other worker (a dozen processes and their DDS traffic on
    two cores) made it lose some (CI: 92 of 4,149 strokes samples in the soak while
    test_events replayed a bag beside it).  A turnstile (taken exclusively, briefly, by
    every test) keeps a waiting timing test from being passed by a stream of shared
    holders."""
    folder = Path(tempfile.gettempdir())
    with open(folder / f'railload_pytest_{run_id}.turnstile', 'a') as turnstile, \
            open(folder / f'railload_pytest_{run_id}.share', 'a') as share:
        start = time.monotonic()
        fcntl.flock(turnstile, fcntl.LOCK_EX)
        try:
            fcntl.flock(share, mode)
        finally:
            fcntl.flock(turnstile, fcntl.LOCK_UN)
        try:
            yield time.monotonic() - start
        finally:
            fcntl.flock(share, fcntl.LOCK_UN)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item: pytest.Item, nextitem: pytest.Item | None):
    """Under xdist: setup, call and teardown of each test (module fixtures included, as
    they are set up and torn down in it) inside :func:`machine_share`; the seconds
    waited are a property of the test in the junit xml."""
    workerinput = getattr(item.config, 'workerinput', None)
    mode = _share_mode(item)
    if workerinput is None or mode is None:
        yield
        return
    with machine_share(workerinput['testrunuid'], mode) as waited:
        item.user_properties.append(('waited for the machine [s]', round(waited, 1)))
        yield


@pytest.fixture(scope='session', autouse=True)
def private_ros_domain() -> str:
    """Make sure this session has its own ROS domain and stays on localhost."""
    _private_ros_environment()
    assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE']
    return os.environ['ROS_DOMAIN_ID']


@pytest.fixture(scope='session')
def repo_root() -> Path:
    """The source tree: the folder holding setup.py and package.xml."""
    return REPO_ROOT


@pytest.fixture(scope='session')
def install_space(repo_root: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The colcon install prefix ``.../install/railload_ros`` (built if missing or stale)."""
    from support.install_space import build_install_space, installed_files_out_of_date

    if CHECK_TIER:
        pytest.fail('the check tier builds nothing: this test belongs out of '
                    'test/check_tier.txt')
    candidate = repo_root / 'install' / PACKAGE
    if candidate.is_dir():
        stale = installed_files_out_of_date(candidate, repo_root)
        if not stale:
            return candidate
        reason = f'{candidate} is older than the sources ({", ".join(stale[:5])}, ...)'
    else:
        reason = f'{candidate} does not exist'
    base = tmp_path_factory.mktemp('colcon')
    sys.stderr.write(f'\nconftest: {reason}; building into {base}\n')
    return build_install_space(base, repo_root)


@pytest.fixture(scope='session')
def package_share(install_space: Path) -> Path:
    """``<install_space>/share/railload_ros``."""
    return install_space / 'share' / PACKAGE


@pytest.fixture
def install_env(install_space: Path) -> dict[str, str]:
    """Environment for subprocesses started from the install space (a fresh copy per test)."""
    from railload_ros.bench.processes import install_env as environment
    return environment(install_space)


@pytest.fixture(scope='session')
def console_scripts(repo_root: Path) -> list[str]:
    """Executable names declared as console_scripts in setup.py."""
    from support.install_space import console_script_names

    return console_script_names(repo_root / 'setup.py')


@pytest.fixture
def stale_install_files(repo_root: Path, install_space: Path) -> list[str]:
    """Files of install_space that are missing or differ from their sources (empty: fresh)."""
    from support.install_space import installed_files_out_of_date

    return installed_files_out_of_date(install_space, repo_root)


@pytest.fixture(scope='session')
def params_file_with(tmp_path_factory: pytest.TempPathFactory):
    """``make(**changes) -> Path``: the bundled parameter file (ROS 2 format) with
    ``changes`` applied, ``__`` separating the levels (``ingest__input_timeout=1.0`` is
    ``ingest.input_timeout``, as support.failsafe_rig.flat_with spells them)."""
    import yaml

    from railload_ros.core.params import default_params_path

    def make(**changes) -> Path:
        document = yaml.safe_load(default_params_path().read_text())
        for key, value in changes.items():
            *branches, leaf = key.split('__')
            node = document['/**']['ros__parameters']
            for branch in branches:
                node = node[branch]
            if leaf not in node:
                raise KeyError(f'no parameter {key.replace("__", ".")}')
            node[leaf] = value
        path = tmp_path_factory.mktemp('params') / 'excavator_17t.yaml'
        path.write_text(yaml.safe_dump(document))
        return path

    return make


@pytest.fixture(scope='session')
def loaded_params_file(params_file_with) -> Path:
    """The bundled parameter file with the watchdog and the join's wait of a loaded
    machine, for the tests that hold whole-bag node runs to the offline chain
    (support.failsafe_rig.LOADED_SUITE says why)."""
    from support.failsafe_rig import LOADED_SUITE
    return params_file_with(**LOADED_SUITE)


@pytest.fixture(scope='session')
def loaded_params(loaded_params_file: Path):
    """The machine of ``loaded_params_file``."""
    from railload_ros.core.params import load_params
    return load_params(loaded_params_file)


@pytest.fixture(scope='session')
def params():
    """The bundled 17 t machine."""
    from railload_ros.core.params import load_params
    return load_params()


@pytest.fixture(scope='session')
def flat_params():
    """The bundled parameter file, flat (``{"boom.mass": 1270.0, ...}``)."""
    from railload_ros.core.params import default_params_path, read_yaml_parameters
    return read_yaml_parameters(default_params_path())


@pytest.fixture
def harness():
    """A fresh in-process ROS world for one test."""
    from support.ros_harness import Harness

    world = Harness()
    try:
        yield world
    finally:
        world.close()


@pytest.fixture
def processes(install_space, install_env, tmp_path):
    """Start installed executables; all of them are stopped (by group) at the end."""
    from railload_ros.bench.processes import Processes

    started = Processes(install_space, install_env, tmp_path)
    try:
        yield started
    finally:
        started.stop_all()


@pytest.fixture(scope='session')
def synthetic_bag(tmp_path_factory) -> Path:
    """6 s at 100 Hz: the alarm clears once primed, fires in the middle, clears again."""
    from support.synthetic import write_sensor_bag
    return write_sensor_bag(tmp_path_factory.mktemp('synthetic') / 'lift')


@pytest.fixture(scope='session')
def synthetic_safe_bag(tmp_path_factory) -> Path:
    """The same motion without the lifting digging force: no lift-off once primed."""
    from support.synthetic import write_sensor_bag
    return write_sensor_bag(tmp_path_factory.mktemp('synthetic') / 'safe', lift_force=0.0)


@pytest.fixture
def railload(capfd):
    """``railload(*args)``: the command in this process (support.cli); a
    CompletedProcess with its exit code and text output."""
    from support.cli import run_in_process

    def run(*args: object) -> subprocess.CompletedProcess:
        return run_in_process(capfd, *args)
    return run


@pytest.fixture(scope='session')
def cycle_bag(tmp_path_factory) -> Path:
    """One synthesized hard cycle (``paper``, seed 1) at 100 Hz with truth (a wheel lifts)."""
    from support.bags import write_cycle_bag
    return write_cycle_bag(tmp_path_factory.mktemp('cli') / 'cycle')


@pytest.fixture(scope='session')
def broken_bags(tmp_path_factory, cycle_bag) -> dict[str, Path]:
    """Bags that must be refused: name -> path."""
    from support.bags import write_broken_bags
    return write_broken_bags(tmp_path_factory.mktemp('broken'), cycle_bag)
