"""Calibration of the model to the machine: inertial parameters, friction, base mass.

:mod:`.regressor` (the joint torques linear in the parameters), :mod:`.fit` (the
Bayesian least-squares fit with a prior toward the nominal file), :mod:`.weighbridge`
(undercarriage and platform from rest poses), :mod:`.recordings` (free-air bags ->
samples, refusing digging, NaNs and gaps), :mod:`.output` (the fitted parameter file).
No ROS import: the CLI ``railload calibrate`` only parses arguments.
"""
