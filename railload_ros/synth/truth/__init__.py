# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The synthesizer's own forward model: the machine as a Pinocchio rigid-body tree.

It shares no dynamics code with :mod:`railload_ros.core` (a test walks the imports):
the truth comes from outside the estimating model.  Modules: :mod:`.effects` (what the
core leaves out: friction, the cylinders' and the linkage's inertia, sensor errors),
:mod:`.machine` (the tree from a parameter file), :mod:`.closure` (the four closed
loops), :mod:`.inverse` (RNEA, actuator and constraint forces, the load on the track),
:mod:`.hydraulic_drives` (areas, friction, chamber and transducer pressures),
:mod:`.simulate` (:class:`TruthModel`, many samples at once), :mod:`.body_imus` (ideal
IMUs on its bodies).
"""

from railload_ros.synth.truth.closure import ClosureError
from railload_ros.synth.truth.effects import (
    EFFECTS,
    effects_from_flat,
    Friction,
    load_effects,
    TruthEffects,
)
from railload_ros.synth.truth.simulate import TruthModel

__all__ = ["ClosureError", "EFFECTS", "Friction", "TruthEffects", "TruthModel",
           "effects_from_flat", "load_effects"]
