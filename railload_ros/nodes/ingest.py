# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""ingest_node: strokes and line pressures -> joint_states (stage 1 of the chain).

Subscribed (sensor-data QoS):
    ``strokes`` (sensor_msgs/JointState; names ``swing``, ``boom_cylinder``,
    ``stick_cylinder``, ``bucket_cylinder`` in any order) and the eight
    ``pressure/<line>`` (sensor_msgs/FluidPressure).
Published (reliable):
    ``joint_states`` (sensor_msgs/JointState): ``swing_joint`` ... ``bucket_joint``,
    position theta2..theta5 [rad], velocity their causal rates [rad/s], effort the
    actuator torques from the pressures [N*m]; with the header of the strokes message.
    Exactly one per strokes message, and never a NaN in it (robot_state_publisher
    turns NaN positions into TF errors): what is not known is left out.  An invalid
    sample (bad message shape, stale or implausible pressure, stroke out of range) has
    an empty ``effort`` (dynamics_node takes that as "unknown") and, as ``position``,
    the latest valid angles (held) or, before any, no joints at all; its reason is
    logged and shown in ``/diagnostics``.  ``velocity`` is empty until the rate filter
    is primed.
    ``/diagnostics``: the node's status every ``diagnostics.period`` (hardware_id
    ``machine_id``), and at once when the input turns bad, good again or silent (at
    most ten times a second).

With ``member_imu.input: members`` (a machine without stroke sensors) the strokes are
not subscribed; instead ``imu/boom``, ``imu/stick``, ``imu/bucket_link``
(sensor_msgs/Imu) and the swing encoder ``swing`` (sensor_msgs/JointState, the one name
``swing``, position theta2) are, all sensor-data QoS.  The member IMUs give theta3..theta5
(core.member_angles; with ``imu.input: undercarriage`` also ``imu``, for the carrier's
gravity, core.track_tilt); each swing message is a sample: its angles as strokes
(the stroke path's core from there on) and, as ``velocity``, the gyros' rates.  A
member IMU that is faulty, settling or older than ``ingest.input_timeout`` makes the
sample invalid, the reason naming the IMU.

Fail-safe input handling:

* ``strokes`` is taken as serialized bytes: a message larger than
  :data:`MAX_STROKES_BYTES` is rejected unread (its length is all that is looked at; a
  stroke message of four joints is a few hundred bytes), the others are deserialized and
  checked (names missing, duplicated or unknown, unequal array lengths).
* A pressure line without a reading within ``ingest.max_pressure_age`` of a sample is
  *stale*: the sample is unknown and the status STALE, naming the line.
* No strokes for ``ingest.input_timeout`` (wall time): the status turns STALE at once
  (wheel_load_node's watchdog raises the alarm).
* Strokes stamps going back by more than ``ingest.max_pressure_age`` (a looping bag, a
  restarted clock) start a new epoch: the waiting samples are processed, the pressure
  readings of the old epoch are dropped, the rate filter restarts (core.rates).

The join, and how long a sample waits for its pressures, is core.live_join's: while the
pressures arrive within ``ingest.max_pressure_age`` of their strokes, late or out of
order, the live join equals the offline one (core.join.join_nearest).  A joined sample
goes through stage 1 of the live chain (core.stages.Ingest.sample).
"""

from __future__ import annotations

import math
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import FluidPressure, JointState

from railload_ros.cdr.layout import peek_name_count
from railload_ros.cdr.single import JointStatePacker
from railload_ros.core.live import causal_filter
from railload_ros.core.live_join import LiveJoin
from railload_ros.core.names import (JOINT_NAMES, MEMBER_IMUS, PRESSURE_LINES, STROKE_NAMES,
                                    SWING_NAME, SWING_TOPIC, member_imu_topic, pressure_topic)
from railload_ros.core.params import MachineParams
from railload_ros.core.rates import CausalDerivatives
from railload_ros.core.stages import Ingest
from railload_ros.nodes.diagnostics import (
    DIAGNOSTICS_TOPIC,
    ERROR,
    OK,
    STALE,
    RateMeter,
    Throttle,
    diagnostic_status,
    status_prefix,
)
from railload_ros.nodes.messages import NAN4, all_finite, stamp_seconds
from railload_ros.nodes.parameters import MachineNode, MachineParameters
from railload_ros.nodes.qos import output_qos, sensor_qos
from railload_ros.nodes.runtime import log_info, run_node
from railload_ros.nodes.wire import (
    JointStateView,
    fluid_pressure_from_cdr,
    joint_state_from_cdr,
    stamp_from_cdr,
)

_STROKE_INDEX = {name: index for index, name in enumerate(STROKE_NAMES)}

#: Largest serialized strokes message decoded [bytes].  Four joints with names, positions,
#: velocities and efforts and a long frame id take well under 1 kB; anything beyond this
#: is rejected from its length alone, before any element is converted.
MAX_STROKES_BYTES = 16 * 1024
#: Fewest seconds between two diagnostics published at once on a change of state.
CHANGE_PERIOD = 0.1
#: Of a run of invalid samples the first is logged, then one every this many seconds.
WARN_PERIOD = 2.0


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


def strokes_from_cdr(raw: bytes) -> tuple[Time | None, str, tuple[float, ...] | None, str]:
    """(stamp, frame_id, strokes, reason) of a serialized strokes message.

    A message above :data:`MAX_STROKES_BYTES` is refused from its length (and, for the
    reason, the O(1) count of its names); only smaller ones are read (with struct,
    ``cdr.single``; rclpy's deserialization only for what that cannot read).
    """
    size = len(raw)
    if size > MAX_STROKES_BYTES:
        count = peek_name_count(raw)
        names = f", {count} names" if count is not None else ""
        return (stamp_from_cdr(raw), "", None,
                f"strokes: message of {size} bytes{names} rejected unread (a strokes "
                f"message has {len(STROKE_NAMES)} joints; limit {MAX_STROKES_BYTES} bytes)")
    fields = joint_state_from_cdr(raw, max_names=MAX_STROKES_BYTES)
    if fields is not None:
        strokes, reason = strokes_from_message(JointStateView(fields))
        return Time(sec=fields.sec, nanosec=fields.nanosec), fields.frame_id, strokes, reason
    try:
        msg = deserialize_message(raw, JointState)
    except Exception as error:  # noqa: BLE001 - whatever rmw makes of broken bytes
        return stamp_from_cdr(raw), "", None, f"strokes: undecodable message ({error})"
    strokes, reason = strokes_from_message(msg)
    return msg.header.stamp, msg.header.frame_id, strokes, reason




class IngestNode(MachineNode):
    """Strokes + pressures -> joint_states; see the module docstring.

    Constructible in-process (e.g. by the monitor) with a shared ``context``, a
    ``namespace`` and explicit ``parameter_overrides`` (see
    :func:`~railload_ros.nodes.parameters.machine_parameter_overrides`).
    """

    def __init__(self, node_name: str = "ingest_node", **kwargs):
        super().__init__(node_name, **kwargs)
        self.machine = MachineParameters.of(self, on_change=self._configure)
        self.join: LiveJoin | None = None
        self.rates: CausalDerivatives | None = None
        self.members = None   # core.member_angles.MemberAngles with member_imu.input members
        self.tilt = None      # core.track_tilt.TrackTilt for the member IMUs' gravity
        self._configure(self.machine.params)
        self.input_topic = "swing" if self.members is not None else "strokes"

        self.output_count = 0
        self.invalid_count = 0
        self.rejected_count = 0
        self.time_resets = 0
        self.last_reason = ""
        self.last_level = OK
        self.last_stamp = None
        self._strokes_stale = False
        self._published_state: tuple[bytes, str] = (OK, "")
        self._published_at = -math.inf
        self.strokes_meter = RateMeter()
        self._warn_throttle = Throttle(WARN_PERIOD)
        self.pressure_meters = [RateMeter() for _ in PRESSURE_LINES]

        self.joint_publisher = self.create_publisher(JointState, "joint_states", output_qos())
        self._joint_state = JointStatePacker(JOINT_NAMES)
        #: The latest valid joint angles, sent (held) while a sample is unknown.
        self.held_theta: tuple[float, ...] | None = None
        self.diagnostics_publisher = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC,
                                                           output_qos(10))
        if self.members is None:
            self.create_subscription(JointState, "strokes", self._on_strokes, sensor_qos(),
                                     raw=True)
        else:
            self._subscribe_members()
        for index, line in enumerate(PRESSURE_LINES):
            self.create_subscription(
                FluidPressure, pressure_topic(line),
                lambda raw, index=index: self._on_pressure(index, raw), sensor_qos(),
                raw=True)  # read with struct (nodes.wire): 8 messages a sample
        self._wait_timer = None
        self._start_wait_timer()
        self.create_timer(self.params.diagnostics_period, self.publish_diagnostics)
        log_info(self, f"ingest_node ready: {self._inputs()} + pressure/* -> joint_states")

    # ------------------------------------------------------------------ parameters
    def _configure(self, params: MachineParams) -> None:
        """(Re)build the stage from the parameters (at start and after a change)."""
        self.ingest = Ingest(params)
        if self.join is None:
            self.join = LiveJoin(params.max_pressure_age, self._process,
                                 restarted=self._on_new_epoch, delay=params.pressure_delay)
        self.join.delay = params.pressure_delay
        if self.join.max_age != params.max_pressure_age:
            self.join.max_age = params.max_pressure_age
            if getattr(self, "_wait_timer", None) is not None:
                self._start_wait_timer()
        # The velocity of joint_states: the causal fit that dynamics_node runs too.
        self.rates = causal_filter(params, self.rates)
        if params.member_imu_input == "members":
            from railload_ros.core.member_angles import MemberAngles, MemberSettings
            if self.members is None:
                self.members = MemberAngles(params, self.ingest.geometry)
            self.members.geometry = self.ingest.geometry
            self.members.configure(MemberSettings.from_params(params))
            if params.imu_input == "undercarriage":
                from railload_ros.core.track_tilt import TiltSettings, TrackTilt
                settings = TiltSettings.from_params(params)
                if self.tilt is None:
                    self.tilt = TrackTilt(settings)
                self.tilt.configure(settings)

    def _inputs(self) -> str:
        if self.members is None:
            return "strokes"
        return ", ".join(member_imu_topic(m) for m in MEMBER_IMUS) + ", swing" + (
            ", imu" if self.tilt is not None else "")

    def _subscribe_members(self) -> None:
        """The member IMUs, the swing encoder (and the undercarriage IMU)."""
        from sensor_msgs.msg import Imu

        self.member_meters = [RateMeter() for _ in MEMBER_IMUS]
        for index, member in enumerate(MEMBER_IMUS):
            self.create_subscription(
                Imu, member_imu_topic(member),
                lambda msg, index=index: self._on_member_imu(index, msg), sensor_qos())
        self.create_subscription(JointState, SWING_TOPIC, self._on_swing, sensor_qos())
        if self.tilt is not None:
            self.create_subscription(Imu, "imu", self._on_undercarriage_imu, sensor_qos())

    def _start_wait_timer(self) -> None:
        """The timer that ends a sample's wait for its pressures after
        ``ingest.max_pressure_age`` (plus ``ingest.pressure_delay``) of wall time (checked
        twice per ``ingest.max_pressure_age``), and
        notices silent strokes."""
        if self._wait_timer is not None:
            self.destroy_timer(self._wait_timer)
        self._wait_timer = self.create_timer(self.params.max_pressure_age / 2.0,
                                             self._on_wait_timer)

    # ------------------------------------------------------------------ inputs
    def _on_pressure(self, index: int, raw: bytes) -> None:
        reading = fluid_pressure_from_cdr(raw)
        if reading is None:
            return  # undecodable: dropped, as a typed subscription drops it
        self.pressure_meters[index].tick()
        sec, nanosec, value = reading
        self.join.add_pressure(index, sec + nanosec * 1e-9, value)  # stamp_seconds

    def _on_strokes(self, raw: bytes) -> None:
        self.strokes_meter.tick()
        if self._strokes_stale:
            self._strokes_stale = False
            self.get_logger().info("strokes received again")
        sample = strokes_from_cdr(raw)
        stamp, _, _, reason = sample
        self.join.add_strokes(sample, stamp_seconds(stamp) if stamp is not None else None,
                              time.monotonic(), needs_pressures=not reason)

    def _on_member_imu(self, index: int, msg) -> None:
        self.member_meters[index].tick()
        a, w = msg.linear_acceleration, msg.angular_velocity
        self.members.update(index, stamp_seconds(msg.header.stamp), (a.x, a.y, a.z),
                            (w.x, w.y, w.z))

    def _on_undercarriage_imu(self, msg) -> None:
        a, w = msg.linear_acceleration, msg.angular_velocity
        self.tilt.update(stamp_seconds(msg.header.stamp), (a.x, a.y, a.z), (w.x, w.y, w.z))

    def _on_swing(self, msg: JointState) -> None:
        """A swing encoder reading: one sample, its strokes from the member IMUs."""
        self.strokes_meter.tick()
        if self._strokes_stale:
            self._strokes_stale = False
            self.get_logger().info("swing received again")
        stamp = msg.header.stamp
        t = stamp_seconds(stamp)
        strokes, rates, reason = None, None, ""
        if list(msg.name) != [SWING_NAME] or len(msg.position) != 1:
            reason = (f"swing: names {list(msg.name)} with {len(msg.position)} positions "
                      f"(one name '{SWING_NAME}' expected)")
        elif not math.isfinite(msg.position[0]):
            reason = f"swing: position {msg.position[0]}"
        else:
            theta2 = float(msg.position[0])
            self.members.set_swing(theta2)
            if self.tilt is not None:
                gravity, _ = self.tilt.gravity_at(t)   # dynamics_node judges the tilt
                if gravity is not None:
                    self.members.set_gravity(gravity)
            theta, joint_rates, reason = self.members.joints_at(t)
            if not reason:
                try:
                    strokes = self.members.strokes_at(theta2, theta)
                except ValueError as error:   # KinematicsError: the linkage cannot reach
                    reason = f"member IMUs: {error}"
                rates = (self.members.swing_rate(), *joint_rates)
        sample = (stamp, msg.header.frame_id, strokes, reason, rates)
        self.join.add_strokes(sample, t, time.monotonic(), needs_pressures=not reason)

    def _on_new_epoch(self, back: float) -> None:
        self.time_resets += 1
        self.get_logger().warn(
            f"strokes stamps went back by {back:.3f} s (a looping bag, a restarted "
            "clock): a new epoch, the rate filter restarts")

    def _on_wait_timer(self) -> None:
        now = time.monotonic()
        self.join.expire(now)
        if not self._strokes_stale and self.strokes_meter.last is not None:
            age = self.strokes_meter.age(now)
            if age > self.params.input_timeout:
                self._strokes_stale = True
                self.get_logger().warn(
                    f"no {self.input_topic} for {age:.2f} s (ingest.input_timeout "
                    f"{self.params.input_timeout:g} s): no joint_states, the load is unknown")
                self.publish_diagnostics()

    # ------------------------------------------------------------------ one sample
    def _process(self, sample, t: float | None, pressures, stale: str) -> None:
        """One sample released by the join: (stamp, frame_id, strokes, reason) of
        :func:`strokes_from_cdr`, its stamp [s], the joined pressures and why any are
        stale (pressures None for a rejected message)."""
        stamp, frame_id, strokes, reason = sample[:4]
        gyro_rates = sample[4] if len(sample) > 4 else None   # the member IMUs' path
        if stamp is None:
            stamp = Time()
        level = ERROR
        theta = torque = rate = NAN4
        if reason:
            if len(sample) == 4:
                self.rejected_count += 1
        elif stale:
            reason, level = stale, STALE
        else:
            reason, theta, torque, _ = self.ingest.sample(strokes, pressures)
        if not reason:
            if gyro_rates is not None:
                rate = gyro_rates
            else:
                rate, _, primed = self.rates.update(t, theta)
                if not primed:
                    rate = NAN4
            level = OK
        else:
            self.invalid_count += 1
            text = f"invalid sample at t = {stamp_seconds(stamp):.3f} s: {reason}"
            first = not self.last_reason  # the first of a run of invalid samples
            if self._warn_throttle.ready() or first:
                self.get_logger().warn(text)
        self.last_reason = reason
        self.last_level = level
        self.last_stamp = stamp
        if all_finite(theta, rate, torque):
            # Packed bytes (nodes.wire), the JointState rclpy would make of these values.
            self.held_theta = theta
            self.joint_publisher.publish(self._joint_state.pack(
                stamp.sec, stamp.nanosec, frame_id, theta, rate, torque))
        else:
            self.joint_publisher.publish(self._partial_joint_state(
                stamp, frame_id, theta, rate, torque))
        self.output_count += 1
        if (level, reason) != self._published_state:
            self._state_changed(level)

    def _partial_joint_state(self, stamp: Time, frame_id: str, theta, rate,
                             torque) -> JointState:
        """The JointState of a sample not fully known: no NaN, the unknown left out."""
        msg = JointState()
        msg.header.stamp = stamp
        msg.header.frame_id = frame_id
        if all_finite(theta):
            self.held_theta = theta
            if all_finite(torque):
                msg.effort = list(torque)
        if self.held_theta is not None:
            msg.name = list(JOINT_NAMES)
            msg.position = list(self.held_theta)
            if msg.effort and all_finite(rate):
                msg.velocity = list(rate)
        return msg

    def _state_changed(self, level: bytes) -> None:
        """Publish the status at once when it changes (a new level always, a new reason at
        most every CHANGE_PERIOD seconds; the 1 Hz status catches up with the rest)."""
        now = time.monotonic()
        if level != self._published_state[0] or now - self._published_at >= CHANGE_PERIOD:
            self.publish_diagnostics()

    # ------------------------------------------------------------------ diagnostics
    def status(self) -> tuple[bytes, str]:
        """(level, message) of the node now."""
        age = self.strokes_meter.age()
        if age > self.params.input_timeout:
            return STALE, (f"no {self.input_topic} received yet"
                           if self.strokes_meter.last is None
                           else f"no {self.input_topic} for {age:.1f} s")
        if self.last_reason:
            kind = "stale input" if self.last_level == STALE else "invalid input"
            return self.last_level, f"{kind}: {self.last_reason}"
        return OK, f"joining {self.input_topic} and pressures"

    def publish_diagnostics(self) -> None:
        """The node's status: input age and rate, the last sample's validity."""
        now = time.monotonic()
        age = self.strokes_meter.age(now)
        level, message = self.status()
        values = {
            "input age [s]": age if math.isfinite(age) else "inf",
            f"{self.input_topic} rate [Hz]": self.strokes_meter.rate(now),
            f"{self.input_topic} received": self.strokes_meter.count,
            "samples published": self.output_count,
            "invalid samples": self.invalid_count,
            "rejected strokes messages": self.rejected_count,
            "waiting samples": self.join.waiting,
            "time resets": self.time_resets,
            "last reason": self.last_reason or "-",
        }
        for line, meter in zip(PRESSURE_LINES, self.pressure_meters):
            values[f"pressure/{line} rate [Hz]"] = meter.rate(now)
        if self.members is not None:
            from railload_ros.core.member_angles import SENSORS
            for member, sensor, meter, state in zip(MEMBER_IMUS, SENSORS, self.member_meters,
                                                    self.members.members):
                values[f"imu/{member} rate [Hz]"] = meter.rate(now)
                values[f"{sensor}"] = state.fault or "valid"
                values[f"{sensor} faults"] = state.faults
        array = DiagnosticArray()
        array.header.stamp = (self.last_stamp if self.last_stamp is not None
                              else self.get_clock().now().to_msg())
        array.status = [diagnostic_status(f"{status_prefix(self)}: ingest_node", level,
                                          message, self.params.machine_id,
                                          values)]
        self.diagnostics_publisher.publish(array)
        self._published_state = (self.last_level, self.last_reason)
        self._published_at = now


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run railload_ros ingest_node``."""
    return run_node(IngestNode, args)


if __name__ == "__main__":
    import sys
    sys.exit(main())
