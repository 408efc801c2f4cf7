# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""cab_display_node: the cab display, a page for a tablet in the cab, served by this
node over HTTP.

A standard-library ``ThreadingHTTPServer`` in a thread of the node serves the static
page (``web/cab.html``, ``cab.js``, ``cab.css`` from the package's share; no build step)
and ``/state.json``, the latest of what the suite published, which the page polls
every 0.1 s.  Subscribed: ``wheel/<a|b|c|d>/load``, ``alarm/state`` (through
nodes.alarm_state_reader), ``lift_off`` and ``motion_permit`` (reliable, transient
local), ``payload`` and ``weighing/totals`` (logbook_node).

``/state.json`` (:meth:`CabDisplayNode.snapshot`): the newest alarm/state sample whose
four wheel loads have come, with those loads (one stamp for all), the alarm and the
permit, the payload and the totals, and how old each is (``age``, seconds by this
node's monotonic clock at the moment it answers).  Freshness is judged on the page by
its own clock: it adds the time since the answer came to the relayed age of
``lift_off`` (a heartbeat of wheel_load_node, sent with every sample and at
``alarm.heartbeat_rate`` at least) and shows "NO DATA", never an old state, once that
is above ``stale_after`` or no answer came for that long.  Unknown values are JSON
null and shown as a dash.

Parameters: the machine's (the alarm limits colour the bars), ``address`` (0.0.0.0: the
cab's network), ``port`` (8080; 0: any free port, logged), ``stale_after`` (0.25 s),
``page_dir`` (empty: share/railload_ros/web).
"""

from __future__ import annotations

import json
import math
import threading
import time
from collections import OrderedDict
from functools import partial
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

from geometry_msgs.msg import InertiaStamped, WrenchStamped
from rcl_interfaces.msg import ParameterDescriptor
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool

from railload_ros.core.names import WHEELS
from railload_ros.logbook.events import reason_name
from railload_ros.nodes.alarm_state_reader import STATE_TYPE, TOPIC, read_alarm_state
from railload_ros.nodes.messages import stamp_key, stamp_seconds
from railload_ros.nodes.parameters import MachineNode, MachineParameters
from railload_ros.nodes.qos import latched_qos, output_qos
from railload_ros.nodes.runtime import LATCHED_READER_PROFILE, NodeStartupError, run_node
from railload_ros.nodes.wire import wrench_from_cdr

#: The files the server hands out, and their content types.
PAGE_FILES = {"/": ("cab.html", "text/html; charset=utf-8"),
              "/cab.html": ("cab.html", "text/html; charset=utf-8"),
              "/cab.js": ("cab.js", "text/javascript; charset=utf-8"),
              "/cab.css": ("cab.css", "text/css; charset=utf-8")}
#: Stamps of wheel loads and alarm states kept for pairing them.
KEPT_STAMPS = 200


def default_page_dir() -> Path:
    """share/railload_ros/web of the install space, else the source tree's web/."""
    try:
        from ament_index_python.packages import get_package_share_directory
        shared = Path(get_package_share_directory("railload_ros")) / "web"
        if (shared / "cab.html").is_file():
            return shared
    except Exception:  # noqa: BLE001 - no ament index: the source tree
        pass
    return Path(__file__).resolve().parents[2] / "web"


def _json_number(value: float | None) -> float | None:
    """A finite float as it is; NaN and inf as None (JSON has neither; where inf means
    something the snapshot says so in a field of its own)."""
    return value if value is not None and math.isfinite(value) else None


class CabDisplayNode(MachineNode):
    """The cab display's server; see the module docstring."""

    def __init__(self, node_name: str = "cab_display_node", **kwargs):
        super().__init__(node_name, **kwargs)
        self.machine = MachineParameters.of(self)
        declare = self._declare
        address = declare("address", "0.0.0.0", "address to serve the page on")
        port = declare("port", 8080, "TCP port of the page (0: any free port)")
        self.stale_after = declare("stale_after", 0.25, "the page shows NO DATA once "
                                   "lift_off is older than this [s]")
        page_dir = declare("page_dir", "", "folder of cab.html (empty: the package's "
                           "share/railload_ros/web)")
        self.page_dir = Path(page_dir) if page_dir else default_page_dir()
        self.lock = threading.Lock()
        self.wheels: OrderedDict[tuple[int, int], list[float]] = OrderedDict()
        self.states: OrderedDict[tuple[int, int], tuple[float, dict, float]] = OrderedDict()
        self.lift_off: tuple[bool, float] | None = None
        self.permit: tuple[bool, float] | None = None
        self.payload: tuple[float, float, float] | None = None   # kg, stamp, received
        self.totals: tuple[dict, float] | None = None
        for index, wheel in enumerate(WHEELS):
            self.create_subscription(WrenchStamped, f"wheel/{wheel}/load",
                                     partial(self._on_wheel, index), output_qos(),
                                     raw=True)
        self.create_subscription(STATE_TYPE, TOPIC, self._on_state, output_qos())
        self.create_subscription(Bool, "lift_off", self._on_lift_off, latched_qos())
        self.create_subscription(Bool, "motion_permit", self._on_permit, latched_qos())
        self.create_subscription(InertiaStamped, "payload", self._on_payload, output_qos(10))
        self.create_subscription(JointState, "weighing/totals", self._on_totals,
                                 output_qos(10))
        try:
            self.server = ThreadingHTTPServer((address, port), partial(CabRequest, self))
        except OSError as error:
            message = f"cab display: cannot serve on {address}:{port}: " \
                      f"{error.strerror or error}"
            self.get_logger().fatal(message)
            self.destroy_node()
            raise NodeStartupError(message) from error
        self.server.daemon_threads = True
        self.port = self.server.server_address[1]
        self.thread = threading.Thread(target=self.server.serve_forever,
                                       name="cab_display_http", daemon=True)
        self.thread.start()
        self.get_logger().info(f"cab display ready at http://{address}:{self.port}/ "
                               f"(page from {self.page_dir})")

    def _declare(self, name: str, default, description: str):
        return self.declare_parameter(name, default, ParameterDescriptor(
            description=description, read_only=True)).value

    # ------------------------------------------------------------------ inputs
    def _on_wheel(self, index: int, raw: bytes) -> None:
        msg = wrench_from_cdr(raw)
        if msg is None:
            return
        sec, nanosec, force, _ = msg
        with self.lock:
            loads = self.wheels.get((sec, nanosec))
            if loads is None:
                loads = self.wheels[(sec, nanosec)] = [math.nan] * len(WHEELS)
                while len(self.wheels) > KEPT_STAMPS:
                    self.wheels.popitem(last=False)
            loads[index] = -force[2]

    def _on_state(self, msg) -> None:
        stamp, state = read_alarm_state(msg)
        with self.lock:
            self.states[stamp_key(msg.header.stamp)] = (stamp, state, time.monotonic())
            while len(self.states) > KEPT_STAMPS:
                self.states.popitem(last=False)

    def _on_lift_off(self, msg: Bool) -> None:
        with self.lock:
            self.lift_off = (bool(msg.data), time.monotonic())

    def _on_permit(self, msg: Bool) -> None:
        with self.lock:
            self.permit = (bool(msg.data), time.monotonic())

    def _on_payload(self, msg: InertiaStamped) -> None:
        with self.lock:
            self.payload = (float(msg.inertia.m), stamp_seconds(msg.header.stamp),
                            time.monotonic())

    def _on_totals(self, msg: JointState) -> None:
        with self.lock:
            self.totals = (dict(zip(msg.name, msg.position)), time.monotonic())

    # ------------------------------------------------------------------ the state
    def snapshot(self) -> dict[str, Any]:
        """What ``/state.json`` answers (module docstring)."""
        p = self.params
        nominal = p.nominal_wheel_load
        with self.lock:
            now = time.monotonic()
            paired = next(((key, self.states[key]) for key in reversed(self.states)
                           if key in self.wheels
                           and all(q == q for q in self.wheels[key])), None)
            sample: dict[str, Any] | None = None
            if paired is not None:
                key, (stamp, state, received) = paired
                loads = self.wheels[key]
                horizon = state["time_to_lift_off"]
                sample = {
                    "stamp": stamp, "stamp_key": f"{key[0]}.{key[1]:09d}",
                    "age": now - received,
                    "wheels": {wheel.upper(): {
                        "q": _json_number(loads[k]),
                        "utilisation": _json_number(state[f"utilisation_{wheel}"])}
                        for k, wheel in enumerate(WHEELS)},
                    "lift_off": (None if math.isnan(state["lift_off"])
                                 else state["lift_off"] >= 0.5),
                    "reason": reason_name(state["reason"]),
                    "wheel_at_risk": (WHEELS[int(state["wheel_at_risk"])].upper()
                                      if state["wheel_at_risk"] >= 0 else None),
                    "min_q": _json_number(state["min_q"]),
                    "margin": _json_number(state["stability_margin"]),
                    "utilisation": _json_number(state["utilisation"]),
                    "time_to_lift_off": _json_number(horizon),
                    "beyond_horizon": horizon == math.inf,
                }
            lift_off, permit = self.lift_off, self.permit
            payload, totals = self.payload, self.totals
        return {
            "machine_id": p.machine_id,
            "stale_after": self.stale_after,
            "limits": {"min_wheel_load": p.min_wheel_load, "nominal_wheel_load": nominal,
                       "warn_utilisation": (1.0 - p.warn_fraction) * nominal
                       / (nominal - p.min_wheel_load),
                       "forecast_horizon": p.forecast_horizon},
            "lift_off": None if lift_off is None else {"raised": lift_off[0],
                                                      "age": now - lift_off[1]},
            "permit": None if permit is None else {"permitted": permit[0],
                                                  "age": now - permit[1]},
            "sample": sample,
            "payload": None if payload is None else {
                "kg": _json_number(payload[0]), "stamp": payload[1],
                "age": now - payload[2]},
            "totals": None if totals is None else {
                **{name: _json_number(value) for name, value in totals[0].items()},
                "age": now - totals[1]},
        }

    def close(self) -> None:
        """Stop the server (run_node calls this on the way out)."""
        self.server.shutdown()
        self.server.server_close()


class CabRequest(BaseHTTPRequestHandler):
    """One request to the cab display: a page file or ``/state.json``."""

    def __init__(self, node: CabDisplayNode, *args, **kwargs):
        self.node = node
        super().__init__(*args, **kwargs)

    def do_GET(self) -> None:  # noqa: N802 - the http.server name
        """Serve a page file or the state."""
        path = self.path.split("?", 1)[0]
        if path == "/state.json":
            body = json.dumps(self.node.snapshot(), allow_nan=False).encode()
            self._send(200, "application/json", body)
            return
        entry = PAGE_FILES.get(path)
        if entry is None:
            self._send(404, "text/plain; charset=utf-8", b"not found\n")
            return
        try:
            body = (self.node.page_dir / entry[0]).read_bytes()
        except OSError as error:
            self._send(500, "text/plain; charset=utf-8",
                       f"cannot read {entry[0]}: {error.strerror}\n".encode())
            return
        self._send(200, entry[1], body)

    def _send(self, code: int, content_type: str, body: bytes) -> None:
        self.send_response(code)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, format: str, *args) -> None:  # noqa: A002 - the base's name
        """Quiet: a request every 0.1 s per tablet is no news."""


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run railload_ros cab_display_node``."""
    return run_node(CabDisplayNode, args, fastdds_profile=LATCHED_READER_PROFILE)


if __name__ == "__main__":
    import sys
    sys.exit(main())
