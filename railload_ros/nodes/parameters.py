# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The machine parameters on a ROS node: descriptors, sources, validation, run-time changes.

Every node that computes declares all of ``core.params.SCHEMA`` with a
``ParameterDescriptor`` (description with the unit, ``read_only`` for the geometry and
the suite-wide parameters, the schema's limits as ranges).  Where the values come from
(the bundled file, ``-p`` on the command line, a complete parameter file) and which may
change at run time: docs/parameters.md#how-a-node-gets-its-parameters.  Every change is
validated again with ``params_from_flat`` and refused with the reason when invalid.

``frame_prefix`` (string, read-only, default '') is put in front of every frame id the
node publishes (``excavator_7/`` gives ``excavator_7/track_center``), so that several
machines share one TF tree.
"""

from __future__ import annotations

import array
import sys
from typing import Any, Callable, Mapping, Sequence

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
    SetParametersResult,
)
from rclpy.node import Node
from rclpy.parameter import Parameter

from railload_ros.core.names import frame_prefix_problem
from railload_ros.core.params import ParameterError, ParamSpec
from railload_ros.core.params import (
    SCHEMA,
    SPECS,
    SUITE_WIDE,
    MachineParams,
    default_params_path,
    params_from_flat,
    read_yaml_parameters,
)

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


def remember_command_line(argv: Sequence[str]) -> None:
    """Note the command line of this process (``run_node``, before the node exists), so
    that :class:`MachineParameters` tells ``-p`` values from a parameter file's."""
    _command_line[:] = argv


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


def nudges_safely(qos_profile: Any) -> bool:
    """Whether a subscription of ``qos_profile`` may take a ``matched`` event callback.

    Not with a liveliness lease: rmw_fastrtps 8.4 takes the event's lock and then the
    reader's to read the matched status, while Fast DDS' receive thread holds the
    reader's and waits for the event's to report a liveliness change; the two deadlocked
    the kill rig's watcher (process stack, 2026-12-22), on a subscription with both.
    Without a lease Fast DDS reports no liveliness change.
    """
    lease = getattr(qos_profile, "liveliness_lease_duration", None)
    if lease is None:   # a depth: the default QoS, no lease
        return True
    from rclpy.duration import Infinite
    return lease.nanoseconds <= 0 or lease >= Infinite


class MachineNode(Node):
    """A node of the suite: an rclpy Node with the machine parameters, ``self.machine``
    (made by the subclass with :meth:`MachineParameters.of` before any publisher)."""

    machine: MachineParameters

    def __init__(self, node_name: str, **kwargs):
        from railload_ros.nodes.diagnostics import SimClockWatch, steady_clock
        from railload_ros.nodes.runtime import DiscoveryNudge
        #: Makes a restarted upstream process send to this node at once (its docstring).
        #: Made before rclpy's Node.__init__, which subscribes to /clock through
        #: :meth:`create_subscription` when ``use_sim_time`` is true.
        self.discovery_nudge = DiscoveryNudge(self)
        super().__init__(node_name, **kwargs)
        self._steady = steady_clock()
        self.sim_clock = SimClockWatch(self)

    @property
    def params(self) -> MachineParams:
        """The current machine parameters."""
        return self.machine.params

    def create_subscription(self, msg_type, topic: str, callback: Callable, qos_profile,
                            *, event_callbacks=None, **kwargs):
        """A subscription whose ``matched`` event nudges a new publisher's process
        (:class:`railload_ros.nodes.runtime.DiscoveryNudge`), unless it has event
        callbacks of its own or a liveliness lease (:func:`nudges_safely`)."""
        if event_callbacks is None and nudges_safely(qos_profile):
            from rclpy.event_handler import SubscriptionEventCallbacks
            event_callbacks = SubscriptionEventCallbacks(matched=self.discovery_nudge.matched)
        return super().create_subscription(msg_type, topic, callback, qos_profile,
                                           event_callbacks=event_callbacks, **kwargs)

    def create_timer(self, timer_period_sec: float, callback: Callable, callback_group=None,
                     clock=None, autostart: bool = True):
        """A timer on the steady clock unless ``clock`` says otherwise: the watchdog, the
        heartbeats and the permit's evaluation run on a node on ``use_sim_time`` whose
        ``/clock`` stopped or never came (their times are ``time.monotonic()`` too)."""
        return super().create_timer(timer_period_sec, callback, callback_group,
                                    clock or self._steady, autostart)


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
        from railload_ros.nodes.runtime import log_info
        if not given:
            log_info(node, f"no machine parameters given: using the bundled "
                           f"{self.source}")
        elif from_command_line:
            log_info(node, f"{', '.join(sorted(given))} from the command line, the "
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
