# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Cant and gradient live from an undercarriage IMU, with its validity checks.

An accelerometer fixed to the undercarriage reads the specific force f = a - g (its
own acceleration less gravity) in its own axes.  Turned into track_center by its
mounting (``imu.mounting_rpy``, roll-pitch-yaw of the IMU's axes in track_center) and
low-pass filtered over ``imu.filter_time`` (a first-order filter on the stamps), the
machine's own accelerations (the chassis rocking on its springs while the arm works,
zero on average while the machine stands) fall away and what is left is -g:

    cant = atan2(-g_y, -g_z)  (+ = left rail higher),
    gradient = tan(asin(-g_x / |g|))  (+ = front higher),

and the gravity the load model uses is :func:`~.params.track_gravity` of the two, of
standard magnitude (an accelerometer's scale error does not change the machine's
weight).  The gyro is read for its validity only: the track's tilt changes while the
machine travels, not while it works, and the filter follows such a change within a few
``imu.filter_time``.

Checks (each makes the IMU invalid, the reason names the sensor):

* not finite, or a stamp that does not increase (the sample is ignored);
* saturated: a component of f or of the rate at or beyond ``imu.saturation`` /
  ``imu.rate_saturation``; the filter restarts;
* frozen: the reading repeated exactly for ``imu.frozen_time`` (a live sensor's noise
  never repeats);
* disagrees with gravity: the filtered |f| off standard gravity by more than
  ``imu.gravity_tolerance``, or a cant or gradient beyond the parameters' own limits;
* not settled: less than ``imu.settle_time`` of good samples since a (re)start;
* too old: no sample for ``ingest.input_timeout`` of stamps before the sample that asks.

What the load model gets (:meth:`TrackTilt.gravity_at`): the IMU's gravity while it is
valid; otherwise, by ``imu.fallback``, nothing (``unknown``: the load is unknown, the
alarm raised) or the parameters' ``support.cant`` and ``support.gradient``
(``parameter``), with the reason either way for the diagnostics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from railload_ros.core.params import G, MachineParams, track_gravity

#: The name the diagnostics give the sensor.
SENSOR = "undercarriage IMU"
#: Choices of ``imu.fallback``.
FALLBACKS = ("unknown", "parameter")
#: Choices of ``imu.input``.
INPUTS = ("none", "undercarriage")
CANT_LIMIT = 0.2          # rad, the range of support.cant
GRADIENT_LIMIT = 0.1      # the range of support.gradient


def mounting_matrix(roll: float, pitch: float, yaw: float) -> tuple[tuple[float, ...], ...]:
    """R (3x3 rows) turning a vector in the IMU's axes into track_center:
    R = Rz(yaw) Ry(pitch) Rx(roll) (REP-103 roll-pitch-yaw)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return ((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
            (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
            (-sp, cp * sr, cp * cr))


def tilt_of(specific_force: tuple[float, ...]) -> tuple[float, float]:
    """(cant [rad], gradient [-]) of a specific force at rest in track_center (f = -g)."""
    f_x, f_y, f_z = specific_force
    size = math.sqrt(f_x * f_x + f_y * f_y + f_z * f_z)
    pitch = math.asin(max(-1.0, min(1.0, f_x / size)))
    return math.atan2(f_y, f_z), math.tan(pitch)


@dataclass(frozen=True)
class TiltSettings:
    """The ``imu.*`` parameters the estimator uses."""

    rotation: tuple[tuple[float, ...], ...]
    filter_time: float
    settle_time: float
    saturation: float
    rate_saturation: float
    frozen_time: float
    gravity_tolerance: float
    timeout: float
    fallback: str
    fallback_gravity: tuple[float, float, float]

    @classmethod
    def from_params(cls, params: MachineParams) -> TiltSettings:
        """The settings of a parameter file."""
        return cls(mounting_matrix(*params.imu_mounting_rpy), params.imu_filter_time,
                   params.imu_settle_time, params.imu_saturation, params.imu_rate_saturation,
                   params.imu_frozen_time, params.imu_gravity_tolerance, params.input_timeout,
                   params.imu_fallback, params.gravity)


class TrackTilt:
    """The live estimator of one IMU (module docstring): :meth:`update` with every IMU
    sample, :meth:`gravity_at` with every sample of the load."""

    def __init__(self, settings: TiltSettings):
        self.settings = settings
        self.filtered: tuple[float, ...] | None = None
        self.stamp = -math.inf           # of the latest sample taken
        self.good_since = math.inf       # stamp the filter (re)started at
        self.fault = "no reading yet"
        self._last_reading: tuple[float, ...] | None = None
        self._same_since = math.inf
        self.cant = math.nan
        self.gradient = math.nan
        self.samples = 0
        self.faults = 0

    def configure(self, settings: TiltSettings) -> None:
        """New parameters; the filter restarts if the mounting or its time changed."""
        if (settings.rotation != self.settings.rotation
                or settings.filter_time != self.settings.filter_time):
            self._restart(self.stamp)
        self.settings = settings

    def _restart(self, stamp: float) -> None:
        self.filtered = None
        self.good_since = stamp

    def update(self, stamp: float, accel: tuple[float, ...], rate: tuple[float, ...]) -> str:
        """Take one IMU sample (specific force [m/s^2] and angular rate [rad/s] in the
        IMU's axes, its stamp [s]); returns the sample's fault ('' if none)."""
        s = self.settings
        reading = (*accel, *rate)
        if not all(math.isfinite(v) for v in reading) or not math.isfinite(stamp):
            return self._faulty(stamp, f"{SENSOR}: reading not finite", restart=False)
        if stamp <= self.stamp:
            return f"{SENSOR}: stamp {stamp:.3f} s not after the last one"
        if (max(abs(v) for v in accel) >= s.saturation
                or max(abs(v) for v in rate) >= s.rate_saturation):
            self.stamp = stamp
            return self._faulty(stamp, f"{SENSOR}: saturated", restart=True)
        if reading == self._last_reading:
            if stamp - self._same_since >= s.frozen_time:
                self.stamp = stamp
                return self._faulty(stamp, f"{SENSOR}: frozen (the same reading for "
                                           f"{stamp - self._same_since:.2f} s)", restart=True)
        else:
            self._last_reading = reading
            self._same_since = stamp
        r = s.rotation
        force = tuple(r[i][0] * accel[0] + r[i][1] * accel[1] + r[i][2] * accel[2]
                      for i in range(3))
        if self.filtered is None:
            filtered = force
            self.good_since = stamp
        else:
            share = 1.0 - math.exp(-(stamp - self.stamp) / s.filter_time)
            filtered = tuple(old + share * (new - old) for old, new in zip(self.filtered, force))
        self.filtered = filtered
        self.stamp = stamp
        self.samples += 1
        f_x, f_y, f_z = filtered
        size = math.sqrt(f_x * f_x + f_y * f_y + f_z * f_z)
        self.cant, self.gradient = tilt_of(filtered) if size > 0.0 else (math.nan, math.nan)
        if abs(size - G) > s.gravity_tolerance:
            return self._faulty(stamp, f"{SENSOR}: disagrees with gravity (|f| = "
                                       f"{size:.2f} m/s^2)", restart=False)
        if not (abs(self.cant) <= CANT_LIMIT and abs(self.gradient) <= GRADIENT_LIMIT):
            return self._faulty(stamp, f"{SENSOR}: implausible tilt (cant "
                                       f"{math.degrees(self.cant):.1f} deg, gradient "
                                       f"{100 * self.gradient:.1f} %)", restart=False)
        if stamp - self.good_since < s.settle_time:
            self.fault = f"{SENSOR}: settling"
            return self.fault
        self.fault = ""
        return ""

    def _faulty(self, stamp: float, reason: str, *, restart: bool) -> str:
        self.faults += 1
        self.fault = reason
        if restart:
            self._restart(stamp)
        return reason

    def state_at(self, stamp: float) -> str:
        """Why the IMU is not valid at ``stamp`` ('' if it is)."""
        if self.fault:
            return self.fault
        if stamp - self.stamp > self.settings.timeout:
            return (f"{SENSOR}: too old (last reading {stamp - self.stamp:.2f} s before the "
                    "sample)")
        return ""

    def gravity_at(self, stamp: float) -> tuple[tuple[float, float, float] | None, str]:
        """(gravity in track_center or None, reason): the IMU's while valid; else by
        ``imu.fallback`` the parameters' (the reason says so) or None (unknown)."""
        reason = self.state_at(stamp)
        if not reason:
            return track_gravity(self.cant, self.gradient), ""
        if self.settings.fallback == "parameter":
            return self.settings.fallback_gravity, f"{reason}; cant and gradient of the " \
                                                   "parameters used"
        return None, reason


def tilt_series(settings: TiltSettings, imu_stamps, accel, rate, stamps):
    """(N, 3) gravity at each of ``stamps`` from an IMU recording (NaN where the load
    is unknown by the checks), and the reason of each: the live estimator run over
    the recording, each sample of the load seeing the IMU samples up to its stamp."""
    tilt = TrackTilt(settings)
    out = []
    reasons = []
    index = 0
    count = len(imu_stamps)
    for stamp in stamps:
        while index < count and imu_stamps[index] <= stamp:
            tilt.update(float(imu_stamps[index]), tuple(float(v) for v in accel[index]),
                        tuple(float(v) for v in rate[index]))
            index += 1
        gravity, reason = tilt.gravity_at(float(stamp))
        out.append(gravity if gravity is not None else (math.nan,) * 3)
        reasons.append(reason)
    return out, reasons
