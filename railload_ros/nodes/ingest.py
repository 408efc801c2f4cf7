"""ingest_node: strokes and line pressures -> joint_states (stage 1 of the chain).

Subscribed (sensor-data QoS):
    ``strokes`` (sensor_msgs/JointState; names ``swing``, ``boom_cylinder``,
    ``stick_cylinder``, ``bucket_cylinder`` in any order) and the eight
    ``pressure/<line>`` (sensor_msgs/FluidPressure).
Published (reliable):
    ``joint_states`` (sensor_msgs/JointState): ``swing_joint`` ... ``bucket_joint``,
    position theta2..theta5 [rad], velocity their causal rates [rad/s] (NaN until the
    filter is primed), effort the actuator torques from the pressures [N*m]; with the
    header of the strokes message.  Exactly one per strokes message: an invalid sample
    (bad message shape, stale or implausible pressure, stroke out of range) gives NaN
    and its reason is logged and shown in ``/diagnostics``.
    ``/diagnostics``: the node's status at 1 Hz.

The join (core.join): each strokes sample takes, per line, the pressure reading nearest
to its stamp within ``ingest.max_pressure_age``.  It waits until every line has a
reading stamped at or after it, or until the next strokes message arrives, or for
``ingest.max_pressure_age`` of wall time, whichever comes first.
"""

from __future__ import annotations

import time
from collections import deque

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, JointState

from railload_ros.core.chain import Ingest
from railload_ros.core.join import PressureJoin
from railload_ros.core.kinematics import KinematicsError
from railload_ros.core.names import JOINT_NAMES, PRESSURE_LINES, STROKE_NAMES, pressure_topic
from railload_ros.core.params import MachineParams
from railload_ros.core.rates import CausalDerivatives
from railload_ros.core.xp import SCALAR
from railload_ros.nodes.common import (
    DIAGNOSTICS_TOPIC,
    NAN4,
    OK,
    STALE,
    WARN,
    MachineParameters,
    RateMeter,
    diagnostic_status,
    output_qos,
    run_node,
    sensor_qos,
    stamp_seconds,
    status_prefix,
)

_STROKE_INDEX = {name: index for index, name in enumerate(STROKE_NAMES)}


def strokes_from_message(msg: JointState) -> tuple[tuple[float, ...] | None, str]:
    """The four strokes in STROKE_NAMES order, or (None, reason) for a bad message."""
    names = list(msg.name)
    positions = msg.position
    if len(positions) != len(names):
        return None, f"strokes: {len(names)} names but {len(positions)} positions"
    for field in ("velocity", "effort"):
        values = getattr(msg, field)
        if len(values) not in (0, len(names)):
            return None, f"strokes: {len(names)} names but {len(values)} {field} values"
    if len(set(names)) != len(names):
        twice = sorted({name for name in names if names.count(name) > 1})
        return None, f"strokes: duplicate names {', '.join(twice)}"
    unknown = [name for name in names if name not in _STROKE_INDEX]
    if unknown:
        return None, f"strokes: unknown names {', '.join(unknown)}"
    missing = [name for name in STROKE_NAMES if name not in names]
    if missing:
        return None, f"strokes: missing {', '.join(missing)}"
    values = [0.0] * len(STROKE_NAMES)
    for name, value in zip(names, positions):
        values[_STROKE_INDEX[name]] = float(value)
    return tuple(values), ""


class IngestNode(Node):
    """Strokes + pressures -> joint_states; see the module docstring.

    Constructible in-process (e.g. by the monitor) with a shared ``context``, a
    ``namespace`` and explicit ``parameter_overrides`` (see
    :func:`~railload_ros.nodes.common.machine_parameter_overrides`).
    """

    def __init__(self, node_name: str = "ingest_node", **kwargs):
        super().__init__(node_name, **kwargs)
        try:
            self.machine = MachineParameters(self, on_change=self._configure)
        except Exception:
            self.destroy_node()
            raise
        self._pending: deque[tuple[JointState, float]] = deque()
        self.join: PressureJoin | None = None
        self.rates: CausalDerivatives | None = None
        self._configure(self.machine.params)

        self.output_count = 0
        self.invalid_count = 0
        self.last_reason = ""
        self.last_stamp = None
        self.strokes_meter = RateMeter()
        self.pressure_meters = [RateMeter() for _ in PRESSURE_LINES]

        self.joint_publisher = self.create_publisher(JointState, "joint_states", output_qos())
        self.diagnostics_publisher = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC,
                                                           output_qos(10))
        self.create_subscription(JointState, "strokes", self._on_strokes, sensor_qos())
        for index, line in enumerate(PRESSURE_LINES):
            self.create_subscription(
                FluidPressure, pressure_topic(line),
                lambda msg, index=index: self._on_pressure(index, msg), sensor_qos())
        self._wait_timer = None
        self._start_wait_timer()
        self.create_timer(1.0, self.publish_diagnostics)
        self.get_logger().info("ingest_node ready: strokes + pressure/* -> joint_states")

    # ------------------------------------------------------------------ parameters
    @property
    def params(self) -> MachineParams:
        """The current machine parameters."""
        return self.machine.params

    def _configure(self, params: MachineParams) -> None:
        """(Re)build the stages from the parameters (at start and after a change)."""
        self.ingest = Ingest(params)
        if self.join is None:
            self.join = PressureJoin(len(PRESSURE_LINES), params.max_pressure_age)
        if self.join.max_age != params.max_pressure_age:
            self.join.max_age = params.max_pressure_age
            if getattr(self, "_wait_timer", None) is not None:
                self._start_wait_timer()
        if (self.rates is None or self.rates.window != params.causal_window
                or self.rates.max_gap != params.max_gap):
            self.rates = CausalDerivatives(len(JOINT_NAMES), window=params.causal_window,
                                           max_gap=params.max_gap)

    def _start_wait_timer(self) -> None:
        """The timer that ends a sample's wait for its pressures after
        ``ingest.max_pressure_age`` of wall time (checked twice per that period)."""
        if self._wait_timer is not None:
            self.destroy_timer(self._wait_timer)
        self._wait_timer = self.create_timer(self.params.max_pressure_age / 2.0,
                                             self._on_wait_timer)

    # ------------------------------------------------------------------ inputs
    def _on_pressure(self, index: int, msg: FluidPressure) -> None:
        self.pressure_meters[index].tick()
        self.join.add(index, stamp_seconds(msg.header.stamp), float(msg.fluid_pressure))
        self._drain(force=False)

    def _on_strokes(self, msg: JointState) -> None:
        self.strokes_meter.tick()
        # The sample before this one waits no longer.
        self._drain(force=True)
        self._pending.append((msg, time.monotonic()))
        self._drain(force=False)

    def _on_wait_timer(self) -> None:
        if not self._pending:
            return
        deadline = time.monotonic() - self.params.max_pressure_age
        while self._pending and self._pending[0][1] <= deadline:
            self._process(self._pending.popleft()[0])
        self._drain(force=False)

    def _drain(self, *, force: bool) -> None:
        """Process the waiting samples whose pressures are complete (all if ``force``)."""
        while self._pending:
            msg = self._pending[0][0]
            if not force and not self.join.ready(stamp_seconds(msg.header.stamp)):
                return
            self._pending.popleft()
            self._process(msg)

    # ------------------------------------------------------------------ one sample
    def _process(self, msg: JointState) -> None:
        stamp = stamp_seconds(msg.header.stamp)
        strokes, reason = strokes_from_message(msg)
        pressures = self.join.join(stamp)
        theta = torque = rate = NAN4
        if not reason:
            reason = self.ingest.check(strokes, pressures)
        if not reason:
            try:
                theta, torque, _ = self.ingest.convert(strokes, pressures, SCALAR)
            except KinematicsError as error:
                reason = str(error)
                theta = torque = NAN4
        if not reason:
            rate, _, primed = self.rates.update(stamp, theta)
            if not primed:
                rate = NAN4
        else:
            self.invalid_count += 1
            text = f"invalid sample at t = {stamp:.3f} s: {reason}"
            if not self.last_reason:  # the first of a run of invalid samples
                self.get_logger().warn(text)
            else:
                self.get_logger().warn(text, throttle_duration_sec=2.0)
        self.last_reason = reason
        self.last_stamp = msg.header.stamp
        out = JointState()
        out.header.stamp = msg.header.stamp
        out.header.frame_id = msg.header.frame_id
        out.name = list(JOINT_NAMES)
        out.position = [float(value) for value in theta]
        out.velocity = [float(value) for value in rate]
        out.effort = [float(value) for value in torque]
        self.joint_publisher.publish(out)
        self.output_count += 1

    # ------------------------------------------------------------------ diagnostics
    def publish_diagnostics(self) -> None:
        """The node's status: input age and rate, the last sample's validity."""
        now = time.monotonic()
        age = self.strokes_meter.age(now)
        if age > self.params.input_timeout:
            level = STALE
            message = ("no strokes received yet" if self.strokes_meter.last is None
                       else f"no strokes for {age:.1f} s")
        elif self.last_reason:
            level, message = WARN, f"invalid input: {self.last_reason}"
        else:
            level, message = OK, "joining strokes and pressures"
        values = {
            "input age [s]": age,
            "strokes rate [Hz]": self.strokes_meter.rate(now),
            "samples published": self.output_count,
            "invalid samples": self.invalid_count,
            "waiting samples": len(self._pending),
            "last reason": self.last_reason or "-",
        }
        for line, meter in zip(PRESSURE_LINES, self.pressure_meters):
            values[f"pressure/{line} rate [Hz]"] = meter.rate(now)
        array = DiagnosticArray()
        array.header.stamp = (self.last_stamp if self.last_stamp is not None
                              else self.get_clock().now().to_msg())
        array.status = [diagnostic_status(f"{status_prefix(self)}: ingest_node", level,
                                          message, self.get_fully_qualified_name(),
                                          values)]
        self.diagnostics_publisher.publish(array)


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run railload_ros ingest_node``."""
    return run_node(IngestNode, args)


if __name__ == "__main__":
    import sys
    sys.exit(main())
