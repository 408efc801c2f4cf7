# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""dynamics_node: joint_states -> load/total, load/static, digging_force (stage 2).

Subscribed (reliable): ``joint_states`` (sensor_msgs/JointState, as ingest_node
publishes it: theta2..theta5 and the actuator torques in ``effort``).
Published (reliable), one of each per joint_states message, with its header stamp:
    ``load/total`` (geometry_msgs/WrenchStamped, frame ``track_center``): F_I and M_I
    about O, with the inertial terms (paper eq. 4-8);
    ``load/static``: the same without the inertial terms (F_Is, M_Is);
    ``digging_force``: W at the cutting edge in track_center axes (torque zero).
    ``payload`` (geometry_msgs/InertiaStamped, frame ``track_center``, prefixed as every
    frame) at most every :data:`PAYLOAD_PERIOD` s of header stamps: ``inertia.m`` the
    mass of the material in the bucket [kg] (core.payload: the mean over
    ``payload.window`` out of the soil, held while digging; NaN before the first
    weighing), ``inertia.com`` the material's centre (``bucket.payload_com``) in
    track_center, the moments of inertia zero (a point mass).
    ``/diagnostics``: the node's status every ``diagnostics.period`` (hardware_id
    ``machine_id``), and at once when the loads turn unknown or known again (at most
    ten times a second).

With ``imu.input: undercarriage`` it also takes ``imu`` (sensor_msgs/Imu, best effort:
the undercarriage IMU's specific force and rates) for the cant and gradient live
(core.track_tilt.TrackTilt): each joint_states sample uses the gravity of the IMU
samples stamped up to it; while the IMU is invalid (frozen, saturated, disagreeing with
gravity, settling, or no sample for ``ingest.input_timeout`` of stamps) the loads are
unknown with the IMU's reason, or with ``imu.fallback: parameter`` computed with
``support.cant`` and ``support.gradient`` and the status WARN naming the IMU.

The work is stage 2 of the live chain (core.live.LiveLoads).  Rates and accelerations
come from the causal quadratic fit over ``rates.causal_window`` seconds
(core.rates.CausalDerivatives) on the positions; until it is primed, and for an
invalid sample (NaN, or without efforts: unknown at ingest_node), the loads are NaN
("unknown").  The filter restarts by itself
when the stamps jump by more than ``rates.max_gap`` or do not increase.
"""

from __future__ import annotations

import math
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import InertiaStamped, WrenchStamped
from sensor_msgs.msg import Imu, JointState

from railload_ros.cdr.single import WrenchPacker
from railload_ros.core.live import NOT_PRIMED, LiveLoads
from railload_ros.core.names import JOINT_NAMES, TRACK_FRAME
from railload_ros.core.params import MachineParams
from railload_ros.core.rates import CausalDerivatives
from railload_ros.core.stages import LoadModel
from railload_ros.core.track_tilt import TiltSettings, TrackTilt
from railload_ros.nodes.diagnostics import (
    DIAGNOSTICS_TOPIC,
    OK,
    STALE,
    WARN,
    RateMeter,
    diagnostic_status,
    status_prefix,
)
from railload_ros.nodes.messages import NAN3, NAN4, all_finite
from railload_ros.nodes.parameters import MachineNode, MachineParameters
from railload_ros.nodes.qos import output_qos, sensor_qos
from railload_ros.nodes.runtime import log_info, run_node
from railload_ros.nodes.wire import joint_state_from_cdr

#: Fewest seconds between two diagnostics published at once on a change of state.
CHANGE_PERIOD = 0.1
#: Fewest seconds of header stamps between two payload messages (a 1 s mean needs no
#: more than 10 Hz, and it costs the 1 kHz path nothing).
PAYLOAD_PERIOD = 0.1

_JOINT_INDEX = {name: index for index, name in enumerate(JOINT_NAMES)}
#: Why a joint_states sample without efforts is unknown (ingest_node leaves out what it
#: does not know instead of sending NaN).
UNKNOWN_JOINTS = "joint state unknown (ingest_node: invalid or stale input)"


def joints_from_message(msg: JointState) -> tuple[tuple, tuple, str]:
    """(theta, effort, reason) in JOINT_NAMES order; NaN and a reason for a bad message."""
    names = list(msg.name)
    if not msg.effort:
        return NAN4, NAN4, UNKNOWN_JOINTS
    if (sorted(names) != sorted(JOINT_NAMES) or len(msg.position) != len(names)
            or len(msg.effort) != len(names)):
        return NAN4, NAN4, "joint_states: unexpected names or array lengths"
    theta = [0.0] * 4
    effort = [0.0] * 4
    for name, position, torque in zip(names, msg.position, msg.effort):
        index = _JOINT_INDEX[name]
        theta[index] = float(position)
        effort[index] = float(torque)
    if not all_finite(theta, effort):
        return NAN4, NAN4, "invalid input sample"
    return tuple(theta), tuple(effort), ""


def joints_from_fields(fields) -> tuple[tuple, tuple, str]:
    """:func:`joints_from_message` of a JointState read by ``wire.joint_state_from_cdr``."""
    names = fields.names
    if not fields.effort:
        return NAN4, NAN4, UNKNOWN_JOINTS
    if (len(names) != len(JOINT_NAMES) or sorted(names) != _SORTED_NAMES
            or len(fields.position) != len(names) or len(fields.effort) != len(names)):
        return NAN4, NAN4, "joint_states: unexpected names or array lengths"
    if names == JOINT_NAMES:
        theta, effort = fields.position, fields.effort
    else:
        theta = [0.0] * 4
        effort = [0.0] * 4
        for name, position, torque in zip(names, fields.position, fields.effort):
            index = _JOINT_INDEX[name]
            theta[index] = position
            effort[index] = torque
    if not all_finite(theta, effort):
        return NAN4, NAN4, "invalid input sample"
    return tuple(theta), tuple(effort), ""


_SORTED_NAMES = sorted(JOINT_NAMES)


class DynamicsNode(MachineNode):
    """joint_states -> loads on the track and W; see the module docstring."""

    def __init__(self, node_name: str = "dynamics_node", **kwargs):
        super().__init__(node_name, **kwargs)
        self.machine = MachineParameters.of(self, on_change=self._configure)
        #: Stage 2 of the live chain: rate filter, load model, payload filter.
        self.stage = LiveLoads(LoadModel(self.machine.params))
        self._payload_at = -math.inf
        self.meter = RateMeter()
        self.input_count = 0
        self.unknown_count = 0
        self.last_reason = "no input yet"
        self._published_unknown = True
        self._published_at = -math.inf
        self._last_stamp: tuple[int, int] | None = None
        self._track_wrench = WrenchPacker(self.machine.frame_prefix + TRACK_FRAME)

        qos = output_qos()
        self.total_publisher = self.create_publisher(WrenchStamped, "load/total", qos)
        self.static_publisher = self.create_publisher(WrenchStamped, "load/static", qos)
        self.digging_publisher = self.create_publisher(WrenchStamped, "digging_force", qos)
        self.payload_publisher = self.create_publisher(InertiaStamped, "payload", qos)
        self.diagnostics_publisher = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC,
                                                           output_qos(10))
        # Taken raw and published as bytes (nodes.wire): the message conversion of rclpy
        # cost more than the load model.
        self.create_subscription(JointState, "joint_states", self._on_joint_states, qos,
                                 raw=True)
        #: The undercarriage IMU's tilt (None: cant and gradient are the parameters').
        self.tilt: TrackTilt | None = None
        self.imu_reason = ""
        if self.params.imu_input == "undercarriage":
            self.tilt = TrackTilt(TiltSettings.from_params(self.params))
            self.create_subscription(Imu, "imu", self._on_imu, sensor_qos())
        self.create_timer(self.params.diagnostics_period, self.publish_diagnostics)
        log_info(self, "dynamics_node ready: joint_states -> load/total, "
                       "load/static, digging_force")

    def _configure(self, params: MachineParams) -> None:
        self.stage.configure(LoadModel(params))
        if self.tilt is not None:
            self.tilt.configure(TiltSettings.from_params(params))

    def _on_imu(self, msg: Imu) -> None:
        a, w = msg.linear_acceleration, msg.angular_velocity
        stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        self.tilt.update(stamp, (a.x, a.y, a.z), (w.x, w.y, w.z))  # type: ignore[union-attr]

    @property
    def rates(self) -> CausalDerivatives:
        """The stage's causal rate filter."""
        return self.stage.rates

    @property
    def last_stamp(self) -> Time | None:
        """The header stamp of the latest joint_states message."""
        key = self._last_stamp
        return None if key is None else Time(sec=key[0], nanosec=key[1])

    def _on_joint_states(self, raw: bytes) -> None:
        fields = joint_state_from_cdr(raw)
        if fields is None:
            return  # undecodable: dropped, as a typed subscription drops it
        self.meter.tick()
        self.input_count += 1
        sec, nanosec = fields.sec, fields.nanosec
        theta, effort, reason = joints_from_fields(fields)
        force = moment = static_force = static_moment = digging = centre = NAN3
        stamp = sec + nanosec * 1e-9
        gravity, imu_reason = None, ""
        if self.tilt is not None:
            gravity, imu_reason = self.tilt.gravity_at(stamp)
        if not reason:
            loads, _, _, primed, reason = self.stage.step(stamp, theta, effort,
                                                          gravity=gravity)
            if self.tilt is not None and gravity is None:
                loads, reason = None, reason or imu_reason   # the rates go on
            if loads is not None:
                force, moment = loads.force, loads.moment
                static_force, static_moment = loads.static_force, loads.static_moment
                digging, centre = loads.digging_force, loads.payload_centre
                if not primed:
                    reason = NOT_PRIMED
        if reason:
            self.unknown_count += 1
        changed = reason != self.last_reason or imu_reason != self.imu_reason
        self.last_reason = reason
        self.imu_reason = imu_reason
        self._last_stamp = (sec, nanosec)
        pack = self._track_wrench.pack
        self.total_publisher.publish(pack(sec, nanosec, force, moment))
        self.static_publisher.publish(pack(sec, nanosec, static_force, static_moment))
        self.digging_publisher.publish(pack(sec, nanosec, digging))
        if not 0.0 <= stamp - self._payload_at < PAYLOAD_PERIOD:
            self._payload_at = stamp
            self._publish_payload(fields, centre)
        if changed:
            self._state_changed()

    def _publish_payload(self, fields, centre) -> None:
        message = InertiaStamped()
        message.header.stamp.sec, message.header.stamp.nanosec = fields.sec, fields.nanosec
        message.header.frame_id = self.machine.frame_prefix + TRACK_FRAME
        message.inertia.m = float(self.stage.payload.value)
        message.inertia.com.x, message.inertia.com.y, message.inertia.com.z = (
            float(v) for v in centre)
        self.payload_publisher.publish(message)

    def _state_changed(self) -> None:
        """The status at once when the loads turn unknown or known again (a new reason at
        most every CHANGE_PERIOD seconds; the 1 Hz status catches up with the rest)."""
        now = time.monotonic()
        if (bool(self.last_reason) != self._published_unknown
                or now - self._published_at >= CHANGE_PERIOD):
            self.publish_diagnostics()

    def publish_diagnostics(self) -> None:
        """The node's status: input age and rate, whether the loads are known."""
        now = time.monotonic()
        age = self.meter.age(now)
        if age > self.params.input_timeout:
            level = STALE
            message = ("no joint_states received yet" if self.meter.last is None
                       else f"no joint_states for {age:.1f} s")
        elif self.last_reason:
            level, message = WARN, f"load unknown: {self.last_reason}"
        elif self.imu_reason:
            level, message = WARN, f"computing the loads: {self.imu_reason}"
        else:
            level, message = OK, "computing the loads"
        values = {
            "input age [s]": age if math.isfinite(age) else "inf",
            "joint_states rate [Hz]": self.meter.rate(now),
            "samples": self.input_count,
            "unknown samples": self.unknown_count,
            "last reason": self.last_reason or "-",
        }
        if self.tilt is not None:
            values.update({
                "imu": self.imu_reason or "valid",
                "cant [deg]": math.degrees(self.tilt.cant),
                "gradient [%]": 100.0 * self.tilt.gradient,
                "imu samples": self.tilt.samples,
                "imu faults": self.tilt.faults})
        array = DiagnosticArray()
        array.header.stamp = (self.last_stamp if self.last_stamp is not None
                              else self.get_clock().now().to_msg())
        array.status = [diagnostic_status(f"{status_prefix(self)}: dynamics_node", level,
                                          message, self.params.machine_id, values)]
        self._published_unknown = bool(self.last_reason)
        self._published_at = now
        self.diagnostics_publisher.publish(array)


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run railload_ros dynamics_node``."""
    return run_node(DynamicsNode, args)


if __name__ == "__main__":
    import sys
    sys.exit(main())
