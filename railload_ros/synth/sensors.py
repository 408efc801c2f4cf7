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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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
