# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Forward model of a manipulation task that synthesizes sensor bags.

Public API::

    synthesize(params=None, *, scenario="paper", rate=100.0, cycles=1, seed=0,
               noise=True, effects=None) -> Synthesis  # the recording and its ground truth
    write_bag(synthesis, path, *, storage="mcap", progress=None, namespace="",
              truth=True) -> int
    SCENARIOS                                  # {"paper": TaskSpec, "safe": TaskSpec}
    TaskSpec, ArmKey, SoilKey, Swing           # to describe another task
    Task, Truth, SynthesisError, SensorModel

Modules: :mod:`.trajectory` (C2 quintic profiles), :mod:`.scenario` (the tasks),
:mod:`.model` (soil and payload -> inverse dynamics -> hydraulics), :mod:`.truth`
(the machine's own rigid-body model in Pinocchio, independent of the core's, and the
effects the core leaves out), :mod:`.sensors` (noise, quantisation, jitter),
:mod:`.synthesis`, :mod:`.bag`.
"""

import importlib
from typing import Any

#: Public name -> the module that holds it, imported on first use (PEP 562): importing
#: one light module of the package (``railload analyze``'s truth comparison takes
#: ``synth.truth.contacts``, numpy only) must not import the rest (scipy, Pinocchio).
_EXPORTS = {
    "TOPICS": "railload_ros.synth.bag",
    "message_count": "railload_ros.synth.bag",
    "write_bag": "railload_ros.synth.bag",
    "SynthesisError": "railload_ros.synth.model",
    "Task": "railload_ros.synth.model",
    "Truth": "railload_ros.synth.model",
    "ArmKey": "railload_ros.synth.scenario",
    "PAPER": "railload_ros.synth.scenario",
    "SAFE": "railload_ros.synth.scenario",
    "SCENARIOS": "railload_ros.synth.scenario",
    "SoilKey": "railload_ros.synth.scenario",
    "Swing": "railload_ros.synth.scenario",
    "TaskSpec": "railload_ros.synth.scenario",
    "SENSORS": "railload_ros.synth.sensors",
    "SensorModel": "railload_ros.synth.sensors",
    "START_TIME": "railload_ros.synth.synthesis",
    "Synthesis": "railload_ros.synth.synthesis",
    "synthesize": "railload_ros.synth.synthesis",
}


def __getattr__(name: str) -> Any:
    """A public name, imported from its module on first use."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


__all__ = [
    "ArmKey", "PAPER", "SAFE", "SCENARIOS", "SENSORS", "START_TIME", "SensorModel",
    "SoilKey", "Swing", "Synthesis", "SynthesisError", "TOPICS", "Task", "TaskSpec",
    "Truth", "message_count", "synthesize", "write_bag",
]
