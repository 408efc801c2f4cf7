# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""One source for the batch (numpy) and the live (plain Python) path.

Every function of the core is written component-wise and takes an ``xp`` namespace:
``NUMPY`` when its arguments are arrays of N samples, ``SCALAR`` when they are the
floats of one live sample.  A numpy ufunc called on a Python float costs about a
microsecond; the ``math`` function costs a few tens of nanoseconds, which is what
keeps one live sample inside its 50 us budget.  Both namespaces expose the same names,
so the live and the batch results are the same arithmetic and agree to rounding.
"""

from __future__ import annotations

import cmath
import math
from types import SimpleNamespace

import numpy as np


def _where(condition, if_true, if_false):
    return if_true if condition else if_false


def _clip(value, low, high):
    return low if value < low else high if value > high else value


def _asarray(value):
    return value


NUMPY = SimpleNamespace(
    name="numpy",
    sqrt=np.sqrt, tanh=np.tanh, sin=np.sin, cos=np.cos, tan=np.tan, arctan2=np.arctan2,
    arccos=np.arccos, arcsin=np.arcsin, exp=np.exp, abs=np.abs, hypot=np.hypot,
    where=np.where, minimum=np.minimum, maximum=np.maximum, clip=np.clip,
    isfinite=np.isfinite, real=np.real, imag=np.imag, conj=np.conj,
    any=np.any, asarray=np.asarray, zeros_like=np.zeros_like,
)

SCALAR = SimpleNamespace(
    name="scalar",
    sqrt=math.sqrt, tanh=math.tanh, sin=math.sin, cos=math.cos, tan=math.tan, arctan2=math.atan2,
    arccos=math.acos, arcsin=math.asin, exp=cmath.exp, abs=abs, hypot=math.hypot,
    where=_where, minimum=min, maximum=max, clip=_clip,
    isfinite=math.isfinite, real=lambda z: z.real, imag=lambda z: z.imag,
    conj=lambda z: z.conjugate(), any=bool, asarray=_asarray,
    zeros_like=lambda x: 0.0,
)


def namespace_of(value) -> SimpleNamespace:
    """Return ``NUMPY`` for an ndarray argument, ``SCALAR`` for a Python number."""
    return NUMPY if isinstance(value, np.ndarray) else SCALAR


def expi(angle, xp):
    """Unit complex number e^{i*angle} (the direction of a member in its plane)."""
    if xp is SCALAR:
        return complex(math.cos(angle), math.sin(angle))
    return np.cos(angle) + 1j * np.sin(angle)
