# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Undercarriage and platform from rest poses on a four-wheel weighbridge.

At rest the load on the track is the machine's weight.  The four wheel loads Q_A..Q_D
(wheel k at (x_k, y_k) = (xi_k L/2, eta_k H/2), core.wheel_split) give, whatever the
split between them, the total vertical force and the two tilting moments

    F_z = -sum Q_k,    M_x = -sum y_k Q_k,    M_y = sum x_k Q_k

and these are linear in the base's masses and first moments:

    F = (m_u + m_p) g + F_arm,    M = (S_u + S_p(psi)) x g + M_arm

with S_u = m_u c_u (fixed in track_center) and S_p = m_p P_s + R(psi) m_p c_p (the
platform turns with the swing angle, so poses at several swing angles tell the two
apart).  F_arm, M_arm are the rest of the machine (arm, cylinders, swing motor, a
test load at its fitted centre) by the core's static load with the torque-fitted parameters.
On level track the heights of the centres of mass do not show (kept at the file's
values); m_u and m_p show only as their sum unless P_s is off the origin, so the
split comes from the prior.  The total weight alone (``total_mass``) is one row F_z.
Rows are weighted by the weighbridge's accuracy :data:`WHEEL_ACCURACY`.

The fourth combination of the wheel loads, the warp w = sum s_k Q_k / sum Q_k (s_k =
xi_k eta_k: +1 on B and C, -1 on A and D), is what the three sums leave: how the
machine's own support divides the load (core.wheel_split).  Its elastic part is linear
in the centre of pressure, w = w_0 + w_xi xi + w_eta eta, with (w_0, w_xi, w_eta) fixed
by the wheel stiffness ratios and the chassis' twist (or w = -+eta for an oscillating
axle).  :func:`fit_support` fits those parameters to the warp of every rest pose, the
least-norm split (equal springs, a rigid chassis, the file's axle) as the prior:
log-stiffnesses +- :data:`STIFFNESS_SCATTER`, the twist compliance as a share of the
wheels' own roll compliance 0 +- :data:`TWIST_SCATTER`.  Three numbers of the warp
show, four parameters make them: one combination of the ratios and the twist stays
at its prior whatever the poses, and the stiffnesses' common scale never shows (it
does not divide the load).  The axle's choice is the one of least cost, the file's
unless another is better by :data:`AXLE_EVIDENCE` (chi-square).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.optimize

from railload_ros.calibration.fit import COM_SCATTER, EXCITED_RATIO, FitResult, MASS_SCATTER
from railload_ros.calibration.recordings import CalibrationError
from railload_ros.core.dynamics import Dynamics
from railload_ros.core.params import G, MachineParams, OSCILLATING_AXLES
from railload_ros.core.wheel_split import warp_coefficients, WHEEL_SIGNS
from railload_ros.core.math_namespace import NUMPY

#: Accuracy of one wheel's reading on the weighbridge, as a share of a quarter of the
#: machine's weight (0.5 %: a class-III road weighbridge over the machine's range).
WHEEL_ACCURACY = 0.005
#: Prior scatter of each wheel contact's log-stiffness (+-20 %: spring preload, wheel
#: wear, the sleeper and ballast under each corner).
STIFFNESS_SCATTER = 0.2
#: Prior scatter of the chassis' twist compliance as a multiple of the wheels' own roll
#: compliance 1 / (k_mean (H/2)^2): a frame up to as soft as the axle on its springs.
TWIST_SCATTER = 1.0
#: Chi-square by which another axle choice must beat the file's to be taken.
AXLE_EVIDENCE = 9.0
SUPPORT_NAMES = ("support.wheel_stiffness[a]", "support.wheel_stiffness[b]",
                 "support.wheel_stiffness[c]", "support.wheel_stiffness[d]",
                 "support.chassis_compliance")
SUPPORT_UNITS = ("N/m", "N/m", "N/m", "N/m", "rad/(N*m)")
NAMES = ("undercarriage.mass", "undercarriage.s_x", "undercarriage.s_y", "platform.mass",
         "platform.s_rho", "platform.s_lateral")
UNITS = ("kg", "kg*m", "kg*m", "kg", "kg*m", "kg*m")


@dataclass
class RestPose:
    """One weighbridge reading: joint angles theta2..theta5 [rad], four wheel loads
    Q_A..Q_D [N] (NaN: only their sum is known), a test load in the bucket [kg]."""

    theta: tuple[float, float, float, float]
    wheels: tuple[float, float, float, float]
    load: float = 0.0
    total_only: bool = False


def read_weighbridge(path: str | Path, lookup=None) -> list[RestPose]:
    """Read a weighbridge CSV (docs/calibration.md): a header, then one row per pose.

    Columns: ``stamp`` [s] (looked up in the recordings by ``lookup(stamp)`` -> theta)
    or ``swing, boom, stick, bucket`` [rad]; ``q_a, q_b, q_c, q_d`` [N]; optionally
    ``load`` [kg].

    Raises:
        CalibrationError: a missing column, a bad number or an unknown stamp.
    """
    path = Path(path)
    try:
        with path.open(newline="") as handle:
            rows = list(csv.DictReader(row for row in handle if not row.startswith("#")))
    except OSError as error:
        raise CalibrationError(f"weighbridge file '{path}': {error.strerror}") from None
    poses = []
    for number, row in enumerate(rows, start=2):
        try:
            wheels = tuple(float(row[f"q_{k}"]) for k in "abcd")
            if "stamp" in row and row["stamp"] not in (None, ""):
                if lookup is None:
                    raise CalibrationError(f"{path}:{number}: a stamp needs the recordings")
                theta = lookup(float(row["stamp"]))
            else:
                theta = tuple(float(row[k]) for k in ("swing", "boom", "stick", "bucket"))
            load = float(row.get("load") or 0.0)
        except KeyError as error:
            raise CalibrationError(f"{path}: column {error} missing") from None
        except (TypeError, ValueError) as error:
            raise CalibrationError(f"{path}:{number}: {error}") from None
        if not all(math.isfinite(v) for v in (*wheels, *theta, load)):
            raise CalibrationError(f"{path}:{number}: not finite")
        poses.append(RestPose(theta, wheels, load))
    if not poses:
        raise CalibrationError(f"weighbridge file '{path}' has no rows")
    return poses


def _base_vector(params: MachineParams) -> np.ndarray:
    m_u, (x_u, y_u, _) = params.undercarriage_mass, params.undercarriage_com
    m_p, (rho, lateral, _) = params.platform_mass, params.platform_com
    return np.array([m_u, m_u * x_u, m_u * y_u, m_p, m_p * rho, m_p * lateral])


def fit_base(params: MachineParams, poses: list[RestPose]) -> FitResult:
    """Fit undercarriage and platform mass and first moments (module docstring)."""
    _, gy, gz = params.gravity
    nominal = _base_vector(params)
    m_u, m_p = nominal[0], nominal[3]
    sigma_p = np.array([MASS_SCATTER * m_u, m_u * COM_SCATTER, m_u * COM_SCATTER,
                        MASS_SCATTER * m_p, m_p * COM_SCATTER, m_p * COM_SCATTER])
    sigma_q = WHEEL_ACCURACY * params.nominal_wheel_load
    ax, ay, az = params.swing_axis
    z_u = params.undercarriage_com[2]
    h_p = params.platform_com[2]
    dynamics = Dynamics(params)
    rows, right, weights = [], [], []
    for pose in poses:
        theta = tuple(np.array([v]) for v in pose.theta)
        zero = tuple(np.zeros(1) for _ in range(4))
        none = tuple(np.zeros(1) for _ in range(3))
        loads = dynamics.evaluate(theta, zero, zero, NUMPY, digging_force=none,
                                  carried=np.array([pose.load]))
        fz = float(loads.static_force[2][0])
        mx, my = float(loads.static_moment[0][0]), float(loads.static_moment[1][0])
        # Take the base's own part (file values) off: what is left is the rest.
        psi = params.zero_yaw + pose.theta[0]
        c, s = math.cos(psi), math.sin(psi)
        row_f = np.array([gz, 0, 0, gz, 0, 0])
        # M_x = S_y gz - S_z gy,  M_y = -S_x gz (S of undercarriage and platform).
        row_mx = np.array([-z_u * gy, 0, gz, ay * gz - (az + h_p) * gy, s * gz, c * gz])
        row_my = np.array([0, -gz, 0, -ax * gz, -c * gz, s * gz])
        arm = np.array([fz, mx, my]) - np.array([row_f, row_mx, row_my]) @ nominal
        q = np.array(pose.wheels)
        if pose.total_only:
            rows.append(row_f)
            right.append(-q.sum() - arm[0])
            weights.append(2.0 * sigma_q)
            continue
        x = np.array([sx for sx, _ in WHEEL_SIGNS]) * params.wheelbase / 2.0
        y = np.array([sy for _, sy in WHEEL_SIGNS]) * params.gauge / 2.0
        measured = np.array([-q.sum(), -(y * q).sum(), (x * q).sum()])
        rows += [row_f, row_mx, row_my]
        right += list(measured - arm)
        weights += [2.0 * sigma_q, sigma_q * params.gauge, sigma_q * params.wheelbase]
    a = np.array(rows) / np.array(weights)[:, None] * sigma_p[None, :]
    b = (np.array(right) - np.array(rows) @ nominal) / np.array(weights)
    stacked = np.vstack([a, np.eye(len(nominal))])
    solution = np.linalg.lstsq(stacked, np.concatenate([b, np.zeros(len(nominal))]),
                               rcond=None)[0]
    fitted = nominal + sigma_p * solution
    covariance = np.linalg.inv(stacked.T @ stacked)
    std_error = sigma_p * np.sqrt(np.diag(covariance))
    excited = std_error < EXCITED_RATIO * sigma_p
    before = np.array(right) - np.array(rows) @ nominal
    after = np.array(right) - np.array(rows) @ fitted
    singular = np.linalg.svd(stacked, compute_uv=False)
    warnings = [f"{name}: not identified by the weighbridge (only the sum of the two masses "
                "shows, and heights never on level track): kept near its prior; what would: "
                "rest poses at several swing angles, four wheel loads each"
                for name, ok in zip(NAMES, excited) if not ok]
    return FitResult(
        names=list(NAMES), units=list(UNITS), nominal=nominal, fitted=fitted,
        std_error=std_error, prior_sigma=sigma_p, excited=excited,
        residual_before=np.array([np.sqrt(np.mean(before ** 2))]),
        residual_after=np.array([np.sqrt(np.mean(after ** 2))]),
        condition_data=float("nan"), rank_data=int(np.linalg.matrix_rank(a)),
        condition=float(singular[0] / singular[-1]), samples=len(poses), warnings=warnings)


def total_weight_pose(mass: float) -> RestPose:
    """The machine's total mass [kg] alone as a rest 'pose' (one row F_z, any pose)."""
    quarter = mass * G / 4.0
    return RestPose((0.0, 0.0, -1.5, -1.0), (quarter,) * 4, 0.0, total_only=True)


@dataclass
class SupportFit:
    """The support fitted to the rest poses' warp (module docstring).

    Attributes:
        result: the stiffnesses and the chassis compliance, as a fit table.
        axle: the chosen ``support.oscillating_axle``.
        axle_cost: the cost (chi-square, data and prior) of each axle choice.
        warp: (w_0, w_xi, w_eta) of the fitted support and their standard errors.
        warp_rms: RMS of the poses' warp residual before (least-norm) and after.
        warp_excited: whether each of (w_0, w_xi, w_eta) was identified (its standard
            error below ``EXCITED_RATIO`` of what the prior alone allows).
    """

    result: FitResult
    axle: str
    axle_cost: dict[str, float]
    warp: tuple[tuple[float, float, float], tuple[float, float, float]]
    warp_rms: tuple[float, float]
    warp_excited: tuple[bool, bool, bool]

    def values(self) -> dict[str, object]:
        """The parameter file's values."""
        fitted = self.result.fitted
        return {"support.wheel_stiffness": [float(v) for v in fitted[:4]],
                "support.chassis_compliance": float(fitted[4]),
                "support.oscillating_axle": self.axle}


def pose_warp(poses: list[RestPose]) -> np.ndarray:
    """(P, 4) of the poses with four wheel readings: Q, xi, eta and the warp w."""
    rows = []
    signs = np.array(WHEEL_SIGNS)
    for pose in poses:
        if pose.total_only:
            continue
        q = np.array(pose.wheels)
        total = q.sum()
        rows.append([total, (signs[:, 0] * q).sum() / total, (signs[:, 1] * q).sum() / total,
                     (signs[:, 0] * signs[:, 1] * q).sum() / total])
    return np.array(rows).reshape(-1, 4)


def _model_warp(coefficients, xi, eta):
    """The support's warp at each pose, clipped to where every wheel presses."""
    w_0, w_xi, w_eta, fixed = coefficients
    elastic = w_0 + w_xi * xi + w_eta * eta
    if fixed:
        return elastic
    normal = [1.0 + sx * xi + sy * eta for sx, sy in WHEEL_SIGNS]
    return np.clip(elastic, np.maximum(-normal[1], -normal[2]),
                   np.minimum(normal[0], normal[3]))


def fit_support(params: MachineParams, poses: list[RestPose]) -> SupportFit:
    """Fit the support's stiffness ratios, twist and axle to the poses' warp.

    Raises:
        CalibrationError: fewer than three poses with four wheel readings.
    """
    data = pose_warp(poses)
    if len(data) < 3:
        raise CalibrationError(f"the support needs at least three rest poses with four wheel "
                               f"loads; the weighbridge gave {len(data)}")
    total, xi, eta, warp = data.T
    sigma_w = 2.0 * WHEEL_ACCURACY * params.nominal_wheel_load / total
    half = 0.5 * params.gauge
    stiffness0 = np.array(params.wheel_stiffness)
    roll_compliance = 1.0 / (stiffness0.mean() * half ** 2)
    twist0 = params.chassis_compliance / roll_compliance
    prior = np.concatenate([np.log(stiffness0), [twist0]])
    sigma_p = np.array([STIFFNESS_SCATTER] * 4 + [TWIST_SCATTER])

    def support(x):
        return tuple(np.exp(x[:4])), float(x[4]) * roll_compliance

    def residual(x, axle):
        stiffness, compliance = support(x)
        model = _model_warp(warp_coefficients(stiffness, compliance, axle, params.gauge),
                            xi, eta)
        return np.concatenate([(warp - model) / sigma_w, (x - prior) / sigma_p])

    solutions, costs = {}, {}
    for axle in OSCILLATING_AXLES:
        if axle == "none":
            found = scipy.optimize.least_squares(
                residual, np.maximum(prior, [-np.inf] * 4 + [0.0]), args=(axle,),
                bounds=([-np.inf] * 4 + [0.0], [np.inf] * 5), x_scale=sigma_p)
            x = found.x
        else:
            x = prior.copy()     # the warp is fixed: the springs do not divide the load
        solutions[axle] = x
        costs[axle] = float(np.sum(residual(x, axle) ** 2))
    axle = params.oscillating_axle
    best = min(costs, key=costs.get)
    if costs[best] < costs[axle] - AXLE_EVIDENCE:
        axle = best
    x = solutions[axle]
    jacobian = _jacobian(lambda v: residual(v, axle), x, sigma_p)
    covariance = np.linalg.pinv(jacobian.T @ jacobian)
    std_x = np.sqrt(np.diag(covariance))
    stiffness, compliance = support(x)
    compliance = compliance if x[4] > 1e-9 else 0.0      # at the bound: rigid
    fitted = np.array([*stiffness, compliance])
    nominal = np.array([*stiffness0, params.chassis_compliance])
    scale = np.array([*stiffness, roll_compliance])
    std_error = std_x * scale          # d k = k d(log k); d C = roll_compliance d twist
    prior_sigma = sigma_p * np.array([*stiffness0, roll_compliance])
    excited = std_x < EXCITED_RATIO * sigma_p
    coefficients = warp_coefficients(stiffness, compliance, axle, params.gauge)
    before = warp - _model_warp(warp_coefficients(tuple(stiffness0), params.chassis_compliance,
                                                  params.oscillating_axle, params.gauge),
                                xi, eta)
    after = warp - _model_warp(coefficients, xi, eta)
    warp_std = _warp_std(x, covariance, support, params.gauge, axle)
    warp_prior = _warp_std(x, np.diag(sigma_p ** 2), support, params.gauge, axle)
    warp_excited = tuple(bool(axle == "none" and std < EXCITED_RATIO * width)
                         for std, width in zip(warp_std, warp_prior))
    warnings = []
    if axle != "none":
        warnings.append(f"support: the {axle} axle oscillates (chi-square "
                        + ", ".join(f"{k} {v:.1f}" for k, v in costs.items())
                        + "): its two wheels share equally, the springs and the chassis' "
                        "twist do not divide the load and are not identified")
    else:
        shown = [name for name, ok in zip(("w_0", "w_xi", "w_eta"), warp_excited) if ok]
        hidden = [name for name, ok in zip(("w_0", "w_xi", "w_eta"), warp_excited) if not ok]
        if hidden:
            warnings.append(f"support warp {', '.join(hidden)}: not identified by the "
                            "weighbridge (the rest poses' centres of pressure span too "
                            "little): kept near the prior; what would: rest poses with the "
                            "load over each corner in turn")
        if not excited.all():
            names = ", ".join(n for n, ok in zip(SUPPORT_NAMES, excited) if not ok)
            warnings.append(f"{names}: not identified one by one (the warp"
                            f"{' ' + ', '.join(shown) if shown else ''} shows at most three "
                            "combinations of the four stiffness ratios and the chassis' "
                            "twist, never their common scale, which does not divide the "
                            "load): the rest follows the prior; what would: a jack lifting "
                            "one wheel at a time (its load against the heave)")
        if costs[best] < costs[axle] - AXLE_EVIDENCE:
            warnings.append(f"support: the {best} axle would fit better (chi-square "
                            f"{costs[best]:.1f} against {costs[axle]:.1f}); kept locked")
    warnings.append("support: lift-off itself is not seen at rest on the weighbridge; "
                    "after a wheel lifts, the three-point split is statics alone")
    singular = np.linalg.svd(jacobian, compute_uv=False)
    result = FitResult(
        names=list(SUPPORT_NAMES), units=list(SUPPORT_UNITS), nominal=nominal,
        fitted=fitted, std_error=std_error, prior_sigma=prior_sigma, excited=excited,
        residual_before=np.array([np.sqrt(np.mean(before ** 2))]),
        residual_after=np.array([np.sqrt(np.mean(after ** 2))]),
        condition_data=float("nan"), rank_data=int(np.linalg.matrix_rank(
            jacobian[:len(data)], tol=1e-6 * max(singular[0], 1e-300))),
        condition=float(singular[0] / singular[-1]), samples=len(data), warnings=warnings)
    return SupportFit(result, axle, costs, (tuple(coefficients[:3]), warp_std),
                      (float(result.residual_before[0]), float(result.residual_after[0])),
                      warp_excited)


def _jacobian(function, x, step_scale):
    """Forward differences of ``function`` at ``x`` (steps 1e-6 of the prior scatter)."""
    base = function(x)
    columns = []
    for i in range(len(x)):
        step = np.zeros_like(x)
        step[i] = 1e-6 * step_scale[i]
        columns.append((function(x + step) - base) / step[i])
    return np.stack(columns, axis=1)


def _warp_std(x, covariance, support, gauge, axle):
    """Standard errors of (w_0, w_xi, w_eta) from the parameters' covariance."""
    def coefficients(v):
        stiffness, compliance = support(v)
        return np.array(warp_coefficients(stiffness, compliance, axle, gauge)[:3])
    jacobian = _jacobian(coefficients, x, np.ones_like(x))
    return tuple(float(v) for v in np.sqrt(np.diag(jacobian @ covariance @ jacobian.T)))
