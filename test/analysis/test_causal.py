# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""--causal: the analysis equals the live chain's batch form (what the nodes publish)."""

from __future__ import annotations

import numpy as np

from railload_ros.analysis import analyze, load_recording
from railload_ros.core.chain import Chain
from support.alarm_margins import assert_decisions_clear


def test_causal_equals_chain_batch_causal(demo_bag, params):
    analysis = analyze(demo_bag, params, causal=True)
    inputs = load_recording(demo_bag, params)
    expected = Chain(params).batch(inputs.stamps, inputs.strokes, inputs.pressures, causal=True)
    for name in ('theta', 'rate', 'accel', 'digging_force', 'force', 'moment', 'q', 'y',
                 'margin', 'lift_off', 'primed'):
        np.testing.assert_array_equal(getattr(analysis.result, name), getattr(expected, name),
                                      err_msg=name)
    assert analysis.summary.causal


def test_causal_equals_the_live_chain_sample_by_sample(demo_bag, params):
    """The batch causal path and LiveChain.step agree (the nodes' arithmetic)."""
    analysis = analyze(demo_bag, params, causal=True)
    inputs = analysis.inputs
    live = Chain(params).live()
    assert_decisions_clear(analysis.result, live.wheels.decision.alarm.limits)
    rows = range(0, 900)
    for row in rows:
        sample = live.step(float(inputs.stamps[row]), tuple(inputs.strokes[row]),
                           tuple(inputs.pressures[row]))
        assert sample.lift_off == bool(analysis.result.lift_off[row])
        if sample.wheels is not None and sample.primed:
            np.testing.assert_allclose(sample.wheels.q, analysis.result.q[row], rtol=1e-9,
                                       atol=1e-6)


def test_causal_lags_but_finds_the_same_lift_offs(demo_bag, params):
    offline = analyze(demo_bag, params).summary.lift_off
    causal = analyze(demo_bag, params, causal=True).summary.lift_off
    assert len(causal) == len(offline)
    for a, b in zip(offline, causal):
        assert abs(a.start - b.start) < 0.1 and abs(a.end - b.end) < 0.1
