"""dynamics_node: joint_states -> load/total, load/static, digging_force (stage 2).

Subscribed (reliable): ``joint_states`` (sensor_msgs/JointState, as ingest_node
publishes it: theta2..theta5 and the actuator torques in ``effort``).
Published (reliable), one of each per joint_states message, with its header stamp:
    ``load/total`` (geometry_msgs/WrenchStamped, frame ``track_center``): F_I and M_I
    about O, with the inertial terms (paper eq. 4-8);
    ``load/static``: the same without the inertial terms (F_Is, M_Is);
    ``digging_force``: W at the cutting edge in track_center axes (torque zero).
    ``/diagnostics``: the node's status at 1 Hz.

Rates and accelerations come from the causal quadratic fit over ``rates.causal_window`` seconds
samples (core.rates.CausalDerivatives) on the positions; until it is primed, and for an
invalid (NaN) sample, the loads are NaN ("unknown").  The filter restarts by itself
when the stamps jump by more than ``rates.max_gap`` or do not increase.
"""

from __future__ import annotations

import math
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState

from railload_ros.core.chain import LoadModel
from railload_ros.core.kinematics import KinematicsError
from railload_ros.core.names import JOINT_NAMES, TRACK_FRAME
from railload_ros.core.params import MachineParams
from railload_ros.core.rates import CausalDerivatives
from railload_ros.core.xp import SCALAR
from railload_ros.nodes.common import (
    DIAGNOSTICS_TOPIC,
    NAN3,
    NAN4,
    OK,
    STALE,
    WARN,
    MachineParameters,
    RateMeter,
    all_finite,
    diagnostic_status,
    output_qos,
    run_node,
    stamp_seconds,
    status_prefix,
    wrench_msg,
)

_JOINT_INDEX = {name: index for index, name in enumerate(JOINT_NAMES)}


def joints_from_message(msg: JointState) -> tuple[tuple, tuple, str]:
    """(theta, effort, reason) in JOINT_NAMES order; NaN and a reason for a bad message."""
    names = list(msg.name)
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


class DynamicsNode(Node):
    """joint_states -> loads on the track and W; see the module docstring."""

    def __init__(self, node_name: str = "dynamics_node", **kwargs):
        super().__init__(node_name, **kwargs)
        try:
            self.machine = MachineParameters(self, on_change=self._configure)
        except Exception:
            self.destroy_node()
            raise
        self.rates: CausalDerivatives | None = None
        self._configure(self.machine.params)
        self.meter = RateMeter()
        self.input_count = 0
        self.unknown_count = 0
        self.last_reason = "no input yet"
        self.last_stamp = None

        qos = output_qos()
        self.total_publisher = self.create_publisher(WrenchStamped, "load/total", qos)
        self.static_publisher = self.create_publisher(WrenchStamped, "load/static", qos)
        self.digging_publisher = self.create_publisher(WrenchStamped, "digging_force", qos)
        self.diagnostics_publisher = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC,
                                                           output_qos(10))
        self.create_subscription(JointState, "joint_states", self._on_joint_states, qos)
        self.create_timer(1.0, self.publish_diagnostics)
        self.get_logger().info("dynamics_node ready: joint_states -> load/total, "
                               "load/static, digging_force")

    @property
    def params(self) -> MachineParams:
        """The current machine parameters."""
        return self.machine.params

    def _configure(self, params: MachineParams) -> None:
        self.model = LoadModel(params)
        if (self.rates is None or self.rates.window != params.causal_window
                or self.rates.max_gap != params.max_gap):
            self.rates = CausalDerivatives(len(JOINT_NAMES), window=params.causal_window,
                                           max_gap=params.max_gap)

    def _on_joint_states(self, msg: JointState) -> None:
        self.meter.tick()
        self.input_count += 1
        stamp = msg.header.stamp
        theta, effort, reason = joints_from_message(msg)
        force = moment = static_force = static_moment = digging = NAN3
        if not reason:
            rate, accel, primed = self.rates.update(stamp_seconds(stamp), theta)
            if not primed:
                rate = accel = NAN4
                reason = "rate filter not primed"
            try:
                loads = self.model.evaluate(theta, rate, accel, effort, SCALAR)
            except (KinematicsError, ValueError, ZeroDivisionError, OverflowError) as error:
                reason = f"load model: {error}"
            else:
                force, moment = loads.force, loads.moment
                static_force, static_moment = loads.static_force, loads.static_moment
                digging = loads.digging_force
        if reason:
            self.unknown_count += 1
        self.last_reason = reason
        self.last_stamp = stamp
        self.total_publisher.publish(wrench_msg(stamp, TRACK_FRAME, force, moment))
        self.static_publisher.publish(wrench_msg(stamp, TRACK_FRAME, static_force,
                                                 static_moment))
        self.digging_publisher.publish(wrench_msg(stamp, TRACK_FRAME, digging))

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
        else:
            level, message = OK, "computing the loads"
        values = {
            "input age [s]": age if math.isfinite(age) else "inf",
            "joint_states rate [Hz]": self.meter.rate(now),
            "samples": self.input_count,
            "unknown samples": self.unknown_count,
            "last reason": self.last_reason or "-",
        }
        array = DiagnosticArray()
        array.header.stamp = (self.last_stamp if self.last_stamp is not None
                              else self.get_clock().now().to_msg())
        array.status = [diagnostic_status(f"{status_prefix(self)}: dynamics_node", level,
                                          message, self.get_fully_qualified_name(), values)]
        self.diagnostics_publisher.publish(array)


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run railload_ros dynamics_node``."""
    return run_node(DynamicsNode, args)


if __name__ == "__main__":
    import sys
    sys.exit(main())
