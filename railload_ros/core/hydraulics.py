# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Hydraulics: line pressures -> actuator forces -> joint torques, and back.

Cylinders (paper eq. 3, d_i1 / d_i2 piston / rod diameters):

    F_j = n_j * (p_head * A_head - p_rod * A_rod)      (n_3 = 2 boom cylinders)
    tau_j = F_j * dc_j/dtheta_j                         (virtual work: F*dc = tau*dtheta)

Swing motor (75 cm^3/rev, gear ratio i), with p_a > p_b turning the platform to
+theta2 (counter-clockwise seen from above).  The drive's losses come off the power
that flows through it: while the motor drives the platform (motoring, tau_2 theta2'
>= 0) with the efficiency eta_m (``swing.efficiency``), while the platform drives the
motor (braking, a pump then) with eta_b (``swing.braking_efficiency``):

    tau_2 = (p_a - p_b) * V / (2*pi) * i * eta_m        motoring (and at rest)
    tau_2 = (p_a - p_b) * V / (2*pi) * i / eta_b        braking

Stage 1 has no rates: it gives the motoring torque (:func:`swing_torque_per_pascal`),
and stage 2 multiplies it by :func:`swing_power_flow_factor`, 1 motoring and
1 / (eta_m eta_b) braking, blended over ``swing.friction_smoothing`` of swing rate
(tanh, as the friction's sign) so that a swing through rest is continuous.  The
paper's one factor both ways is eta_b = 1 / eta_m (the nominal file's).

Friction (fitted by ``railload calibrate``, docs/calibration.md; 0 in the nominal file).
Seal friction opposes the stroke speed v = dc/dt = (dc/dtheta) theta', so the pressures
push harder than the linkage is pushed; what the mechanism receives is

    tau_j,mech = tau_j - (dc_j/dtheta_j) * (F_c tanh(v / v_s) + F_v v)

and for the swing drive tau_2,mech = tau_2 - (T_c tanh(theta2' / w_s) + T_v theta2').
The tanh stands for the sign of v, smoothed over v_s (stick-slip is not modelled).
Transducer offsets make the pressures show a force F_0 (swing: a torque T_0) where
there is none; it is taken off the same way: tau_j,mech = tau_j - (dc_j/dtheta_j) F_0.
"""

from __future__ import annotations

import math

from railload_ros.core.params import Cylinder, MachineParams


def swing_torque_per_pascal(params: MachineParams) -> float:
    """Platform torque per pascal of swing-line pressure difference [N*m/Pa]."""
    return (params.motor_displacement / (2.0 * math.pi) * params.gear_ratio
            * params.swing_efficiency)


def swing_braking_share(params: MachineParams, torque, rate, xp):
    """0 while the swing drive motors, 1 while it brakes, between over
    ``swing.friction_smoothing`` of swing rate (module docstring)."""
    flow = xp.tanh(rate / params.swing_friction_smoothing) * xp.where(torque >= 0.0, 1.0, -1.0)
    return xp.maximum(-flow, 0.0 * flow)


def swing_power_flow_factor(params: MachineParams, torque, rate, xp):
    """Factor on the motoring torque tau_2 at the swing ``rate`` (module docstring)."""
    return 1.0 + swing_braking_share(params, torque, rate, xp) * (
        1.0 / (params.swing_efficiency * params.swing_braking_efficiency) - 1.0)


def cylinder_force(cylinder: Cylinder, head_pressure, rod_pressure):
    """Force of all cylinders of one drive, + pushing the pins apart [N]."""
    return cylinder.count * (head_pressure * cylinder.head_area
                             - rod_pressure * cylinder.rod_area)


def pressures_for_force(cylinder: Cylinder, force, back_pressure, xp):
    """The head and rod pressures that make ``force`` with ``back_pressure`` on the
    unloaded side (the synthesizer's hydraulics: the loaded side is solved).

    Returns:
        (head_pressure, rod_pressure) [Pa].
    """
    per_cylinder = force / cylinder.count
    pushing = per_cylinder >= 0.0
    head_if_push = (per_cylinder + back_pressure * cylinder.rod_area) / cylinder.head_area
    rod_if_pull = (back_pressure * cylinder.head_area - per_cylinder) / cylinder.rod_area
    head = xp.where(pushing, head_if_push, back_pressure)
    rod = xp.where(pushing, back_pressure, rod_if_pull)
    return head, rod


def swing_pressures_for_torque(params: MachineParams, torque, back_pressure, xp):
    """Swing-motor line pressures (p_a, p_b) that give ``torque`` [Pa]."""
    difference = torque / swing_torque_per_pascal(params)
    positive = difference >= 0.0
    line_a = xp.where(positive, back_pressure + difference, back_pressure)
    line_b = xp.where(positive, back_pressure, back_pressure - difference)
    return line_a, line_b


def friction(coulomb: float, viscous: float, smoothing: float, speed, xp):
    """Friction force (or torque) of a drive at ``speed``: F_c tanh(v / v_s) + F_v v."""
    return coulomb * xp.tanh(speed / smoothing) + viscous * speed


def cylinder_levers(geometry, theta, linkage, xp):
    """dc_j/dtheta_j [m/rad] of the boom, stick and bucket cylinders at the angles
    ``theta`` (theta2..theta5), with the bucket four-bar's (K, dK/dtheta5)."""
    _, theta3, theta4, _ = theta
    boom, stick = geometry.boom, geometry.stick
    k_point, d_k = linkage
    arm = k_point - geometry.A5
    return (boom.lever(theta3, boom.length(theta3, xp), xp),
            stick.lever(theta4, stick.length(theta4, xp), xp),
            xp.real(xp.conj(arm) * d_k) / xp.abs(arm))


def friction_torques(params: MachineParams, geometry, theta, rate, linkage, xp):
    """Friction and offset torques (tau2..tau5) [N*m] to take off the measured ones
    (module docstring)."""
    swing = friction(params.swing_friction_coulomb, params.swing_friction_viscous,
                     params.swing_friction_smoothing, rate[0], xp)
    torques = [swing + params.swing_torque_offset]
    for cylinder, lever, joint_rate in zip(params.cylinders,
                                           cylinder_levers(geometry, theta, linkage, xp),
                                           rate[1:]):
        force = friction(cylinder.friction_coulomb, cylinder.friction_viscous,
                         params.friction_smoothing, lever * joint_rate, xp) + cylinder.force_offset
        torques.append(lever * force)
    return tuple(torques)
