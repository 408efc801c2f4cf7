# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Recordings (+ weighbridge) -> fitted parameters and the file: :func:`calibrate`."""

from __future__ import annotations

import datetime
from dataclasses import dataclass, field
from pathlib import Path

from railload_ros.calibration.fit import fit, FitResult, format_table
from railload_ros.calibration.output import Fitted, fitted_values, write_parameter_file
from railload_ros.calibration.pressure_delay import identify_pressure_delay
from railload_ros.calibration.recordings import CalibrationError, Samples, samples_from_bag
from railload_ros.calibration.weighbridge import (fit_base, fit_support, read_weighbridge,
                                                  RestPose, SupportFit, total_weight_pose)
from railload_ros.core.params import MachineParams, params_from_flat


@dataclass
class Calibration:
    """Everything one calibration found."""

    arm: FitResult
    base: FitResult | None
    fitted: Fitted
    samples: Samples
    sources: list[str]
    messages: list[str] = field(default_factory=list)
    support: SupportFit | None = None

    def params(self, nominal: MachineParams) -> MachineParams:
        """The calibrated machine."""
        flat = dict(nominal.flat)
        flat.update(self.fitted.values)
        return params_from_flat(flat)

    def report(self) -> str:
        """Messages, the tables and the warnings, for the terminal."""
        lines = list(self.messages)
        lines.append(format_table(self.arm))
        if self.base is not None:
            lines.append("weighbridge:")
            lines.append(format_table(self.base).split("\ntorque residual")[0])
            lines.append(f"weighbridge residual RMS [N, N*m] before -> after: "
                         f"{self.base.residual_before[0]:.4g} -> "
                         f"{self.base.residual_after[0]:.4g}")
        support_warnings = []
        if self.support is not None:
            lines.append("wheel support (the weighbridge's warp):")
            lines.append(format_table(self.support.result).split("\ntorque residual")[0])
            (w_0, w_xi, w_eta), (s_0, s_xi, s_eta) = self.support.warp
            lines.append(f"support warp w_0 {w_0:+.4f} +- {s_0:.4f}, w_xi {w_xi:+.4f} +- "
                         f"{s_xi:.4f}, w_eta {w_eta:+.4f} +- {s_eta:.4f}; oscillating axle "
                         f"{self.support.axle}; warp residual RMS before -> after: "
                         f"{self.support.warp_rms[0]:.4g} -> {self.support.warp_rms[1]:.4g}")
            support_warnings = self.support.result.warnings
        for warning in (self.arm.warnings + (self.base.warnings if self.base else [])
                        + support_warnings):
            lines.append(f"warning: {warning}")
        lines += [f"note: {remark}" for remark in self.fitted.remarks]
        return "\n".join(lines)


def calibrate(params: MachineParams, recordings: list[tuple[str, float]], *,
              weighbridge: str | Path | None = None, total_mass: float | None = None,
              ground_height: float = 0.0, namespace: str | None = None) -> Calibration:
    """Fit the machine to free-air recordings (path, test load [kg]) and, if given, a
    weighbridge file or the total mass (docs/calibration.md).

    Raises:
        CalibrationError: a recording or the weighbridge file cannot be used.
        BagError: a bag cannot be read.
    """
    if params.gradient != 0.0:
        # The regressor and the weighbridge rows take gravity in the track's y-z plane.
        raise CalibrationError(f"support.gradient = {params.gradient:g}: calibrate on track "
                               "level along its length (a weighbridge), gradient 0")
    parts = [samples_from_bag(path, params, test_load=load, ground_height=ground_height,
                              namespace=namespace) for path, load in recordings]
    samples = Samples.join(parts)
    arm = fit(params, samples)
    sources = [f"{path} (test load {load:g} kg)" for path, load in recordings]
    fitted = fitted_values(params, arm, None)
    base = None
    support = None
    poses: list[RestPose] = []
    if weighbridge is not None:
        poses += read_weighbridge(weighbridge, samples.pose_at)
        sources.append(f"weighbridge {weighbridge} ({len(poses)} rest poses)")
    if total_mass is not None:
        poses.append(total_weight_pose(total_mass))
        sources.append(f"total mass {total_mass:g} kg")
    if poses:
        # The base is fitted against the rest of the machine as the torques fitted it.
        partial = dict(params.flat)
        partial.update(fitted.values)
        base = fit_base(params_from_flat(partial), poses)
        fitted = fitted_values(params, arm, base)
        if sum(not pose.total_only for pose in poses) >= 3:
            support = fit_support(params, poses)
            fitted.values.update(support.values())
            # The split depends on the warp alone: the values are 'fitted' when it was.
            fitted.excited.update({
                "support.wheel_stiffness": any(support.warp_excited),
                "support.chassis_compliance": any(support.warp_excited),
                "support.oscillating_axle": support.axle_cost[support.axle] < min(
                    cost for axle, cost in support.axle_cost.items()
                    if axle != support.axle)})
    messages = list(samples.messages)
    calibrated = dict(params.flat)
    calibrated.update(fitted.values)
    delay = identify_pressure_delay(params_from_flat(calibrated), recordings,
                                    ground_height=ground_height, namespace=namespace)
    if delay.recordings:
        fitted.values["ingest.pressure_delay"] = round(delay.delay, 4)
        fitted.excited["ingest.pressure_delay"] = True
        messages.append(f"pressures lag the strokes by {1e3 * delay.delay:.1f} ms "
                        f"(ingest.pressure_delay, from {delay.recordings} recording(s) "
                        "without a test load)")
    else:
        messages.append("pressure delay not identified: no recording without a test load "
                        "(ingest.pressure_delay stays as in the file)")
    _member_imus(params, recordings, namespace, fitted, messages)
    return Calibration(arm, base, fitted, samples, sources, messages, support)


def _member_imus(params: MachineParams, recordings: list[tuple[str, float]],
                 namespace: str | None, fitted: Fitted, messages: list[str]) -> None:
    """The member IMUs' mounting angles and gyro biases from the first recording that has
    them beside the strokes (calibration/member_imu_mounting.py); nothing without."""
    from railload_ros.calibration.member_imu_mounting import (describe,
                                                              fit_mounting_from_bag,
                                                              MountingError)
    for path, _ in recordings:
        try:
            fit = fit_mounting_from_bag(params, path, namespace)
        except MountingError as error:
            messages.append(f"member IMUs of {path} not calibrated: {error}")
            continue
        if fit is None:
            continue
        for name, value in (("member_imu.mounting", fit.mounting),
                            ("member_imu.gyro_bias", fit.gyro_bias)):
            fitted.values[name] = [round(v, 6) for v in value]
            fitted.excited[name] = True
        messages.append(f"{describe(fit)}\n  (from {path})")
        return


def write(calibration: Calibration, nominal_path: str | Path, out_path: str | Path) -> None:
    """Write the calibrated parameter file (comments: what was fitted, from what)."""
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    header = [f"Calibrated by railload calibrate ({stamp}) from {nominal_path}, on:"]
    header += [f"  {source}" for source in calibration.sources]
    header += ["Values marked 'fitted' come from these recordings; 'near prior' ones were not",
               "excited and stay near the nominal file's (docs/calibration.md).", ""]
    write_parameter_file(nominal_path, out_path, calibration.fitted, header)
