# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""What the truth model adds to the estimating model: the effects the core leaves out.

The core (paper section 2) treats the cylinders as point weights without inertia, lumps
the bucket linkage's rocker and link into the bucket, and knows neither friction nor
sensor errors.  Each of these is a parameter of the truth, off by default, so that the
default truth is the machine exactly as the core assumes it:

* ``cylinder_friction`` / ``swing_friction``: Coulomb + viscous friction of each
  cylinder (seals, guide bands) and of the swing drive (slewing ring, gear),
  ``F = coulomb * tanh(v / smoothing) + viscous * v`` against the motion.  The
  hydraulic force (what the pressures measure) is the force that moves the machine
  plus this friction.
* ``cylinder_inertia``: each cylinder is a barrel turning about its base pin and a rod
  (with the piston) sliding in it, each with its own mass, centre of mass and inertia.
  Off: the drive's mass is the core's point weight, ``1 - com_fraction`` of it at the
  base pin and ``com_fraction`` at the rod pin, gravity only.
* ``linkage_inertia``: the rocker and the link are bodies of their own, their mass
  taken out of the bucket's.  Off: massless (lumped into the bucket, as in the core).
* ``pressure_offset`` / ``pressure_gain``: reading = (1 + gain) * true + offset, per line.
* ``stroke_offset``: reading = true + offset, per stroke sensor (swing in rad).
* ``load_body``: the carried material as a body of its own in the bucket (mass from the
  task's payload profile, centre of mass and radii of gyration in the bucket frame), in
  the Pinocchio tree.  Off: its weight and d'Alembert force act at the cutting edge.
* ``seals``: the cylinders' seal friction as a Stribeck curve with stiction (a LuGre
  bristle state: at rest the seal holds part of the load, up to its breakaway force,
  on the side of the last motion) whose Coulomb and breakaway levels grow with the
  chamber pressures (:mod:`.hydraulic_drives`).  Off: the tanh law above.
* ``line_loss``: a pressure drop between each chamber and its transducer, laminar plus
  orifice in the flow, of its own size into and out of the chamber.
* ``swing_power_flow``: the swing drive's efficiency by the direction of the power:
  motoring tau = dp V i eta / (2 pi), braking tau = dp V i / (2 pi eta).  Off: eta
  applies the same way whichever way the power flows (the core's assumption).
* ``pin_offsets``: the as-built pins' offsets [du, dw] from the drawing.
* ``attachment``: a quick coupler or tiltrotator on the bucket pins, a body of its own
  (mass, centre of mass, principal inertias in the bucket frame).
* ``sensor_timing``: the pressure transducers' lag, skew against the strokes, coloured
  noise and a CAN bus's sample-and-hold (``truth.sensors.*``,
  :class:`railload_ros.synth.sensors.SensorTiming`).
* ``support``: the wheel contacts' stiffness, the chassis' torsion and an oscillating
  axle (``truth.support.*``, :mod:`.contacts`); default equal stiffness, a rigid
  chassis and both axles locked.

The values come from the ``truth:`` block of a parameter file (only the synthesizer
reads it; the core's loader ignores it): see config/excavator_17t_as_built.yaml.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

from railload_ros.core.names import PRESSURE_LINES, STROKE_NAMES
from railload_ros.core.params import ParameterError
from railload_ros.core.params import read_yaml_parameters
from railload_ros.synth.sensors import IDEAL_TIMING, SensorTiming, timing_from_flat
from railload_ros.synth.truth.contacts import RIGID, Support, support_from_flat

#: The drives with cylinders, in the core's order.
CYLINDER_DRIVES = ("boom_cylinder", "stick_cylinder", "bucket_cylinder")
#: The effects one can switch on one at a time (:meth:`TruthEffects.only`).
EFFECTS = ("cylinder_friction", "swing_friction", "cylinder_inertia", "linkage_inertia",
           "pressure_errors", "stroke_offsets", "load_body", "seals", "line_loss",
           "swing_power_flow", "pin_offsets", "attachment")
#: The as-built pins that ``truth.pin_offsets`` may move: parameter -> key.
PINS = ("boom.pivot", "boom_cylinder.base_pin", "boom_cylinder.rod_pin",
        "stick_cylinder.base_pin", "stick_cylinder.rod_pin", "bucket_cylinder.base_pin",
        "bucket_linkage.rocker_pivot", "bucket_linkage.bucket_pin")


@dataclass(frozen=True)
class Friction:
    """Friction of one drive: Coulomb [N or N*m], viscous [N*s/m or N*m*s/rad], and the
    velocity [m/s or rad/s] below which the Coulomb part fades out (tanh)."""

    coulomb: float = 0.0
    viscous: float = 0.0
    smoothing: float = 0.005

    def force(self, velocity):
        """Friction force against ``velocity`` (its sign is that of the velocity)."""
        return self.coulomb * np.tanh(velocity / self.smoothing) + self.viscous * velocity


@dataclass(frozen=True)
class Seal:
    """A drive's seal friction beyond the tanh law (``seals``, :mod:`.hydraulic_drives`).

    Attributes:
        pressure_area: growth of the Coulomb and the breakaway level with the sum of
            the two chamber pressures [N/Pa = m^2]: the lips' contact load times their
            friction coefficient, per pascal.
        breakaway: breakaway force at zero pressure [N] (0: no stiction, the tanh law
            with the pressure-dependent level); at least the drive's Coulomb force.
        stribeck_velocity: speed over which the level falls from breakaway to Coulomb,
            ``exp(-(v / v_s)^2)`` [m/s].
        presliding: the rod's elastic travel in the seal before it slides at the
            breakaway force [m] (the bristle stiffness is breakaway / presliding).
    """

    pressure_area: float = 0.0
    breakaway: float = 0.0
    stribeck_velocity: float = 0.01
    presliding: float = 1.0e-4

    @property
    def any(self) -> bool:
        """True if the seal adds anything to the tanh law."""
        return self.pressure_area != 0.0 or self.breakaway != 0.0


@dataclass(frozen=True)
class LineLoss:
    """Pressure drop between a chamber and its transducer (hoses, pipes, valve block).

    ``dp = sign(Q) * loss * (f |Q|/Q_r + (1 - f) (Q/Q_r)^2)`` with ``loss`` the drop at
    the rated flow ``Q_r`` into (``into_chamber``) or out of (``out_of_chamber``) the
    chamber and ``f`` its laminar share; the transducer reads ``p_chamber + dp`` (flow
    into the chamber comes from the valve, where the transducer sits).
    """

    rated_flow: float = 2.5e-3
    into_chamber: float = 0.0
    out_of_chamber: float = 0.0
    laminar_fraction: float = 0.3

    @property
    def any(self) -> bool:
        """True if there is a drop."""
        return self.into_chamber != 0.0 or self.out_of_chamber != 0.0

    def drop(self, flow):
        """Transducer minus chamber pressure [Pa] at ``flow`` into the chamber [m^3/s]."""
        ratio = np.asarray(flow, dtype=float) / self.rated_flow
        size = np.where(ratio >= 0.0, self.into_chamber, self.out_of_chamber)
        return size * (self.laminar_fraction * ratio
                       + (1.0 - self.laminar_fraction) * ratio * np.abs(ratio))


@dataclass(frozen=True)
class LoadBody:
    """The carried material as a body in the bucket: its centre of mass [u, w] from O5
    in the bucket's plane frame [m] and its radii of gyration about it [m] (principal
    inertias = mass * radius^2, along u, w, n)."""

    com: tuple[float, float] = (0.0, 0.0)
    gyration: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Attachment:
    """A quick coupler or tiltrotator fixed to the bucket: mass [kg], centre of mass
    [u, w] from O5 in the bucket frame [m], principal inertias [kg*m^2]."""

    mass: float = 0.0
    com: tuple[float, float] = (0.0, 0.0)
    inertia: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class CylinderBodies:
    """How a drive's mass splits into barrel and rod when ``cylinder_inertia`` is on.

    Attributes:
        rod_fraction: share of the drive's mass in the rod and piston [-].
        barrel_com: barrel's centre of mass from the base pin, along the axis [m].
        rod_com: rod's centre of mass from the rod pin, along the axis [m].
        barrel_length, rod_length: lengths of the two slender bodies for their
            transverse inertia m * L^2 / 12 [m].
    """

    rod_fraction: float = 0.35
    barrel_com: float = 0.6
    rod_com: float = 0.6
    barrel_length: float = 1.4
    rod_length: float = 1.4


@dataclass(frozen=True)
class TruthEffects:
    """Every effect of the truth that the estimating model leaves out (module docstring)."""

    cylinder_friction: tuple[Friction, Friction, Friction] = (Friction(),) * 3
    swing_friction: Friction = Friction(smoothing=0.01)
    cylinder_inertia: bool = False
    cylinder_bodies: tuple[CylinderBodies, ...] = (CylinderBodies(),) * 3
    linkage_inertia: bool = False
    rocker_mass: float = 0.0
    link_mass: float = 0.0
    pressure_offset: tuple[float, ...] = (0.0,) * len(PRESSURE_LINES)
    pressure_gain: tuple[float, ...] = (0.0,) * len(PRESSURE_LINES)
    stroke_offset: tuple[float, ...] = (0.0,) * len(STROKE_NAMES)
    load_body: bool = False
    load: LoadBody = LoadBody()
    seals: tuple[Seal, Seal, Seal] = (Seal(),) * 3
    line_loss: LineLoss = LineLoss()
    swing_power_flow: bool = False
    pin_offsets: tuple[tuple[float, float], ...] = ((0.0, 0.0),) * len(PINS)
    attachment: Attachment = Attachment()
    support: Support = RIGID
    sensor_timing: SensorTiming = IDEAL_TIMING
    source: str = field(default="", compare=False)

    @property
    def any(self) -> bool:
        """True if any effect is on."""
        return self != TruthEffects()

    def only(self, effect: str) -> TruthEffects:
        """These magnitudes with every effect but ``effect`` off (one of EFFECTS,
        "support" or "sensor_timing"); all off if ``effect`` is off here.  The seals come
        with the Coulomb and viscous friction they add to."""
        off = TruthEffects()
        keep = {"cylinder_friction": ("cylinder_friction",),
                "swing_friction": ("swing_friction",),
                "cylinder_inertia": ("cylinder_inertia", "cylinder_bodies"),
                "linkage_inertia": ("linkage_inertia", "rocker_mass", "link_mass"),
                "pressure_errors": ("pressure_offset", "pressure_gain"),
                "stroke_offsets": ("stroke_offset",),
                "load_body": ("load_body", "load"),
                "seals": ("seals", "cylinder_friction"),
                "line_loss": ("line_loss",),
                "swing_power_flow": ("swing_power_flow",),
                "pin_offsets": ("pin_offsets",),
                "attachment": ("attachment",),
                "support": ("support",),
                "sensor_timing": ("sensor_timing",)}
        if effect not in keep:
            raise ValueError(f"unknown truth effect {effect!r}; choose one of "
                             f"{', '.join(keep)}")
        primary = keep[effect][0]
        if getattr(self, primary) == getattr(off, primary):
            return dataclasses.replace(off, source=self.source)
        return dataclasses.replace(off, source=self.source,
                                   **{name: getattr(self, name) for name in keep[effect]})


def effects_from_flat(flat: Mapping[str, Any], source: str = "") -> TruthEffects:
    """The ``truth.*`` parameters of a flattened parameter file (none: every effect off).

    Raises:
        ParameterError: a ``truth.*`` value of the wrong type or size, or an unknown key.
    """
    values = {key[len("truth."):]: value for key, value in flat.items()
              if key.startswith("truth.")}
    used: set[str] = set()

    def number(key: str, default: float) -> float:
        if key not in values:
            return default
        used.add(key)
        value = values[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"parameter 'truth.{key}' = {value!r}: expected a number")
        return float(value)

    def flag(key: str) -> bool:
        if key not in values:
            return False
        used.add(key)
        if not isinstance(values[key], bool):
            raise ParameterError(f"parameter 'truth.{key}' = {values[key]!r}: expected "
                                 "true or false")
        return values[key]

    def numbers(key: str, size: int) -> tuple[float, ...]:
        if key not in values:
            return (0.0,) * size
        used.add(key)
        value = values[key]
        if (not isinstance(value, (list, tuple)) or len(value) != size
                or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in value)):
            raise ParameterError(f"parameter 'truth.{key}' = {value!r}: expected a list of "
                                 f"{size} numbers")
        return tuple(float(v) for v in value)

    def pair(key: str, size: int = 2) -> tuple[float, ...]:
        return numbers(key, size)

    def friction(prefix: str, smoothing: float) -> Friction:
        return Friction(number(f"{prefix}.coulomb", 0.0), number(f"{prefix}.viscous", 0.0),
                        number(f"{prefix}.smoothing", smoothing))

    support, support_keys = support_from_flat(values, source)
    used |= support_keys
    timing, timing_keys = timing_from_flat(values, source)
    used |= timing_keys
    default = CylinderBodies()
    bodies = tuple(CylinderBodies(
        **{name.name: number(f"{drive}.{name.name}", getattr(default, name.name))
           for name in dataclasses.fields(CylinderBodies)}) for drive in CYLINDER_DRIVES)
    effects = TruthEffects(
        cylinder_friction=tuple(friction(drive, 0.005) for drive in CYLINDER_DRIVES),
        swing_friction=friction("swing", 0.01),
        cylinder_inertia=flag("cylinder_inertia"), cylinder_bodies=bodies,
        linkage_inertia=flag("linkage_inertia"),
        rocker_mass=number("bucket_linkage.rocker_mass", 0.0),
        link_mass=number("bucket_linkage.link_mass", 0.0),
        pressure_offset=numbers("pressure_offset", len(PRESSURE_LINES)),
        pressure_gain=numbers("pressure_gain", len(PRESSURE_LINES)),
        stroke_offset=numbers("stroke_offset", len(STROKE_NAMES)),
        load_body=flag("load_body.enabled"),
        load=LoadBody(com=pair("load_body.com"), gyration=pair("load_body.gyration", 3)),
        seals=tuple(Seal(number(f"{drive}.pressure_area", 0.0),
                         number(f"{drive}.breakaway", 0.0),
                         number(f"{drive}.stribeck_velocity", Seal.stribeck_velocity),
                         number(f"{drive}.presliding", Seal.presliding))
                    for drive in CYLINDER_DRIVES),
        line_loss=LineLoss(number("line_loss.rated_flow", LineLoss.rated_flow),
                           number("line_loss.into_chamber", 0.0),
                           number("line_loss.out_of_chamber", 0.0),
                           number("line_loss.laminar_fraction", LineLoss.laminar_fraction)),
        swing_power_flow=flag("swing.power_flow_efficiency"),
        pin_offsets=tuple(pair(f"pin_offsets.{pin.replace('.', '_')}") for pin in PINS),
        attachment=Attachment(number("attachment.mass", 0.0), pair("attachment.com"),
                              pair("attachment.inertia", 3)),
        support=support, sensor_timing=timing, source=source)
    unknown = sorted(set(values) - used)
    if unknown:
        names = ", ".join("truth." + key for key in unknown)
        raise ParameterError(f"unknown truth parameter(s) {names} in "
                             f"{source or 'the parameter file'}")
    _check_new_effects(effects)
    for index, body in enumerate(bodies):
        if not 0.0 < body.rod_fraction < 1.0:
            raise ParameterError(f"parameter 'truth.{CYLINDER_DRIVES[index]}.rod_fraction' = "
                                 f"{body.rod_fraction}: must be within (0, 1)")
    return effects


def _check_new_effects(effects: TruthEffects) -> None:
    """Values the hydraulics and the tree cannot use, named (ParameterError)."""
    for drive, seal, friction in zip(CYLINDER_DRIVES, effects.seals,
                                     effects.cylinder_friction):
        if seal.pressure_area < 0.0:
            raise ParameterError(f"parameter 'truth.{drive}.pressure_area' = "
                                 f"{seal.pressure_area}: must be >= 0")
        if seal.breakaway and seal.breakaway < friction.coulomb:
            raise ParameterError(f"parameter 'truth.{drive}.breakaway' = {seal.breakaway}: "
                                 f"must be 0 or at least its coulomb ({friction.coulomb})")
        if seal.stribeck_velocity <= 0.0 or seal.presliding <= 0.0:
            raise ParameterError(f"parameters 'truth.{drive}.stribeck_velocity' and "
                                 f"'.presliding' must be > 0")
    loss = effects.line_loss
    if loss.rated_flow <= 0.0 or loss.into_chamber < 0.0 or loss.out_of_chamber < 0.0 \
            or not 0.0 <= loss.laminar_fraction <= 1.0:
        raise ParameterError("parameters 'truth.line_loss.*': rated_flow > 0, losses >= 0 "
                             "and laminar_fraction within 0..1")
    if effects.attachment.mass < 0.0 or min(effects.attachment.inertia) < 0.0:
        raise ParameterError("parameters 'truth.attachment.mass' and '.inertia' must be >= 0")
    if min(effects.load.gyration) < 0.0:
        raise ParameterError("parameter 'truth.load_body.gyration' must be >= 0")


def load_effects(path) -> TruthEffects:
    """The truth effects of a parameter file (its ``truth:`` block)."""
    return effects_from_flat(read_yaml_parameters(path), source=str(path))
