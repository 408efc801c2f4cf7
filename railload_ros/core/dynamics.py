# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Newton-Euler loads of the excavator on the track, and the digging resistance W.

Paper eq. 4-6 with correction 1 of docs/interfaces.md (d'Alembert force -m*u):

    F_I = W + sum_i m_i (g - u_i) + sum_c m_c g
    M_I = r_w x W + sum_i r_i x m_i (g - u_i) - sum_i (J_i eps_i + w_i x J_i w_i)
          + sum_c r_c x m_c g

over the members i (undercarriage L1, platform L2 with the swing motor, boom L3,
stick L4, bucket L5) and the cylinders c (gravity only, as in the paper).  The static
load F_Is, M_Is drops the inertial terms (u_i = 0, eps_i = w_i = 0) and keeps W.

Everything on the platform is computed in the rotating basis (d, e, z) about the
swing-axis point P_s, where the manipulator is planar, then turned into track_center
and moved to O.  Accelerations of a planar point (rho, h) seen from track_center with
psi = zero_yaw + theta2:

    u_d = rho'' - rho*psi'^2,   u_e = 2*rho'*psi' + rho*psi'',   u_z = h''

Angular velocity of a member at absolute plane angle phi: w = psi' z + phi' n with
n = d x z = -e; in the member's principal axes (u, w, n):
w = (psi' sin phi, psi' cos phi, phi'), and since dn/dt = psi' d,
eps = (psi'' sin phi + phi' psi' cos phi, psi'' cos phi - phi' psi' sin phi, phi'').

The digging resistance W follows from the principle of virtual work (generalized
forces Q_j of gravity and d'Alembert loads on the members outboard of joint j):

    tau_j + Q_j + (dr_w/dtheta_j) . W = 0,   j = 2..5

four equations for three unknowns, solved by least squares; the RMS of what is left
is the consistency figure ``w_residual`` [N*m].  The swing row alone fixes the
component across the digging plane (W_e = -(tau_2 + Q_2)/rho_w).  The bucket linkage
(rocker, link) is lumped into the bucket; the cylinders' own inertia is neglected.

The carried material is a body: a point mass m_p at ``bucket.payload_com`` c (in the
bucket's frame, from O5; Ferlibas & Ghabcheloo's weighing model), whose weight and
d'Alembert force m_p (g - a_c) act at c, not at the edge.  Its rotational inertia is
neglected (assumed: a 0.6 m^3 heap's ~0.3 m radius of gyration gives 80 kg*m^2 at
900 kg, 2 % of the bucket joint's inertia with the stick's).  Out of the soil (the
edge more than ``payload.clearance`` above the top of rail) W_soil = 0, and the three
in-plane rows tau_j + Q_j + m k_j = 0, k_j = (dc/dtheta_j) . (g - a_c), j = 3..5, give
the sample's mass by least squares with the gravity lever z_j = (dc/dtheta_j) . g as
instrument (the torque per kg of the load's weight alone):

    m_s = N_s / D_s,   N_s = -sum_j z_j (tau_j + Q_j),   D_s = sum_j z_j k_j.

The accelerations are differentiated from noisy strokes; D_s is linear in them, so a
mean over samples taken as sum N_s / sum D_s (:mod:`.payload`) has no bias from their
noise, where the mean of the ratios has (E[1/(g + n)] > 1/g: +4..5 % on the calibrated
as-built machine's calibration routine, live, against 0.2..1 % as a ratio of sums).
The body carries m_p = m_s out of the soil.  In the soil the three in-plane rows
tau_j + Q_j + m k_j + (dr_w/dtheta_j) . W_soil = 0 are solved for W_d, W_z and m
together (the material at c and the soil's force at the edge have different levers);
where the levers line up the solve is ill-conditioned, so m_p is held to
[0, payload capacity]; with c at the edge they are the same lever, any m gives the same
loads and m_p = 0 is the paper's (docs/accuracy.md, the error budget).  The rest of the
torques is the soil's force at the edge, W_soil, by the least squares above; the
published W is the resultant W_soil + m_p (g - a_c) at the edge (docs/interfaces.md).
With c at the edge this is exactly the paper's W and load (the body's share is taken
out of the rows and put back at the same point).  The static load keeps the material's
resultant m_p (g - a_c) at c, as it keeps W (the paper's static load with the material
in W; the unloading dQ/Q and Figure 7's inertial force are the members' own).
"""

from __future__ import annotations

from dataclasses import dataclass

from railload_ros.core.kinematics import Geometry
from railload_ros.core.params import MachineParams
from railload_ros.core.math_namespace import SCALAR, expi


@dataclass
class Loads:
    """Result of one evaluation (arrays of N samples or floats of one sample).

    Forces [N] and moments about O [N*m] in track_center; the cutting edge r_w [m] in
    track_center; generalized forces Q_j [N*m] of gravity + inertia (j = 2..5).
    """

    edge: tuple
    force: tuple
    moment: tuple
    static_force: tuple
    static_moment: tuple
    digging_force: tuple
    w_residual: object
    generalized: tuple
    psi: object
    payload_sample: object = None
    """m_s of the module docstring [kg] (estimated W), or the carried mass (known W)."""
    payload_centre: tuple = ()
    """The material's centre ``bucket.payload_com`` in track_center [m]."""
    payload_weight: object = None
    """D_s of m_s = N_s / D_s [(N*m/kg)^2]: a mean of masses over samples weights each
    by it (a ratio of sums, module docstring); 1 with a known W."""


class Dynamics:
    """Inverse dynamics of the rail-road excavator (paper section 2)."""

    def __init__(self, params: MachineParams, geometry: Geometry | None = None):
        self.params = params
        self.geometry = geometry or Geometry(params)
        g = self.geometry
        p = params
        self.gravity = p.gravity
        # Planar coefficients (a3, a4, a5) of P = O3 + a3 E3 + a4 E4 + a5 E5.
        self.boom_com = p.boom.com
        self.stick_a3, self.stick_com = g.s3, p.stick.com
        self.bucket_com = p.bucket.com
        self.payload_com = p.payload_com
        # Cylinder masses and the fraction of each carried with its rod-end member.
        self.c3 = p.boom_cylinder
        self.c4 = p.stick_cylinder
        self.c5 = p.bucket_cylinder

    # ---------------------------------------------------------------- forward model
    def evaluate(self, theta, rate, accel, xp, *, torques=None, digging_force=None,
                 linkage=None, carried=None, gravity=None):
        """Loads on the track for joint states and either actuator torques or a known W.

        Args:
            theta, rate, accel: 4-tuples (theta2..theta5) of angles [rad], rates
                [rad/s], accelerations [rad/s^2] (arrays or floats).
            xp: the namespace of the arguments.
            torques: 4-tuple of actuator torques tau2..tau5 [N*m]; W is estimated.
            digging_force: known soil force W_soil (x, y, z) at the edge in
                track_center [N] (instead of torques).
            carried: with ``digging_force``, the mass of the material in the bucket [kg]
                (a body at ``bucket.payload_com``; None: none).  With ``torques`` the mass
                is estimated (module docstring).
            linkage: (K, dK/dtheta5) of the bucket four-bar in stick coordinates, if the
                caller has them from :meth:`Geometry.levers` already.
            gravity: (g_x, g_y, g_z) in track_center [m/s^2] of this sample (floats or
                arrays: cant and gradient measured live); default the parameters'.

        Returns:
            :class:`Loads`.
        """
        p, geo = self.params, self.geometry
        theta2, theta3, theta4, theta5 = theta
        w2, w3r, w4r, w5r = rate
        a2, a3r, a4r, a5r = accel
        psi = p.zero_yaw + theta2
        cos_psi, sin_psi = xp.cos(psi), xp.sin(psi)
        w2sq = w2 * w2
        g_x, g_y, g_z = gravity or self.gravity
        g_d, g_e = g_x * cos_psi + g_y * sin_psi, g_y * cos_psi - g_x * sin_psi
        g_plane = g_d + 1j * g_z

        # Absolute member angles, their rates and accelerations.
        w3, w4 = w3r, w3r + w4r
        w5 = w4 + w5r
        acc3, acc4 = a3r, a3r + a4r
        acc5 = acc4 + a5r
        e3 = expi(theta3, xp)
        e4 = e3 * expi(theta4, xp)
        e5 = e4 * expi(theta5, xp)
        d1_3, d1_4, d1_5 = 1j * w3 * e3, 1j * w4 * e4, 1j * w5 * e5
        d2_3 = (1j * acc3 - w3 * w3) * e3
        d2_4 = (1j * acc4 - w4 * w4) * e4
        d2_5 = (1j * acc5 - w5 * w5) * e5
        o3 = geo.O3
        o4 = o3 + geo.s3 * e3
        o5 = o4 + geo.s4 * e4
        edge = o5 + geo.s5 * e5

        # Sums in the platform basis about P_s (written out as locals: this is the live
        # path's inner loop): force f*, moment m*, static force s*, static moment t*,
        # generalized forces q2..q5.  A force (v_d, v_e, v_z) at the in-plane point
        # (rho, 0, h) has the moment (-h v_e, h v_d - rho v_z, rho v_e) about P_s; the
        # point loads that are static and dynamic alike go through _with_point_force.
        fd = fe = fz = md = me = mz = 0.0
        sd = se = sz = td = te = tz = 0.0
        q2 = q3 = q4 = q5 = 0.0

        # --- members in the manipulator plane (boom, stick, bucket)
        members = (
            (p.boom, o3 + self.boom_com * e3, self.boom_com * d1_3, self.boom_com * d2_3,
             e3, w3, acc3, 3),
            (p.stick, o4 + self.stick_com * e4,
             geo.s3 * d1_3 + self.stick_com * d1_4, geo.s3 * d2_3 + self.stick_com * d2_4,
             e4, w4, acc4, 4),
            (p.bucket, o5 + self.bucket_com * e5,
             geo.s3 * d1_3 + geo.s4 * d1_4 + self.bucket_com * d1_5,
             geo.s3 * d2_3 + geo.s4 * d2_4 + self.bucket_com * d2_5,
             e5, w5, acc5, 5),
        )
        for member, position, velocity, acceleration, direction, w_phi, a_phi, index in members:
            rho, height = xp.real(position), xp.imag(position)
            mass = member.mass
            u_d = xp.real(acceleration) - rho * w2sq
            u_e = 2.0 * xp.real(velocity) * w2 + rho * a2
            u_z = xp.imag(acceleration)
            f_d, f_e, f_z = mass * (g_d - u_d), mass * (g_e - u_e), mass * (g_z - u_z)
            s_d, s_e, s_z = mass * g_d, mass * g_e, mass * g_z
            # Euler: M = -(J eps + w x J w) in principal axes (u, w, n) of the member.
            cos_phi, sin_phi = xp.real(direction), xp.imag(direction)
            j_u, j_w, j_n = member.inertia
            om_u, om_w = w2 * sin_phi, w2 * cos_phi
            eps_u = a2 * sin_phi + w_phi * w2 * cos_phi
            eps_w = a2 * cos_phi - w_phi * w2 * sin_phi
            m_u = -(j_u * eps_u + (j_n - j_w) * om_w * w_phi)
            m_w = -(j_w * eps_w + (j_u - j_n) * w_phi * om_u)
            m_n = -(j_n * a_phi + (j_w - j_u) * om_u * om_w)
            m_z = m_u * sin_phi + m_w * cos_phi
            m_e = -m_n
            fd, fe, fz = fd + f_d, fe + f_e, fz + f_z
            md = md - height * f_e + (m_u * cos_phi - m_w * sin_phi)
            me = me + height * f_d - rho * f_z + m_e
            mz = mz + rho * f_e + m_z
            sd, se, sz = sd + s_d, se + s_e, sz + s_z
            td, te, tz = td - height * s_e, te + height * s_d - rho * s_z, tz + rho * s_e
            # Generalized forces: swing about z through P_s, joints j <= index about n.
            q2 = q2 + rho * f_e + m_z
            f_plane = f_d + 1j * f_z
            q3 = q3 + xp.imag(xp.conj(position - o3) * f_plane) - m_e
            if index >= 4:
                q4 = q4 + xp.imag(xp.conj(position - o4) * f_plane) - m_e
            if index == 5:
                q5 = q5 + xp.imag(xp.conj(position - o5) * f_plane) - m_e

        # --- platform and swing motor: rigid with the platform, off the plane
        for mass, (rho, lateral, height), inertia_z in (
                (p.platform_mass, p.platform_com, p.platform_inertia[2]),
                (p.motor_mass, p.motor_position, 0.0)):
            u_d = -rho * w2sq - lateral * a2
            u_e = rho * a2 - lateral * w2sq
            f_d, f_e, f_z = mass * (g_d - u_d), mass * (g_e - u_e), mass * g_z
            s_d, s_e, s_z = mass * g_d, mass * g_e, mass * g_z
            m_z = -inertia_z * a2
            fd, fe, fz = fd + f_d, fe + f_e, fz + f_z
            md = md + lateral * f_z - height * f_e
            me = me + height * f_d - rho * f_z
            mz = mz + rho * f_e - lateral * f_d + m_z
            sd, se, sz = sd + s_d, se + s_e, sz + s_z
            td = td + lateral * s_z - height * s_e
            te = te + height * s_d - rho * s_z
            tz = tz + rho * s_e - lateral * s_d
            q2 = q2 + rho * f_e - lateral * f_d + m_z

        # --- cylinders: gravity only (paper eq. 4-5), at com_fraction along base -> rod
        c3, c4, c5 = self.c3, self.c4, self.c5
        if linkage is None:
            linkage = geo.linkage_velocity(theta5, xp)
        k_local, dk_local = linkage
        rod3 = o3 + c3.rod_pin * e3
        base4, rod4 = o3 + c4.base_pin * e3, o4 + c4.rod_pin * e4
        base5, rod5 = o4 + c5.base_pin * e4, o4 + k_local * e4
        centres = []
        sums = (fd, fe, fz, md, me, mz, sd, se, sz, td, te, tz, q2)
        for cylinder, base, rod in ((c3, c3.base_pin, rod3), (c4, base4, rod4),
                                    (c5, base5, rod5)):
            mass = cylinder.total_mass
            position = base + cylinder.com_fraction * (rod - base)
            centres.append(position)
            sums = _with_point_force(sums, xp.real(position), xp.imag(position),
                                     mass * g_d, mass * g_e, mass * g_z)
        weight3 = c3.total_mass * g_plane
        weight4 = c4.total_mass * g_plane
        weight5 = c5.total_mass * g_plane
        centre4, centre5 = centres[1], centres[2]
        # Virtual work of a point weight at (1-f)*base + f*rod: each end moves with its
        # own member, so only the ends outboard of joint j count.
        q3 = (q3 + c3.com_fraction * xp.imag(xp.conj(rod3 - o3) * weight3)
              + xp.imag(xp.conj(centre4 - o3) * weight4)
              + xp.imag(xp.conj(centre5 - o3) * weight5))
        q4 = (q4 + c4.com_fraction * xp.imag(xp.conj(rod4 - o4) * weight4)
              + xp.imag(xp.conj(centre5 - o4) * weight5))
        q5 = q5 + c5.com_fraction * xp.real(xp.conj(dk_local * e4) * weight5)

        # --- the carried material: a point mass at payload_com (module docstring).
        # k*: its gravity + d'Alembert force per kg; j*: its generalized forces per kg.
        centre = o5 + self.payload_com * e5
        centre_velocity = geo.s3 * d1_3 + geo.s4 * d1_4 + self.payload_com * d1_5
        centre_accel = geo.s3 * d2_3 + geo.s4 * d2_4 + self.payload_com * d2_5
        rho_c, h_c = xp.real(centre), xp.imag(centre)
        k_d = g_d - (xp.real(centre_accel) - rho_c * w2sq)
        k_e = g_e - (2.0 * xp.real(centre_velocity) * w2 + rho_c * a2)
        k_z = g_z - xp.imag(centre_accel)
        k_plane = k_d + 1j * k_z
        j3 = xp.imag(xp.conj(centre - o3) * k_plane)
        j4 = xp.imag(xp.conj(centre - o4) * k_plane)
        j5 = xp.imag(xp.conj(centre - o5) * k_plane)
        rho_w, h_w = xp.real(edge), xp.imag(edge)
        if digging_force is not None:
            mass = 0.0 * rho_w if carried is None else carried
            sample, weight = mass, 1.0 + 0.0 * rho_w
        else:
            tau2, tau3, tau4, tau5 = torques
            z3 = xp.imag(xp.conj(centre - o3) * g_plane)
            z4 = xp.imag(xp.conj(centre - o4) * g_plane)
            z5 = xp.imag(xp.conj(centre - o5) * g_plane)
            weight = j3 * z3 + j4 * z4 + j5 * z5
            sample = -((tau3 + q3) * z3 + (tau4 + q4) * z4 + (tau5 + q5) * z5) / weight
            out_of_soil = h_w + p.swing_axis[2] > p.payload_clearance
            # In the soil the joint solve is ill-conditioned where the levers of c and
            # the edge line up: held to what a bucket can hold, [0, payload_capacity].
            if xp is SCALAR and out_of_soil:
                mass = sample                   # the live path skips the solve
            else:
                in_soil = _in_soil_mass((tau3 + q3, tau4 + q4, tau5 + q5), (j3, j4, j5),
                                        (edge - o3, edge - o4, edge - o5), xp)
                mass = xp.where(out_of_soil, sample,
                                xp.clip(in_soil, 0.0 * sample, p.payload_capacity + 0.0 * sample))
        f_d, f_e, f_z = mass * k_d, mass * k_e, mass * k_z
        sums = _with_point_force(sums, rho_c, h_c, f_d, f_e, f_z)
        q3, q4, q5 = q3 + mass * j3, q4 + mass * j4, q5 + mass * j5

        # --- the soil's force at the cutting edge
        if digging_force is not None:
            wx, wy, w_z = digging_force
            w_d = wx * cos_psi + wy * sin_psi
            w_e = -wx * sin_psi + wy * cos_psi
            residual = 0.0 * rho_w
        else:
            w_d, w_e, w_z, residual = self._estimate_w(
                torques, (sums[12], q3, q4, q5), (o3, o4, o5), edge, rho_w, xp)
        fd, fe, fz, md, me, mz, sd, se, sz, td, te, tz, q2 = _with_point_force(
            sums, rho_w, h_w, w_d, w_e, w_z)
        w_plane = w_d + 1j * w_z
        q3 = q3 + xp.imag(xp.conj(edge - o3) * w_plane)
        q4 = q4 + xp.imag(xp.conj(edge - o4) * w_plane)
        q5 = q5 + xp.imag(xp.conj(edge - o5) * w_plane)

        # --- into track_center, about O; add the undercarriage
        def to_track(v_d, v_e, v_z):
            return (v_d * cos_psi - v_e * sin_psi, v_d * sin_psi + v_e * cos_psi, v_z)

        axis_x, axis_y, axis_z = p.swing_axis
        mu = p.undercarriage_mass
        ux, uy, uz = p.undercarriage_com
        under = (mu * g_x, mu * g_y, mu * g_z)
        under_moment = _cross(ux, uy, uz, *under)

        def about_o(force_p, moment_p):
            fx, fy, fz = to_track(*force_p)
            mx, my, mz = to_track(*moment_p)
            tx, ty, tz = _cross(axis_x, axis_y, axis_z, fx, fy, fz)
            return ((fx + under[0], fy + under[1], fz + under[2]),
                    (mx + tx + under_moment[0], my + ty + under_moment[1],
                     mz + tz + under_moment[2]))

        force, moment = about_o((fd, fe, fz), (md, me, mz))
        static_force, static_moment = about_o((sd, se, sz), (td, te, tz))
        ex, ey, ez = to_track(rho_w, 0.0 * rho_w, h_w)
        cx, cy, cz = to_track(rho_c, 0.0 * rho_c, h_c)
        if xp is not SCALAR:
            # A component that is the same for every sample (e.g. a weight) is a scalar
            # so far: give every output the shape of the samples.
            def shaped(vector):
                return tuple(component + 0.0 * psi for component in vector)
        else:
            def shaped(vector):
                return vector
        return Loads(
            edge=shaped((axis_x + ex, axis_y + ey, axis_z + ez)), force=shaped(force),
            moment=shaped(moment), static_force=shaped(static_force),
            static_moment=shaped(static_moment),
            digging_force=shaped(to_track(w_d + f_d, w_e + f_e, w_z + f_z)),
            w_residual=residual, generalized=shaped((q2, q3, q4, q5)), psi=psi,
            payload_sample=sample, payload_weight=weight,
            payload_centre=shaped((axis_x + cx, axis_y + cy, axis_z + cz)))

    @staticmethod
    def _estimate_w(torques, generalized, joints, edge, rho_w, xp):
        """Least-squares W from tau_j + Q_j + (dr_w/dtheta_j).W = 0 (module docstring)."""
        tau2, tau3, tau4, tau5 = torques
        q2, q3, q4, q5 = generalized
        w_e = -(tau2 + q2) / rho_w
        # In-plane rows: (rho_w - rho_j) W_z - (h_w - h_j) W_d = -(tau_j + Q_j).
        rows = []
        for tau, q, joint in ((tau3, q3, joints[0]), (tau4, q4, joints[1]),
                              (tau5, q5, joints[2])):
            arm = edge - joint
            rows.append((-xp.imag(arm), xp.real(arm), -(tau + q)))
        n11 = n12 = n22 = r1 = r2 = 0.0
        for a, b, rhs in rows:
            n11 = n11 + a * a
            n12 = n12 + a * b
            n22 = n22 + b * b
            r1 = r1 + a * rhs
            r2 = r2 + b * rhs
        det = n11 * n22 - n12 * n12
        w_d = (n22 * r1 - n12 * r2) / det
        w_z = (n11 * r2 - n12 * r1) / det
        square = 0.0
        for a, b, rhs in rows:
            left = a * w_d + b * w_z - rhs
            square = square + left * left
        return w_d, w_e, w_z, xp.sqrt(square / 3.0)

    def actuator_torques(self, theta, rate, accel, digging_force, xp, carried=None):
        """Torques tau2..tau5 [N*m] the actuators must give for a motion, a known soil
        force W_soil at the edge and a carried mass (this model's inverse dynamics,
        tau_j = -(Q_j + dr_w/dtheta_j . W_soil), the carried body in Q_j; for tests that
        need actuator torques of a known load; the synthesizer has its own model)."""
        loads = self.evaluate(theta, rate, accel, xp, digging_force=digging_force,
                              carried=carried)
        return tuple(-q for q in loads.generalized), loads


def _in_soil_mass(rows, per_kg, arms, xp):
    """The carried mass in the soil: the three in-plane rows tau_j + Q_j + m k_j +
    (dr_w/dtheta_j) . W_soil = 0 (j = 3..5) solved for (W_d, W_z, m) at once (Cramer's
    rule); the material at c and the soil's force at the edge have different levers
    about the three joints (module docstring)."""
    (r3, r4, r5), (k3, k4, k5) = rows, per_kg
    (a3, b3), (a4, b4), (a5, b5) = ((-xp.imag(arm), xp.real(arm)) for arm in arms)
    det = (a3 * (b4 * k5 - k4 * b5) - b3 * (a4 * k5 - k4 * a5) + k3 * (a4 * b5 - b4 * a5))
    minor = (a3 * (b4 * r5 - r4 * b5) - b3 * (a4 * r5 - r4 * a5) + r3 * (a4 * b5 - b4 * a5))
    # c at the edge (the nominal file): no lever tells m from W_soil, det = 0; any m
    # gives the same loads, and m = 0 is the paper's.
    if xp is SCALAR:
        return 0.0 if det == 0.0 else -minor / det
    singular = det == 0.0
    return xp.where(singular, 0.0 * det, -minor / xp.where(singular, 1.0, det))


def _with_point_force(sums, rho, height, v_d, v_e, v_z):
    """``sums`` (force, moment, static force, static moment about P_s in the platform
    basis, then the swing's generalized force q2) with a force (v_d, v_e, v_z) added at
    the in-plane point (rho, 0, height): a load that is static and dynamic alike (a
    cylinder's weight, the carried mass's, the soil's); its moment is
    (-h v_e, h v_d - rho v_z, rho v_e)."""
    fd, fe, fz, md, me, mz, sd, se, sz, td, te, tz, q2 = sums
    m_d, m_e, m_z = -height * v_e, height * v_d - rho * v_z, rho * v_e
    return (fd + v_d, fe + v_e, fz + v_z, md + m_d, me + m_e, mz + m_z,
            sd + v_d, se + v_e, sz + v_z, td + m_d, te + m_e, tz + m_z, q2 + m_z)


def _cross(ax, ay, az, bx, by, bz):
    return (ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx)

