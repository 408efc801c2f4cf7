# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The joint torques as a linear function of the inertial and friction parameters.

The equations of motion are linear in each body's standard inertial parameters
(mass m, first moment s = m c, inertia tensor I_O about a fixed point of the body), so
the four actuator torques of N samples are

    tau = Y(theta, theta', theta'') p + tau_known,      Y: (N, 4, P)

with tau_known the torques of what is not fitted (a known force at the cutting edge,
the platform's weight on a canted track, the test load's mass).  Derivation (written
independently of :mod:`railload_ros.core.dynamics`, whose results it must reproduce):
in the platform basis (d, e, z) about P_s, member k (boom, stick, bucket) at plane angle phi_k has
the axes u = (cos phi, 0, sin phi), w = (-sin phi, 0, cos phi), n = u x w = (0, -1, 0),
the angular velocity omega = (0, -phi', psi'), the angular acceleration
alpha = (phi' psi', -phi'', psi'') (dn/dt = psi' d) and its joint O_k the acceleration
a_O = (rho'' - rho psi'^2, 2 rho' psi' + rho psi'', h'').  The d'Alembert + gravity
wrench of the member about O_k (Newton-Euler with the body's parameters about O_k):

    F = m (g - a_O) - alpha x s - omega x (omega x s)
    M = s x (g - a_O) - I_O alpha - omega x (I_O omega)

Joint j (n through O_j; the swing: z through P_s) receives Q_j = axis . sum over the
members outboard of it of (M + (O_k - O_j) x F), and tau_j = -Q_j - (dr_w/dtheta_j) . W
(virtual work; paper eq. 4-6).  A planar member has s_n = I_un = I_wn = 0, which leaves
seven parameters per member: m, s_u, s_w, I_uu, I_ww, I_nn, I_uw.  The platform and the
swing motor turn about z only: one parameter, their inertia about the swing axis.  The
cylinders are weights at ``com_fraction`` between their pins (as in the paper), one
mass per drive.  Friction adds, per drive, its Coulomb and viscous coefficients
(:func:`railload_ros.core.hydraulics.friction`, in the drive's own force units) and
the force (swing: torque) its transducers' offsets show.

The test load is a point mass m_t (known) at the centre c = [c_u, c_w] in the bucket's
frame (the core's load body, :mod:`railload_ros.core.dynamics`): its standard
parameters about O5 are m_t [1, c_u, c_w, c_w^2, c_u^2, c_u^2 + c_w^2, -c_u c_w], so
its torques are the bucket's columns times these.  The two in c (first moment) are the
columns ``bucket.payload_u``, ``bucket.payload_w`` (m_t times the bucket's s_u, s_w
columns: the centre is fitted); the mass and the inertia terms (quadratic in c, at the
centre given) are in tau_known.  The centre is seen apart from the bucket's own centre
because it is present in the loaded recording only, and its two components apart from
each other only if the bucket's absolute angle varies (the test load held at several
curl angles).

The swing drive's efficiency by the direction of the power flow
(:func:`railload_ros.core.hydraulics.swing_power_flow_factor`): the mechanism receives
tau_2,mech = tau_2 (a w_m + b w_b) of the motoring torque tau_2 the file's
``swing.efficiency`` gives, w_b the braking share and w_m = 1 - w_b; a = eta_m / eta_m0
and b = 1 / (eta_m0 eta_b) are the columns ``swing.motoring_gain`` and
``swing.braking_gain``.  Their columns hold measured torques, so :func:`regressor`
leaves them zero and the fit (:mod:`.fit`) fills them, the swing row's measured torque
moved to the regressor's side.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railload_ros.core.hydraulics import cylinder_levers
from railload_ros.core.kinematics import Geometry
from railload_ros.core.params import MachineParams
from railload_ros.core.math_namespace import NUMPY

MEMBERS = ("boom", "stick", "bucket")
MEMBER_COLUMNS = ("m", "s_u", "s_w", "I_uu", "I_ww", "I_nn", "I_uw")
#: The bucket's columns in the regressor (its block of MEMBER_COLUMNS).
BUCKET = 2 * len(MEMBER_COLUMNS)
PAYLOAD_COLUMNS = ("bucket.payload_u", "bucket.payload_w")
#: The swing drive's efficiency by the power flow (fit.py fills their columns).
SWING_GAIN_COLUMNS = ("swing.motoring_gain", "swing.braking_gain")
DRIVES = ("swing", "boom_cylinder", "stick_cylinder", "bucket_cylinder")


@dataclass(frozen=True)
class Column:
    """One parameter of the regressor: its name, unit and the group it belongs to."""

    name: str
    unit: str
    group: str          # "member", "platform", "cylinder", "friction"


def columns() -> tuple[Column, ...]:
    """Every parameter of :func:`regressor`, in column order."""
    units = {"m": "kg", "s_u": "kg*m", "s_w": "kg*m", "I_uu": "kg*m^2", "I_ww": "kg*m^2",
             "I_nn": "kg*m^2", "I_uw": "kg*m^2"}
    out = [Column(f"{member}.{symbol}", units[symbol], "member")
           for member in MEMBERS for symbol in MEMBER_COLUMNS]
    out.append(Column("platform.I_zz_axis", "kg*m^2", "platform"))
    out += [Column(f"{drive}.mass_total", "kg", "cylinder") for drive in DRIVES[1:]]
    for drive in DRIVES:
        swing = drive == "swing"
        out.append(Column(f"{drive}.friction_coulomb", "N*m" if swing else "N", "friction"))
        out.append(Column(f"{drive}.friction_viscous", "N*m*s/rad" if swing else "N*s/m",
                          "friction"))
        out.append(Column(f"{drive}.torque_offset" if swing else f"{drive}.force_offset",
                          "N*m" if swing else "N", "offset"))
    out += [Column(name, "m", "payload") for name in PAYLOAD_COLUMNS]
    out += [Column(name, "-", "efficiency") for name in SWING_GAIN_COLUMNS]
    return tuple(out)


def standard_parameters(params: MachineParams) -> np.ndarray:
    """The parameter vector of a parameter file (inertias moved to the joints)."""
    values = []
    for member in (params.boom, params.stick, params.bucket):
        m, (j_u, j_w, j_n) = member.mass, member.inertia
        c_u, c_w = member.com.real, member.com.imag
        values += [m, m * c_u, m * c_w, j_u + m * c_w ** 2, j_w + m * c_u ** 2,
                   j_n + m * (c_u ** 2 + c_w ** 2), -m * c_u * c_w]
    rho, lateral, _ = params.platform_com
    m_rho, m_lat, _ = params.motor_position
    values.append(params.platform_inertia[2] + params.platform_mass * (rho ** 2 + lateral ** 2)
                  + params.motor_mass * (m_rho ** 2 + m_lat ** 2))
    values += [cylinder.total_mass for cylinder in params.cylinders]
    values += [params.swing_friction_coulomb, params.swing_friction_viscous,
               params.swing_torque_offset]
    for cylinder in params.cylinders:
        values += [cylinder.friction_coulomb, cylinder.friction_viscous, cylinder.force_offset]
    values += [params.payload_com.real, params.payload_com.imag]
    # The swing torque as the file's motoring torque times these (1 and 1/(eta_m eta_b)).
    values += [1.0, 1.0 / (params.swing_efficiency * params.swing_braking_efficiency)]
    return np.array(values)


def point_mass_torques(matrix: np.ndarray, test_load: np.ndarray, centre: complex
                       ) -> np.ndarray:
    """(N, 4) torques of the test load's mass and its inertia about O5 at ``centre``: the
    part of its torques not in the payload columns (module docstring)."""
    c_u, c_w = centre.real, centre.imag
    weights = np.array([1.0, 0.0, 0.0, c_w ** 2, c_u ** 2, c_u ** 2 + c_w ** 2, -c_u * c_w])
    bucket = matrix[:, :, BUCKET:BUCKET + len(MEMBER_COLUMNS)]
    return test_load[:, None] * np.einsum("nkp,p->nk", bucket, weights)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.cross(a, b)


def _planar(point: np.ndarray) -> np.ndarray:
    """(N,) complex rho + i h -> (N, 3) vectors (rho, 0, h) in (d, e, z)."""
    return np.stack([point.real, np.zeros(point.shape), point.imag], axis=1)


def regressor(params: MachineParams, theta: np.ndarray, rate: np.ndarray, accel: np.ndarray,
              load: np.ndarray | None = None, geometry: Geometry | None = None, *,
              test_load: np.ndarray | None = None, centre: complex | None = None
              ) -> tuple[np.ndarray, np.ndarray]:
    """Y (N, 4, P) and tau_known (N, 4) for N samples (module docstring).

    Args:
        params: the machine (its geometry; the fitted values are not used).
        theta, rate, accel: (N, 4) theta2..theta5 and their derivatives.
        load: (N, 3) known force at the cutting edge in track_center [N], None for none.
        geometry: of ``params``, if the caller has it.
        test_load: (N,) the test load's mass in the bucket [kg], None for none.
        centre: the centre [u, w] (u + 1j*w) at which tau_known takes the test load's
            inertia terms; None: ``params.payload_com``.
    """
    geo = geometry or Geometry(params)
    count = len(theta)
    psi = params.zero_yaw + theta[:, 0]
    w2, a2 = rate[:, 0], accel[:, 0]
    _, gy, gz = params.gravity
    gravity = np.stack([gy * np.sin(psi), gy * np.cos(psi), np.full(count, gz)], axis=1)
    phi = np.cumsum(theta[:, 1:], axis=1)
    phi_rate = np.cumsum(rate[:, 1:], axis=1)
    phi_accel = np.cumsum(accel[:, 1:], axis=1)
    unit = np.exp(1j * phi)
    lengths = (geo.s3, geo.s4, geo.s5)
    # Joints O3, O4, O5 (and the edge) with their planar velocities and accelerations.
    joints, velocities, accelerations = [], [], []
    point = np.full(count, geo.O3, dtype=complex)
    velocity = np.zeros(count, dtype=complex)
    acceleration = np.zeros(count, dtype=complex)
    for k in range(3):
        joints.append(point)
        velocities.append(velocity)
        accelerations.append(acceleration)
        e_k = unit[:, k]
        point = point + lengths[k] * e_k
        velocity = velocity + lengths[k] * 1j * phi_rate[:, k] * e_k
        acceleration = acceleration + lengths[k] * (1j * phi_accel[:, k]
                                                    - phi_rate[:, k] ** 2) * e_k
    edge = point
    z_axis = np.array([0.0, 0.0, 1.0])
    n_axis = np.array([0.0, -1.0, 0.0])

    def generalized(force: np.ndarray, moment: np.ndarray, origin: int) -> np.ndarray:
        """(N, 4) tau = -Q of a wrench (F, M about O_origin) on member ``origin``."""
        out = np.zeros((count, 4))
        at = _planar(joints[origin])
        out[:, 0] = -(moment + _cross(at, force)) @ z_axis
        for j in range(origin + 1):
            arm = _planar(joints[origin] - joints[j])
            out[:, 1 + j] = -(moment + _cross(arm, force)) @ n_axis
        return out

    blocks = []
    for k in range(3):
        rho = joints[k].real
        a_o = np.stack([accelerations[k].real - rho * w2 * w2,
                        2.0 * velocities[k].real * w2 + rho * a2,
                        accelerations[k].imag], axis=1)
        free = gravity - a_o
        omega = np.stack([np.zeros(count), -phi_rate[:, k], w2], axis=1)
        alpha = np.stack([phi_rate[:, k] * w2, -phi_accel[:, k], a2], axis=1)
        cos_phi, sin_phi = unit[:, k].real, unit[:, k].imag
        zero = np.zeros(count)
        u_axis = np.stack([cos_phi, zero, sin_phi], axis=1)
        w_axis = np.stack([-sin_phi, zero, cos_phi], axis=1)
        n_world = np.broadcast_to(n_axis, (count, 3))
        none = np.zeros((count, 3))
        blocks.append(generalized(free, none, k))
        for axis in (u_axis, w_axis):
            force = -_cross(alpha, axis) - _cross(omega, _cross(omega, axis))
            blocks.append(generalized(force, _cross(axis, free), k))
        for left, right in ((u_axis, u_axis), (w_axis, w_axis), (n_world, n_world),
                            (u_axis, w_axis)):
            def times(v, left=left, right=right):
                # (left right^T + right left^T) v / (2 if left is right else 1)
                if left is right:
                    return left * np.einsum("ij,ij->i", right, v)[:, None]
                return (left * np.einsum("ij,ij->i", right, v)[:, None]
                        + right * np.einsum("ij,ij->i", left, v)[:, None])
            moment = -times(alpha) - _cross(omega, times(omega))
            blocks.append(generalized(none, moment, k))
    # Platform + motor: their inertia about the swing axis, d'Alembert moment -I psi''.
    platform = np.zeros((count, 4))
    platform[:, 0] = a2
    blocks.append(platform)
    blocks += _cylinder_columns(params, geo, theta, joints, unit, gravity)
    blocks += _friction_columns(params, geo, theta, rate)
    mass = np.zeros(count) if test_load is None else np.asarray(test_load, dtype=float)
    blocks += [mass[:, None] * blocks[BUCKET + 1], mass[:, None] * blocks[BUCKET + 2]]
    blocks += [np.zeros((count, 4)) for _ in SWING_GAIN_COLUMNS]
    matrix = np.stack(blocks, axis=2)
    known = _known_torques(params, gravity, joints, edge, psi, load)
    if test_load is not None:
        known += point_mass_torques(matrix, mass,
                                    params.payload_com if centre is None else centre)
    return matrix, known


def _cylinder_columns(params, geo, theta, joints, unit, gravity) -> list[np.ndarray]:
    """tau of a unit mass at each drive's centre of mass (virtual work of its weight)."""
    weight = gravity[:, 0] + 1j * gravity[:, 2]
    o3, o4, o5 = joints
    e3, e4 = unit[:, 0], unit[:, 1]     # absolute directions of boom and stick
    k_local, dk_local = geo.linkage_velocity(theta[:, 3], NUMPY)
    c3, c4, c5 = params.cylinders
    rod3 = o3 + c3.rod_pin * e3
    base4, rod4 = o3 + c4.base_pin * e3, o4 + c4.rod_pin * e4
    base5, rod5 = o4 + c5.base_pin * e4, o4 + k_local * e4

    def work(displacement):
        return np.real(np.conj(displacement) * weight)

    out = []
    # Displacements of the centre per unit joint rotation (j = 3, 4, 5).
    for cylinder, base, rod, moves in (
            (c3, c3.base_pin, rod3, lambda p, f: (f * 1j * (rod3 - o3), 0.0, 0.0)),
            (c4, base4, rod4, lambda p, f: (1j * (p - o3), f * 1j * (rod4 - o4), 0.0)),
            (c5, base5, rod5, lambda p, f: (1j * (p - o3), 1j * (p - o4),
                                            f * dk_local * e4))):
        centre = base + cylinder.com_fraction * (rod - base)
        column = np.zeros((len(theta), 4))
        column[:, 0] = -centre.real * gravity[:, 1]
        for j, displacement in enumerate(moves(centre, cylinder.com_fraction)):
            column[:, 1 + j] = -work(displacement)
        out.append(column)
    return out


def _friction_columns(params, geo, theta, rate) -> list[np.ndarray]:
    """tau per unit Coulomb / viscous coefficient and force offset of each drive."""
    count = len(theta)
    linkage = geo.linkage_velocity(theta[:, 3], NUMPY)
    levers = cylinder_levers(geo, tuple(theta.T), linkage, NUMPY)
    out = []
    for j, (lever, smoothing) in enumerate(zip((1.0, *levers), (
            params.swing_friction_smoothing, *(params.friction_smoothing,) * 3))):
        speed = lever * rate[:, j]
        coulomb, viscous, offset = (np.zeros((count, 4)) for _ in range(3))
        coulomb[:, j] = lever * np.tanh(speed / smoothing)
        viscous[:, j] = lever * speed
        offset[:, j] = lever
        out += [coulomb, viscous, offset]
    return out


def _known_torques(params, gravity, joints, edge, psi, load) -> np.ndarray:
    """tau of what is not fitted: the platform's and motor's weight (zero on level
    track) and a known force at the cutting edge."""
    count = len(psi)
    known = np.zeros((count, 4))
    for mass, (rho, lateral, _) in ((params.platform_mass, params.platform_com),
                                    (params.motor_mass, params.motor_position)):
        known[:, 0] -= mass * (rho * gravity[:, 1] - lateral * gravity[:, 0])
    if load is not None:
        cos_psi, sin_psi = np.cos(psi), np.sin(psi)
        w_d = load[:, 0] * cos_psi + load[:, 1] * sin_psi
        w_e = -load[:, 0] * sin_psi + load[:, 1] * cos_psi
        plane = w_d + 1j * load[:, 2]
        known[:, 0] -= edge.real * w_e
        for j in range(3):
            known[:, 1 + j] -= np.imag(np.conj(edge - joints[j]) * plane)
    return known
