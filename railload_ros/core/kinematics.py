# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Kinematics of the manipulator: strokes <-> joint angles, positions, rates of points.

The manipulator (boom L3, stick L4, bucket L5) moves in a vertical plane through the
swing axis.  A planar point is the complex number ``rho + 1j*h`` (rho outward along d,
h up, from the swing-axis point P_s); a member's own points are ``u + 1j*w`` from its
proximal joint.  With absolute member angles phi3 = theta3, phi4 = phi3 + theta4,
phi5 = phi4 + theta5 and E_k = exp(i*phi_k), every point of the chain is

    P = O3 + a3*E3 + a4*E4 + a5*E5          (a_k constant complex coefficients)

so its velocity and acceleration follow term by term (paper eq. 2: e_i, s_i, t_i):

    P'  = sum a_k * (i*phi_k')              * E_k
    P'' = sum a_k * (i*phi_k'' - phi_k'^2)  * E_k

Strokes give the angles through the triangle of each cylinder's pins (boom, stick) and
through the backhoe four-bar linkage (bucket).  Every function takes the ``xp``
namespace of :mod:`railload_ros.core.math_namespace` so it runs on arrays (batch) and
floats (live).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from railload_ros.core.params import ParameterError
from railload_ros.core.params import MachineParams
from railload_ros.core.math_namespace import NUMPY, SCALAR, expi


class KinematicsError(ValueError):
    """A stroke or angle the linkage cannot reach."""


@dataclass(frozen=True)
class Triangle:
    """A cylinder between two members that meet in one joint.

    The cylinder length c obeys c^2 = ra^2 + rb^2 - 2*ra*rb*cos(theta + delta), with
    ra, rb the distances of its pins from the joint and theta the joint angle.
    """

    name: str
    ra: float
    rb: float
    delta: float
    branch: float          # sign of sin(theta + delta) over the joint range

    def length(self, theta, xp):
        """Cylinder length for joint angle ``theta``."""
        return xp.sqrt(self.ra * self.ra + self.rb * self.rb
                       - 2.0 * self.ra * self.rb * xp.cos(theta + self.delta))

    def angle(self, length, xp):
        """Joint angle for a cylinder ``length`` (the inverse of :meth:`length`)."""
        cosine = (self.ra * self.ra + self.rb * self.rb - length * length) / (
            2.0 * self.ra * self.rb)
        _check_cosine(cosine, self.name, length, xp)
        return self.branch * xp.arccos(cosine) - self.delta

    def lever(self, theta, length, xp):
        """dc/dtheta [m/rad]: the cylinder's lever arm about the joint."""
        return self.ra * self.rb * xp.sin(theta + self.delta) / length


def _check_cosine(cosine, name, length, xp) -> None:
    if xp is SCALAR:
        if not -1.0 <= cosine <= 1.0:
            raise KinematicsError(f"{name} length {length:.4f} m: the linkage cannot reach it")
        return
    bad = ~((cosine >= -1.0) & (cosine <= 1.0))
    if bad.any():
        index = int(np.flatnonzero(bad)[0])
        value = np.broadcast_to(length, bad.shape)[index]
        raise KinematicsError(f"{name} length {value:.4f} m (sample {index}, "
                              f"{int(bad.sum())} in all): the linkage cannot reach it")


def _triangle(name: str, pin_a: complex, pin_b: complex, joint_range) -> Triangle:
    """Cylinder from ``pin_a`` (fixed to the inner member, joint at 0) to ``pin_b``
    (on the outer member, joint at 0, at joint angle 0)."""
    delta = math.atan2(pin_b.imag, pin_b.real) - math.atan2(pin_a.imag, pin_a.real)
    middle = 0.5 * (joint_range[0] + joint_range[1])
    branch = 1.0 if math.sin(middle + delta) >= 0 else -1.0
    tri = Triangle(name, abs(pin_a), abs(pin_b), delta, branch)
    for theta in np.linspace(joint_range[0], joint_range[1], 64):
        if math.sin(theta + delta) * branch <= 1e-3:
            raise ParameterError(f"{name} pins: the cylinder passes its dead point within the "
                                 f"joint range (at {math.degrees(theta):.1f} deg)")
    return tri


class Geometry:
    """Constants of the kinematic chain derived once from :class:`MachineParams`."""

    def __init__(self, params: MachineParams):
        self.params = params
        boom, stick, bucket = params.boom, params.stick, params.bucket
        self.O3 = params.boom_pivot
        self.s3, self.s4, self.s5 = boom.length, stick.length, bucket.length
        self.boom = _triangle("boom_cylinder", params.boom_cylinder.base_pin - self.O3,
                              params.boom_cylinder.rod_pin,
                              (boom.angle_min, boom.angle_max))
        self.stick = _triangle("stick_cylinder",
                               params.stick_cylinder.base_pin - complex(self.s3, 0.0),
                               params.stick_cylinder.rod_pin,
                               (stick.angle_min, stick.angle_max))
        link = params.linkage
        # Bucket four-bar, in stick coordinates from O4: cylinder base A, rocker pivot E,
        # rocker E-K, link K-F, F on the bucket; the bucket turns about O5 = s4.
        self.A5 = params.bucket_cylinder.base_pin
        self.E = link.rocker_pivot
        self.r_ek = link.rocker_length
        self.r_kf = link.link_length
        self.F_local = link.bucket_pin
        self.r_f = abs(link.bucket_pin)
        self.arg_f = math.atan2(link.bucket_pin.imag, link.bucket_pin.real)
        self.assembly = float(link.assembly)
        self.O5_local = complex(self.s4, 0.0)
        self.d_ae = abs(self.A5 - self.E)
        self.arg_ae = math.atan2((self.A5 - self.E).imag, (self.A5 - self.E).real)
        self._derive_bucket_branches()
        self._check_cylinder_ranges()

    def _check_cylinder_ranges(self) -> None:
        """Every length between a cylinder's limits must map into its joint's range."""
        p = self.params
        for name, cylinder, member, index in (
                ("boom_cylinder", p.boom_cylinder, p.boom, 0),
                ("stick_cylinder", p.stick_cylinder, p.stick, 1),
                ("bucket_cylinder", p.bucket_cylinder, p.bucket, 2)):
            lengths = np.linspace(cylinder.min_length, cylinder.max_length, 33)
            strokes = [np.full_like(lengths, c.min_length) for c in
                       (p.boom_cylinder, p.stick_cylinder, p.bucket_cylinder)]
            strokes[index] = lengths
            try:
                angles = self.angles_from_strokes(*strokes, NUMPY)[index]  # type: ignore[call-arg]
            except KinematicsError as error:
                raise ParameterError(f"parameter '{name}.min_length'/'max_length' = "
                                     f"{cylinder.min_length}..{cylinder.max_length}: {error}"
                                     ) from None
            if angles.min() < member.angle_min - 1e-9 or angles.max() > member.angle_max + 1e-9:
                raise ParameterError(
                    f"parameter '{name}.min_length'/'max_length' = {cylinder.min_length}.."
                    f"{cylinder.max_length} m: reaches joint angles "
                    f"{np.degrees(angles.min()):.1f}..{np.degrees(angles.max()):.1f} deg, "
                    "outside the joint's angle_range")

    # ------------------------------------------------------------------ bucket linkage
    def linkage_from_angle(self, theta5, xp):
        """Rocker joint K (stick coordinates) for bucket angle theta5, and F."""
        f_point = self.O5_local + self.F_local * expi(theta5, xp)
        ef = f_point - self.E
        d_ef = xp.abs(ef)
        cosine = (d_ef * d_ef + self.r_ek * self.r_ek - self.r_kf * self.r_kf) / (
            2.0 * d_ef * self.r_ek)
        _check_cosine(cosine, "bucket linkage", theta5, xp)
        angle_k = xp.arctan2(xp.imag(ef), xp.real(ef)) + self.assembly * xp.arccos(cosine)
        return self.E + self.r_ek * expi(angle_k, xp), f_point

    def _derive_bucket_branches(self) -> None:
        bucket = self.params.bucket
        grid = np.linspace(bucket.angle_min, bucket.angle_max, 128)
        k_point, f_point = self.linkage_from_angle(grid, NUMPY)
        # Orientation of the triangles (A, E, K) and (K, O5, F) along the range: a sign
        # change means the linkage folds through a dead point -> impossible geometry.
        turn_aek = np.imag(np.conj(self.A5 - self.E) * (k_point - self.E))
        turn_kof = np.imag(np.conj(k_point - self.O5_local) * (f_point - self.O5_local))
        for name, turn in (("bucket_cylinder/rocker", turn_aek), ("link/bucket", turn_kof)):
            if not (np.all(turn > 1e-6) or np.all(turn < -1e-6)):
                raise ParameterError(f"bucket_linkage: the {name} triangle passes a dead point "
                                     "within bucket.angle_range")
        self.branch_k = float(np.sign(turn_aek[0]))
        self.branch_f = float(np.sign(turn_kof[0]))
        lengths = np.abs(k_point - self.A5)
        if not (np.all(np.diff(lengths) > 0) or np.all(np.diff(lengths) < 0)):
            raise ParameterError("bucket_linkage: the bucket cylinder length is not monotonic "
                                 "over bucket.angle_range")

    # ------------------------------------------------------------------ strokes <-> angles
    def angles_from_strokes(self, c3, c4, c5, xp):
        """Joint angles theta3, theta4, theta5 [rad] from the cylinder lengths [m].

        Raises:
            KinematicsError: a length outside the cylinder's range or the linkage's reach.
        """
        p = self.params
        for cylinder, name, length in ((p.boom_cylinder, "boom_cylinder", c3),
                                       (p.stick_cylinder, "stick_cylinder", c4),
                                       (p.bucket_cylinder, "bucket_cylinder", c5)):
            check_stroke_range(name, length, cylinder.min_length, cylinder.max_length, xp)
        theta3 = self.boom.angle(c3, xp)
        theta4 = self.stick.angle(c4, xp)
        # Triangle A-E-K gives K, triangle K-O5-F gives F, F gives theta5.
        cosine = (self.d_ae * self.d_ae + self.r_ek * self.r_ek - c5 * c5) / (
            2.0 * self.d_ae * self.r_ek)
        _check_cosine(cosine, "bucket_cylinder", c5, xp)
        k_point = self.E + self.r_ek * expi(self.arg_ae + self.branch_k * xp.arccos(cosine), xp)
        ko = k_point - self.O5_local
        d_ko = xp.abs(ko)
        cosine = (d_ko * d_ko + self.r_f * self.r_f - self.r_kf * self.r_kf) / (
            2.0 * d_ko * self.r_f)
        _check_cosine(cosine, "bucket_cylinder", c5, xp)
        angle_f = xp.arctan2(xp.imag(ko), xp.real(ko)) + self.branch_f * xp.arccos(cosine)
        theta5 = _wrap_near(angle_f - self.arg_f, 0.5 * (p.bucket.angle_min
                                                          + p.bucket.angle_max), xp)
        return theta3, theta4, theta5

    def strokes_from_angles(self, theta3, theta4, theta5, xp):
        """Cylinder lengths c3, c4, c5 [m] for joint angles [rad] (inverse kinematics)."""
        k_point, _ = self.linkage_from_angle(theta5, xp)
        return (self.boom.length(theta3, xp), self.stick.length(theta4, xp),
                xp.abs(k_point - self.A5))

    def levers(self, theta3, theta4, theta5, c3, c4, c5, xp):
        """dc_j/dtheta_j [m/rad] of the three cylinders, and dK/dtheta5 (stick coords).

        For the bucket, by velocity analysis of the four-bar: F turns about O5 with
        dF = i(F - O5), K about E with dK = w*i(K - E), and the link keeps its length:
        Re(conj(K - F)(dK - dF)) = 0.
        """
        k_point, d_k = self.linkage_velocity(theta5, xp)
        lever5 = xp.real(xp.conj(k_point - self.A5) * d_k) / c5
        return (self.boom.lever(theta3, c3, xp), self.stick.lever(theta4, c4, xp),
                lever5, k_point, d_k)

    def linkage_velocity(self, theta5, xp):
        """K and dK/dtheta5 of the bucket four-bar (stick coordinates)."""
        k_point, f_point = self.linkage_from_angle(theta5, xp)
        d_f = 1j * (f_point - self.O5_local)
        kf = xp.conj(k_point - f_point)
        rocker = 1j * (k_point - self.E)
        omega = xp.real(kf * d_f) / xp.real(kf * rocker)
        return k_point, omega * rocker

    def edge_position(self, theta3, theta4, theta5, xp):
        """Cutting edge r_w in the manipulator plane (rho + i*h from P_s)."""
        e3 = expi(theta3, xp)
        e4 = e3 * expi(theta4, xp)
        e5 = e4 * expi(theta5, xp)
        return self.O3 + self.s3 * e3 + self.s4 * e4 + self.s5 * e5


def check_stroke_range(name: str, length, low: float, high: float, xp) -> None:
    """Raise :class:`KinematicsError` for a length outside [low, high] or not finite."""
    if xp is SCALAR:
        if not low <= length <= high:
            raise KinematicsError(f"{name} length {length!r} m is outside its range "
                                  f"{low}..{high} m")
        return
    bad = ~((length >= low) & (length <= high))
    if bad.any():
        index = int(np.flatnonzero(bad)[0])
        raise KinematicsError(f"{name} length {float(length[index])!r} m (sample {index}, "
                              f"{int(bad.sum())} in all) is outside its range {low}..{high} m")


def _wrap_near(angle, centre, xp):
    """Shift ``angle`` by a multiple of 2*pi into (centre - pi, centre + pi]."""
    two_pi = 2.0 * math.pi
    if xp is SCALAR:
        return angle - two_pi * math.floor((angle - centre + math.pi) / two_pi)
    return angle - two_pi * np.floor((angle - centre + math.pi) / two_pi)
