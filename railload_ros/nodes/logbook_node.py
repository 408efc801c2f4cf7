# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""logbook_node: the machine's logbook and the live weighing totals.

Subscribed: ``alarm/state`` (through nodes.alarm_state_reader), ``motion_permit``
(std_msgs/Bool, reliable, transient local), ``/diagnostics`` (this machine's statuses,
by their ``railload <namespace>:`` prefix) and ``payload`` (geometry_msgs/InertiaStamped).
Written to the logbook (logbook.store, in the folder ``folder``): the parameter file's
identity at the start and on every change, every alarm start and end, every permit
change with its reason, every fault the nodes diagnose, every weighed cycle, tare and
shift reset (logbook.events, logbook.weighing; docs/logbook.md).  Each record is logged
once it is on the disk: ``logbook #<seq> <kind> <hash>``.
Published: ``weighing/totals`` (sensor_msgs/JointState as a named vector, stamped with
the payload's stamp: :data:`TOTALS_NAMES` in kg, the cycle count as a float) with
every payload message; ``/diagnostics``: ``railload <namespace>: logbook_node`` every
``diagnostics.period`` and at once when writing fails (ERROR, with why) or works again.
Services (std_srvs/Trigger): ``weighing/tare`` (the reading now is the empty bucket),
``weighing/reset_shift`` (the shift's total and count back to zero).

Not on the alarm path: the node only reads the suite's topics, and a logbook that
cannot be written (a full disk) costs the records, never a sample of the alarm.

Parameters (config/logbook.yaml): the machine's, ``folder``, ``max_file_mb``,
``max_files``, ``max_page_count``, ``lost_after``, ``weighing.loaded_above``,
``weighing.empty_below``.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import InertiaStamped
from rcl_interfaces.msg import ParameterDescriptor
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

from railload_ros.core.params import ParameterError
from railload_ros.core.params import MachineParams, default_params_path, read_yaml_parameters
from railload_ros.logbook.events import (
    AlarmEpisodes,
    Event,
    Faults,
    PermitChanges,
    parameters_identity,
)
from railload_ros.logbook.store import Logbook, LogbookError
from railload_ros.logbook.weighing import Weighing
from railload_ros.nodes.alarm_state_reader import STATE_TYPE, TOPIC, read_alarm_state
from railload_ros.nodes.diagnostics import (
    DIAGNOSTICS_TOPIC,
    ERROR,
    OK,
    Throttle,
    diagnostic_status,
    status_prefix,
)
from railload_ros.nodes.messages import stamp_seconds
from railload_ros.nodes.parameters import MachineNode, MachineParameters
from railload_ros.nodes.qos import latched_qos, output_qos
from railload_ros.nodes.runtime import LATCHED_READER_PROFILE, NodeStartupError, run_node

#: ``name`` of ``weighing/totals``, in kg but the count.
TOTALS_NAMES = ("bucket", "tare", "last_cycle", "shift_total", "shift_cycles")
#: The weighing records a restart takes the shift's state from.
WEIGHING_KINDS = ("cycle", "tare", "shift_reset")
#: How often the trackers look for late permit reasons and lost statuses [s].
TICK = 0.1


def default_folder() -> str:
    """``$ROS_HOME/railload_logbook`` (``~/.ros/railload_logbook``)."""
    home = os.environ.get("ROS_HOME") or os.path.join(os.path.expanduser("~"), ".ros")
    return os.path.join(home, "railload_logbook")


def params_file_of(argv: list[str]) -> Path:
    """The last ``--params-file`` of the command line with machine parameters in it
    (not config/logbook.yaml), else the bundled file."""
    files = [argv[k + 1] for k, word in enumerate(argv[:-1]) if word == "--params-file"]
    for path in reversed(files):
        try:
            if "machine_id" in read_yaml_parameters(path):
                return Path(path)
        except ParameterError:
            continue
    return default_params_path()


class LogbookNode(MachineNode):
    """The logbook and the weighing; see the module docstring."""

    def __init__(self, node_name: str = "logbook_node", **kwargs):
        super().__init__(node_name, **kwargs)
        self.machine = MachineParameters.of(self, on_change=self._parameters_changed)
        declare = self._declare
        folder = declare("folder", "", "the logbook's folder (empty: "
                         "$ROS_HOME/railload_logbook)") or default_folder()
        max_file_mb = declare("max_file_mb", 64.0, "start a new logbook file above this "
                              "size [MB]")
        max_files = declare("max_files", 0, "keep this many logbook files, removing the "
                            "oldest (0: all)")
        max_page_count = declare("max_page_count", 0, "SQLite max_page_count of a file (0: "
                                 "SQLite's default; a small value makes a full disk)")
        self.lost_after = declare("lost_after", 5.0, "a status not heard this long is a "
                                  "node lost [s]")
        loaded_above = declare("weighing.loaded_above", 150.0, "a cycle starts when the "
                               "net payload rises above this [kg]")
        empty_below = declare("weighing.empty_below", 75.0, "a cycle ends when the net "
                              "payload falls below this [kg]")
        self.prefix = status_prefix(self)
        self.status_name = f"{self.prefix}: logbook_node"
        try:
            self.book = Logbook(folder, max_file_bytes=int(max_file_mb * 2**20),
                                max_files=max_files, max_page_count=max_page_count)
            self.weighing = Weighing(loaded_above, empty_below)
        except (LogbookError, ValueError) as error:
            self.get_logger().fatal(str(error))
            self.destroy_node()
            raise NodeStartupError(str(error)) from error
        self.written = 0
        self.lost = 0
        self.error = ""
        self._error_log = Throttle(5.0)
        self.alarm = AlarmEpisodes()
        self.permit = PermitChanges()
        self.faults = Faults(self.lost_after, ignore_prefix=self.status_name)
        self._restore_weighing()

        self.totals_publisher = self.create_publisher(JointState, "weighing/totals",
                                                      output_qos(100))
        self.diagnostics_publisher = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC,
                                                           output_qos(100))
        self.create_subscription(STATE_TYPE, TOPIC, self._on_state, output_qos())
        self.create_subscription(Bool, "motion_permit", self._on_permit, latched_qos())
        self.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, self._on_diagnostics,
                                 output_qos(100))
        self.create_subscription(InertiaStamped, "payload", self._on_payload,
                                 output_qos(100))
        self.create_service(Trigger, "weighing/tare", self._on_tare)
        self.create_service(Trigger, "weighing/reset_shift", self._on_reset_shift)
        self.create_timer(TICK, self._tick)
        self.create_timer(self.params.diagnostics_period, self.publish_diagnostics)
        self._write(Event("parameters", time.time(), self._identity()))
        self.get_logger().info(f"logbook_node ready: logbook {self.book.folder} "
                               f"(record {self.book.seq} last)")

    def _declare(self, name: str, default, description: str):
        return self.declare_parameter(name, default, ParameterDescriptor(
            description=description, read_only=True)).value

    def _identity(self) -> dict:
        argv = list(sys.argv)
        return parameters_identity(params_file_of(argv), self.machine.flat,
                                   self.params.machine_id)

    def _parameters_changed(self, params: MachineParams) -> None:
        self._write(Event("parameters", time.time(), self._identity()))

    def _restore_weighing(self) -> None:
        try:
            last = self.book.last(WEIGHING_KINDS)
        except LogbookError as error:
            self.get_logger().error(f"cannot read the shift from the logbook: {error}")
            return
        if last is not None:
            data = last.data
            self.weighing.restore(float(data.get("shift_total", 0.0)),
                                  int(data.get("shift_cycles", 0)),
                                  float(data.get("tare", 0.0)))

    # ------------------------------------------------------------------ writing
    def _write(self, event: Event) -> None:
        try:
            record = self.book.append(event.kind, event.stamp, self.params.machine_id,
                                      event.data)
        except LogbookError as error:
            self.lost += 1
            first = not self.error
            self.error = str(error)
            if self._error_log.ready():
                self.get_logger().error(f"logbook: {event.kind} record lost: {error}")
            if first:
                self.publish_diagnostics()
            return
        self.written += 1
        if self.error:
            self.error = ""
            self.publish_diagnostics()
        self.get_logger().info(f"logbook #{record.seq} {record.kind} {record.hash}")

    def _write_all(self, events: list[Event]) -> None:
        for event in events:
            self._write(event)

    # ------------------------------------------------------------------ inputs
    def _on_state(self, msg) -> None:
        stamp, state = read_alarm_state(msg)
        self._write_all(self.alarm.update(stamp, state))

    def _on_permit(self, msg: Bool) -> None:
        self._write_all(self.permit.on_permit(bool(msg.data), time.time(), time.monotonic()))

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        stamp = stamp_seconds(msg.header.stamp)
        now = time.monotonic()
        own = self.prefix + ":"
        for status in msg.status:
            if not status.name.startswith(own):
                continue
            level = status.level[0] if isinstance(status.level, bytes) else int(status.level)
            if status.name.endswith(": permit_node"):
                permitted = {kv.key: kv.value for kv in status.values}.get(
                    "motion_permit") == "true"
                reason = status.message.split(": ", 1)[-1]
                self._write_all(self.permit.on_status(permitted, reason, now))
            self._write_all(self.faults.on_status(status.name, level, status.message,
                                                  status.hardware_id, stamp, now))

    def _on_payload(self, msg: InertiaStamped) -> None:
        stamp = stamp_seconds(msg.header.stamp)
        self._write_all(self.weighing.update(stamp, float(msg.inertia.m)))
        self._publish_totals(msg.header.stamp)

    def _tick(self) -> None:
        now = time.monotonic()
        self._write_all(self.permit.tick(now))
        self._write_all(self.faults.tick(time.time(), now))

    # ------------------------------------------------------------------ weighing
    def _publish_totals(self, stamp) -> None:
        totals = self.weighing.totals()
        msg = JointState()
        msg.header.stamp = stamp
        msg.name = list(TOTALS_NAMES)
        msg.position = [float(totals.bucket), float(totals.tare), float(totals.last_cycle),
                        float(totals.shift_total), float(totals.shift_cycles)]
        self.totals_publisher.publish(msg)

    def _weighing_event(self, event: Event) -> Event:
        totals = self.weighing.totals()
        return Event(event.kind, event.stamp, {
            **event.data, "tare": totals.tare, "shift_total": totals.shift_total,
            "shift_cycles": totals.shift_cycles})

    def _on_tare(self, request, response):
        try:
            event = self.weighing.take_tare(time.time())
        except ValueError as error:
            response.success, response.message = False, str(error)
            return response
        self._write(self._weighing_event(event))
        response.success = True
        response.message = f"tare {self.weighing.tare:.0f} kg"
        return response

    def _on_reset_shift(self, request, response):
        before = self.weighing.totals()
        self._write(self._weighing_event(self.weighing.reset_shift(time.time())))
        response.success = True
        response.message = (f"new shift; the last one: {before.shift_total:.0f} kg in "
                            f"{before.shift_cycles} cycles")
        return response

    # ------------------------------------------------------------------ diagnostics
    def publish_diagnostics(self) -> None:
        """ERROR while the logbook cannot be written, else OK."""
        level = ERROR if self.error else OK
        message = (f"cannot write the logbook: {self.error}" if self.error
                   else f"{self.written} records written")
        array = DiagnosticArray()
        array.header.stamp = self.get_clock().now().to_msg()
        array.status = [diagnostic_status(self.status_name, level, message[:300],
                                          self.params.machine_id, {
                                              "folder": str(self.book.folder),
                                              "file": self.book.path.name,
                                              "last record": self.book.seq,
                                              "records written": self.written,
                                              "records lost": self.lost})]
        self.diagnostics_publisher.publish(array)

    def close(self) -> None:
        """Close the logbook (run_node calls this on the way out)."""
        self.book.close()


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run railload_ros logbook_node``."""
    # motion_permit is latched: no XML profile (nodes.runtime.LATCHED_READER_PROFILE).
    return run_node(LogbookNode, args, fastdds_profile=LATCHED_READER_PROFILE)


if __name__ == "__main__":
    sys.exit(main())
