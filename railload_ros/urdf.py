# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A URDF of the machine, made from the parameter file (``railload urdf``).

Pure: :class:`~railload_ros.core.params.MachineParams` in, URDF XML text out, no rclpy.
robot_state_publisher turns it and the suite's ``joint_states`` into TF, so RViz shows
the machine, its wheel frames and its cutting edge where the core computes them.

The tree (frames as in docs/interfaces.md)::

    track_center                      root: O on the top-of-rail plane, x to the front
    |                                 axle, y left, z up
    +- wheel_a .. wheel_d             fixed at (-+L/2, +-H/2, 0), track_center orientation
    +- undercarriage                  fixed at O (its centre of mass at undercarriage.com)
       +- platform      swing_joint   continuous about +z at P_s = swing.axis, origin yaw
       |  |                           swing.zero_yaw, so position = theta2; platform axes
       |  |                           (x, y, z) = (d, e, z) of the core
       |  +- swing_motor              fixed point mass at swing.motor_position
       |  +- boom       boom_joint    at O3 = boom.pivot, position theta3
       |     +- stick   stick_joint   at O4 = (boom.length, 0, 0) on the boom, theta4
       |        +- bucket  bucket_joint  at O5 = (stick.length, 0, 0) on the stick, theta5
       |           +- cutting_edge    fixed at (bucket.length, 0, 0) on the bucket

With a frame prefix (``frame_prefix='excavator_7/'``) every link name gets it, so that
robot_state_publisher (without a frame_prefix of its own) publishes
``excavator_7/track_center`` and the rest, as the suite's nodes stamp their outputs, and
RViz's RobotModel finds them with an empty TF prefix; joint names stay as they are (the
suite's ``joint_states`` names them).  With a parent frame (``parent_frame='base_link'``,
taken as given, no prefix) the tree hangs under that frame by the fixed joint
``<prefix>track_center_mount`` at ``mount_xyz``/``mount_rpy``: the REP-105 tie to a
vehicle's ``base_link`` (or ``base_footprint``: track_center lies on the top-of-rail
plane under the machine, where REP-105 puts base_footprint), or a link of an existing
robot description.

A member's link frame has x along its pin line (the core's u), z at +90 deg from it in
the manipulator plane (the core's w) and y = z x x = e, to the left of the digging
direction, so all frames line up with the platform's when theta3..theta5 are 0.  The
joint axis of theta3..theta5 is n = d x z = -e, i.e. ``0 -1 0`` in these frames: a
positive position turns the member's outer end up, as in the core.  A member's
centre of mass [u, w] is ``xyz="u 0 w"`` and its principal inertia (J_u, J_w, J_n) is
``ixx=J_u iyy=J_n izz=J_w``.

The hydraulic cylinders are left out: each one's centre of mass moves against both
members it joins (and the bucket cylinder's rod end rides on the linkage's rocker),
so no rigid link can carry it; the core counts their weight as point masses.  The
swing motor is rigid with the platform and is a fixed point-mass link, as in the core.

Joint limits: positions from the ``*.angle_range`` parameters (the swing turns without
end: ``continuous``); effort = the torque at ``hydraulics.max_pressure`` on the piston
side (swing: across the motor, through the gear) with the largest lever over the range;
velocity = assumed typical rates (:data:`VELOCITY_LIMITS`).  The undercarriage inertia
(not a parameter) is that of a uniform block; visual and collision shapes are simple
boxes and cylinders, display only.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from railload_ros.core.kinematics import Geometry
from railload_ros.core.names import (
    frame_prefix_problem,
    JOINT_NAMES,
    TRACK_FRAME,
    WHEELS,
    wheel_frame,
)
from railload_ros.core.params import ParameterError
from railload_ros.core.params import MachineParams
from railload_ros.core.math_namespace import NUMPY

#: The robot's name in the URDF.
ROBOT_NAME = "railload_excavator"

#: Axis of theta3..theta5 in the member frames: n = d x z = -e.
MEMBER_AXIS = (0.0, -1.0, 0.0)

#: Joint speed limits [rad/s], assumed (not parameters; nothing in the suite uses them):
#: about 11 rpm of swing and typical full-flow rates of a 17 t machine's members.
VELOCITY_LIMITS = {"swing_joint": 1.2, "boom_joint": 1.0, "stick_joint": 1.2,
                   "bucket_joint": 1.8}

# Display sizes [m] of the <visual>/<collision> shapes, assumed (not parameters).
WHEEL_RADIUS = 0.23       # rail-gear wheel, 460 mm tread diameter
WHEEL_WIDTH = 0.13
MEMBER_SECTION = {"boom": (0.50, 0.60), "stick": (0.40, 0.45)}   # (across, depth)
BUCKET_WIDTH = 0.90
PIN_RADIUS = 0.09

MATERIALS = {"machine_yellow": "0.95 0.70 0.05 1", "dark_grey": "0.25 0.25 0.27 1",
             "black": "0.08 0.08 0.08 1", "steel": "0.62 0.64 0.66 1",
             "edge_red": "0.85 0.10 0.10 1"}


@dataclass(frozen=True)
class Inertial:
    """Mass [kg], centre of mass [m] in the link frame, principal inertia
    (ixx, iyy, izz) [kg*m^2] about it in the link frame's axes."""

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float]


def urdf_from_params(params: MachineParams, *, source: str | None = None,
                     frame_prefix: str = "", parent_frame: str = "",
                     mount_xyz=(0.0, 0.0, 0.0), mount_rpy=(0.0, 0.0, 0.0)) -> str:
    """The URDF of the machine described by ``params``.

    Args:
        params: the validated machine parameters.
        source: where the parameters came from, named in the header comment.
        frame_prefix: put in front of every link name (module docstring).
        parent_frame: a frame to hang ``<prefix>track_center`` under ('' : none, the
            tree's root is ``<prefix>track_center``).
        mount_xyz: position [m] of ``<prefix>track_center`` in ``parent_frame``.
        mount_rpy: its orientation (roll, pitch, yaw) [rad] there.

    Returns:
        The URDF document as text (UTF-8 XML with a declaration, ending in a newline).

    Raises:
        ParameterError: a frame prefix or parent frame tf2 would not take.
    """
    problem = frame_prefix_problem(frame_prefix) or _parent_frame_problem(parent_frame)
    if problem:
        raise ParameterError(problem)
    robot = ET.Element("robot", name=ROBOT_NAME)
    robot.append(ET.Comment(_comment(
        f" Generated by 'railload urdf' from {source or 'the parameter file'}; "
        "regenerate it after changing the parameters. Frames, joint signs and zeros: "
        "docs/interfaces.md and the parameter file's header. Left out: the hydraulic "
        f"cylinders ({_cylinder_mass(params):.0f} kg in all), whose centre of mass moves "
        "against both members they join; the core counts them as point weights. ")))
    for name, rgba in MATERIALS.items():
        ET.SubElement(ET.SubElement(robot, "material", name=name), "color", rgba=rgba)

    L, H = params.wheelbase, params.gauge
    _link(robot, TRACK_FRAME)
    for wheel in WHEELS:
        x = -L / 2.0 if wheel in ("a", "b") else L / 2.0
        y = H / 2.0 if wheel in ("a", "c") else -H / 2.0
        link = _link(robot, wheel_frame(wheel))
        _shape(link, _cylinder(WHEEL_RADIUS, WHEEL_WIDTH),
               xyz=(0.0, 0.0, WHEEL_RADIUS), rpy=(math.pi / 2.0, 0.0, 0.0), material="black")
        _joint(robot, f"{wheel_frame(wheel)}_joint", "fixed", TRACK_FRAME, wheel_frame(wheel),
               xyz=(x, y, 0.0))

    # Undercarriage: frame at O; only mass and centre of mass are parameters.
    under = _link(robot, "undercarriage", _undercarriage_inertial(params))
    bottom, top = 2.0 * WHEEL_RADIUS, max(params.swing_axis[2] - 0.05,
                                          2.0 * WHEEL_RADIUS + 0.2)
    _shape(under, _box(L + 0.6, H + 0.9, top - bottom),
           xyz=(0.0, 0.0, 0.5 * (bottom + top)), material="dark_grey")
    ring = (params.swing_axis[0], params.swing_axis[1], top + 0.05)
    _shape(under, _cylinder(0.8, 0.1), xyz=ring, material="steel")
    _joint(robot, "undercarriage_joint", "fixed", TRACK_FRAME, "undercarriage")

    # Platform: frame at P_s, axes (d, e, z); com and inertia are given in them.
    platform = _link(robot, "platform", Inertial(params.platform_mass, params.platform_com,
                                                 params.platform_inertia))
    block = _box_of_inertia(params.platform_mass, params.platform_inertia, (3.0, 2.5, 1.6))
    _shape(platform, _box(*block), xyz=params.platform_com, material="machine_yellow")
    swing_name, boom_name, stick_name, bucket_name = JOINT_NAMES
    _joint(robot, swing_name, "continuous", "undercarriage", "platform",
           xyz=params.swing_axis, rpy=(0.0, 0.0, params.zero_yaw), axis=(0.0, 0.0, 1.0),
           effort=_swing_torque(params), velocity=VELOCITY_LIMITS[swing_name])
    _link(robot, "swing_motor", Inertial(params.motor_mass, (0.0, 0.0, 0.0),
                                         (0.0, 0.0, 0.0)))
    _joint(robot, "swing_motor_joint", "fixed", "platform", "swing_motor",
           xyz=params.motor_position)

    # Manipulator: member frames x = u (pin line), y = e, z = w; axis n = (0, -1, 0).
    efforts = _member_torques(params)
    parent, origin = "platform", (params.boom_pivot.real, 0.0, params.boom_pivot.imag)
    for joint_name, link_name, member, effort in (
            (boom_name, "boom", params.boom, efforts[0]),
            (stick_name, "stick", params.stick, efforts[1]),
            (bucket_name, "bucket", params.bucket, efforts[2])):
        j_u, j_w, j_n = member.inertia
        link = _link(robot, link_name, Inertial(
            member.mass, (member.com.real, 0.0, member.com.imag), (j_u, j_n, j_w)))
        _member_shapes(link, link_name, member.length, member.com)
        _joint(robot, joint_name, "revolute", parent, link_name, xyz=origin,
               axis=MEMBER_AXIS, limits=(member.angle_min, member.angle_max),
               effort=effort, velocity=VELOCITY_LIMITS[joint_name])
        parent, origin = link_name, (member.length, 0.0, 0.0)
    edge = _link(robot, "cutting_edge")
    _shape(edge, _box(0.04, BUCKET_WIDTH, 0.04), material="edge_red", collision=False)
    _joint(robot, "cutting_edge_joint", "fixed", "bucket", "cutting_edge", xyz=origin)

    _prefix_links(robot, frame_prefix)
    if parent_frame:
        _link(robot, parent_frame)
        _joint(robot, f"{frame_prefix}{TRACK_FRAME}_mount", "fixed", parent_frame,
               frame_prefix + TRACK_FRAME, xyz=mount_xyz, rpy=mount_rpy)
    ET.indent(robot, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


# ----------------------------------------------------------------------------- physics
def _swing_torque(params: MachineParams) -> float:
    """Largest swing torque [N*m]: full line pressure across the motor, through the gear."""
    return (params.max_pressure * params.motor_displacement / (2.0 * math.pi)
            * params.gear_ratio * params.swing_efficiency)


def _member_torques(params: MachineParams) -> tuple[float, float, float]:
    """Largest joint torque [N*m] of boom, stick and bucket: full pressure on the piston
    side times the largest lever of the cylinder over the joint's range."""
    geometry = Geometry(params)
    grids = [np.linspace(m.angle_min, m.angle_max, 129)
             for m in (params.boom, params.stick, params.bucket)]
    strokes = geometry.strokes_from_angles(*grids, NUMPY)
    levers = geometry.levers(*grids, *strokes, NUMPY)[:3]
    torques = []
    for cylinder, lever in zip((params.boom_cylinder, params.stick_cylinder,
                                params.bucket_cylinder), levers):
        force = cylinder.count * cylinder.head_area * params.max_pressure
        torques.append(float(force * np.abs(lever).max()))
    return tuple(torques)


def _cylinder_mass(params: MachineParams) -> float:
    return (params.boom_cylinder.total_mass + params.stick_cylinder.total_mass
            + params.bucket_cylinder.total_mass)


def _undercarriage_inertial(params: MachineParams) -> Inertial:
    """The parameter file gives the undercarriage's mass and centre of mass only (it never
    moves in the model): its inertia here is that of a uniform block of the chassis' size,
    for completeness of the URDF."""
    mass = params.undercarriage_mass
    a, b, c = params.wheelbase + 0.6, params.gauge + 0.9, 0.8
    return Inertial(mass, params.undercarriage_com,
                    (round(mass * (b * b + c * c) / 12.0, 1),
                     round(mass * (a * a + c * c) / 12.0, 1),
                     round(mass * (a * a + b * b) / 12.0, 1)))


def _box_of_inertia(mass: float, inertia, fallback) -> tuple[float, float, float]:
    """Sides of the uniform box with this mass and principal inertia (display only);
    ``fallback`` where no such box exists."""
    i_x, i_y, i_z = inertia
    squares = (6.0 * (i_y + i_z - i_x) / mass, 6.0 * (i_x + i_z - i_y) / mass,
               6.0 * (i_x + i_y - i_z) / mass)
    if min(squares) <= 0.01:
        return tuple(fallback)
    return tuple(math.sqrt(s) for s in squares)


# ----------------------------------------------------------------------------- shapes
def _member_shapes(link: ET.Element, name: str, length: float, com: complex) -> None:
    """A box along the pin line (the bucket: a shell on its centre-of-mass side) and the
    proximal pin as a cylinder along the joint axis."""
    if name == "bucket":
        depth = max(2.0 * abs(com.imag), 0.3)
        side = math.copysign(0.5 * depth, com.imag if com.imag else 1.0)
        _shape(link, _box(length, BUCKET_WIDTH, depth), xyz=(0.5 * length, 0.0, side),
               material="machine_yellow")
        across = BUCKET_WIDTH
    else:
        across, depth = MEMBER_SECTION[name]
        _shape(link, _box(length, across, depth), xyz=(0.5 * length, 0.0, 0.0),
               material="machine_yellow")
    _shape(link, _cylinder(PIN_RADIUS, across + 0.1), rpy=(math.pi / 2.0, 0.0, 0.0),
           material="steel", collision=False)


def _box(x: float, y: float, z: float) -> ET.Element:
    """A box of these sides (rounded to the millimetre: display only)."""
    return ET.Element("box", size=_vector(round(side, 3) for side in (x, y, z)))


def _cylinder(radius: float, length: float) -> ET.Element:
    """A cylinder along its z axis (rounded to the millimetre: display only)."""
    return ET.Element("cylinder", radius=_number(round(radius, 3)),
                      length=_number(round(length, 3)))


def _shape(link: ET.Element, geometry: ET.Element, *, xyz=(0.0, 0.0, 0.0),
           rpy=(0.0, 0.0, 0.0), material: str, collision: bool = True) -> None:
    """A <visual> (and the same <collision>) of one primitive shape."""
    for tag in ("visual", "collision") if collision else ("visual",):
        element = ET.SubElement(link, tag)
        ET.SubElement(element, "origin", xyz=_vector(xyz), rpy=_vector(rpy))
        ET.SubElement(ET.SubElement(element, "geometry"), geometry.tag, geometry.attrib)
        if tag == "visual":
            ET.SubElement(element, "material", name=material)


# ----------------------------------------------------------------------------- frames
def _parent_frame_problem(frame: str) -> str:
    """Why ``frame`` cannot be the parent frame ('' if it can): a frame id for tf2."""
    if not frame:
        return ""
    problem = frame_prefix_problem(frame)
    if problem:
        return problem.replace("frame_prefix", "parent frame")
    if frame.endswith("/"):
        return f"parent frame '{frame}' ends with '/': it names no frame"
    return ""


def _prefix_links(robot: ET.Element, prefix: str) -> None:
    """Put ``prefix`` in front of every link name and every joint's parent and child."""
    if not prefix:
        return
    for link in robot.iter("link"):
        link.set("name", prefix + link.get("name"))
    for joint in robot.iter("joint"):
        for end in (joint.find("parent"), joint.find("child")):
            end.set("link", prefix + end.get("link"))


# ----------------------------------------------------------------------------- elements
def _link(robot: ET.Element, name: str, inertial: Inertial | None = None) -> ET.Element:
    link = ET.SubElement(robot, "link", name=name)
    if inertial is not None:
        element = ET.SubElement(link, "inertial")
        ET.SubElement(element, "origin", xyz=_vector(inertial.com), rpy="0 0 0")
        ET.SubElement(element, "mass", value=_number(inertial.mass))
        i_x, i_y, i_z = inertial.inertia
        ET.SubElement(element, "inertia", ixx=_number(i_x), ixy="0", ixz="0",
                      iyy=_number(i_y), iyz="0", izz=_number(i_z))
    return link


def _joint(robot: ET.Element, name: str, kind: str, parent: str, child: str, *,
           xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0), axis=None, limits=None,
           effort: float | None = None, velocity: float | None = None) -> ET.Element:
    joint = ET.SubElement(robot, "joint", name=name, type=kind)
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=_vector(xyz), rpy=_vector(rpy))
    if axis is not None:
        ET.SubElement(joint, "axis", xyz=_vector(axis))
    if effort is not None:
        attributes = {"effort": _number(round(effort, -1)), "velocity": _number(velocity)}
        if limits is not None:
            attributes = {"lower": _number(limits[0]), "upper": _number(limits[1]),
                          **attributes}
        ET.SubElement(joint, "limit", attributes)
    return joint


def _number(value: float) -> str:
    """Shortest text that reads back as exactly the same double ('0' for zero)."""
    value = float(value)
    if value == 0.0:
        return "0"
    if value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return repr(value)


def _vector(values) -> str:
    return " ".join(_number(v) for v in values)


def _comment(text: str) -> str:
    """XML comments may not hold '--'."""
    while "--" in text:
        text = text.replace("--", "- -")
    return text
