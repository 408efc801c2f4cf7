"""The checks of the machine's parameters that no single parameter's spec can state.

A spec (core/param_schema.py) checks one value: its type, shape and range.  What is
left is here: a value out of a few allowed ones, and relations between parameters (a
rod thinner than its piston, joint limits in order, pins apart).  A new parameter needs
a check here only when it has such a relation.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Mapping

from railload_ros.core.param_schema import ParameterError

if TYPE_CHECKING:
    from railload_ros.core.params import MachineParams, Point3


def check_values(v: Mapping[str, Any]) -> None:
    """Check the validated values by name (allowed values, relations between them).

    Raises:
        ParameterError: naming the first offending parameter and its value.
    """
    if v["alarm.split"] not in ("rigid", "paper"):
        raise ParameterError(f"parameter 'alarm.split' = {v['alarm.split']!r}: must be "
                             "'rigid' or 'paper'")
    if not v["machine_id"].strip():
        raise ParameterError("parameter 'machine_id' = '': must name the machine")
    if v["alarm.liveliness_lease"] < 1.0 / v["alarm.heartbeat_rate"]:
        raise ParameterError(f"parameter 'alarm.liveliness_lease' = "
                             f"{v['alarm.liveliness_lease']!r}: must be at least one period "
                             f"of alarm.heartbeat_rate = {v['alarm.heartbeat_rate']!r}")
    if v["bucket_linkage.assembly"] not in (-1, 1):
        raise ParameterError("parameter 'bucket_linkage.assembly' = "
                             f"{v['bucket_linkage.assembly']!r}: must be +1 or -1")
    _check_inertia("platform.inertia", v["platform.inertia"])
    for member in ("boom", "stick", "bucket"):
        low, high = v[f"{member}.angle_range"]
        if not low < high:
            raise ParameterError(f"parameter '{member}.angle_range' = {[low, high]}: the "
                                 "lower limit must be below the upper")
        _check_inertia(f"{member}.inertia", v[f"{member}.inertia"])
    for drive in ("boom_cylinder", "stick_cylinder", "bucket_cylinder"):
        piston, rod = v[f"{drive}.piston_diameter"], v[f"{drive}.rod_diameter"]
        if rod >= piston:
            raise ParameterError(f"parameter '{drive}.rod_diameter' = {rod!r}: must be "
                                 f"smaller than {drive}.piston_diameter = {piston!r}")
        shortest, longest = v[f"{drive}.min_length"], v[f"{drive}.max_length"]
        if shortest >= longest:
            raise ParameterError(f"parameter '{drive}.max_length' = {longest!r}: must exceed "
                                 f"{drive}.min_length = {shortest!r}")


def _check_inertia(name: str, inertia: Point3) -> None:
    a, b, c = inertia
    if min(inertia) < 0 or a + b < c or b + c < a or a + c < b:
        raise ParameterError(f"parameter '{name}' = {list(inertia)}: principal moments must be "
                             ">= 0 and obey the triangle inequality")


def check_machine(params: MachineParams) -> None:
    """Check what needs the built record: no coincident pins (they make a triangle of
    the linkage degenerate), an alarm limit below the nominal wheel load.

    Raises:
        ParameterError: naming the first offending parameter and its value.
    """
    tolerance = 1e-3
    pairs = [
        ("boom_cylinder.base_pin", params.boom_cylinder.base_pin, "boom.pivot",
         params.boom_pivot),
        ("boom_cylinder.rod_pin", params.boom_cylinder.rod_pin, "boom.pivot (O3)", 0j),
        ("stick_cylinder.base_pin", params.stick_cylinder.base_pin, "stick pin O4",
         complex(params.boom.length, 0.0)),
        ("stick_cylinder.rod_pin", params.stick_cylinder.rod_pin, "stick pin O4 (u=0)", 0j),
        ("bucket_cylinder.base_pin", params.bucket_cylinder.base_pin,
         "bucket_linkage.rocker_pivot", params.linkage.rocker_pivot),
        ("bucket_linkage.rocker_pivot", params.linkage.rocker_pivot, "bucket pin O5",
         complex(params.stick.length, 0.0)),
        ("bucket_linkage.bucket_pin", params.linkage.bucket_pin, "bucket pin O5 (u=0)", 0j),
    ]
    for name, pin, other_name, other in pairs:
        if abs(pin - other) < tolerance:
            raise ParameterError(f"parameter '{name}' = [{pin.real}, {pin.imag}]: coincides "
                                 f"with {other_name}")
    if not params.min_wheel_load < params.nominal_wheel_load:
        raise ParameterError(f"parameter 'alarm.min_wheel_load' = {params.min_wheel_load!r}: "
                             f"must be below the nominal wheel load "
                             f"{params.nominal_wheel_load:.0f} N (a quarter of the weight)")
