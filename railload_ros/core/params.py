"""Machine parameters: the schema, the YAML loader and the validation.

One YAML file in ROS 2 format (``/**: ros__parameters:``) serves every node and every
offline tool.  This module knows every parameter (name, type, unit, meaning, whether it
may change at run time) and turns a flat ``{"boom.mass": 1270.0, ...}`` mapping, from
the YAML or from a node's declared parameters, into a validated, immutable
:class:`MachineParams`.  Every error names the parameter and its value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import yaml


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


def _body(prefix: str, what: str) -> list[ParamSpec]:
    return [
        ParamSpec(f"{prefix}.mass", "float", "kg", f"mass of the {what}", positive=True),
        ParamSpec(f"{prefix}.inertia", "float3", "kg*m^2",
                  f"principal moments of inertia of the {what} about its centre of mass"),
    ]


def _member(prefix: str, what: str, symbol: str) -> list[ParamSpec]:
    return _body(prefix, what) + [
        ParamSpec(f"{prefix}.length", "float", "m", f"{symbol}: pin-line length of the {what}",
                  positive=True),
        ParamSpec(f"{prefix}.com", "float2", "m",
                  f"centre of mass [u, w] of the {what} from its proximal joint"),
        ParamSpec(f"{prefix}.angle_range", "float2", "rad", f"joint limits of the {what}"),
    ]


def _cylinder(prefix: str, what: str, pins: str) -> list[ParamSpec]:
    return [
        ParamSpec(f"{prefix}.count", "int", "-", f"number of {what}s acting together",
                  low=1, high=4),
        ParamSpec(f"{prefix}.mass", "float", "kg", f"mass of one {what}", positive=True),
        ParamSpec(f"{prefix}.piston_diameter", "float", "m", f"piston diameter of the {what}",
                  positive=True),
        ParamSpec(f"{prefix}.rod_diameter", "float", "m", f"rod diameter of the {what}",
                  positive=True),
        ParamSpec(f"{prefix}.base_pin", "float2", "m", f"base (barrel) pin of the {what}, {pins}"),
        ParamSpec(f"{prefix}.min_length", "float", "m", f"pin-to-pin length of the retracted "
                  f"{what}", positive=True),
        ParamSpec(f"{prefix}.max_length", "float", "m", f"pin-to-pin length of the extended "
                  f"{what}", positive=True),
        ParamSpec(f"{prefix}.com_fraction", "float", "-", f"centre of mass of the {what} as a "
                  "fraction of the way from the base pin to the rod pin", low=0.0, high=1.0),
        ParamSpec(f"{prefix}.friction_coulomb", "float", "N", f"Coulomb (seal) friction of "
                  f"all {what}s together, taken off the measured force", low=0.0,
                  default=0.0),
        ParamSpec(f"{prefix}.friction_viscous", "float", "N*s/m", f"viscous friction of all "
                  f"{what}s together per m/s of stroke speed", low=0.0, default=0.0),
        ParamSpec(f"{prefix}.force_offset", "float", "N", f"force the pressures of the {what}s "
                  "show at no force (transducer offsets), taken off", default=0.0),
    ]


#: Every parameter of ``config/excavator_17t.yaml``.
SCHEMA: tuple[ParamSpec, ...] = tuple([
    ParamSpec("support.wheelbase", "float", "m", "L: distance between the rail axles",
              positive=True),
    ParamSpec("support.gauge", "float", "m", "H: distance between the wheel-rail contacts "
              "of one axle", positive=True),
    ParamSpec("support.cant", "float", "rad", "track cant, + = left rail higher; tilts gravity "
              "in track_center", low=-0.2, high=0.2),
    ParamSpec("wheel.flange_angle", "float", "rad", "wheel flange angle for Nadal's limit",
              read_only=False, low=0.5, high=1.5),
    ParamSpec("wheel.friction", "float", "-", "flange friction coefficient for Nadal's limit",
              read_only=False, low=0.0, high=1.0),
    *_body("undercarriage", "undercarriage")[:1],
    ParamSpec("undercarriage.com", "float3", "m", "centre of mass of the undercarriage in "
              "track_center"),
    ParamSpec("swing.axis", "float3", "m", "P_s: the swing axis at the slewing ring, in "
              "track_center"),
    ParamSpec("swing.zero_yaw", "float", "rad", "yaw of the manipulator plane at theta2 = 0",
              low=-math.pi, high=math.pi),
    ParamSpec("swing.motor_displacement", "float", "m^3", "swing motor displacement per "
              "revolution", positive=True),
    ParamSpec("swing.gear_ratio", "float", "-", "motor turns per platform turn",
              positive=True),
    ParamSpec("swing.efficiency", "float", "-", "hydro-mechanical efficiency of the swing "
              "drive", low=0.01, high=1.0),
    ParamSpec("swing.motor_mass", "float", "kg", "mass of the swing motor", positive=True),
    ParamSpec("swing.motor_position", "float3", "m", "swing motor [rho, lateral, h] on the "
              "platform from P_s"),
    ParamSpec("swing.friction_coulomb", "float", "N*m", "Coulomb friction of the swing drive "
              "at the platform, taken off the measured torque", low=0.0, default=0.0),
    ParamSpec("swing.friction_viscous", "float", "N*m*s/rad", "viscous friction of the swing "
              "drive per rad/s of swing rate", low=0.0, default=0.0),
    ParamSpec("swing.torque_offset", "float", "N*m", "swing torque the pressures show at no "
              "torque (transducer offsets), taken off", default=0.0),
    ParamSpec("swing.friction_smoothing", "float", "rad/s", "swing rate over which the "
              "Coulomb friction changes sign (tanh)", positive=True, default=0.02),
    *_body("platform", "rotating platform"),
    ParamSpec("platform.com", "float3", "m", "centre of mass [rho, lateral, h] of the "
              "platform from P_s"),
    *_member("boom", "boom", "s3"),
    ParamSpec("boom.pivot", "float2", "m", "O3: boom foot pin [rho, h] from P_s"),
    *_member("stick", "stick", "s4"),
    *_member("bucket", "bucket", "s5"),
    ParamSpec("bucket.capacity", "float", "m^3", "heaped bucket capacity", positive=True),
    ParamSpec("bucket.material_density", "float", "kg/m^3", "density of the dug material",
              positive=True),
    *_cylinder("boom_cylinder", "boom cylinder", "[rho, h] on the platform from P_s"),
    ParamSpec("boom_cylinder.rod_pin", "float2", "m", "rod pin of the boom cylinder [u, w] on "
              "the boom from O3"),
    *_cylinder("stick_cylinder", "stick cylinder", "[u, w] on the boom from O3"),
    ParamSpec("stick_cylinder.rod_pin", "float2", "m", "rod pin of the stick cylinder [u, w] "
              "on the stick from O4"),
    *_cylinder("bucket_cylinder", "bucket cylinder", "[u, w] on the stick from O4"),
    ParamSpec("bucket_linkage.rocker_pivot", "float2", "m", "E: rocker pivot [u, w] on the "
              "stick from O4"),
    ParamSpec("bucket_linkage.rocker_length", "float", "m", "|EK|: rocker length, K = bucket "
              "cylinder rod pin", positive=True),
    ParamSpec("bucket_linkage.link_length", "float", "m", "|KF|: link from K to the bucket",
              positive=True),
    ParamSpec("bucket_linkage.bucket_pin", "float2", "m", "F: link pin [u, w] on the bucket "
              "from O5"),
    ParamSpec("bucket_linkage.assembly", "int", "-", "which closure of the four-bar (+1/-1)",
              low=-1, high=1),
    ParamSpec("hydraulics.friction_smoothing", "float", "m/s", "stroke speed over which a "
              "cylinder's Coulomb friction changes sign (tanh)", positive=True, default=0.005),
    ParamSpec("payload.clearance", "float", "m", "the cutting edge this far above the top "
              "of rail counts as out of the soil (payload weighed)", read_only=False,
              default=0.5),
    ParamSpec("payload.window", "float", "s", "the live payload is the mean over this long "
              "out of the soil", read_only=False, positive=True, default=1.0),
    ParamSpec("hydraulics.max_pressure", "float", "Pa", "highest plausible line pressure; "
              "above it a reading is a fault", read_only=False, positive=True),
    ParamSpec("rates.causal_window", "float", "s", "live (causal) quadratic-fit window for "
              "rates and accelerations", read_only=False, low=0.005, high=2.0),
    ParamSpec("rates.offline_window", "float", "s", "Savitzky-Golay window of the offline "
              "analysis", read_only=False, positive=True),
    ParamSpec("rates.max_gap", "float", "s", "a larger gap between stamps restarts the rate "
              "filter", read_only=False, positive=True),
    ParamSpec("alarm.min_wheel_load", "float", "N", "a wheel at or below this vertical load "
              "raises the lift-off alarm", read_only=False, low=0.0),
    ParamSpec("alarm.hysteresis", "float", "N", "the load must exceed the limit by this to "
              "clear the alarm", read_only=False, low=0.0),
    ParamSpec("alarm.clear_delay", "float", "s", "... for this long", read_only=False,
              low=0.0),
    ParamSpec("alarm.warn_fraction", "float", "-", "WARN below this fraction of the nominal "
              "wheel load", read_only=False, low=0.0, high=1.0),
    ParamSpec("alarm.split", "str", "-", "wheel-load model feeding the alarm: rigid or paper",
              read_only=False),
    ParamSpec("ingest.max_pressure_age", "float", "s", "a strokes sample joins pressures no "
              "older than this", read_only=False, positive=True),
    ParamSpec("ingest.input_timeout", "float", "s", "no valid strokes for this long makes the "
              "load state unknown", read_only=False, positive=True),
    ParamSpec("alarm.heartbeat_rate", "float", "Hz", "lift_off and motion_permit are sent "
              "with every sample and at least this often; their QoS deadline is two periods",
              low=4.0, high=1000.0),
    ParamSpec("alarm.liveliness_lease", "float", "s", "QoS liveliness lease of lift_off and "
              "motion_permit (automatic liveliness)", low=0.01, high=0.5),
    ParamSpec("alarm.trend_window", "float", "s", "window of the fit of the lift-off margin's "
              "trend", read_only=False, low=0.02, high=5.0),
    ParamSpec("alarm.forecast_horizon", "float", "s", "time to lift-off predicted within this "
              "raises the forecast WARN; beyond it none is reported", read_only=False,
              low=0.0, high=10.0),
    ParamSpec("diagnostics.period", "float", "s", "period of every node's /diagnostics",
              low=0.05, high=60.0),
    ParamSpec("machine_id", "str", "-", "the machine's identity: the hardware_id of every "
              "diagnostic status"),
])

SPECS: dict[str, ParamSpec] = {spec.name: spec for spec in SCHEMA}

#: Parameters that several nodes use (ingest, dynamics and wheel_load_node all time out
#: on ``ingest.input_timeout``; ingest and dynamics both filter with ``rates.*``): read
#: from the parameter file at start and read-only at run time, so that no node's copy
#: can drift from the others'.
SUITE_WIDE: frozenset[str] = frozenset({"ingest.input_timeout", "rates.causal_window",
                                        "rates.max_gap"})


# ----------------------------------------------------------------------------- records
Point2 = tuple[float, float]
Point3 = tuple[float, float, float]


@dataclass(frozen=True)
class Member:
    """One member L_i of the manipulator (paper eq. 2: e_i, s_i, t_i, m_i, J_i)."""

    length: float
    mass: float
    com: complex          # t_i as u + i*w from the proximal joint
    inertia: Point3       # principal (J_uu, J_ww, J_nn)
    angle_min: float
    angle_max: float


@dataclass(frozen=True)
class Cylinder:
    """One hydraulic drive (paper eq. 3: d_i1, d_i2, a_i, b_i, m_ci)."""

    count: int
    mass: float           # of one cylinder
    piston_diameter: float
    rod_diameter: float
    base_pin: complex
    rod_pin: complex      # 0j for the bucket cylinder (its rod ends at the linkage)
    min_length: float
    max_length: float
    com_fraction: float
    friction_coulomb: float = 0.0   # [N] all cylinders of the drive together
    friction_viscous: float = 0.0   # [N*s/m]
    force_offset: float = 0.0       # [N] shown by the pressures at no force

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


@dataclass(frozen=True)
class Linkage:
    """The bucket's four-bar: rocker E-K on the stick, link K-F to the bucket."""

    rocker_pivot: complex
    rocker_length: float
    link_length: float
    bucket_pin: complex
    assembly: int


@dataclass(frozen=True)
class MachineParams:
    """Every parameter of the machine, validated.  Built by :func:`params_from_flat`."""

    wheelbase: float
    gauge: float
    cant: float
    flange_angle: float
    flange_friction: float
    undercarriage_mass: float
    undercarriage_com: Point3
    swing_axis: Point3
    zero_yaw: float
    motor_displacement: float
    gear_ratio: float
    swing_efficiency: float
    motor_mass: float
    motor_position: Point3
    platform_mass: float
    platform_com: Point3
    platform_inertia: Point3
    boom_pivot: complex
    boom: Member
    stick: Member
    bucket: Member
    bucket_capacity: float
    material_density: float
    boom_cylinder: Cylinder
    stick_cylinder: Cylinder
    bucket_cylinder: Cylinder
    linkage: Linkage
    max_pressure: float
    causal_window: float
    offline_window: float
    max_gap: float
    min_wheel_load: float
    hysteresis: float
    clear_delay: float
    warn_fraction: float
    split: str
    max_pressure_age: float
    input_timeout: float
    heartbeat_rate: float
    liveliness_lease: float
    trend_window: float
    forecast_horizon: float
    diagnostics_period: float
    machine_id: str
    swing_friction_coulomb: float
    swing_friction_viscous: float
    swing_friction_smoothing: float
    swing_torque_offset: float
    friction_smoothing: float
    payload_clearance: float
    payload_window: float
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


#: Standard gravity [m/s^2].
G = 9.81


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


def _checked(flat: Mapping[str, Any], spec: ParamSpec) -> Any:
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


def _complex(pair: Point2) -> complex:
    return complex(pair[0], pair[1])


def params_from_flat(flat: Mapping[str, Any]) -> MachineParams:
    """Validate a flat parameter mapping and build :class:`MachineParams`.

    Raises:
        ParameterError: naming the first offending parameter and its value.
    """
    v = {spec.name: _checked(flat, spec) for spec in SCHEMA}

    def member(prefix: str) -> Member:
        low, high = v[f"{prefix}.angle_range"]
        if not low < high:
            raise ParameterError(f"parameter '{prefix}.angle_range' = {[low, high]}: the "
                                 "lower limit must be below the upper")
        inertia = v[f"{prefix}.inertia"]
        _check_inertia(f"{prefix}.inertia", inertia)
        return Member(length=v[f"{prefix}.length"], mass=v[f"{prefix}.mass"],
                      com=_complex(v[f"{prefix}.com"]), inertia=inertia,
                      angle_min=low, angle_max=high)

    def cylinder(prefix: str) -> Cylinder:
        piston, rod = v[f"{prefix}.piston_diameter"], v[f"{prefix}.rod_diameter"]
        if rod >= piston:
            raise ParameterError(f"parameter '{prefix}.rod_diameter' = {rod!r}: must be "
                                 f"smaller than {prefix}.piston_diameter = {piston!r}")
        shortest, longest = v[f"{prefix}.min_length"], v[f"{prefix}.max_length"]
        if shortest >= longest:
            raise ParameterError(f"parameter '{prefix}.max_length' = {longest!r}: must exceed "
                                 f"{prefix}.min_length = {shortest!r}")
        rod_pin = v.get(f"{prefix}.rod_pin", (0.0, 0.0))
        return Cylinder(count=v[f"{prefix}.count"], mass=v[f"{prefix}.mass"],
                        piston_diameter=piston, rod_diameter=rod,
                        base_pin=_complex(v[f"{prefix}.base_pin"]), rod_pin=_complex(rod_pin),
                        min_length=shortest, max_length=longest,
                        com_fraction=v[f"{prefix}.com_fraction"],
                        friction_coulomb=v[f"{prefix}.friction_coulomb"],
                        friction_viscous=v[f"{prefix}.friction_viscous"],
                        force_offset=v[f"{prefix}.force_offset"])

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
    params = MachineParams(
        wheelbase=v["support.wheelbase"], gauge=v["support.gauge"], cant=v["support.cant"],
        flange_angle=v["wheel.flange_angle"], flange_friction=v["wheel.friction"],
        undercarriage_mass=v["undercarriage.mass"], undercarriage_com=v["undercarriage.com"],
        swing_axis=v["swing.axis"], zero_yaw=v["swing.zero_yaw"],
        motor_displacement=v["swing.motor_displacement"], gear_ratio=v["swing.gear_ratio"],
        swing_efficiency=v["swing.efficiency"], motor_mass=v["swing.motor_mass"],
        motor_position=v["swing.motor_position"],
        platform_mass=v["platform.mass"], platform_com=v["platform.com"],
        platform_inertia=v["platform.inertia"],
        boom_pivot=_complex(v["boom.pivot"]),
        boom=member("boom"), stick=member("stick"), bucket=member("bucket"),
        bucket_capacity=v["bucket.capacity"], material_density=v["bucket.material_density"],
        boom_cylinder=cylinder("boom_cylinder"), stick_cylinder=cylinder("stick_cylinder"),
        bucket_cylinder=cylinder("bucket_cylinder"),
        linkage=Linkage(rocker_pivot=_complex(v["bucket_linkage.rocker_pivot"]),
                        rocker_length=v["bucket_linkage.rocker_length"],
                        link_length=v["bucket_linkage.link_length"],
                        bucket_pin=_complex(v["bucket_linkage.bucket_pin"]),
                        assembly=v["bucket_linkage.assembly"]),
        max_pressure=v["hydraulics.max_pressure"],
        causal_window=v["rates.causal_window"], offline_window=v["rates.offline_window"],
        max_gap=v["rates.max_gap"],
        min_wheel_load=v["alarm.min_wheel_load"], hysteresis=v["alarm.hysteresis"],
        clear_delay=v["alarm.clear_delay"], warn_fraction=v["alarm.warn_fraction"],
        split=v["alarm.split"],
        max_pressure_age=v["ingest.max_pressure_age"], input_timeout=v["ingest.input_timeout"],
        heartbeat_rate=v["alarm.heartbeat_rate"], liveliness_lease=v["alarm.liveliness_lease"],
        trend_window=v["alarm.trend_window"], forecast_horizon=v["alarm.forecast_horizon"],
        diagnostics_period=v["diagnostics.period"], machine_id=v["machine_id"],
        swing_friction_coulomb=v["swing.friction_coulomb"],
        swing_friction_viscous=v["swing.friction_viscous"],
        swing_friction_smoothing=v["swing.friction_smoothing"],
        swing_torque_offset=v["swing.torque_offset"],
        friction_smoothing=v["hydraulics.friction_smoothing"],
        payload_clearance=v["payload.clearance"], payload_window=v["payload.window"],
        flat=dict(v),
    )
    _check_pins(params)
    if not params.min_wheel_load < params.nominal_wheel_load:
        raise ParameterError(f"parameter 'alarm.min_wheel_load' = {params.min_wheel_load!r}: "
                             f"must be below the nominal wheel load "
                             f"{params.nominal_wheel_load:.0f} N (a quarter of the weight)")
    return params


def _check_inertia(name: str, inertia: Point3) -> None:
    a, b, c = inertia
    if min(inertia) < 0 or a + b < c or b + c < a or a + c < b:
        raise ParameterError(f"parameter '{name}' = {list(inertia)}: principal moments must be "
                             ">= 0 and obey the triangle inequality")


def _check_pins(params: MachineParams) -> None:
    """Coincident pins make a triangle of the linkage degenerate: reject them."""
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
