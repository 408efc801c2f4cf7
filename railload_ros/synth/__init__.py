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
:mod:`.synthesize`, :mod:`.bag`.
"""

from railload_ros.synth.bag import TOPICS, message_count, write_bag
from railload_ros.synth.model import SynthesisError, Task, Truth
from railload_ros.synth.scenario import ArmKey, PAPER, SAFE, SCENARIOS, SoilKey, Swing, TaskSpec
from railload_ros.synth.sensors import SENSORS, SensorModel
from railload_ros.synth.synthesize import START_TIME, Synthesis, synthesize

__all__ = [
    "ArmKey", "PAPER", "SAFE", "SCENARIOS", "SENSORS", "START_TIME", "SensorModel",
    "SoilKey", "Swing", "Synthesis", "SynthesisError", "TOPICS", "Task", "TaskSpec",
    "Truth", "message_count", "synthesize", "write_bag",
]
