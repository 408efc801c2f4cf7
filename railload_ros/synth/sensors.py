# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""What the transducers and the clock make of the true signals: noise, steps, jitter.

* Strokes: Gaussian noise (0.1 mm on the cylinders, 1e-4 rad on the swing encoder),
  then quantised to the transducer's step (0.05 mm, 5e-5 rad).
* Pressures: Gaussian noise of 0.05 MPa, quantised to 0.01 MPa, never below zero.
* Clock: the samples are due every 1/rate s; each stamp is off by a uniform jitter of
  up to +-3 % of the period (so the stamps still increase strictly) and the true
  signals are evaluated at the jittered stamps.  Strokes and pressures of one sample
  share its header stamp.
* Receive times (the bag's timestamps): the stamp plus a transport delay, uniform in
  2-8 % of the period for the strokes and 3-15 % for each pressure line (0.2-1.5 ms at
  100 Hz).  The delays stay well below the smallest step between stamps, so every
  topic arrives in stamp order.

One ``numpy.random.Generator`` (PCG64) seeded with the seed draws everything in a fixed
order, so the same seed gives the same numbers, bit for bit.

The truth may add (:class:`SensorTiming`, the ``truth:`` block's ``sensors.*``, off for
the nominal machine): a first-order lag of each pressure transducer, a skew of its
sampling instant against the strokes', coloured (Gauss-Markov) noise, and the
sample-and-hold of a CAN bus: the pressures arrive in frames of their own period, the
receiver holds the last frame's values and the sample carries them with its own stamp
(stamped on receipt).  Their noise comes from a generator of its own (seeded with the
seed and 20), so that the draws of the default sensors stay what they were.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railload_ros.core.params import ParameterError


@dataclass(frozen=True)
class SensorModel:
    """Noise, resolution and timing of the sensors (SI units; delays as fractions of
    the sampling period)."""

    stroke_noise: float = 1.0e-4      # [m] standard deviation, cylinder transducers
    swing_noise: float = 1.0e-4       # [rad] standard deviation, swing encoder
    pressure_noise: float = 5.0e4     # [Pa] standard deviation
    stroke_step: float = 5.0e-5       # [m] quantisation of a cylinder length
    swing_step: float = 5.0e-5        # [rad] quantisation of the swing angle
    pressure_step: float = 1.0e4      # [Pa] quantisation of a pressure
    jitter: float = 0.03              # [-] half-width of the stamp jitter / period
    stroke_delay: tuple[float, float] = (0.02, 0.08)     # [-] receive delay / period
    pressure_delay: tuple[float, float] = (0.03, 0.15)   # [-] receive delay / period


#: The default transducers.
SENSORS = SensorModel()


def sample_times(rng: np.random.Generator | None, count: int, rate: float,
                 model: SensorModel = SENSORS) -> np.ndarray:
    """Sample times [s] from 0: k / rate, jittered unless ``rng`` is None."""
    times = np.arange(count, dtype=float) / rate
    if rng is None:
        return times
    jitter = rng.uniform(-model.jitter, model.jitter, count) / rate
    jitter[0] = 0.0
    return times + jitter


def measure(rng: np.random.Generator, strokes: np.ndarray, pressures: np.ndarray,
            model: SensorModel = SENSORS) -> tuple[np.ndarray, np.ndarray]:
    """Noisy, quantised readings of true strokes (N, 4) and pressures (N, 8)."""
    count = len(strokes)
    sigma = np.array([model.swing_noise] + [model.stroke_noise] * 3)
    step = np.array([model.swing_step] + [model.stroke_step] * 3)
    noisy = strokes + rng.standard_normal((count, 4)) * sigma
    measured_strokes = np.round(noisy / step) * step
    noisy = pressures + rng.standard_normal((count, pressures.shape[1])) * model.pressure_noise
    measured_pressures = np.maximum(np.round(noisy / model.pressure_step)
                                    * model.pressure_step, 0.0)
    return measured_strokes, measured_pressures


def receive_delays(rng: np.random.Generator | None, count: int, rate: float,
                   model: SensorModel = SENSORS) -> tuple[np.ndarray, np.ndarray]:
    """Transport delays [ns] of the strokes (N,) and of each pressure line (N, 8);
    zero without ``rng``."""
    if rng is None:
        return np.zeros(count, dtype=np.int64), np.zeros((count, 8), dtype=np.int64)
    period_ns = 1.0e9 / rate
    strokes = rng.uniform(*model.stroke_delay, count) * period_ns
    pressures = rng.uniform(*model.pressure_delay, (count, 8)) * period_ns
    return np.rint(strokes).astype(np.int64), np.rint(pressures).astype(np.int64)


@dataclass(frozen=True)
class SensorTiming:
    """How the pressure transducers and the bus deliver their readings (the ``truth:``
    block's ``sensors.*``; every part off by default).

    Attributes:
        pressure_lag: time constant of each transducer's first-order lag [s].
        pressure_skew: per line, how much earlier than the strokes' sample the
            transducer sampled what the bus delivers with it [s].
        noise: standard deviation of the coloured (first-order Gauss-Markov) part of
            each transducer's noise [Pa], on top of the white noise of SensorModel.
        noise_time: correlation time of that noise [s].
        bus_period: period of the CAN frames carrying the pressures [s]; the receiver
            holds the last frame's values until the next (0: no bus, every sample read
            fresh).
        bus_offset: time of the first frame after t = 0 [s] (the bus is not locked to
            the strokes' clock).
    """

    pressure_lag: float = 0.0
    pressure_skew: tuple[float, ...] = (0.0,) * 8
    noise: float = 0.0
    noise_time: float = 0.1
    bus_period: float = 0.0
    bus_offset: float = 0.0

    @property
    def any(self) -> bool:
        """True if any part is on."""
        return (self.pressure_lag > 0.0 or any(s != 0.0 for s in self.pressure_skew)
                or self.noise > 0.0 or self.bus_period > 0.0)


#: No lag, no skew, white noise only, every sample read fresh.
IDEAL_TIMING = SensorTiming()


def first_order_lag(t: np.ndarray, signal: np.ndarray, time_constant: float) -> np.ndarray:
    """y' = (x - y) / T over the samples ``t`` (N,) of ``signal`` (N, k), starting
    settled (y = x at t[0]); exact for a signal linear between samples."""
    signal = np.asarray(signal, dtype=float)
    if time_constant <= 0.0:
        return signal.copy()
    out = np.empty_like(signal)
    out[0] = signal[0]
    steps = np.diff(np.asarray(t, dtype=float))
    decay = np.exp(-steps / time_constant)
    ramp = 1.0 - time_constant * (1.0 - decay) / steps
    for k in range(len(steps)):
        out[k + 1] = (decay[k] * out[k] + (1.0 - decay[k]) * signal[k]
                      + (signal[k + 1] - signal[k]) * ramp[k])
    return out


def gauss_markov(rng: np.random.Generator, t: np.ndarray, lines: int, sigma: float,
                 correlation_time: float) -> np.ndarray:
    """(N, lines) stationary first-order Gauss-Markov noise of standard deviation
    ``sigma`` and correlation time ``correlation_time`` at the times ``t``."""
    out = np.empty((len(t), lines))
    draws = rng.standard_normal((len(t), lines))
    out[0] = sigma * draws[0]
    keep = np.exp(-np.diff(np.asarray(t, dtype=float)) / correlation_time)
    for k in range(len(keep)):
        out[k + 1] = keep[k] * out[k] + sigma * np.sqrt(1.0 - keep[k] ** 2) * draws[k + 1]
    return out


def bus_frames(t: np.ndarray, timing: SensorTiming) -> np.ndarray:
    """(N,) per sample time, the index of the last bus frame received at or before it
    (frames at bus_offset + j * bus_period, j = 0, 1, ...; frame -1 before the first is
    the one just before t = 0), or the sample's own index without a bus."""
    t = np.asarray(t, dtype=float)
    if timing.bus_period <= 0.0:
        return np.arange(len(t))
    return np.floor((t - timing.bus_offset) / timing.bus_period + 1e-9).astype(np.int64)


def transducer_pressures(t: np.ndarray, pressures: np.ndarray, timing: SensorTiming,
                         rng: np.random.Generator | None) -> tuple[np.ndarray, np.ndarray]:
    """What the receiver holds at each sample time of the true line pressures (N, 8):
    each transducer's lagged output, sampled ``pressure_skew`` before the frame that
    carries it, plus coloured noise (with ``rng``), held from frame to frame.

    Returns:
        (pressures (N, 8) [Pa], the frame of each sample (N,): samples of one frame
        hold one reading).
    """
    t = np.asarray(t, dtype=float)
    frames = bus_frames(t, timing)
    if timing.bus_period > 0.0:
        frame_times = timing.bus_offset + frames * timing.bus_period
    else:
        frame_times = t
    lagged = first_order_lag(t, pressures, timing.pressure_lag)
    out = np.empty_like(lagged)
    for line in range(lagged.shape[1]):
        out[:, line] = np.interp(frame_times - timing.pressure_skew[line], t, lagged[:, line])
    if rng is not None and timing.noise > 0.0:
        unique, first = np.unique(frames, return_index=True)
        noise = gauss_markov(rng, frame_times[first], lagged.shape[1], timing.noise,
                             timing.noise_time)
        out += noise[np.searchsorted(unique, frames)]
    return out, frames


def hold_frames(values: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """Each sample's row replaced by that of the first sample of its frame (a held
    reading repeats exactly, noise and quantisation included)."""
    _, first, inverse = np.unique(frames, return_index=True, return_inverse=True)
    return values[first[inverse]]


def timing_from_flat(values: dict, source: str = "") -> tuple[SensorTiming, set[str]]:
    """The ``truth.sensors.*`` parameters (keys without the ``truth.`` prefix) and the
    keys used.

    Raises:
        ParameterError: a value of the wrong type or out of range (one line).
    """
    where = f" in {source}" if source else ""
    used: set[str] = set()
    fields = {}
    for name in ("pressure_lag", "noise", "noise_time", "bus_period", "bus_offset"):
        key = f"sensors.{name}"
        if key in values:
            used.add(key)
            value = values[key]
            if (isinstance(value, bool) or not isinstance(value, (int, float))
                    or not np.isfinite(value) or value < 0.0):
                raise ParameterError(f"parameter 'truth.{key}' = {value!r}{where}: expected a "
                                 "finite number >= 0")
            fields[name] = float(value)
    if "sensors.pressure_skew" in values:
        used.add("sensors.pressure_skew")
        value = values["sensors.pressure_skew"]
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            value = [value] * 8
        if (not isinstance(value, (list, tuple)) or len(value) != 8
                or any(isinstance(v, bool) or not isinstance(v, (int, float))
                       or not abs(v) < 1.0 for v in value)):
            raise ParameterError(f"parameter 'truth.sensors.pressure_skew' = {value!r}{where}: "
                             "expected a number or a list of 8, each within +-1 s")
        fields["pressure_skew"] = tuple(float(v) for v in value)
    timing = SensorTiming(**fields)
    if timing.noise > 0.0 and not timing.noise_time > 0.0:
        raise ParameterError(f"parameter 'truth.sensors.noise_time'{where}: must be > 0 with "
                         "coloured noise")
    return timing, used
