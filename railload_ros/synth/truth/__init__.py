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

import importlib
from typing import Any

#: Public name -> the module that holds it, imported on first use (PEP 562): importing
#: one light module of the package (``railload analyze``'s truth comparison takes
#: ``synth.truth.contacts``, numpy only) must not import the rest (scipy, Pinocchio).
_EXPORTS = {
    "ClosureError": "railload_ros.synth.truth.closure",
    "EFFECTS": "railload_ros.synth.truth.effects",
    "effects_from_flat": "railload_ros.synth.truth.effects",
    "Friction": "railload_ros.synth.truth.effects",
    "load_effects": "railload_ros.synth.truth.effects",
    "TruthEffects": "railload_ros.synth.truth.effects",
    "TruthModel": "railload_ros.synth.truth.simulate",
}


def __getattr__(name: str) -> Any:
    """A public name, imported from its module on first use."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


__all__ = ["ClosureError", "EFFECTS", "Friction", "TruthEffects", "TruthModel",
           "effects_from_flat", "load_effects"]
