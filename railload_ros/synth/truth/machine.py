# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The machine as a Pinocchio rigid-body tree, built from a parameter file.

Bodies and joints (the tree; the four closed loops are cut and closed again by the
constraints of :mod:`.closure`):

=====  ===================  =========  ===========================================
index  joint (coordinate)   parent     body
=====  ===================  =========  ===========================================
1      swing (theta2)       universe   platform with counterweight and swing motor
2      boom (theta3)        swing      boom L3
3      stick (theta4)       boom       stick L4
4      bucket (theta5)      stick      bucket L5
5, 6   boom_cylinder        swing      barrel (turns about its base pin), rod (slides)
7, 8   stick_cylinder       boom       barrel, rod
9      rocker               stick      rocker E-K of the bucket linkage
10     link                 rocker     link K-F
11,12  bucket_cylinder      stick      barrel, rod (its rod pin is K)
=====  ===================  =========  ===========================================

The world frame is track_center; the undercarriage is not a body of the tree (it does
not move): its weight is added to the load on the track.  The swing joint turns about z
through P_s; its frame has x along the manipulator's plane direction d and y along e.
Every other frame is a plane frame: x along the member's pin line u, y along w (in the
plane, +90 deg from u), z along n = d x z, so every planar joint is a revolute about
its local z and a positive angle turns u towards z (the parameter file's convention).
A cylinder's barrel frame has x from the base pin towards the rod pin; the rod's
prismatic coordinate is the pin-to-pin length itself.

The tree is the machine as built: the pins moved by ``pin_offsets`` (:func:`as_built`)
and, on the bucket, the attachment (a quick coupler or tiltrotator) as part of its body.
The carried material (``load_body``) is not in the tree's inertias: its mass changes
with every sample, so :mod:`.inverse` adds it to the bucket's inertia sample by sample
(:meth:`Machine.load_inertia`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from railload_ros.core.params import MachineParams
from railload_ros.synth.truth.effects import CYLINDER_DRIVES, PINS, TruthEffects

#: Rotation from a plane frame (u, w, n) to the swing frame (d, e, z): w = z, n = -e.
PLANE = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
#: Coordinates in the order of the tree's joints (q index = joint index - 1).
COORDINATES = ("swing", "boom", "stick", "bucket",
               "boom_cylinder_barrel", "boom_cylinder_rod",
               "stick_cylinder_barrel", "stick_cylinder_rod",
               "rocker", "link", "bucket_cylinder_barrel", "bucket_cylinder_rod")
#: The independent coordinates theta2..theta5 and the actuated ones (swing, rods).
INDEPENDENT = (0, 1, 2, 3)
DEPENDENT = tuple(range(4, 12))
ACTUATED = (0, 5, 7, 11)
#: Frames that meet at a cut of a closed loop: (frame on one side, frame on the other).
LOOPS = (("boom_cylinder_rod_pin", "boom_rod_pin"),
         ("stick_cylinder_rod_pin", "stick_rod_pin"),
         ("link_bucket_end", "bucket_link_pin"),
         ("bucket_cylinder_rod_pin", "rocker_k"))


def _plane_point(point: complex) -> np.ndarray:
    """A member's point u + i*w (the parameter file's convention) in its plane frame."""
    return np.array([point.real, point.imag, 0.0])


def _swing_point(point: complex) -> np.ndarray:
    """A planar point rho + i*h from P_s in the swing frame (d, e, z)."""
    return np.array([point.real, 0.0, point.imag])


def _inertia(mass: float, com: np.ndarray, principal) -> pin.Inertia:
    return pin.Inertia(mass, com, np.diag(np.asarray(principal, dtype=float)))


def _slender(mass: float, com_x: float, length: float) -> pin.Inertia:
    """A slender bar along x: transverse inertia m L^2 / 12 about its centre of mass."""
    transverse = mass * length ** 2 / 12.0
    return _inertia(mass, np.array([com_x, 0.0, 0.0]), (0.0, transverse, transverse))


def as_built(params: MachineParams, effects: TruthEffects) -> MachineParams:
    """``params`` with every pin of :data:`PINS` moved by its ``pin_offsets`` [du, dw]
    (the platform's boom foot by [drho, dh]); the same object when none moves."""
    if not any(any(offset) for offset in effects.pin_offsets):
        return params
    moved = {name: complex(*offset) for name, offset in zip(PINS, effects.pin_offsets)}
    records = {"boom_cylinder": params.boom_cylinder, "stick_cylinder": params.stick_cylinder,
               "bucket_cylinder": params.bucket_cylinder, "bucket_linkage": params.linkage}
    changes: dict[str, dict[str, complex]] = {}
    pivot = params.boom_pivot + moved.pop("boom.pivot")
    for name, offset in moved.items():
        record, field_name = name.split(".")
        changes.setdefault(record, {})[field_name] = \
            getattr(records[record], field_name) + offset
    replaced = {("linkage" if record == "bucket_linkage" else record):
                dataclasses.replace(records[record], **fields)
                for record, fields in changes.items()}
    return dataclasses.replace(params, boom_pivot=pivot, **replaced)


@dataclass(frozen=True)
class PointWeight:
    """A weight without inertia on a joint's body (the core's cylinder model)."""

    joint: int
    point: np.ndarray   # in the joint's frame [m]
    mass: float


class Machine:
    """The Pinocchio model of one machine (module docstring) and what it needs besides.

    Attributes:
        params: the machine's parameters.
        effects: the truth effects (inertia of cylinders / linkage are built in here).
        model: the pin.Model; ``frame(name)`` gives a frame id.
        point_weights: the cylinders' weights when their inertia is off.
    """

    def __init__(self, params: MachineParams, effects: TruthEffects | None = None):
        self.effects = effects or TruthEffects()
        self.params = as_built(params, self.effects)
        params = self.params
        model = pin.Model()
        model.name = "railload_truth"
        gravity = np.zeros(6)
        gravity[:3] = params.gravity
        model.gravity = pin.Motion(gravity)
        self.model = model
        self.point_weights: list[PointWeight] = []
        self._build()
        if tuple(model.names)[1:] != COORDINATES:  # q index = joint index - 1, as listed
            raise AssertionError(f"joint order {tuple(model.names)[1:]} is not COORDINATES")
        self._frames = {frame.name: index for index, frame in enumerate(model.frames)}

    def frame(self, name: str) -> int:
        """Id of a named frame."""
        return self._frames[name]

    # ----------------------------------------------------------------- building
    def _joint(self, parent: int, joint_model, translation, rotation, name: str,
               inertia: pin.Inertia) -> int:
        placement = pin.SE3(np.asarray(rotation, dtype=float),
                            np.asarray(translation, dtype=float))
        index = self.model.addJoint(parent, joint_model, placement, name)
        self.model.appendBodyToJoint(index, inertia, pin.SE3.Identity())
        self.model.addFrame(pin.Frame(name, index, pin.SE3.Identity(),
                                      pin.FrameType.BODY))
        return index

    def _point(self, name: str, joint: int, point: np.ndarray) -> None:
        self.model.addFrame(pin.Frame(name, joint, pin.SE3(np.eye(3), point),
                                      pin.FrameType.OP_FRAME))

    def _build(self) -> None:
        p, fx = self.params, self.effects
        rz = pin.JointModelRZ
        # Platform with the swing motor (a point mass), in the swing frame (d, e, z).
        platform = (_inertia(p.platform_mass, np.array(p.platform_com), p.platform_inertia)
                    + pin.Inertia(p.motor_mass, np.array(p.motor_position), np.zeros((3, 3))))
        yaw = pin.utils.rpyToMatrix(0.0, 0.0, p.zero_yaw)
        swing = self._joint(0, rz(), p.swing_axis, yaw, "swing", platform)
        bucket_mass = p.bucket.mass
        if fx.linkage_inertia:
            bucket_mass -= fx.rocker_mass + fx.link_mass
        members = []
        parent, rotation = swing, PLANE
        origin = _swing_point(p.boom_pivot)
        for name, member, mass in (("boom", p.boom, p.boom.mass),
                                   ("stick", p.stick, p.stick.mass),
                                   ("bucket", p.bucket, bucket_mass)):
            inertia = _inertia(mass, _plane_point(member.com), member.inertia)
            parent = self._joint(parent, rz(), origin, rotation, name, inertia)
            members.append(parent)
            origin, rotation = _plane_point(member.length), np.eye(3)
        boom, stick, bucket = members
        self._point("edge", bucket, _plane_point(p.bucket.length))
        attachment = fx.attachment
        if attachment.mass > 0.0:
            self.model.appendBodyToJoint(
                bucket, _inertia(attachment.mass, np.array([*attachment.com, 0.0]),
                                 attachment.inertia), pin.SE3.Identity())
        # Cylinders of the boom and the stick: barrel on the inner member, rod pin on
        # the outer one.
        link = p.linkage
        mounts = ((swing, _swing_point(p.boom_cylinder.base_pin), PLANE),
                  (boom, _plane_point(p.stick_cylinder.base_pin), np.eye(3)),
                  (stick, _plane_point(p.bucket_cylinder.base_pin), np.eye(3)))
        self._point("boom_rod_pin", boom, _plane_point(p.boom_cylinder.rod_pin))
        self._point("stick_rod_pin", stick, _plane_point(p.stick_cylinder.rod_pin))
        self._point("bucket_link_pin", bucket, _plane_point(link.bucket_pin))
        cylinders = (p.boom_cylinder, p.stick_cylinder, p.bucket_cylinder)
        for index, (drive, cylinder, (parent, base, rotation)) in enumerate(
                zip(CYLINDER_DRIVES, cylinders, mounts)):
            if index == 2:
                self._linkage(stick)
            barrel_inertia, rod_inertia = self._cylinder_bodies(index, cylinder.total_mass)
            barrel = self._joint(parent, rz(), base, rotation, f"{drive}_barrel",
                                 barrel_inertia)
            self._point(f"{drive}_base_pin", barrel, np.zeros(3))
            rod = self._joint(barrel, pin.JointModelPX(), np.zeros(3), np.eye(3),
                              f"{drive}_rod", rod_inertia)
            self._point(f"{drive}_rod_pin", rod, np.zeros(3))
            if not fx.cylinder_inertia:
                share = cylinder.com_fraction
                self.point_weights += [
                    PointWeight(barrel, np.zeros(3), (1.0 - share) * cylinder.total_mass),
                    PointWeight(rod, np.zeros(3), share * cylinder.total_mass)]

    def _linkage(self, stick: int) -> None:
        p, fx = self.params, self.effects
        link = p.linkage
        rocker_inertia = link_inertia = pin.Inertia.Zero()
        if fx.linkage_inertia:
            rocker_inertia = _slender(fx.rocker_mass, 0.5 * link.rocker_length,
                                      link.rocker_length)
            link_inertia = _slender(fx.link_mass, 0.5 * link.link_length, link.link_length)
        rocker = self._joint(stick, pin.JointModelRZ(), _plane_point(link.rocker_pivot),
                             np.eye(3), "rocker", rocker_inertia)
        self._point("rocker_k", rocker, _plane_point(link.rocker_length))
        bar = self._joint(rocker, pin.JointModelRZ(), _plane_point(link.rocker_length),
                          np.eye(3), "link", link_inertia)
        self._point("link_bucket_end", bar, _plane_point(link.link_length))

    def _cylinder_bodies(self, index: int, mass: float) -> tuple[pin.Inertia, pin.Inertia]:
        """Barrel and rod inertias (massless when the cylinders' inertia is off)."""
        if not self.effects.cylinder_inertia:
            return pin.Inertia.Zero(), pin.Inertia.Zero()
        body = self.effects.cylinder_bodies[index]
        rod_mass = body.rod_fraction * mass
        return (_slender(mass - rod_mass, body.barrel_com, body.barrel_length),
                _slender(rod_mass, -body.rod_com, body.rod_length))

    def load_inertia(self, mass: float) -> pin.Inertia:
        """The carried material of ``mass`` [kg] as a body in the bucket's frame: at the
        ``load_body`` centre of mass, principal inertias mass * gyration^2."""
        load = self.effects.load
        # The mass profile between 0 and the payload can fall a rounding error below 0
        # (-1.1e-13 kg at a sample of the safe task's uniform clock), which Pinocchio
        # refuses as an inertia.
        mass = max(mass, 0.0)
        return _inertia(mass, np.array([*load.com, 0.0]),
                        mass * np.asarray(load.gyration) ** 2)

    # ----------------------------------------------------------------- derived
    @property
    def total_mass(self) -> float:
        """Mass of the whole machine, undercarriage included [kg]."""
        tree = sum(inertia.mass for inertia in self.model.inertias)
        return (tree + sum(weight.mass for weight in self.point_weights)
                + self.params.undercarriage_mass)
