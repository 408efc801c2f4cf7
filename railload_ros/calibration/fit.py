# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The fit: linear least squares on the regressor with a prior toward the nominal file.

With the regressor Y (:mod:`.regressor`), the measured torques tau and the known part
tau_0, the parameters p minimise (Bayesian least squares, a Tikhonov term per
parameter scaled by its stated prior uncertainty sigma_p)

    sum_rows ((tau - tau_0 - Y p) / sigma_tau,j)^2 + sum_i ((p_i - p_nominal,i) / sigma_p,i)^2

solved in the scaled unknowns x = (p - p_nominal) / sigma_p (normal equations of the
stacked system, Cholesky).
sigma_tau,j, the torque scatter of drive j, is the RMS residual of a first fit (two
passes).  The posterior covariance (A^T A)^-1 of the stacked system gives each
parameter's standard error; a parameter whose standard error is not below
:data:`EXCITED_RATIO` of its prior uncertainty was not excited by the recordings
and stays (near) its prior, which the table says.  Noise in the differentiated joint
states is not excitation: a column that is no larger than :data:`NOISE_RATIO` times
its change between the filter and one twice as wide (the regressor's noise, mostly)
is left out of the data, so its parameter is its prior exactly (otherwise the noise
would also bias it toward zero).

Prior uncertainties (:func:`prior_sigma`, typical as-built scatter of a machine
against its data sheet): masses 20 %, centres of mass 0.15 m, inertias 30 % (about
the joint), cylinder masses 20 %; friction 0 +- 3 % of the drive's largest force
(Coulomb) and that per 0.1 m/s (0.3 rad/s for the swing) (viscous); force offsets
0 +- 0.5 MPa on the piston area (swing: on the motor); the test load's centre
:data:`PAYLOAD_COM_SCATTER` about the file's ``bucket.payload_com`` (the paper's
cutting edge is ~0.7 m from a heap's centre: a weak prior).  The test load's inertia
terms depend on its centre (:func:`~.regressor.point_mass_torques`): the fit is
repeated once with them at the centre the first fit found.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from railload_ros.calibration.recordings import Samples
from railload_ros.calibration.regressor import (columns, PAYLOAD_COLUMNS, point_mass_torques,
                                                regressor, standard_parameters,
                                                SWING_GAIN_COLUMNS)
from railload_ros.core.hydraulics import swing_braking_share, swing_torque_per_pascal
from railload_ros.core.kinematics import Geometry
from railload_ros.core.params import MachineParams
from railload_ros.core.math_namespace import NUMPY

#: A parameter counts as excited when its standard error is below this share of its
#: prior uncertainty (the recordings told more than the prior).
EXCITED_RATIO = 0.5
MASS_SCATTER = 0.20
COM_SCATTER = 0.15         # [m]
INERTIA_SCATTER = 0.30
FRICTION_SCATTER = 0.03    # of the drive's largest force or torque
VISCOUS_SPEED = 0.1        # [m/s]
SWING_VISCOUS_RATE = 0.3   # [rad/s]
OFFSET_SCATTER = 0.5e6     # [Pa] of transducer offset on the piston side
PAYLOAD_COM_SCATTER = 0.5  # [m]
MOTORING_GAIN_SCATTER = 0.05
BRAKING_GAIN_SCATTER = 0.3
#: A fitted mass below this share of its nominal value is held at the nominal value.
MIN_MASS_SHARE = 0.25

#: A column whose RMS is below this multiple of its noise RMS is not excited.
NOISE_RATIO = 3.0

#: What motion excites each kind of parameter (for the warnings).
HINTS = {
    "m": "no joint torque sees a member's own mass at its joint: weigh the machine "
         "(weighbridge) or lift known loads; a mass error there barely moves the loads",
    "s_u": "hold and sweep the joint through its range slowly (gravity torque vs angle)",
    "s_w": "sweep the joint slowly through a wide range of angles",
    "I_uu": "swing with the member steep (its long axis near vertical), both ways",
    "I_ww": "swing briskly with the arm stretched out, both ways",
    "I_nn": "sweep the joint briskly (start and stop hard), at two speeds",
    "I_uw": "swing while sweeping the joint",
    "I_zz_axis": "swing with hard starts and stops, both ways",
    "mass_total": "sweep the joint slowly through its range (the cylinder's weight)",
    "friction_coulomb": "move the drive both ways at a slow, steady speed",
    "friction_viscous": "move the drive both ways at two different speeds",
    "force_offset": "hold the joint at rest at several angles (the offset does not turn "
                    "with the gravity torque)",
    "torque_offset": "hold the platform at rest at several swing angles",
    "payload_u": "record the routine with a known test load, held at several curl angles",
    "payload_w": "record the routine with a known test load, held at several curl angles",
    "motoring_gain": "swing with hard starts, both ways",
    "braking_gain": "swing with hard stops, both ways",
}


@dataclass
class FitResult:
    """The fitted parameters with their uncertainty and what was excited."""

    names: list[str]
    units: list[str]
    nominal: np.ndarray
    fitted: np.ndarray
    std_error: np.ndarray
    prior_sigma: np.ndarray
    excited: np.ndarray            # (P,) bool
    residual_before: np.ndarray    # (4,) RMS torque residual per drive [N*m]
    residual_after: np.ndarray
    condition_data: float          # of the scaled regressor alone (inf: rank deficient)
    rank_data: int
    condition: float               # with the prior
    samples: int
    warnings: list[str]

    def value(self, name: str) -> float:
        """The fitted value of a parameter."""
        return float(self.fitted[self.names.index(name)])


def prior_sigma(params: MachineParams) -> np.ndarray:
    """Stated prior uncertainty of each parameter (module docstring), column order."""
    nominal = standard_parameters(params)
    sigma = []
    index = 0
    for member in (params.boom, params.stick, params.bucket):
        m = member.mass
        mass, s_u, s_w, i_uu, i_ww, i_nn, i_uw = nominal[index:index + 7]
        first = [np.hypot(MASS_SCATTER * s, m * COM_SCATTER) for s in (s_u, s_w)]
        inertias = [INERTIA_SCATTER * value for value in (i_uu, i_ww, i_nn)]
        sigma += [MASS_SCATTER * mass, *first, *inertias,
                  INERTIA_SCATTER * np.sqrt(i_uu * i_ww)]
        index += 7
    sigma.append(INERTIA_SCATTER * nominal[index])
    sigma += [MASS_SCATTER * c.total_mass for c in params.cylinders]
    swing = FRICTION_SCATTER * swing_torque_per_pascal(params) * params.max_pressure
    offset = OFFSET_SCATTER * swing_torque_per_pascal(params)
    sigma += [swing, swing / SWING_VISCOUS_RATE, offset]
    for c in params.cylinders:
        force = FRICTION_SCATTER * c.count * c.head_area * params.max_pressure
        sigma += [force, force / VISCOUS_SPEED, OFFSET_SCATTER * c.count * c.head_area]
    sigma += [PAYLOAD_COM_SCATTER, PAYLOAD_COM_SCATTER]
    sigma += [MOTORING_GAIN_SCATTER, BRAKING_GAIN_SCATTER]
    return np.asarray(sigma)


def fit(params: MachineParams, samples: Samples, *, passes: int = 2) -> FitResult:
    """Fit the parameters to the samples (module docstring)."""
    geometry = Geometry(params)
    matrix, known = regressor(params, samples.theta, samples.rate, samples.accel,
                              geometry=geometry, test_load=samples.test_load)
    wide, _ = regressor(params, samples.theta, samples.rate_wide, samples.accel_wide,
                        geometry=geometry, test_load=samples.test_load)
    nominal = standard_parameters(params)
    sigma_p = prior_sigma(params)
    gain_rows = np.array([_index(name) for name in SWING_GAIN_COLUMNS])
    masses = np.array([c.group in ("member", "cylinder") and c.unit == "kg"
                       for c in columns()])
    fixed = np.zeros(len(masses), dtype=bool)
    fixed[gain_rows] = True             # fitted afterwards: _swing_gains
    result = _solve(params, samples, matrix, wide, known, passes, fixed)
    if np.any(samples.test_load):
        centre = complex(result.value(PAYLOAD_COLUMNS[0]), result.value(PAYLOAD_COLUMNS[1]))
        known = (known - point_mass_torques(matrix, samples.test_load, params.payload_com)
                 + point_mass_torques(matrix, samples.test_load, centre))
        result = _solve(params, samples, matrix, wide, known, passes, fixed)
    # A mass below MIN_MASS_SHARE of its nominal value is no mass (the file could not
    # hold it): the fit made up with it for what the model lacks.  It is held at its
    # nominal value and the rest fitted again.
    while True:
        low = masses & ~fixed & (result.fitted < MIN_MASS_SHARE * result.nominal)
        if not low.any():
            break
        fixed |= low
        result = _solve(params, samples, matrix, wide, known, passes, fixed)
    # The swing drive's gains against the swing torque the fitted machine predicts
    # (the file's gains are in the measured torques the fit saw).
    measured = samples.torque[:, 0]
    braking = swing_braking_share(params, measured, samples.rate[:, 0], NUMPY)
    predicted = matrix[:, 0, :] @ result.fitted + known[:, 0]
    file_gains = nominal[gain_rows]
    gains, error = _swing_gains(measured * (file_gains[0] * (1.0 - braking)
                                            + file_gains[1] * braking),
                                predicted, braking, file_gains, sigma_p[gain_rows])
    result.fitted[gain_rows] = gains
    result.std_error[gain_rows] = error
    result.excited[gain_rows] = error < EXCITED_RATIO * sigma_p[gain_rows]
    names = [c.name for c in columns()]
    result.warnings = [w for w in result.warnings if w.split(":")[0] not in SWING_GAIN_COLUMNS]
    result.warnings += [_warning(names[k], error[n] / sigma_p[k], False)
                        for n, k in enumerate(gain_rows) if not result.excited[k]]
    fixed[gain_rows] = False
    result.warnings += [f"{name}: fitted below {MIN_MASS_SHARE:g} of its nominal value, "
                        "held at the nominal value (the model lacks what it made up for)"
                        for name, hold in zip(names, fixed) if hold]
    return result


def _swing_gains(mechanism: np.ndarray, predicted: np.ndarray, braking: np.ndarray,
                 prior: np.ndarray, sigma: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The swing gains (a, b) relative to the file's and their standard errors.

    ``mechanism`` is the measured swing torque at the file's gains, which the fit
    explained by ``predicted`` P; with gains g relative to the file's,
    mechanism = P ((1 - w_b) / g_m + w_b / g_b): linear in 1/g with P (from the joint
    states, not the pressures) in the regressor, so the pressures' noise does not bias
    the gains toward zero as the measured torque in the regressor would.
    """
    columns_ = np.stack([(1.0 - braking) * predicted, braking * predicted], axis=1)
    inverse_sigma = sigma / prior       # relative, as the gains are here
    residual = mechanism - columns_.sum(axis=1)
    scatter = max(float(np.sqrt(np.mean(residual ** 2))), 1e-9)
    rows = np.vstack([columns_ / scatter, np.diag(1.0 / inverse_sigma)])
    right = np.concatenate([mechanism / scatter, 1.0 / inverse_sigma])
    solution, *_ = np.linalg.lstsq(rows, right, rcond=None)
    covariance = np.linalg.inv(rows.T @ rows)
    relative = 1.0 / solution
    error = np.sqrt(np.diag(covariance)) * relative ** 2 * prior
    return prior * relative, error


def _index(name: str) -> int:
    return [c.name for c in columns()].index(name)


def _solve(params: MachineParams, samples: Samples, matrix: np.ndarray, wide: np.ndarray,
           known: np.ndarray, passes: int, fixed: np.ndarray) -> FitResult:
    """The least squares of the module docstring with the known torques given and the
    parameters ``fixed`` at their nominal values."""
    count, drives, size = matrix.shape
    nominal = standard_parameters(params)
    sigma_p = prior_sigma(params)
    target = samples.torque - known
    before = target - np.einsum("nkp,p->nk", matrix, nominal)
    residual_before = np.sqrt(np.mean(before ** 2, axis=0))
    scatter = np.maximum(residual_before, 1e-6 * np.abs(target).max(axis=0) + 1e-9)
    signal = np.sqrt(np.mean((matrix / scatter[None, :, None]) ** 2, axis=(0, 1)))
    noise = np.sqrt(np.mean(((matrix - wide) / scatter[None, :, None]) ** 2, axis=(0, 1)))
    noisy = ~(signal > NOISE_RATIO * noise)
    scaled = matrix * np.where(noisy | fixed, 0.0, sigma_p)[None, None, :]
    for _ in range(passes):
        rows = (scaled / scatter[None, :, None]).reshape(count * drives, size)
        right = (before / scatter[None, :]).reshape(count * drives)
        # The stacked system [rows; I] x = [right; 0] through its normal equations
        # (P x P: a 120,000-row least squares in milliseconds; the prior keeps them
        # well conditioned, see the condition number reported).
        # (einsum, not BLAS: OpenBLAS' threads on a busy two-core machine took 15x as
        # long for this tall, narrow product.)
        normal = np.einsum("ij,ik->jk", rows, rows)
        posterior = normal + np.eye(size)
        factor = scipy.linalg.cho_factor(posterior)
        solution = scipy.linalg.cho_solve(factor, np.einsum("ij,i->j", rows, right))
        fitted = nominal + sigma_p * solution
        after = target - np.einsum("nkp,p->nk", matrix, fitted)
        scatter = np.maximum(np.sqrt(np.mean(after ** 2, axis=0)), scatter * 1e-3)
    covariance = scipy.linalg.cho_solve(factor, np.eye(size))
    std_error = sigma_p * np.sqrt(np.diag(covariance))
    excited = (std_error < EXCITED_RATIO * sigma_p) & ~noisy & ~fixed
    eigen = np.clip(np.linalg.eigvalsh(normal), 0.0, None)[::-1]
    data_singular = np.sqrt(eigen)
    rank = int((data_singular > 1e-7 * data_singular[0]).sum())
    condition_data = (float(data_singular[0] / data_singular[-1])
                      if data_singular[-1] > 1e-7 * data_singular[0] else float("inf"))
    condition = float(np.sqrt((eigen[0] + 1.0) / (eigen[-1] + 1.0)))
    names = [c.name for c in columns()]
    warnings = [_warning(name, ratio, bad) for name, ratio, ok, bad in
                zip(names, std_error / sigma_p, excited, noisy) if not ok]
    return FitResult(names=names, units=[c.unit for c in columns()], nominal=nominal,
                     fitted=fitted, std_error=std_error, prior_sigma=sigma_p,
                     excited=excited, residual_before=residual_before,
                     residual_after=np.sqrt(np.mean(after ** 2, axis=0)),
                     condition_data=condition_data, rank_data=rank, condition=condition,
                     samples=count, warnings=warnings)


def _warning(name: str, ratio: float, noisy: bool) -> str:
    kind = name.split(".", 1)[1]
    why = ("the recordings show only sensor noise in it" if noisy else
           f"standard error {100 * ratio:.0f} % of the prior's")
    return (f"{name}: not identified by the recordings ({why}): kept near its prior; "
            f"what would: {HINTS.get(kind, '-')}")


def format_table(result: FitResult) -> str:
    """The table: parameter, nominal, fitted, standard error, excited or prior."""
    lines = [f"{'parameter':34s} {'nominal':>12s} {'fitted':>12s} {'std error':>10s}  "
             f"{'unit':10s} source"]
    for i, name in enumerate(result.names):
        lines.append(f"{name:34s} {result.nominal[i]:12.5g} {result.fitted[i]:12.5g} "
                     f"{result.std_error[i]:10.3g}  {result.units[i]:10s} "
                     f"{'excited' if result.excited[i] else 'prior'}")
    drives = ("swing", "boom", "stick", "bucket")
    lines.append("torque residual RMS [kN*m] before -> after: " + ", ".join(
        f"{d} {b / 1e3:.3f} -> {a / 1e3:.3f}" for d, b, a in
        zip(drives, result.residual_before, result.residual_after)))
    lines.append(f"condition number (columns scaled by the prior): recordings alone "
                 f"{result.condition_data:.3g} (rank {result.rank_data} of "
                 f"{len(result.names)}), with the prior {result.condition:.3g}; "
                 f"{result.samples} samples")
    return "\n".join(lines)
