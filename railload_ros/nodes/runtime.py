# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""How a node's process runs: ``run_node`` (the body of every ``main``), the executor,
the Fast DDS profile and the memory settings.

``run_node``: ``rclpy.init``, the node, an ``EventsExecutor``, and on the way out
(Ctrl-C, SIGTERM, the end of a replay) ``destroy_node`` and ``rclpy.try_shutdown``.
Before ``rclpy.init`` it gives Fast DDS :data:`FASTDDS_PROFILE` and fixes glibc's mmap
threshold, and after the node is made it freezes the startup objects: why, with the
figures, in docs/design.md#runtime-dds-and-memory.
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
import time
from typing import Any, Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from railload_ros.core.params import ParameterError
from railload_ros.nodes.parameters import params_file_problem, remember_command_line


class NodeStartupError(Exception):
    """A node cannot start (bad parameter, unreadable bag); already logged by the node."""

    railload_logged = True


#: Exit code of a node that cannot start (invalid parameters, missing bag).
EXIT_STARTUP = 2


def spin(executor: Any, context: Any, *, until: Callable[[], bool] | None = None,
         period: float = 0.1) -> None:
    """Spin ``executor`` until the context shuts down or ``until()`` is True.

    A loop over ``spin_once`` with a timeout: ``EventsExecutor.spin()`` of rclpy 7.1
    busy-waits and does not return on SIGTERM (docs/design.md#runtime-dds-and-memory).

    Raises:
        ExternalShutdownException: the context was shut down (SIGINT, SIGTERM).
    """
    while context.ok():
        if until is not None and until():
            return
        executor.spin_once(timeout_sec=period)
    raise ExternalShutdownException()


def spin_until(executor: Any, predicate: Callable[[], bool], timeout: float, *,
               step: float = 0.01) -> bool:
    """Spin ``executor`` in steps of at most ``step`` s until ``predicate()`` holds or
    ``timeout`` s (monotonic) have passed; the predicate's last value."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return bool(predicate())
        executor.spin_once(timeout_sec=step)
    return True


def make_executor(context: Any) -> Any:
    """The EventsExecutor of rclpy 7.1 (several times the rate of the others)."""
    from rclpy.experimental import EventsExecutor
    return EventsExecutor(context=context)


#: The Fast DDS XML profile of the suite's processes (docs/design.md#runtime-dds-and-memory).
FASTDDS_PROFILE = """\
<?xml version="1.0" encoding="UTF-8"?>
<!-- railload_ros: subscriptions free each payload once taken; publishers as rmw_fastrtps
     makes them by default, but with a heartbeat every 0.1 s instead of 3 s (a reliable
     reader asks for what it missed when it hears one: at 1 kHz the repair must come well
     within the writer's history of 1 s).  Written by
     railload_ros.nodes.runtime.use_fastdds_profile. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <subscriber profile_name="railload subscriber" is_default_profile="true">
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
    </subscriber>
    <publisher profile_name="railload publisher" is_default_profile="true">
      <qos><publishMode><kind>SYNCHRONOUS</kind></publishMode></qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </publisher>
  </profiles>
</dds>
"""

#: The profile of a process that reads latched topics (``railload record``, permit_node):
#: none, rmw_fastrtps' defaults, under which a late reader gets the latched state
#: (docs/design.md#runtime-dds-and-memory).
LATCHED_READER_PROFILE: str | None = None

#: Environment variables by which a user chooses Fast DDS profiles (then left alone).
_PROFILE_VARIABLES = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE",
                      "RMW_FASTRTPS_USE_QOS_FROM_XML")


#: Environment variable that turns :data:`FASTDDS_PROFILE` off (``0``, ``false``, ``off``).
PROFILE_SWITCH = "RAILLOAD_FASTDDS_PROFILE"


def use_fastdds_profile(environ: dict | None = None, profile: str = FASTDDS_PROFILE) -> str:
    """Point Fast DDS at ``profile`` (call before ``rclpy.init``).

    Writes it to ``<tempdir>/railload_fastdds_<uid>_<hash>.xml`` and sets
    ``FASTRTPS_DEFAULT_PROFILES_FILE`` and ``RMW_FASTRTPS_USE_QOS_FROM_XML=1`` in this
    process.  Nothing happens when another RMW is chosen, when the environment names a
    Fast DDS profile already, or when :data:`PROFILE_SWITCH` turns it off.  Returns the
    profile file used ('' if none).
    """
    env = os.environ if environ is None else environ
    if env.get(PROFILE_SWITCH, "").strip().lower() in ("0", "false", "off", "no"):
        return ""
    if env.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp") not in ("rmw_fastrtps_cpp",
                                                                  "rmw_fastrtps_dynamic_cpp"):
        return ""
    if any(env.get(name) for name in _PROFILE_VARIABLES):
        return ""
    digest = hashlib.sha1(profile.encode()).hexdigest()[:12]
    path = os.path.join(tempfile.gettempdir(), f"railload_fastdds_{os.getuid()}_{digest}.xml")
    try:
        if not os.path.isfile(path):
            scratch = f"{path}.{os.getpid()}"
            with open(scratch, "w") as handle:
                handle.write(profile)
            os.replace(scratch, path)
    except OSError:
        return ""  # no writable temp folder: rmw_fastrtps' defaults
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = path
    env["RMW_FASTRTPS_USE_QOS_FROM_XML"] = "1"
    return path


#: glibc's initial (and, fixed, only) mmap threshold [bytes]; M_MMAP_THRESHOLD = -3.
MMAP_THRESHOLD = 128 * 1024
_M_MMAP_THRESHOLD = -3


def return_large_blocks() -> bool:
    """Fix glibc's mmap threshold, so that freed large blocks go back to the system
    (docs/design.md#runtime-dds-and-memory); False without glibc."""
    import ctypes
    import ctypes.util

    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        return bool(libc.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD))
    except (OSError, AttributeError):
        return False


def freeze_startup_objects() -> None:
    """Move every object alive now (the imports, rclpy, numpy, scipy, the node) out of the
    garbage collector's reach (``gc.freeze``), so that a collection does not stall the
    node by scanning them all (docs/design.md#runtime-dds-and-memory)."""
    import gc

    gc.collect()
    gc.freeze()


def run_node(node_factory: Callable[..., Node], args: list[str] | None = None, *,
             fastdds_profile: str | None = FASTDDS_PROFILE) -> int:
    """The body of a node's ``main``: init, construct, spin, clean up; the exit code.

    ``fastdds_profile``: the Fast DDS XML profile of the process (None: rmw_fastrtps'
    defaults, for a process that reads latched topics: :data:`LATCHED_READER_PROFILE`).

    The node may define ``finished()`` (True when it is done, e.g. a replay at the end
    of its bag) and ``exit_code`` (returned then).  SIGINT and SIGTERM end the spin
    through rclpy's signal handlers (ExternalShutdownException): exit code 0.
    Parameter and bag errors raised by the constructor give exit code 2.
    """
    command_line = sys.argv if args is None else args
    remember_command_line(command_line)
    problem = params_file_problem(command_line)
    if problem:
        print(f"[FATAL] {problem}", file=sys.stderr)
        return EXIT_STARTUP
    if fastdds_profile is not None:
        use_fastdds_profile(profile=fastdds_profile)
    return_large_blocks()
    try:
        rclpy.init(args=args)
    except Exception as error:  # noqa: BLE001 - e.g. an unparsable --params-file
        message = " ".join(str(error).split()) or type(error).__name__
        print(f"[FATAL] cannot initialize ROS: {message.splitlines()[0][:300]}",
              file=sys.stderr)
        return EXIT_STARTUP
    node = None
    code = 0
    try:
        node = node_factory()
        executor = make_executor(node.context)
        executor.add_node(node)
        freeze_startup_objects()
        finished = getattr(node, "finished", None)
        spin(executor, node.context, until=finished)
        code = int(getattr(node, "exit_code", 0) or 0)
    except (KeyboardInterrupt, ExternalShutdownException):
        code = int(getattr(node, "exit_code", 0) or 0) if node is not None else 0
    except Exception as error:  # noqa: BLE001 - one line instead of a traceback
        from railload_ros.bagio.errors import BagError
        if node is not None and not node.context.ok():
            # SIGINT/SIGTERM shut the context down while a callback was publishing
            # ("publisher's context is invalid"): that is the shutdown, not a failure.
            code = int(getattr(node, "exit_code", 0) or 0)
        elif isinstance(error, (ParameterError, BagError, NodeStartupError)):
            if not getattr(error, "railload_logged", False):
                rclpy.logging.get_logger("railload").fatal(str(error))
            code = EXIT_STARTUP
        else:
            raise
    finally:
        if node is not None:
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
    return code
