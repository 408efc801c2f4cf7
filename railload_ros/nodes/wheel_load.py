# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""wheel_load_node: load/total + load/static -> wheel loads and the lift-off alarm (stage 3).

Subscribed (reliable): ``load/total`` and ``load/static`` (geometry_msgs/WrenchStamped
in ``track_center``), paired by identical header stamp.
Published, per pair, with its stamp:
    ``wheel/<a|b|c|d>/load`` (WrenchStamped, frame ``wheel_<x>``, torque zero): the
    force the wheel exerts on its rail (fx, fy, -Q) from the total load;
    ``wheel/<x>/static_load``: the same from the static load.
    NaN while the load is unknown.
``lift_off`` (std_msgs/Bool; reliable, transient local, QoS deadline and liveliness:
nodes.heartbeat): True at start, then with every sample and, while none comes, at
``alarm.heartbeat_rate``: the fail-safe alarm of core.alarm (raised at or below
``alarm.min_wheel_load``, tipping, or load unknown: invalid input, filters not primed,
no input for ``ingest.input_timeout``).
``alarm/state`` (railload_msgs/AlarmState, nodes.alarm_state): per sample, the numbers
behind the alarm, with its reason and the time-to-lift-off forecast (core.risk);
``wheel/loads`` (railload_msgs/WheelLoads): the four wheel loads of the sample together.
``/diagnostics`` every ``diagnostics.period`` and at once on every alarm change, forecast
and pre-warning (a wheel below ``alarm.warn_fraction`` of the nominal wheel load): a
status per wheel (Q, Y, Y/Q, dQ/Q, margin, utilisation; OK, WARN low, ERROR at the limit
or tipping, STALE unknown) and one for this node (input age, rate, alarm and reason,
time to lift-off; WARN while a lift-off is forecast), hardware_id ``machine_id``,
stamped with the latest sample's stamp.  Every alarm change, forecast and pre-warning
is logged (``/rosout``, which ``railload record`` records).

Pairing: load/total and load/static of one sample carry the same stamp; two samples
with the same stamp (a duplicated stamp) are paired in order of arrival.

The work per pair is stage 3 of the live chain (core.live.LiveWheels): the wheel model,
then the alarm decision of core.decision; this node publishes and logs its outcome.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped

from railload_ros.cdr.single import WrenchPacker
from railload_ros.core import alarm as alarm_rule
from railload_ros.core.alarm import AlarmState, Reason
from railload_ros.core.live import LiveWheels
from railload_ros.core.names import TRACK_FRAME, WHEELS, wheel_frame
from railload_ros.core.params import MachineParams
from railload_ros.core.risk import UNKNOWN as FORECAST_UNKNOWN
from railload_ros.core.risk import Forecast
from railload_ros.core.stages import WheelModel, WheelResult
from railload_ros.nodes.alarm_state import (
    AlarmStatePublisher,
    state_values,
    WheelLoadsPublisher,
)
from railload_ros.nodes.diagnostics import DIAGNOSTICS_TOPIC, RateMeter
from railload_ros.nodes.heartbeat import HeartbeatPublisher
from railload_ros.nodes.messages import NAN3, NAN4, stamp_seconds
from railload_ros.nodes.parameters import MachineNode, MachineParameters
from railload_ros.nodes.qos import OUTPUT_DEPTH, output_qos
from railload_ros.nodes.runtime import log_info, run_node
from railload_ros.nodes.wheel_load_status import wheel_load_diagnostics
from railload_ros.nodes.wire import wrench_from_cdr

#: The watchdog looks at the input's age this many times per ``ingest.input_timeout``:
#: the alarm comes at most a tenth of the timeout late (20 ms at 0.2 s, permit_node's
#: evaluation step), a part of the permit's drop after a node upstream dies.
WATCHDOG_STEPS = 10

#: Largest number of unpaired stamps kept per topic: twice the writers' history, since a
#: reliable stream may run up to a whole history ahead of the other while the DDS repairs
#: a loss on one of them.
_MAX_UNPAIRED = 2 * OUTPUT_DEPTH


def _take(store: dict, key: tuple[int, int]):
    """The oldest waiting message with stamp ``key`` (None if there is none)."""
    waiting = store.get(key)
    if waiting is None:
        return None
    msg = waiting.pop(0)
    if not waiting:
        del store[key]
    return msg


@dataclass
class Sample:
    """The outcome of one sample (for /diagnostics and in-process listeners)."""

    stamp: object          #: builtin_interfaces/Time of the input sample
    known: bool            #: finite loads
    wheels: WheelResult | None  #: the wheel model's result (None while unknown)
    reason: str            #: why the alarm is in its state
    lift_off: bool = True  #: the alarm after this sample
    forecast: Forecast = FORECAST_UNKNOWN  #: the time-to-lift-off forecast after it


class WheelLoadNode(MachineNode):
    """Wheel loads, the lift-off alarm and /diagnostics; see the module docstring."""

    def __init__(self, node_name: str = "wheel_load_node", **kwargs):
        super().__init__(node_name, **kwargs)
        self.machine = MachineParameters.of(self, on_change=self._configure)
        #: Stage 3 of the live chain: the wheel model and the alarm decision.
        self.stage = LiveWheels(WheelModel(self.params))
        self.watchdog = None
        # Waiting inputs by stamp: (sec, nanosec, force, torque) of wire.wrench_from_cdr.
        self._totals: dict[tuple[int, int], list[tuple]] = {}
        self._statics: dict[tuple[int, int], list[tuple]] = {}
        self.received = {"load/total": 0, "load/static": 0}
        self.unpaired_dropped = 0
        self._wheel_wrenches = [WrenchPacker(wheel_frame(wheel, self.machine.frame_prefix))
                                for wheel in WHEELS]
        self.meter = RateMeter()
        self.sample_count = 0
        self.unknown_count = 0
        self.latest: Sample | None = None
        self.alarm_reason = self.stage.decision.reason
        self.stale = True
        self.published_alarm: bool | None = None
        self.warning_count = 0
        self.forecast_count = 0
        #: Called with each processed :class:`Sample` (for an in-process monitor).
        self.sample_listeners: list[Callable[[Sample], None]] = []

        qos = output_qos()
        self.load_publishers = [self.create_publisher(WrenchStamped, f"wheel/{wheel}/load", qos)
                                for wheel in WHEELS]
        self.static_publishers = [
            self.create_publisher(WrenchStamped, f"wheel/{wheel}/static_load", qos)
            for wheel in WHEELS]
        self.lift_off = HeartbeatPublisher(self, "lift_off", self.params, True)
        self.lift_off_publisher = self.lift_off.publisher
        self.published_alarm = True
        track_frame = self.machine.frame_prefix + TRACK_FRAME
        self.state_publisher = AlarmStatePublisher(self, track_frame)
        self.wheel_loads_publisher = WheelLoadsPublisher(self, track_frame)
        self.diagnostics_publisher = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC,
                                                           output_qos(10))
        # Taken raw and published as bytes (nodes.wire): rclpy's message conversion of
        # two inputs and eight outputs cost more than the wheel model.
        self.create_subscription(WrenchStamped, "load/total", self._on_total, qos, raw=True)
        self.create_subscription(WrenchStamped, "load/static", self._on_static, qos, raw=True)
        self._start_watchdog()
        self.create_timer(self.params.diagnostics_period, self.publish_diagnostics)
        log_info(self, "wheel_load_node ready: load/total + load/static -> "
                       "wheel/*/load, lift_off (raised until the load is known)")

    # ------------------------------------------------------------------ parameters
    def _configure(self, params: MachineParams) -> None:
        self.stage.configure(WheelModel(params))
        if self.watchdog is not None:
            self._start_watchdog()

    @property
    def model(self) -> WheelModel:
        """The stage's wheel model."""
        return self.stage.model

    @property
    def alarm(self) -> AlarmState:
        """The lift-off alarm's state (the stage's decision holds it)."""
        return self.stage.decision.alarm

    @property
    def forecast_warning(self) -> bool:
        """A lift-off forecast within the horizon while the alarm is clear."""
        return self.stage.decision.forecast_warning

    def _start_watchdog(self) -> None:
        if self.watchdog is not None:
            self.destroy_timer(self.watchdog)
        self.watchdog = self.create_timer(self.params.input_timeout / WATCHDOG_STEPS,
                                          self._on_watchdog)

    # ------------------------------------------------------------------ inputs
    def _on_total(self, raw: bytes) -> None:
        msg = wrench_from_cdr(raw)
        if msg is None:
            return  # undecodable: dropped, as a typed subscription drops it
        self.received["load/total"] += 1
        key = (msg[0], msg[1])
        static = _take(self._statics, key)
        if static is None:
            self._keep(self._totals, key, msg)
        else:
            self._process(msg, static)

    def _on_static(self, raw: bytes) -> None:
        msg = wrench_from_cdr(raw)
        if msg is None:
            return
        self.received["load/static"] += 1
        key = (msg[0], msg[1])
        total = _take(self._totals, key)
        if total is None:
            self._keep(self._statics, key, msg)
        else:
            self._process(total, msg)

    def _keep(self, store: dict, key: tuple[int, int], msg: tuple) -> None:
        waiting = store.get(key)
        if waiting is None:
            store[key] = [msg]
        else:
            waiting.append(msg)
        while len(store) > _MAX_UNPAIRED:
            self.unpaired_dropped += len(store.pop(next(iter(store))))

    # ------------------------------------------------------------------ one sample
    def _process(self, total: tuple, static: tuple) -> None:
        """One sample from its two inputs, each (sec, nanosec, force, torque)."""
        self.meter.tick()
        self.sample_count += 1
        sec, nanosec, force, moment = total
        stamp = Time(sec=sec, nanosec=nanosec)
        t = stamp_seconds(stamp)
        decision = self.stage.decision
        was_raised = decision.alarm.raised
        wheels = self.stage.step(t, force, moment, static[2], static[3])
        known = decision.known
        if not known:
            self.unknown_count += 1
        raised = decision.alarm.raised
        reason = self.alarm_reason = decision.reason
        self.stale = False
        forecast = decision.forecast_now
        self.latest = Sample(stamp, known, wheels, reason, raised, forecast)

        for k, packer in enumerate(self._wheel_wrenches):
            if known:
                self.load_publishers[k].publish(packer.pack(sec, nanosec, wheels.force[k]))
                self.static_publishers[k].publish(
                    packer.pack(sec, nanosec, wheels.static_force[k]))
            else:
                self.load_publishers[k].publish(packer.pack(sec, nanosec, NAN3))
                self.static_publishers[k].publish(packer.pack(sec, nanosec, NAN3))
        self.wheel_loads_publisher.publish(sec, nanosec, wheels if known else None)
        self.state_publisher.publish(stamp, state_values(
            self.params, decision.code, wheels.q if known else NAN4,
            wheels.margin if known else math.nan, forecast, raised))
        warned = self._log_warnings(wheels, t)
        changed = raised != was_raised or raised != self.published_alarm
        if changed:
            self._log_alarm(raised, t, reason, wheels if known else None)
        self._publish_alarm()
        if changed or warned:
            self.publish_diagnostics()
        for listener in self.sample_listeners:
            listener(self.latest)

    def _log_warnings(self, wheels: WheelResult | None, t: float) -> bool:
        """Log a wheel entering the pre-warning and a lift-off forecast beginning; True
        if either happened (the diagnostics then go out at once)."""
        decision = self.stage.decision
        entered = decision.entered
        if entered:
            self.warning_count += 1
            p = self.params
            shown = ", ".join(f"wheel {WHEELS[k].upper()} Q = {wheels.q[k] / 1e3:.2f} kN"
                              for k in entered)
            self.get_logger().warn(
                f"pre-warning at t = {t:.3f} s: {shown}, below "
                f"{100 * p.warn_fraction:g} % of the nominal wheel load "
                f"({decision.warn_load / 1e3:.2f} kN; alarm at "
                f"{p.min_wheel_load / 1e3:.2f} kN)")
        if decision.forecast_began:
            self.forecast_count += 1
            self.get_logger().warn(
                f"lift-off forecast at t = {t:.3f} s: a wheel reaches the limit in "
                f"{decision.forecast_now.time_to_lift_off:.2f} s if its trend holds "
                f"(alarm.forecast_horizon {self.params.forecast_horizon:g} s)")
        return bool(entered) or decision.forecast_began

    def _log_alarm(self, raised: bool, stamp: float, reason: str,
                   wheels: WheelResult | None) -> None:
        shown = _min_q_text(wheels)
        if raised:
            self.get_logger().warn(f"LIFT-OFF ALARM raised at t = {stamp:.3f} s: {reason} "
                                   f"(min Q = {shown})")
        else:
            self.get_logger().info(f"lift-off alarm cleared at t = {stamp:.3f} s: {reason} "
                                   f"(min Q = {shown})")

    def _publish_alarm(self) -> None:
        self.published_alarm = self.alarm.raised
        self.lift_off.publish(self.alarm.raised)

    # ------------------------------------------------------------------ watchdog
    def _on_watchdog(self) -> None:
        age = self.meter.age()
        if self.stale or age <= self.params.input_timeout:
            return
        self.stale = True
        self.stage.decision.reset()
        self.alarm_reason = f"{alarm_rule.REASON_UNKNOWN}: no input for {age:.2f} s"
        if self.latest is not None:
            # The reason in the numbers too, at the stamp of the last sample (which the
            # stamp does not advance past: a consumer sees the input has stopped).
            self.state_publisher.publish(self.latest.stamp, state_values(
                self.params, Reason.NO_INPUT, NAN4, math.nan, FORECAST_UNKNOWN, True))
        if self.published_alarm is not True:
            self.get_logger().warn(f"LIFT-OFF ALARM raised: {self.alarm_reason} "
                                   "(min Q = unknown)")
            self._publish_alarm()
        else:
            self.get_logger().info(f"input stale: {self.alarm_reason}")
        self.publish_diagnostics()

    # ------------------------------------------------------------------ diagnostics
    def diagnostic_array(self) -> DiagnosticArray:
        """The statuses of the four wheels and of this node, as published."""
        return wheel_load_diagnostics(self)

    def publish_diagnostics(self) -> None:
        """Publish :meth:`diagnostic_array`."""
        self.diagnostics_publisher.publish(self.diagnostic_array())


def _min_q_text(wheels: WheelResult | None) -> str:
    """``1.23 kN at wheel B`` (the smallest wheel load), or ``unknown``."""
    if wheels is None or not math.isfinite(wheels.min_q):
        return "unknown"
    k = min(range(4), key=lambda i: wheels.q[i])
    return f"{wheels.min_q / 1e3:.2f} kN at wheel {WHEELS[k].upper()}"


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run railload_ros wheel_load_node``."""
    return run_node(WheelLoadNode, args)


if __name__ == "__main__":
    import sys
    sys.exit(main())
