"""The machine's parameters: each declared once, the record the core computes with.

One YAML file in ROS 2 format (``/**: ros__parameters:``) serves every node and every
offline tool.  Each parameter (name, type, unit, meaning, limits, whether it may change
at run time) is declared once, as a field of :class:`MachineParams` or of a record in it
(core/param_schema.py tells how); :data:`SCHEMA`, the nodes' ROS parameter descriptors
and the table of docs/parameters.md come from these declarations.
:func:`params_from_flat` turns a flat ``{"boom.mass": 1270.0, ...}`` mapping, from the
YAML or from a node's declared parameters, into a validated, immutable
:class:`MachineParams`.  Every error names the parameter and its value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import yaml

from railload_ros.core.param_checks import check_machine, check_values
from railload_ros.core.param_schema import (
    ParameterError,
    ParamSpec,
    build,
    param,
    record,
    schema_of,
    validated,
)

Point2 = tuple[float, float]
Point3 = tuple[float, float, float]

#: Standard gravity [m/s^2].
G = 9.81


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
                                    "efficiency of the swing drive", low=0.01, high=1.0)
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
        """Gravity in track_center [m/s^2], tilted by the cant (-z on level track)."""
        return (0.0, -G * math.sin(self.cant), -G * math.cos(self.cant))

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
def read_yaml_parameters(path: str | Path) -> dict[str, Any]:
    """Read a ROS 2 parameter file and return its parameters flattened to dotted names.

    Accepts ``/**:`` or any node name as the top key; the first ``ros__parameters``
    block found is used.

    Raises:
        ParameterError: the file is missing, is not YAML, or has no ros__parameters.
    """
    path = Path(path)
    try:
        document = yaml.safe_load(path.read_text())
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


def default_params_path() -> Path:
    """The bundled ``config/excavator_17t.yaml`` (source tree or install space)."""
    here = Path(__file__).resolve()
    candidates = [here.parents[2] / "config" / "excavator_17t.yaml"]
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.append(Path(get_package_share_directory("railload_ros"))
                          / "config" / "excavator_17t.yaml")
    except Exception:  # noqa: BLE001 - no ament index: source tree only
        pass
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    raise ParameterError("cannot find config/excavator_17t.yaml; pass a parameter file")


def params_from_flat(flat: Mapping[str, Any],
                     record_type: type[MachineParams] = MachineParams) -> MachineParams:
    """Validate a flat parameter mapping and build :class:`MachineParams` (or the
    ``record_type`` that extends it with more declarations).

    Raises:
        ParameterError: naming the first offending parameter and its value.
    """
    values = validated(schema_of(record_type), flat)
    check_values(values)
    params = build(record_type, values, flat=dict(values))
    check_machine(params)
    return params

