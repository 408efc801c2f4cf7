# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The ``/diagnostics`` of wheel_load_node: a status per wheel and one for the node.

Per wheel (``railload: wheel A`` ...): Q, Y, Y/Q, dQ/Q, static Q, the stability margin,
the utilisation; OK, WARN below ``alarm.warn_fraction`` of the nominal wheel load,
ERROR at or below the limit or tipping, STALE while the load is unknown.  For the node:
input age and rate, the alarm and its reason, the smallest Q, the time to lift-off and
the utilisation, the counters; OK, WARN while a lift-off is forecast or the alarm is
recovering, ERROR while raised, STALE while unknown.  hardware_id is ``machine_id``.
"""

from __future__ import annotations

import math

from diagnostic_msgs.msg import DiagnosticArray

from railload_ros.core import alarm as alarm_rule
from railload_ros.core.names import WHEELS
from railload_ros.core.params import MachineParams
from railload_ros.core.risk import UNKNOWN as FORECAST_UNKNOWN
from railload_ros.core.risk import utilisation
from railload_ros.nodes.diagnostics import (
    ERROR,
    OK,
    STALE,
    WARN,
    diagnostic_status,
    status_prefix,
)
from railload_ros.nodes.messages import NAN4


def wheel_level(params: MachineParams, q: float, tipping: bool) -> tuple[bytes, str]:
    """Diagnostic level and message of one wheel with vertical load ``q`` [N]."""
    if not q > params.min_wheel_load:
        return ERROR, f"lift-off: Q = {q / 1e3:.2f} kN at or below the limit"
    if tipping:
        return ERROR, "tipping: centre of pressure outside the support rectangle"
    if q < params.warn_fraction * params.nominal_wheel_load:
        return WARN, f"low: Q = {q / 1e3:.2f} kN"
    return OK, f"Q = {q / 1e3:.2f} kN"


def wheel_load_diagnostics(node) -> DiagnosticArray:
    """The statuses of the four wheels and of wheel_load_node ``node``, as published."""
    p = node.params
    prefix = status_prefix(node)
    hardware = p.machine_id
    sample = node.latest
    known = sample is not None and sample.known and not node.stale
    statuses = []
    shares = utilisation(p, sample.wheels.q) if known else NAN4
    for k, wheel in enumerate(WHEELS):
        name = f"{prefix}: wheel {wheel.upper()}"
        if known:
            w = sample.wheels
            level, message = wheel_level(p, w.q[k], w.tipping)
            values = {"Q [N]": w.q[k], "Y [N]": w.y[k], "Y/Q": w.y_over_q[k],
                      "dQ/Q": w.unloading[k], "static Q [N]": w.static_q[k],
                      "stability margin [m]": w.margin, "utilisation": shares[k],
                      "Nadal limit Y/Q": node.model.nadal}
        else:
            level, message = STALE, "load unknown"
            values = {"Q [N]": "nan", "Y [N]": "nan", "Y/Q": "nan", "dQ/Q": "nan",
                      "stability margin [m]": "nan"}
        statuses.append(diagnostic_status(name, level, message, hardware, values))
    age = node.meter.age()
    if not known:
        level = STALE
    elif not node.alarm.raised:
        level = WARN if node.forecast_warning else OK
    elif node.alarm_reason == alarm_rule.REASON_RECOVERING:
        level = WARN
    else:
        level = ERROR
    state = "LIFT-OFF ALARM" if node.alarm.raised else "clear"
    forecast = sample.forecast if known else FORECAST_UNKNOWN
    if node.forecast_warning and not node.alarm.raised:
        state = f"lift-off forecast in {forecast.time_to_lift_off:.2f} s"
    values = {
        "input age [s]": age if math.isfinite(age) else "inf",
        "message rate [Hz]": node.meter.rate(),
        "alarm": node.alarm.raised,
        "reason": node.alarm_reason,
        "min Q [N]": (sample.wheels.min_q if known else "nan"),
        "time to lift-off [s]": forecast.time_to_lift_off,
        "utilisation": max(utilisation(p, sample.wheels.q)) if known else "nan",
        "forecast warnings": node.forecast_count,
        "samples": node.sample_count,
        "load/total received": node.received["load/total"],
        "load/static received": node.received["load/static"],
        "unpaired inputs dropped": node.unpaired_dropped,
        "unknown samples": node.unknown_count,
        "pre-warnings": node.warning_count,
    }
    statuses.append(diagnostic_status(f"{prefix}: wheel_load_node", level,
                                      f"{state}: {node.alarm_reason}", hardware, values))
    array = DiagnosticArray()
    array.header.stamp = (sample.stamp if sample is not None
                          else node.get_clock().now().to_msg())
    array.status = statuses
    return array
