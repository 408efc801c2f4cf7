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


def use_fastdds_profile(environ: dict | None = None, profile: str = FASTDDS_PROFILE, *,
                        qos_from_xml: bool = True) -> str:
    """Point Fast DDS at ``profile`` (call before ``rclpy.init``).

    Writes it to ``<tempdir>/railload_fastdds_<uid>_<hash>.xml`` and sets
    ``FASTRTPS_DEFAULT_PROFILES_FILE`` and (``qos_from_xml``, for a profile of
    publishers and subscribers) ``RMW_FASTRTPS_USE_QOS_FROM_XML=1`` in this process.
    Nothing happens when another RMW is chosen, when the environment names a Fast DDS
    profile already, or when :data:`PROFILE_SWITCH` turns a ``qos_from_xml`` profile
    off.  Returns the profile file used ('' if none).
    """
    env = os.environ if environ is None else environ
    if qos_from_xml and env.get(PROFILE_SWITCH, "").strip().lower() in ("0", "false", "off",
                                                                         "no"):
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
    if qos_from_xml:
        env["RMW_FASTRTPS_USE_QOS_FROM_XML"] = "1"
    return path


#: Environment variable that keeps Fast DDS' shared-memory transport (``shm``); by
#: default the suite's processes talk over UDP only (:func:`use_udp_transport`).
TRANSPORT_SWITCH = "RAILLOAD_TRANSPORT"
#: Socket buffers of the UDP transport [bytes]: 4 MiB holds thousands of the suite's
#: messages while a process stalls (Fast DDS' shared-memory port held 512); the kernel
#: caps it at net.core.rmem_max / wmem_max.
UDP_BUFFER = 4 * 1024 * 1024
#: Participant IDs on 127.0.0.1 a participant announces itself to (Fast DDS: 4): the
#: suite, its replay, a recorder, RViz and the tools of a machine's computer.
UDP_PEERS_RANGE = 32

#: Seconds between two of a participant's announcements of itself (Fast DDS: 3 s).  A
#: process started again learns of the running ones from their periodic announcement
#: (traced: a restarted node's first input came 0-2.8 s after the node was made,
#: ingest_node's at bag_replay's 3 s phase; at 0.2 s within 20 ms in 22 of 24
#: restarts, 0.16 s at most): docs/what_happens_when.md, "Supervising the suite".
ANNOUNCEMENT_PERIOD = 0.2

#: The discovery part of every participant profile of :func:`use_udp_transport`.
DISCOVERY_CONFIG = f"""\
          <discovery_config>
            <leaseAnnouncement>
              <sec>{int(ANNOUNCEMENT_PERIOD)}</sec>
              <nanosec>{round(ANNOUNCEMENT_PERIOD % 1 * 1e9)}</nanosec>
            </leaseAnnouncement>
          </discovery_config>
"""

#: The participant part of a profile of :func:`use_udp_transport` with the builtin
#: transports (narrowed to UDPv4 by ``FASTDDS_BUILTIN_TRANSPORTS``).
UDP_PARTICIPANT = f"""\
    <participant profile_name="railload participant" is_default_profile="true">
      <rtps>
        <builtin>
{DISCOVERY_CONFIG}        </builtin>
      </rtps>
    </participant>
"""

#: The participant part of a profile of :func:`use_udp_transport`: UDPv4 on the loopback
#: interface only (the reach of ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST), no shared memory.
LOOPBACK_UDP_PARTICIPANT = f"""\
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>railload loopback udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>{UDP_BUFFER}</sendBufferSize>
        <receiveBufferSize>{UDP_BUFFER}</receiveBufferSize>
        <maxInitialPeersRange>{UDP_PEERS_RANGE}</maxInitialPeersRange>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="railload participant" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>railload loopback udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
{DISCOVERY_CONFIG}          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
"""


def use_udp_transport(environ: dict | None = None) -> str:
    """Run this process's DDS participant without Fast DDS' shared-memory transport
    (call before ``rclpy.init``); the participant part of the XML profile to use ('' if
    none is needed).

    Why: Fast DDS 2.14's shared memory can leave a restarted reader without input for
    good (eProsima/Fast-DDS#5053).  A participant's shared-memory port is numbered by
    its participant ID, which a process started again after a SIGKILL takes over from
    its predecessor; it finds the predecessor's port a zombie, deletes the segment and
    makes a new one, while the writers that served the predecessor keep writing into the
    deleted segment they still map (the mechanism eProsima/Fast-DDS#4728 describes).
    Over UDP a port is a socket, freed with the process: nothing of it outlives it.

    With ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` rmw_fastrtps adds shared memory
    whatever a profile says, so the range becomes SUBNET with UDPv4 on 127.0.0.1 only
    and 127.0.0.1 as the initial peer (:data:`LOOPBACK_UDP_PARTICIPANT`): the same
    reach.  Otherwise Fast DDS' builtin transports are narrowed to UDPv4
    (``FASTDDS_BUILTIN_TRANSPORTS``, :data:`UDP_PARTICIPANT`).  Either way the
    participant announces itself every :data:`ANNOUNCEMENT_PERIOD` s.  Nothing happens
    when :data:`TRANSPORT_SWITCH` is ``shm``, another RMW is chosen, or the environment
    names Fast DDS profiles or transports already.
    """
    env = os.environ if environ is None else environ
    if env.get(TRANSPORT_SWITCH, "udp").strip().lower() == "shm":
        return ""
    if env.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp") not in ("rmw_fastrtps_cpp",
                                                                  "rmw_fastrtps_dynamic_cpp"):
        return ""
    if any(env.get(name) for name in (*_PROFILE_VARIABLES, "FASTDDS_BUILTIN_TRANSPORTS")):
        return ""
    if env.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "").strip().upper() == "LOCALHOST" \
            or env.get("ROS_LOCALHOST_ONLY", "") == "1":
        env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "SUBNET"
        env.pop("ROS_LOCALHOST_ONLY", None)
        return LOOPBACK_UDP_PARTICIPANT
    env["FASTDDS_BUILTIN_TRANSPORTS"] = "UDPv4"
    return UDP_PARTICIPANT


def with_participant(profile: str | None, participant: str) -> str | None:
    """``profile`` (an XML profile, None: none) with ``participant`` added to its
    ``<profiles>`` (a profile of its own if ``profile`` is None)."""
    if not participant:
        return profile
    if profile is None:
        return ('<?xml version="1.0" encoding="UTF-8"?>\n'
                '<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">\n'
                f"  <profiles>\n{participant}  </profiles>\n</dds>\n")
    head, tail = profile.split("<profiles>\n", 1)
    return f"{head}<profiles>\n{participant}{tail}"


def log_info(node: Node, message: str) -> None:
    """``node.get_logger().info(message)`` without rclpy's search for the caller.

    rclpy's logger finds the calling frame with ``inspect.getframeinfo``, whose first
    call resolves the path of every module loaded (~0.1 s of a node's start, measured on
    a loaded two-core machine; ~1 ms a call after it).  A node's start-up lines go to
    rcutils directly, with the caller's function, file and line as rclpy gives them.
    """
    from rclpy.impl.implementation_singleton import rclpy_implementation
    from rclpy.logging import LoggingSeverity

    logger = node.get_logger()
    if not logger.is_enabled_for(LoggingSeverity.INFO):
        return
    caller = sys._getframe(1)
    try:
        rclpy_implementation.rclpy_logging_rcutils_log(
            int(LoggingSeverity.INFO), logger.name, message, caller.f_code.co_name,
            os.path.abspath(caller.f_code.co_filename), caller.f_lineno)
    except AttributeError:   # another rclpy: its own logger
        logger.info(message)


#: The hidden topic of :class:`DiscoveryNudge`'s passing subscription.
NUDGE_TOPIC = "_railload_discovery_nudge"
#: Fewest seconds between two nudges: one repairs everything a new process lacks of this
#: one, and the publishers of one process are matched within a few ms of each other.
NUDGE_PERIOD = 0.1


class DiscoveryNudge:
    """Makes a process started again learn this node's subscriptions at once instead of
    at Fast DDS' next endpoint-discovery heartbeat (every 1 s, fixed in Fast DDS 2.14).

    The running participant learns of a new one first (its announcements) and sends it
    its endpoints at once, before the new one knows the sender: they are dropped, and
    resent only when the sender's discovery writer next sends a heartbeat (reasoned
    from the phase below, not traced on the wire).  Until then the new process's
    publishers know no reader here and send nothing (traced: a restarted node's output
    reached a running reader 0-2.3 s after it was first published, at the reader's own
    1 s phase).  When a subscription here is matched with a new publisher, the new
    process knows this one (it sent the publisher); a subscription made and destroyed
    then is a new endpoint, sent with a heartbeat, so the new process asks for what it
    lacks (traced after it: within 10 ms of the first publication in 7 of 8 restarts,
    0.24 s once).  Call :meth:`matched` from a subscription's ``matched`` event; not on
    one with a liveliness lease (``nodes.parameters.nudges_safely``).
    """

    def __init__(self, node: Node):
        self.node = node
        self.count = 0
        self._at = -float("inf")

    def matched(self, status: Any) -> None:
        """The ``matched`` event of a subscription: nudge unless a publisher went away.

        A change of 0 nudges too: under the EventsExecutor the event at times reports a
        new publisher with ``current_count_change`` 0 (3 of 4 probes, the count up by
        one), and a nudge too many costs a passing subscription.
        """
        if status.current_count_change < 0:
            return
        now = time.monotonic()
        if now - self._at < NUDGE_PERIOD:
            return
        self._at = now
        from std_msgs.msg import Empty
        try:
            passing = Node.create_subscription(self.node, Empty, NUDGE_TOPIC, _ignore, 1)
            self.node.destroy_subscription(passing)
        except Exception:  # noqa: BLE001 - a context shutting down: nothing to repair
            return
        self.count += 1


def _ignore(_message: Any) -> None:
    """The passing subscription's callback (it never receives anything)."""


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
    """Move every object alive now (the imports, rclpy, numpy, the node) out of the
    garbage collector's reach (``gc.freeze``), so that a collection does not stall the
    node by scanning them all (docs/design.md#runtime-dds-and-memory)."""
    import gc

    gc.collect()
    gc.freeze()


def env_profile_switch_off() -> bool:
    """Whether :data:`PROFILE_SWITCH` turns :data:`FASTDDS_PROFILE` off here."""
    return os.environ.get(PROFILE_SWITCH, "").strip().lower() in ("0", "false", "off", "no")


def run_node(node_factory: Callable[..., Node], args: list[str] | None = None, *,
             fastdds_profile: str | None = FASTDDS_PROFILE) -> int:
    """The body of a node's ``main``: init, construct, spin, clean up; the exit code.

    ``fastdds_profile``: the Fast DDS XML profile of the process (None: rmw_fastrtps'
    defaults, for a process that reads latched topics: :data:`LATCHED_READER_PROFILE`).
    Either way the process talks over UDP only (:func:`use_udp_transport`).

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
    if env_profile_switch_off():
        fastdds_profile = None
    participant = use_udp_transport()
    if fastdds_profile is not None:
        use_fastdds_profile(profile=with_participant(fastdds_profile, participant))
    elif participant:
        use_fastdds_profile(profile=with_participant(None, participant), qos_from_xml=False)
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
