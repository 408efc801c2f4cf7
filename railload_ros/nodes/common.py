"""What every railload node shares: parameters, QoS, message conversion and ``main``.

Parameters.  Every node that computes declares all of ``core.params.SCHEMA`` with a
``ParameterDescriptor`` (description with the unit, ``read_only`` for the machine
geometry, ``FloatingPointRange`` / ``IntegerRange`` where the schema gives limits) and no
built-in defaults:

* a node that got no machine parameter at all (no ``--params-file``, no overrides) takes
  the bundled ``config/excavator_17t.yaml`` and says so in its log;
* a node whose machine parameters all come from ``-p name:=value`` on its command line
  takes those and the rest from the bundled file (and logs which it set);
* a node that got machine parameters from a parameter file (or as overrides in-process)
  needs all of them, valid, since a file for another machine that forgets one must not
  silently take the 17 t machine's value: otherwise it logs one line naming the
  parameter (the :class:`~railload_ros.core.param_schema.ParameterError` message), publishes
  nothing and its ``main`` exits with code 2.

The tunable parameters (``alarm.*``, ``ingest.max_pressure_age``, ...) may be set while
the node runs; every change is validated again with ``params_from_flat`` and refused
with the reason when invalid.  Setting a read-only (geometry) parameter is refused by
rclpy, and so is setting a suite-wide one (``core.params.SUITE_WIDE``: used by several
nodes, whose copies would drift apart after one ``ros2 param set``): the parameter file
is their one source.

``frame_prefix`` (string, read-only, default '') is put in front of every frame id the
node publishes (``excavator_7/`` gives ``excavator_7/track_center``), so that several
machines share one TF tree.

QoS.  Sensor inputs: ``qos_profile_sensor_data`` (best effort, volatile) with a deeper
queue (:data:`SENSOR_DEPTH`); outputs: reliable, volatile, keep last
:data:`OUTPUT_DEPTH`; ``lift_off``: reliable,
transient local, keep last 1.

Stamps.  Outputs carry the very ``builtin_interfaces/Time`` object of the input sample
(so the stamps are equal bit for bit); the core works on float seconds
``sec + nanosec * 1e-9``, the formula bagio uses for recordings.

``run_node`` is the body of every ``main``: ``rclpy.init``, the node, an
``EventsExecutor``, and on the way out (Ctrl-C, SIGTERM, the end of a replay)
``destroy_node`` and ``rclpy.try_shutdown``.

DDS memory.  With rmw_fastrtps' defaults a subscription keeps a payload buffer per
history slot, each grown to the largest message it ever held and never shrunk: a few
oversized messages (a faulty driver sending 10^6-element arrays) make a node grow by up
to depth x their size, for good.  ``run_node`` therefore gives Fast DDS, before
``rclpy.init`` and unless the environment chooses a Fast DDS profile itself or turns it
off (``RAILLOAD_FASTDDS_PROFILE=0``), the profile :data:`FASTDDS_PROFILE` (written to a
temporary file, named in ``FASTRTPS_DEFAULT_PROFILES_FILE`` with
``RMW_FASTRTPS_USE_QOS_FROM_XML=1`` in this process; docs/parameters.md):
subscriptions free a payload once it is taken (``DYNAMIC``),
publishers keep rmw_fastrtps' defaults (synchronous, preallocated with realloc;
rmw_fastrtps publishes synchronously since ros2/rmw_fastrtps#571: an asynchronous
publisher hands every message to a thread of its own, a context switch per message
that costs a relay ~60 us of CPU per message on a 2-core machine) but send a heartbeat
every 0.1 s instead of Fast DDS' 3 s: a reliable reader asks again for a sample lost
on the way (a full shared-memory port while the reader's process stalled) when it
hears one, and at 1 kHz that must happen well within the writer's history of
:data:`OUTPUT_DEPTH` samples (a 10 min soak at 1 kHz had lost 512 samples in one piece
between dynamics_node and wheel_load_node with the 3 s period).  And ``run_node``
fixes glibc's mmap threshold at its initial 128 kB (:func:`return_large_blocks`): freed
blocks above it go back to the system at once, where glibc would otherwise raise the
threshold to the size of the first large block freed and keep later ones in its heaps
(one per thread).  Together: a node's own memory (RssAnon) after any number of
oversized messages is what it was before them (test/failsafe/test_bad_messages.py);
while it lags it holds the messages queued for it, at most :data:`SENSOR_DEPTH` per
sensor topic, each freed when taken.  Its VmRSS also counts the pages of a publisher's
shared-memory segment that a message touched (RssShmem, at most that segment's size,
512 kB by Fast DDS' default): the publisher's memory, mapped in, and unmapped a few
seconds after the publisher has gone (measured: 15 MiB after 16 MB messages through a
128 MB segment, gone 1.5-5 s after the publisher exited).
"""

from __future__ import annotations

import array
import hashlib
import math
import os
import sys
import tempfile
import time
from collections import deque
from typing import Any, Callable, Iterable, Mapping, Sequence

import rclpy
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
    SetParametersResult,
)
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)

from railload_ros.core.names import frame_prefix_problem
from railload_ros.core.param_schema import ParameterError, ParamSpec
from railload_ros.core.params import (
    SCHEMA,
    SPECS,
    SUITE_WIDE,
    MachineParams,
    default_params_path,
    params_from_flat,
    read_yaml_parameters,
)

# ----------------------------------------------------------------------------- QoS
#: Keep-last depth of the sensor subscriptions: 0.5 s of samples at 1 kHz, so that a
#: stall of the node's process (a busy two-core machine stalls one for tens of ms) or a
#: burst of a replay catching up does not overflow the best-effort reader's queue.  The
#: subscriptions allocate a payload only while it is queued (FASTDDS_PROFILE), so the
#: depth costs memory only when it is used.
SENSOR_DEPTH = 500
#: Keep-last depth of the reliable outputs and internal topics: 1 s of samples at 1 kHz
#: (a reader that lags by more than the writer's history loses the samples between).
OUTPUT_DEPTH = 1000


def sensor_qos(depth: int = SENSOR_DEPTH) -> QoSProfile:
    """``qos_profile_sensor_data`` (best effort, volatile) with a keep-last ``depth``."""
    profile = QoSProfile(depth=depth)
    profile.history = qos_profile_sensor_data.history
    profile.reliability = qos_profile_sensor_data.reliability
    profile.durability = qos_profile_sensor_data.durability
    return profile


def output_qos(depth: int = OUTPUT_DEPTH) -> QoSProfile:
    """Outputs and the internal topics: reliable, volatile, keep last ``depth``."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def latched_qos() -> QoSProfile:
    """``lift_off``: reliable, transient local (latched), keep last 1."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


#: The diagnostics topic (absolute: one per system, not per machine namespace).
DIAGNOSTICS_TOPIC = "/diagnostics"

# ----------------------------------------------------------------------------- stamps
ZERO3 = (0.0, 0.0, 0.0)
NAN3 = (math.nan, math.nan, math.nan)
NAN4 = (math.nan,) * 4


def stamp_seconds(stamp: Time) -> float:
    """Float seconds of a header stamp: ``sec + nanosec * 1e-9`` (as bagio computes it)."""
    return stamp.sec + stamp.nanosec * 1e-9


def stamp_key(stamp: Time) -> tuple[int, int]:
    """An exact, hashable key of a stamp (for pairing messages by identical stamp)."""
    return (stamp.sec, stamp.nanosec)


def seconds_stamp(seconds: float) -> Time:
    """A ``builtin_interfaces/Time`` for float seconds, rounded to the nanosecond."""
    sec = math.floor(seconds)
    nanosec = int(round((seconds - sec) * 1e9))
    if nanosec >= 1_000_000_000:
        sec, nanosec = sec + 1, nanosec - 1_000_000_000
    return Time(sec=int(sec), nanosec=nanosec)


def wrench_msg(stamp: Time, frame_id: str, force: Sequence[float],
               torque: Sequence[float] = ZERO3) -> WrenchStamped:
    """A ``geometry_msgs/WrenchStamped`` with the given stamp object (not a copy)."""
    msg = WrenchStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    vector = msg.wrench.force
    vector.x, vector.y, vector.z = float(force[0]), float(force[1]), float(force[2])
    vector = msg.wrench.torque
    vector.x, vector.y, vector.z = float(torque[0]), float(torque[1]), float(torque[2])
    return msg


def wrench_vectors(msg: WrenchStamped) -> tuple[tuple[float, float, float],
                                                tuple[float, float, float]]:
    """(force, torque) of a WrenchStamped as tuples of floats."""
    force, torque = msg.wrench.force, msg.wrench.torque
    return (force.x, force.y, force.z), (torque.x, torque.y, torque.z)


def all_finite(*vectors: Iterable[float]) -> bool:
    """Whether every component of every vector is finite."""
    return all(math.isfinite(value) for vector in vectors for value in vector)


# ----------------------------------------------------------------------------- diagnostics
#: DiagnosticStatus levels (bytes in rclpy).
OK, WARN, ERROR, STALE = (DiagnosticStatus.OK, DiagnosticStatus.WARN,
                          DiagnosticStatus.ERROR, DiagnosticStatus.STALE)


def status_prefix(node: Node) -> str:
    """``railload`` in the root namespace, ``railload /excavator_7`` under a namespace,
    so that several machines can share the absolute ``/diagnostics`` topic."""
    namespace = node.get_namespace()
    return "railload" if namespace in ("", "/") else f"railload {namespace}"


def diagnostic_status(name: str, level: bytes, message: str, hardware_id: str,
                      values: Mapping[str, Any]) -> DiagnosticStatus:
    """A DiagnosticStatus; floats in ``values`` are written with 6 significant digits."""
    status = DiagnosticStatus()
    status.name = name
    status.level = level
    status.message = message
    status.hardware_id = hardware_id
    status.values = [KeyValue(key=key, value=_shown(value)) for key, value in values.items()]
    return status


def _shown(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


class Throttle:
    """Lets an action through at most once per ``period`` seconds (wall time).

    rclpy's ``throttle_duration_sec`` decides only after it has located the caller
    (``inspect`` and ``os.path.realpath`` on every call): ~0.2 ms a suppressed message on
    this machine, a fifth of a core at 1 kHz for a node that meets a run of bad input.
    Deciding first keeps bad input as cheap as good input.
    """

    def __init__(self, period: float):
        self.period = period
        self._next = -math.inf

    def ready(self, now: float | None = None) -> bool:
        """Whether the action may happen now (and if so, the period starts again)."""
        now = time.monotonic() if now is None else now
        if now < self._next:
            return False
        self._next = now + self.period
        return True


class RateMeter:
    """Message rate over a sliding wall-clock window, and the age of the newest message."""

    def __init__(self, window: float = 2.0):
        self.window = window
        self._times: deque[float] = deque()
        self.last: float | None = None
        self.count = 0

    def tick(self, now: float | None = None) -> None:
        """Count one message received at ``now`` (monotonic seconds)."""
        now = time.monotonic() if now is None else now
        self._times.append(now)
        self.last = now
        self.count += 1
        self._trim(now)

    def _trim(self, now: float) -> None:
        while self._times and self._times[0] < now - self.window:
            self._times.popleft()

    def rate(self, now: float | None = None) -> float:
        """Messages per second over the window [Hz]."""
        now = time.monotonic() if now is None else now
        self._trim(now)
        return len(self._times) / self.window

    def age(self, now: float | None = None) -> float:
        """Seconds since the newest message (inf if none yet)."""
        now = time.monotonic() if now is None else now
        return math.inf if self.last is None else now - self.last


# ----------------------------------------------------------------------------- parameters
_ROS_TYPES = {
    "float": ParameterType.PARAMETER_DOUBLE,
    "int": ParameterType.PARAMETER_INTEGER,
    "str": ParameterType.PARAMETER_STRING,
}


def parameter_descriptor(spec: ParamSpec) -> ParameterDescriptor:
    """The ROS descriptor of one schema parameter (description with unit, ranges);
    read-only for the geometry and the suite-wide parameters."""
    kind = _ROS_TYPES.get(spec.kind, ParameterType.PARAMETER_DOUBLE_ARRAY)
    bounds = []
    if spec.positive:
        bounds.append("> 0")
    if spec.low is not None or spec.high is not None:
        bounds.append(f"range [{'-inf' if spec.low is None else spec.low}, "
                      f"{'inf' if spec.high is None else spec.high}]")
    shape = "" if spec.kind in _ROS_TYPES else f" ({spec.kind[5:]} numbers)"
    text = f"{spec.description} [{spec.unit}]{shape}"
    if bounds:
        text += "; " + ", ".join(bounds)
    if spec.name in SUITE_WIDE:
        text += "; suite-wide: set it in the parameter file, read-only at run time"
    descriptor = ParameterDescriptor(name=spec.name, type=kind, description=text,
                                     read_only=spec.read_only or spec.name in SUITE_WIDE)
    if spec.kind == "float" and (spec.low is not None or spec.high is not None):
        descriptor.floating_point_range = [FloatingPointRange(
            from_value=-sys.float_info.max if spec.low is None else float(spec.low),
            to_value=sys.float_info.max if spec.high is None else float(spec.high),
            step=0.0)]
    elif spec.kind == "int" and spec.low is not None and spec.high is not None:
        descriptor.integer_range = [IntegerRange(from_value=int(spec.low),
                                                 to_value=int(spec.high), step=1)]
    return descriptor


def _plain(value: Any) -> Any:
    """rclpy parameter values as plain Python (arrays -> lists)."""
    if isinstance(value, (array.array, tuple, list)):
        return list(value)
    return value


def _ros_value(spec: ParamSpec, value: Any) -> Any:
    """A validated value in the type of the parameter's descriptor (ints of a float
    parameter become floats)."""
    if spec.kind == "float":
        return float(value)
    if spec.kind.startswith("float"):
        return [float(item) for item in value]
    return value


def machine_overrides_given(node: Node) -> dict[str, Any]:
    """The machine parameters among a node's overrides (params files, constructor)."""
    overrides = getattr(node, "_parameter_overrides", {}) or {}
    return {name: _plain(parameter.value) for name, parameter in overrides.items()
            if name in SPECS}


def command_line_parameters(argv: Sequence[str]) -> set[str]:
    """Names set with ``-p name:=value`` / ``--param`` in ``argv`` (``-p node:name:=v``
    counts for every node)."""
    names = set()
    for flag, word in zip(argv, argv[1:]):
        if flag in ("-p", "--param") and ":=" in word:
            names.add(word.split(":=", 1)[0].rsplit(":", 1)[-1])
    return names


#: The command line of this process as ``run_node`` handed it to ``rclpy.init``.
_command_line: list[str] = []


def machine_parameter_overrides(source: str | Mapping[str, Any] | None = None
                                ) -> list[Parameter]:
    """Machine parameters as ``parameter_overrides`` for constructing a node in-process.

    Args:
        source: a ROS 2 parameter file, a flat ``{"boom.mass": ...}`` mapping, or None
            for the bundled ``config/excavator_17t.yaml``.
    """
    if source is None or isinstance(source, (str, bytes)) or hasattr(source, "__fspath__"):
        flat = read_yaml_parameters(source or default_params_path())
    else:
        flat = dict(source)
    return [Parameter(name, value=_plain(value)) for name, value in flat.items()
            if name in SPECS]


class MachineParameters:
    """The machine parameters of one node: declared, validated, tunable at run time.

    Args:
        node: the node to declare them on (before it creates any publisher).
        on_change: called with the new :class:`MachineParams` after an accepted change
            of tunable parameters.

    Raises:
        ParameterError: a parameter is missing, of the wrong type or invalid; the node
            has logged it (one line) and ``error.railload_logged`` is True.
    """

    @classmethod
    def of(cls, node: Node, on_change: Callable[[MachineParams], None] | None = None
           ) -> MachineParameters:
        """The parameters of a node under construction; a node that cannot have them
        is destroyed before the error goes on (it must not stay half made on the graph)."""
        try:
            return cls(node, on_change)
        except Exception:
            node.destroy_node()
            raise

    def __init__(self, node: Node, on_change: Callable[[MachineParams], None] | None = None):
        self.node = node
        self.on_change = on_change
        self._pending: tuple[MachineParams, dict[str, Any]] | None = None
        given = machine_overrides_given(node)
        from_command_line = set(given) <= command_line_parameters(_command_line or sys.argv)
        try:
            if given and not from_command_line:
                flat = given
                self.source = "parameter overrides"
            else:
                path = default_params_path()
                flat = {**read_yaml_parameters(path), **given}
                self.source = str(path)
            self.params = params_from_flat(flat)
            self.frame_prefix = self._declare_frame_prefix(node)
        except ParameterError as error:
            node.get_logger().fatal(str(error))
            error.railload_logged = True
            raise
        if not given:
            node.get_logger().info(f"no machine parameters given: using the bundled "
                                   f"{self.source}")
        elif from_command_line:
            node.get_logger().info(f"{', '.join(sorted(given))} from the command line, the "
                                   f"other parameters from the bundled {self.source}")
        self.flat = {spec.name: _ros_value(spec, self.params.flat[spec.name])
                     for spec in SCHEMA}
        node.declare_parameters("", [(spec.name, self.flat[spec.name],
                                      parameter_descriptor(spec)) for spec in SCHEMA],
                                ignore_override=True)
        node.add_on_set_parameters_callback(self._validate)
        node.add_post_set_parameters_callback(self._apply)

    @staticmethod
    def _declare_frame_prefix(node: Node) -> str:
        descriptor = ParameterDescriptor(
            name="frame_prefix", type=ParameterType.PARAMETER_STRING, read_only=True,
            description="put in front of every published frame id, e.g. excavator_7/ "
                        "(several machines on one TF tree) [-]")
        prefix = node.declare_parameter("frame_prefix", "", descriptor).value
        problem = frame_prefix_problem(prefix)
        if problem:
            raise ParameterError(f"parameter {problem}")
        return prefix

    def _validate(self, parameters: list[Parameter]) -> SetParametersResult:
        changed = {p.name: _plain(p.value) for p in parameters if p.name in SPECS}
        if not changed:
            return SetParametersResult(successful=True)
        flat = dict(self.flat)
        flat.update(changed)
        try:
            params = params_from_flat(flat)
        except ParameterError as error:
            return SetParametersResult(successful=False, reason=str(error))
        self._pending = (params, flat)
        return SetParametersResult(successful=True)

    def _apply(self, parameters: list[Parameter]) -> None:
        if self._pending is None:
            return
        params, flat = self._pending
        self._pending = None
        self.params = params
        self.flat = {spec.name: _ros_value(spec, flat[spec.name]) for spec in SCHEMA}
        names = ", ".join(p.name for p in parameters if p.name in SPECS)
        self.node.get_logger().info(f"parameters changed: {names}")
        if self.on_change is not None:
            self.on_change(params)


# ----------------------------------------------------------------------------- main
class NodeStartupError(Exception):
    """A node cannot start (bad parameter, unreadable bag); already logged by the node."""

    railload_logged = True


#: Exit code of a node that cannot start (invalid parameters, missing bag).
EXIT_STARTUP = 2


def spin(executor: Any, context: Any, *, until: Callable[[], bool] | None = None,
         period: float = 0.1) -> None:
    """Spin ``executor`` until the context shuts down or ``until()`` is True.

    rclpy 7.1's ``EventsExecutor.spin()`` busy-waits and does not return on SIGTERM;
    ``spin_once`` with a timeout does neither, so this loops over it.

    Raises:
        ExternalShutdownException: the context was shut down (SIGINT, SIGTERM).
    """
    while context.ok():
        if until is not None and until():
            return
        executor.spin_once(timeout_sec=period)
    raise ExternalShutdownException()


def make_executor(context: Any) -> Any:
    """The EventsExecutor of rclpy 7.1 (several times the rate of the others)."""
    from rclpy.experimental import EventsExecutor
    return EventsExecutor(context=context)


def params_file_problem(argv: Sequence[str]) -> str:
    """Why a ``--params-file`` of the command line cannot be read ('' if all can).

    rcl would refuse them too, but with a multi-line message at ``rclpy.init``.
    """
    argv = list(argv)
    for index, word in enumerate(argv[:-1]):
        if word == "--params-file":
            try:
                read_yaml_parameters(argv[index + 1])
            except ParameterError as error:
                return str(error)
    return ""


#: The Fast DDS XML profile of the suite's processes (see the module docstring).
FASTDDS_PROFILE = """\
<?xml version="1.0" encoding="UTF-8"?>
<!-- railload_ros: subscriptions free each payload once taken; publishers as rmw_fastrtps
     makes them by default, but with a heartbeat every 0.1 s instead of 3 s (a reliable
     reader asks for what it missed when it hears one: at 1 kHz the repair must come well
     within the writer's history of 1 s).  Written by
     railload_ros.nodes.common.use_fastdds_profile. -->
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

#: The profile of a process that reads latched topics (``railload record``): none, the
#: rmw_fastrtps defaults.  Under an XML profile (RMW_FASTRTPS_USE_QOS_FROM_XML=1), a
#: reader of lift_off often did not get the writer's history when it matched: over
#: 40-start runs of the suite and the recorder here, lift_off's state had not come 2 s
#: after its publisher appeared in 14 of 160 starts with the recorder under a profile
#: (FASTDDS_PROFILE, or it without the subscriber or the heartbeat part), in none of 119
#: without (whatever the nodes used).  The recorder stores every message anyway, so
#: the bounded memory of DYNAMIC readers buys it nothing.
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
    """Fix glibc's mmap threshold (see the module docstring); False without glibc."""
    import ctypes
    import ctypes.util

    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        return bool(libc.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD))
    except (OSError, AttributeError):
        return False


def freeze_startup_objects() -> None:
    """Move every object alive now (the imports, rclpy, numpy, scipy, the node) out of the
    garbage collector's reach (``gc.freeze``).

    A full collection would otherwise scan them all, some 80 000 objects, ~30 ms on an idle
    core and several times that on a busy machine: at 1 kHz a stall longer than a
    subscription's queue (:data:`SENSOR_DEPTH` samples on the sensor topics) loses input.
    Afterwards a collection scans only what was made since, which the nodes keep small.
    """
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
    _command_line[:] = sys.argv if args is None else args
    problem = params_file_problem(_command_line)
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
