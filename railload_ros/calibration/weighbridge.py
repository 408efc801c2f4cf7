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
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from railload_ros.calibration.fit import COM_SCATTER, EXCITED_RATIO, FitResult, MASS_SCATTER
from railload_ros.calibration.recordings import CalibrationError
from railload_ros.core.dynamics import Dynamics
from railload_ros.core.params import G, MachineParams
from railload_ros.core.wheel_split import WHEEL_SIGNS
from railload_ros.core.math_namespace import NUMPY

#: Accuracy of one wheel's reading on the weighbridge, as a share of a quarter of the
#: machine's weight (0.5 %: a class-III road weighbridge over the machine's range).
WHEEL_ACCURACY = 0.005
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
