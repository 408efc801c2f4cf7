# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The machine's parameters: each declared once, the record the core computes with.

One YAML file in ROS 2 format (``/**: ros__parameters:``) serves every node and every
offline tool.  Each parameter (name, type, unit, meaning, limits, whether it may change
at run time) is declared once, as a field of :class:`MachineParams` or of a record in it
(the declaration section below tells how); :data:`SCHEMA`, the nodes' ROS parameter descriptors
and the table of docs/parameters.md come from these declarations.
:func:`params_from_flat` turns a flat ``{"boom.mass": 1270.0, ...}`` mapping, from the
YAML or from a node's declared parameters, into a validated, immutable
:class:`MachineParams`.  Every error names the parameter and its value.

The module's sections, in order: how a parameter is declared and what its one
declaration yields (:class:`ParamSpec`, :func:`param`, :func:`record`, :func:`schema_of`,
:func:`validated`, :func:`build`); the records of the machine; the checks between
parameters that no single spec can state (:func:`check_values`, :func:`check_machine`);
loading the YAML.  One concern: what a valid machine file is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from functools import lru_cache
from pathlib import Path
from typing import Any, Mapping, get_type_hints

import yaml


# ------------------------------------------------------------------------- declaration
# How a parameter is declared, and what its one declaration yields.
#
# A parameter is declared once, as a field of a frozen dataclass (a *record*)::
#
#     wheelbase: float = param("support.wheelbase", "float", "m", "L: ...", positive=True)
#
# The field's metadata holds the parameter's :class:`ParamSpec`.  A field that is itself a
# record is declared with :func:`record`: its parameters are named under the record's
# prefix, and their descriptions are formatted with the record's words (``"mass of the
# {what}"``).  From the records come
#
# * :func:`schema_of`: every :class:`ParamSpec` in field order (the ROS parameter
#   descriptors of the nodes and the table of docs/parameters.md are made from these);
# * :func:`validated`: each value of a flat ``{"boom.mass": 1270.0, ...}`` mapping checked
#   against its spec (type, shape, range), every error naming the parameter and its value;
# * :func:`build`: the record filled from the validated values (a ``complex`` field from
#   its [u, w] pair).

_SPEC = "railload_ros.param"
_RECORD = "railload_ros.record"


class ParameterError(ValueError):
    """A parameter is missing, of the wrong type, or physically impossible."""


@dataclass(frozen=True)
class ParamSpec:
    """What one parameter is.

    Attributes:
        name: dotted ROS parameter name, e.g. ``boom.mass``.
        kind: ``float``, ``int``, ``str`` or ``floatN`` (an array of N doubles).
        unit: SI unit, ``-`` for dimensionless.
        description: one line for the descriptor and the README.
        read_only: machine geometry cannot change while a node runs.
        low, high: allowed closed range of a scalar (None = unbounded).
        positive: must be > 0 (masses, lengths).
        default: taken when a file does not give the parameter (None: it must); only
            for parameters whose absence has one meaning, e.g. friction 0 (none fitted).
    """

    name: str
    kind: str
    unit: str
    description: str
    read_only: bool = True
    low: float | None = None
    high: float | None = None
    positive: bool = False
    default: Any = None


@dataclass(frozen=True)
class _Record:
    prefix: str
    words: Mapping[str, str]
    without: tuple[str, ...]


def param(name: str, kind: str, unit: str, description: str, *, absent: Any = None,
          **spec: Any) -> Any:
    """Declare a record field as the parameter ``name`` (keywords: those of
    :class:`ParamSpec`).  ``absent`` is the field's value in a record declared
    ``without`` it."""
    metadata = {_SPEC: ParamSpec(name, kind, unit, description, **spec)}
    if absent is None:
        return field(metadata=metadata)
    return field(default=absent, metadata=metadata)


def record(prefix: str, *, without: tuple[str, ...] = (), **words: str) -> Any:
    """Declare a record field whose parameters are named ``prefix.<name>``, their
    descriptions formatted with ``words``, leaving out the fields named in ``without``."""
    return field(metadata={_RECORD: _Record(prefix, words, without)})


@lru_cache(maxsize=None)
def _hints(cls: type) -> dict[str, Any]:
    return get_type_hints(cls)


def _declared(cls: type, without: tuple[str, ...] = ()):
    """(field, spec or None, record or None) of each declared field of ``cls``."""
    for item in fields(cls):
        if item.name not in without and (_SPEC in item.metadata or _RECORD in item.metadata):
            yield item, item.metadata.get(_SPEC), item.metadata.get(_RECORD)


@lru_cache(maxsize=None)
def schema_of(cls: type) -> tuple[ParamSpec, ...]:
    """Every parameter declared in the record ``cls`` and the records in it, in order."""
    return tuple(_specs(cls, "", {}, ()))


def _specs(cls: type, prefix: str, words: Mapping[str, str], without: tuple[str, ...]):
    for item, spec, nested in _declared(cls, without):
        if spec is not None:
            yield replace(spec, name=prefix + spec.name,
                          description=spec.description.format(**words) if words
                          else spec.description)
        else:
            yield from _specs(_hints(cls)[item.name], f"{prefix}{nested.prefix}.",
                              nested.words, nested.without)


def build(cls: type, values: Mapping[str, Any], **others: Any) -> Any:
    """The record ``cls`` from validated values by parameter name; ``others`` are its
    fields that are no parameters."""
    return _filled(cls, values, "", (), others)


def _filled(cls: type, values: Mapping[str, Any], prefix: str, without: tuple[str, ...],
            others: Mapping[str, Any]) -> Any:
    hints = _hints(cls)
    given: dict[str, Any] = {}
    for item, spec, nested in _declared(cls, without):
        if spec is None:
            given[item.name] = _filled(hints[item.name], values, f"{prefix}{nested.prefix}.",
                                       nested.without, {})
        elif hints[item.name] is complex:
            u, w = values[prefix + spec.name]
            given[item.name] = complex(u, w)
        else:
            given[item.name] = values[prefix + spec.name]
    return cls(**given, **others)


def validated(schema: tuple[ParamSpec, ...], flat: Mapping[str, Any]) -> dict[str, Any]:
    """Each parameter of ``schema`` from ``flat`` (or its default), checked.

    Raises:
        ParameterError: naming the first offending parameter (schema order) and its value.
    """
    return {spec.name: checked(flat, spec) for spec in schema}


def checked(flat: Mapping[str, Any], spec: ParamSpec) -> Any:
    """The value of ``spec`` in ``flat``, checked and as the core uses it (an array as
    a tuple of floats, a float parameter given as an int as a float)."""
    if spec.name not in flat and spec.default is not None:
        return spec.default
    if spec.name not in flat:
        raise ParameterError(f"parameter '{spec.name}' is missing ({spec.description}, "
                             f"{spec.unit})")
    value = flat[spec.name]
    shown = repr(value)
    if spec.kind.startswith("float") and spec.kind != "float":
        size = int(spec.kind[5:])
        if (not isinstance(value, (list, tuple)) or len(value) != size
                or not all(_is_number(item) for item in value)):
            raise ParameterError(f"parameter '{spec.name}' = {shown}: expected a list of "
                                 f"{size} numbers [{spec.unit}]")
        value = tuple(float(item) for item in value)
        if not all(math.isfinite(item) for item in value):
            raise ParameterError(f"parameter '{spec.name}' = {shown}: must be finite")
        return value
    if spec.kind == "float":
        if not _is_number(value):
            raise ParameterError(f"parameter '{spec.name}' = {shown}: expected a number "
                                 f"[{spec.unit}]")
        value = float(value)
    elif spec.kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParameterError(f"parameter '{spec.name}' = {shown}: expected an integer")
    elif spec.kind == "str":
        if not isinstance(value, str):
            raise ParameterError(f"parameter '{spec.name}' = {shown}: expected a string")
        return value
    if not math.isfinite(value):
        raise ParameterError(f"parameter '{spec.name}' = {shown}: must be finite")
    if spec.positive and value <= 0:
        raise ParameterError(f"parameter '{spec.name}' = {shown}: must be > 0 [{spec.unit}]")
    if spec.low is not None and value < spec.low:
        raise ParameterError(f"parameter '{spec.name}' = {shown}: must be >= {spec.low}")
    if spec.high is not None and value > spec.high:
        raise ParameterError(f"parameter '{spec.name}' = {shown}: must be <= {spec.high}")
    return value


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


Point2 = tuple[float, float]
Point3 = tuple[float, float, float]

#: Choices of ``support.oscillating_axle``.
OSCILLATING_AXLES = ("none", "front", "rear")

#: Standard gravity [m/s^2].
G = 9.81


def track_gravity(cant: float, gradient: float) -> Point3:
    """Gravity in track_center [m/s^2] on a track of ``cant`` [rad] (+ = left rail higher:
    a roll about x) and ``gradient`` (rise over run, + = front higher: the x axis pitched
    up by beta = atan(gradient)): g = -G (sin beta, cos beta sin cant, cos beta cos cant).
    """
    pitch = math.atan(gradient)
    return (-G * math.sin(pitch), -G * math.cos(pitch) * math.sin(cant),
            -G * math.cos(pitch) * math.cos(cant))


# ----------------------------------------------------------------------------- records
@dataclass(frozen=True, kw_only=True)
class Member:
    """One member L_i of the manipulator (paper eq. 2: e_i, s_i, t_i, m_i, J_i)."""

    mass: float = param("mass", "float", "kg", "mass of the {what}", positive=True)
    inertia: Point3 = param("inertia", "float3", "kg*m^2", "principal moments of inertia "
                            "of the {what} about its centre of mass")   # (J_uu, J_ww, J_nn)
    length: float = param("length", "float", "m", "{symbol}: pin-line length of the {what}",
                          positive=True)
    com: complex = param("com", "float2", "m", "centre of mass [u, w] of the {what} from "
                         "its proximal joint")                          # t_i as u + i*w
    angle_range: Point2 = param("angle_range", "float2", "rad", "joint limits of the {what}")

    @property
    def angle_min(self) -> float:
        """Lower joint limit [rad]."""
        return self.angle_range[0]

    @property
    def angle_max(self) -> float:
        """Upper joint limit [rad]."""
        return self.angle_range[1]


@dataclass(frozen=True, kw_only=True)
class Cylinder:
    """One hydraulic drive (paper eq. 3: d_i1, d_i2, a_i, b_i, m_ci)."""

    count: int = param("count", "int", "-", "number of {what}s acting together",
                       low=1, high=4)
    mass: float = param("mass", "float", "kg", "mass of one {what}", positive=True)
    piston_diameter: float = param("piston_diameter", "float", "m",
                                   "piston diameter of the {what}", positive=True)
    rod_diameter: float = param("rod_diameter", "float", "m", "rod diameter of the {what}",
                                positive=True)
    base_pin: complex = param("base_pin", "float2", "m",
                              "base (barrel) pin of the {what}, {base_pins}")
    min_length: float = param("min_length", "float", "m",
                              "pin-to-pin length of the retracted {what}", positive=True)
    max_length: float = param("max_length", "float", "m",
                              "pin-to-pin length of the extended {what}", positive=True)
    com_fraction: float = param("com_fraction", "float", "-", "centre of mass of the {what} "
                                "as a fraction of the way from the base pin to the rod pin",
                                low=0.0, high=1.0)
    friction_coulomb: float = param("friction_coulomb", "float", "N", "Coulomb (seal) "
                                    "friction of all {what}s together, taken off the "
                                    "measured force", low=0.0, default=0.0)
    friction_viscous: float = param("friction_viscous", "float", "N*s/m", "viscous friction "
                                    "of all {what}s together per m/s of stroke speed",
                                    low=0.0, default=0.0)
    force_offset: float = param("force_offset", "float", "N", "force the pressures of the "
                                "{what}s show at no force (transducer offsets), taken off",
                                default=0.0)
    # 0j for the bucket cylinder: its rod ends at the linkage.
    rod_pin: complex = param("rod_pin", "float2", "m", "rod pin of the {what} {rod_pins}",
                             absent=0j)

    @property
    def head_area(self) -> float:
        """Piston-side area of one cylinder [m^2]."""
        return math.pi / 4.0 * self.piston_diameter ** 2

    @property
    def rod_area(self) -> float:
        """Rod-side (annulus) area of one cylinder [m^2]."""
        return math.pi / 4.0 * (self.piston_diameter ** 2 - self.rod_diameter ** 2)

    @property
    def total_mass(self) -> float:
        """Mass of all cylinders of this drive [kg]."""
        return self.count * self.mass


@dataclass(frozen=True, kw_only=True)
class Linkage:
    """The bucket's four-bar: rocker E-K on the stick, link K-F to the bucket."""

    rocker_pivot: complex = param("rocker_pivot", "float2", "m",
                                  "E: rocker pivot [u, w] on the stick from O4")
    rocker_length: float = param("rocker_length", "float", "m", "|EK|: rocker length, "
                                 "K = bucket cylinder rod pin", positive=True)
    link_length: float = param("link_length", "float", "m", "|KF|: link from K to the "
                               "bucket", positive=True)
    bucket_pin: complex = param("bucket_pin", "float2", "m", "F: link pin [u, w] on the "
                                "bucket from O5")
    assembly: int = param("assembly", "int", "-", "which closure of the four-bar (+1/-1)",
                          low=-1, high=1)


@dataclass(frozen=True, kw_only=True)
class MachineParams:
    """Every parameter of the machine, validated.  Built by :func:`params_from_flat`.

    The field order is the parameters' order in :data:`SCHEMA` and docs/parameters.md.
    """

    wheelbase: float = param("support.wheelbase", "float", "m", "L: distance between the "
                             "rail axles", positive=True)
    gauge: float = param("support.gauge", "float", "m", "H: distance between the wheel-rail "
                         "contacts of one axle", positive=True)
    cant: float = param("support.cant", "float", "rad", "track cant, + = left rail higher; "
                        "tilts gravity in track_center", low=-0.2, high=0.2)
    gradient: float = param("support.gradient", "float", "-", "track gradient, rise over "
                            "run, + = front axle higher; tilts gravity in track_center",
                            low=-0.1, high=0.1, default=0.0)
    wheel_stiffness: tuple[float, float, float, float] = param(
        "support.wheel_stiffness", "float4", "N/m", "vertical stiffness of the wheel "
        "contacts A, B, C, D; only their ratios divide the load", default=(1.0e7,) * 4)
    chassis_compliance: float = param("support.chassis_compliance", "float", "rad/(N*m)",
                                      "torsional compliance of the chassis axle to axle "
                                      "(1 / stiffness; 0: rigid)", low=0.0, default=0.0)
    oscillating_axle: str = param("support.oscillating_axle", "str", "-", "axle on a free "
                                  "pivot about x: none (both locked), front or rear",
                                  default="none")
    flange_angle: float = param("wheel.flange_angle", "float", "rad", "wheel flange angle "
                                "for Nadal's limit", read_only=False, low=0.5, high=1.5)
    flange_friction: float = param("wheel.friction", "float", "-", "flange friction "
                                   "coefficient for Nadal's limit", read_only=False,
                                   low=0.0, high=1.0)
    undercarriage_mass: float = param("undercarriage.mass", "float", "kg",
                                      "mass of the undercarriage", positive=True)
    undercarriage_com: Point3 = param("undercarriage.com", "float3", "m", "centre of mass "
                                      "of the undercarriage in track_center")
    swing_axis: Point3 = param("swing.axis", "float3", "m", "P_s: the swing axis at the "
                               "slewing ring, in track_center")
    zero_yaw: float = param("swing.zero_yaw", "float", "rad", "yaw of the manipulator plane "
                            "at theta2 = 0", low=-math.pi, high=math.pi)
    motor_displacement: float = param("swing.motor_displacement", "float", "m^3", "swing "
                                      "motor displacement per revolution", positive=True)
    gear_ratio: float = param("swing.gear_ratio", "float", "-", "motor turns per platform "
                              "turn", positive=True)
    swing_efficiency: float = param("swing.efficiency", "float", "-", "hydro-mechanical "
                                    "efficiency of the swing drive while the motor drives "
                                    "the platform (motoring)", low=0.01, high=1.0)
    swing_braking_efficiency: float = param(
        "swing.braking_efficiency", "float", "-", "hydro-mechanical efficiency of the swing "
        "drive while the platform drives the motor (braking): tau = dp V i / (2 pi eta_b); "
        "1 / swing.efficiency is one factor both ways", low=0.01, high=2.0)
    motor_mass: float = param("swing.motor_mass", "float", "kg", "mass of the swing motor",
                              positive=True)
    motor_position: Point3 = param("swing.motor_position", "float3", "m", "swing motor "
                                   "[rho, lateral, h] on the platform from P_s")
    swing_friction_coulomb: float = param("swing.friction_coulomb", "float", "N*m",
                                          "Coulomb friction of the swing drive at the "
                                          "platform, taken off the measured torque",
                                          low=0.0, default=0.0)
    swing_friction_viscous: float = param("swing.friction_viscous", "float", "N*m*s/rad",
                                          "viscous friction of the swing drive per rad/s "
                                          "of swing rate", low=0.0, default=0.0)
    swing_torque_offset: float = param("swing.torque_offset", "float", "N*m", "swing torque "
                                       "the pressures show at no torque (transducer "
                                       "offsets), taken off", default=0.0)
    swing_friction_smoothing: float = param("swing.friction_smoothing", "float", "rad/s",
                                            "swing rate over which the Coulomb friction "
                                            "changes sign (tanh)", positive=True,
                                            default=0.02)
    platform_mass: float = param("platform.mass", "float", "kg",
                                 "mass of the rotating platform", positive=True)
    platform_inertia: Point3 = param("platform.inertia", "float3", "kg*m^2", "principal "
                                     "moments of inertia of the rotating platform about "
                                     "its centre of mass")
    platform_com: Point3 = param("platform.com", "float3", "m", "centre of mass [rho, "
                                 "lateral, h] of the platform from P_s")
    boom: Member = record("boom", what="boom", symbol="s3")
    boom_pivot: complex = param("boom.pivot", "float2", "m", "O3: boom foot pin [rho, h] "
                                "from P_s")
    stick: Member = record("stick", what="stick", symbol="s4")
    bucket: Member = record("bucket", what="bucket", symbol="s5")
    bucket_capacity: float = param("bucket.capacity", "float", "m^3", "heaped bucket "
                                   "capacity", positive=True)
    material_density: float = param("bucket.material_density", "float", "kg/m^3",
                                    "density of the dug material", positive=True)
    payload_com: complex = param("bucket.payload_com", "float2", "m", "centre of mass "
                                 "[u, w] of the carried material from O5 in the bucket's "
                                 "frame (fitted from the test load by railload calibrate)")
    boom_cylinder: Cylinder = record(
        "boom_cylinder", what="boom cylinder", base_pins="[rho, h] on the platform from P_s",
        rod_pins="[u, w] on the boom from O3")
    stick_cylinder: Cylinder = record(
        "stick_cylinder", what="stick cylinder", base_pins="[u, w] on the boom from O3",
        rod_pins="[u, w] on the stick from O4")
    bucket_cylinder: Cylinder = record(
        "bucket_cylinder", what="bucket cylinder", base_pins="[u, w] on the stick from O4",
        without=("rod_pin",))
    linkage: Linkage = record("bucket_linkage")
    friction_smoothing: float = param("hydraulics.friction_smoothing", "float", "m/s",
                                      "stroke speed over which a cylinder's Coulomb "
                                      "friction changes sign (tanh)", positive=True,
                                      default=0.005)
    payload_clearance: float = param("payload.clearance", "float", "m", "the cutting edge "
                                     "this far above the top of rail counts as out of the "
                                     "soil (payload weighed)", read_only=False, default=0.5)
    payload_window: float = param("payload.window", "float", "s", "the live payload is the "
                                  "mean over this long out of the soil", read_only=False,
                                  positive=True, default=1.0)
    max_pressure: float = param("hydraulics.max_pressure", "float", "Pa", "highest "
                                "plausible line pressure; above it a reading is a fault",
                                read_only=False, positive=True)
    causal_window: float = param("rates.causal_window", "float", "s", "live (causal) "
                                 "quadratic-fit window for rates and accelerations",
                                 read_only=False, low=0.005, high=2.0)
    offline_window: float = param("rates.offline_window", "float", "s", "Savitzky-Golay "
                                  "window of the offline analysis", read_only=False,
                                  positive=True)
    max_gap: float = param("rates.max_gap", "float", "s", "a larger gap between stamps "
                           "restarts the rate filter", read_only=False, positive=True)
    min_wheel_load: float = param("alarm.min_wheel_load", "float", "N", "a wheel at or "
                                  "below this vertical load raises the lift-off alarm",
                                  read_only=False, low=0.0)
    hysteresis: float = param("alarm.hysteresis", "float", "N", "the load must exceed the "
                              "limit by this to clear the alarm", read_only=False, low=0.0)
    clear_delay: float = param("alarm.clear_delay", "float", "s", "... for this long",
                               read_only=False, low=0.0)
    warn_fraction: float = param("alarm.warn_fraction", "float", "-", "WARN below this "
                                 "fraction of the nominal wheel load", read_only=False,
                                 low=0.0, high=1.0)
    split: str = param("alarm.split", "str", "-", "wheel-load model feeding the alarm: "
                       "rigid or paper", read_only=False)
    max_pressure_age: float = param("ingest.max_pressure_age", "float", "s", "a strokes "
                                    "sample joins pressures no older than this",
                                    read_only=False, positive=True)
    pressure_delay: float = param("ingest.pressure_delay", "float", "s", "the pressure "
                                  "readings lag the strokes by this (transducer lag, skew, "
                                  "bus frames): a strokes sample joins the readings stamped "
                                  "nearest its stamp plus this", read_only=False, low=0.0,
                                  high=0.1, default=0.0)
    input_timeout: float = param("ingest.input_timeout", "float", "s", "no valid strokes "
                                 "for this long makes the load state unknown",
                                 read_only=False, positive=True)
    heartbeat_rate: float = param("alarm.heartbeat_rate", "float", "Hz", "lift_off and "
                                  "motion_permit are sent with every sample and at least "
                                  "this often; their QoS deadline is two periods",
                                  low=4.0, high=1000.0)
    liveliness_lease: float = param("alarm.liveliness_lease", "float", "s", "QoS liveliness "
                                    "lease of lift_off and motion_permit (automatic "
                                    "liveliness)", low=0.01, high=0.5)
    trend_window: float = param("alarm.trend_window", "float", "s", "window of the fit of "
                                "the lift-off margin's trend", read_only=False,
                                low=0.02, high=5.0)
    forecast_horizon: float = param("alarm.forecast_horizon", "float", "s", "time to "
                                    "lift-off predicted within this raises the forecast "
                                    "WARN; beyond it none is reported", read_only=False,
                                    low=0.0, high=10.0)
    diagnostics_period: float = param("diagnostics.period", "float", "s", "period of every "
                                      "node's /diagnostics", low=0.05, high=60.0)
    imu_input: str = param("imu.input", "str", "-", "cant and gradient from an IMU on the "
                           "topic imu: none (the parameters') or undercarriage",
                           default="none")
    imu_mounting_rpy: Point3 = param("imu.mounting_rpy", "float3", "rad", "roll, pitch, yaw "
                                     "of the IMU's axes in track_center",
                                     default=(0.0, 0.0, 0.0))
    imu_filter_time: float = param("imu.filter_time", "float", "s", "time constant of the "
                                   "low-pass on the IMU's specific force (the machine's own "
                                   "accelerations filtered out)", low=0.01, high=60.0,
                                   default=1.0)
    imu_settle_time: float = param("imu.settle_time", "float", "s", "good IMU samples for "
                                   "this long after a (re)start before its tilt is used",
                                   low=0.0, high=300.0, default=3.0)
    imu_saturation: float = param("imu.saturation", "float", "m/s^2", "an accelerometer "
                                  "component at or beyond this is saturated",
                                  positive=True, default=39.2)
    imu_rate_saturation: float = param("imu.rate_saturation", "float", "rad/s", "a gyro "
                                       "component at or beyond this is saturated",
                                       positive=True, default=4.36)
    imu_frozen_time: float = param("imu.frozen_time", "float", "s", "the IMU's reading "
                                   "repeated exactly for this long is frozen", positive=True,
                                   default=0.1)
    imu_gravity_tolerance: float = param("imu.gravity_tolerance", "float", "m/s^2", "the "
                                         "filtered specific force off standard gravity by "
                                         "more than this disagrees with gravity",
                                         positive=True, default=0.3)
    imu_fallback: str = param("imu.fallback", "str", "-", "an invalid IMU makes the load "
                              "unknown, or the parameters' cant and gradient are used: "
                              "unknown or parameter", read_only=False, default="unknown")
    member_imu_input: str = param("member_imu.input", "str", "-", "theta3..theta5 from: "
                                  "strokes (the topic strokes) or members (the IMUs "
                                  "imu/boom, imu/stick, imu/bucket_link and the swing "
                                  "encoder on the topic swing)", default="strokes")
    member_imu_mounting: Point3 = param("member_imu.mounting", "float3", "rad", "in-plane "
                                        "angle of each IMU's x axis from its member's pin "
                                        "line u, about n: boom, stick, bucket link (rocker)",
                                        default=(0.0, 0.0, 0.0))
    member_imu_gyro_bias: Point3 = param("member_imu.gyro_bias", "float3", "rad/s", "bias "
                                         "of each IMU's z gyro (about n): boom, stick, "
                                         "bucket link", default=(0.0, 0.0, 0.0))
    member_imu_boom_position: complex = param("member_imu.boom_position", "float2", "m",
                                              "the boom IMU [u, w] from O3",
                                              default=(2.5, 0.3))
    member_imu_stick_position: complex = param("member_imu.stick_position", "float2", "m",
                                               "the stick IMU [u, w] from O4",
                                               default=(0.8, 0.2))
    member_imu_link_position: complex = param("member_imu.link_position", "float2", "m",
                                              "the bucket-link IMU [u, w] on the rocker from "
                                              "its pivot E", default=(0.25, 0.0))
    member_imu_filter_time: float = param("member_imu.filter_time", "float", "s", "time "
                                          "constant of the complementary filter: the gyro "
                                          "above, gravity below", low=0.02, high=30.0,
                                          default=1.0)
    member_imu_gravity_tolerance: float = param("member_imu.gravity_tolerance", "float",
                                                "m/s^2", "a member IMU's filtered in-plane "
                                                "specific force off the expected by more "
                                                "than this disagrees with gravity",
                                                positive=True, default=1.0)
    machine_id: str = param("machine_id", "str", "-", "the machine's identity: the "
                            "hardware_id of every diagnostic status")
    #: The validated values by parameter name (arrays as tuples).
    flat: Mapping[str, Any]

    @property
    def total_mass(self) -> float:
        """Mass of the whole machine without payload [kg]."""
        return (self.undercarriage_mass + self.platform_mass + self.motor_mass
                + self.boom.mass + self.stick.mass + self.bucket.mass
                + self.boom_cylinder.total_mass + self.stick_cylinder.total_mass
                + self.bucket_cylinder.total_mass)

    @property
    def gravity(self) -> Point3:
        """Gravity in track_center [m/s^2], tilted by the cant and the gradient (-z on
        level track)."""
        return track_gravity(self.cant, self.gradient)

    @property
    def nominal_wheel_load(self) -> float:
        """A quarter of the machine's weight [N]: the scale of a wheel load."""
        return self.total_mass * G / 4.0

    @property
    def deadline(self) -> float:
        """QoS deadline of lift_off and motion_permit: two heartbeat periods [s]."""
        return 2.0 / self.heartbeat_rate

    def has_friction(self) -> bool:
        """Whether any drive has friction or an offset to take off the measured torques."""
        return any(value != 0.0 for value in (
            self.swing_friction_coulomb, self.swing_friction_viscous, self.swing_torque_offset,
            *(c.friction_coulomb for c in self.cylinders),
            *(c.friction_viscous for c in self.cylinders),
            *(c.force_offset for c in self.cylinders)))

    @property
    def cylinders(self) -> tuple[Cylinder, Cylinder, Cylinder]:
        """The boom, stick and bucket drives."""
        return (self.boom_cylinder, self.stick_cylinder, self.bucket_cylinder)

    @property
    def payload_capacity(self) -> float:
        """Mass of a full bucket of material [kg] (0.6 m^3 * 1500 kg/m^3 = 900 kg)."""
        return self.bucket_capacity * self.material_density


#: Every parameter of ``config/excavator_17t.yaml``, in declaration order.
SCHEMA: tuple[ParamSpec, ...] = schema_of(MachineParams)

SPECS: dict[str, ParamSpec] = {spec.name: spec for spec in SCHEMA}

#: Parameters that several nodes use (ingest, dynamics and wheel_load_node all time out
#: on ``ingest.input_timeout``; ingest and dynamics both filter with ``rates.*``): read
#: from the parameter file at start and read-only at run time, so that no node's copy
#: can drift from the others'.
SUITE_WIDE: frozenset[str] = frozenset({"ingest.input_timeout", "rates.causal_window",
                                        "rates.max_gap"})


# ----------------------------------------------------------------------------- loading
#: PyYAML's safe loader in C (libyaml) where the wheel has it: a node reads its
#: parameter file in ~14 ms instead of ~80 ms of the pure-Python loader (measured on the
#: bundled file, one loaded two-core machine), a part of every node's start.
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def read_yaml_parameters(path: str | Path) -> dict[str, Any]:
    """Read a ROS 2 parameter file and return its parameters flattened to dotted names.

    Accepts ``/**:`` or any node name as the top key; the first ``ros__parameters``
    block found is used.

    Raises:
        ParameterError: the file is missing, is not YAML, or has no ros__parameters.
    """
    path = Path(path)
    try:
        document = yaml.load(path.read_text(), Loader=_SAFE_LOADER)
    except OSError as error:
        raise ParameterError(f"parameter file '{path}': {error.strerror}") from None
    except yaml.YAMLError as error:
        raise ParameterError(f"parameter file '{path}' is not valid YAML: "
                             f"{str(error).splitlines()[0]}") from None
    if isinstance(document, dict):
        for value in document.values():
            if isinstance(value, dict) and isinstance(value.get("ros__parameters"), dict):
                return flatten(value["ros__parameters"])
    raise ParameterError(f"parameter file '{path}' has no '<node>: ros__parameters:' block")


def flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Flatten nested dictionaries into ROS-style dotted names."""
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(flatten(value, f"{name}."))
        else:
            flat[name] = value
    return flat


def load_params(path: str | Path | None = None) -> MachineParams:
    """Load and validate a parameter file (default: the bundled 17 t machine)."""
    return params_from_flat(read_yaml_parameters(path or default_params_path()))


def package_file(relative: str) -> Path:
    """A file the package installs to its share folder (``config/...``, ``rviz/...``):
    the source tree's, or the install space's.

    Raises:
        ParameterError: in neither place.
    """
    here = Path(__file__).resolve()
    candidates = [here.parents[2] / relative]
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.append(Path(get_package_share_directory("railload_ros")) / relative)
    except Exception:  # noqa: BLE001 - no ament index: source tree only
        pass
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    raise ParameterError(f"cannot find {relative}")


def default_params_path() -> Path:
    """The bundled ``config/excavator_17t.yaml`` (source tree or install space)."""
    try:
        return package_file("config/excavator_17t.yaml")
    except ParameterError:
        raise ParameterError("cannot find config/excavator_17t.yaml; pass a parameter "
                             "file") from None


def params_from_flat(flat: Mapping[str, Any],
                     record_type: type[MachineParams] = MachineParams) -> MachineParams:
    """Validate a flat parameter mapping and build :class:`MachineParams` (or the
    ``record_type`` that extends it with more declarations).

    Raises:
        ParameterError: naming the first offending parameter and its value.
    """
    values = validated(schema_of(record_type), flat)  # type: ignore[arg-type]
    check_values(values)
    params = build(record_type, values, flat=dict(values))
    check_machine(params)
    return params


# ------------------------------------------------------------------------------ checks
# The checks of the machine's parameters that no single parameter's spec can state.
#
# A spec (the declaration section above) checks one value: its type, shape and range.  What is
# left is here: a value out of a few allowed ones, and relations between parameters (a
# rod thinner than its piston, joint limits in order, pins apart).  A new parameter needs
# a check here only when it has such a relation.


def check_values(v: Mapping[str, Any]) -> None:
    """Check the validated values by name (allowed values, relations between them).

    Raises:
        ParameterError: naming the first offending parameter and its value.
    """
    if v["alarm.split"] not in ("rigid", "paper"):
        raise ParameterError(f"parameter 'alarm.split' = {v['alarm.split']!r}: must be "
                             "'rigid' or 'paper'")
    if v["support.oscillating_axle"] not in OSCILLATING_AXLES:
        raise ParameterError(f"parameter 'support.oscillating_axle' = "
                             f"{v['support.oscillating_axle']!r}: must be one of "
                             f"{', '.join(OSCILLATING_AXLES)}")
    if not all(k > 0.0 for k in v["support.wheel_stiffness"]):
        raise ParameterError(f"parameter 'support.wheel_stiffness' = "
                             f"{list(v['support.wheel_stiffness'])}: every stiffness must be "
                             "> 0 [N/m]")
    for name, choices in (("imu.input", ("none", "undercarriage")),
                          ("imu.fallback", ("unknown", "parameter")),
                          ("member_imu.input", ("strokes", "members"))):
        if v[name] not in choices:
            raise ParameterError(f"parameter '{name}' = {v[name]!r}: must be one of "
                                 f"{', '.join(choices)}")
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
    u, w = v["bucket.payload_com"]
    if not math.hypot(u, w) <= 1.5 * v["bucket.length"]:
        raise ParameterError(f"parameter 'bucket.payload_com' = {[u, w]}: must lie within "
                             f"1.5 bucket lengths ({1.5 * v['bucket.length']:g} m) of O5")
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
