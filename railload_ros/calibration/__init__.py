# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Calibration of the model to the machine: inertial parameters, friction, base mass.

:mod:`.regressor` (the joint torques linear in the parameters), :mod:`.fit` (Bayesian
least squares with a prior toward the nominal file), :mod:`.weighbridge` (undercarriage
and platform from rest poses), :mod:`.recordings` (free-air bags -> samples, refusing
digging, NaNs and gaps), :mod:`.output` (the fitted parameter file), :mod:`.run` (all
of it, as ``railload calibrate`` runs it), :mod:`.cycle_accuracy` (the figures on a
synthesized cycle); ``make bench``'s line is :mod:`railload_ros.bench.calibrate`.
No ROS import: the CLI only parses arguments.  docs/calibration.md describes the routine
and the model.
"""
