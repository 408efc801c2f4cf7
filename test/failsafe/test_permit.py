# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The motion permit under node faults while the paper cycle plays (docs/permit.md).

The suite and permit_node run as processes from the install space with the bundled
parameters, bag_replay plays bags/paper_cycle in a loop with its ground truth, and a
watcher in this process (railload_ros.bench.permit_drop.KillRig) holds a subscriber of
``motion_permit`` and a plain subscriber of ``lift_off`` with the documented QoS.
While the permit is given, each of ingest_node, dynamics_node and wheel_load_node is
killed (SIGKILL) and started again, wheel_load_node is stopped (SIGSTOP) and
continued, and permit_node itself is stopped and continued, then killed and started
again.  Every time:

* the watcher's relay, following docs/permit.md's rule (energised only while the
  latest ``motion_permit`` is True; opened by a False, a missed deadline or a fall of
  the permit's liveliness), opens within 0.5 s of the signal (the requirement; the QoS
  bound is 0.22 s: the deadline of two heartbeat periods, or ``ingest.input_timeout``,
  plus one evaluation step of permit_node; the rest is delivery and the scheduling of
  a busy machine, printed); for the faults of the other nodes ``motion_permit`` =
  False itself arrives within 0.5 s;
* for wheel_load_node, the plain subscriber gets "requested deadline missed" and
  "liveliness changed" to no live publisher, both within 0.5 s;
* the permit comes back after the node is started again or continued, without any
  other process started again (a restarted node without input fails the test).

Over the whole run, the permit is never True while the truth (``truth/load/total``,
split onto the wheels by core.wheel_split) has a wheel at or below ``alarm.min_wheel_load``:
for every such sample, the permit the watcher held when that sample's ``alarm/state``
arrived was False.
"""

from __future__ import annotations

import signal

import numpy as np
import pytest

pytest.importorskip("rclpy")

from support.bags import bundled_bag  # noqa: E402
from support.failsafe_rig import unique_namespace  # noqa: E402
from railload_ros.bench.permit_drop import KillRig  # noqa: E402
from railload_ros.core.wheel_split import wheel_loads  # noqa: E402
from railload_ros.core.math_namespace import NUMPY  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.timing]

#: The requirement: the permit drops within this of a fault [s].
REQUIRED = 0.5
#: wheel_load_node is stopped before it is killed, so that the stop is watched on the
#: publisher that the watcher matched first, not next to a killed one still matched.
FAULTS = [("ingest_node", signal.SIGKILL), ("dynamics_node", signal.SIGKILL),
          ("wheel_load_node", signal.SIGSTOP), ("wheel_load_node", signal.SIGKILL),
          ("permit_node", signal.SIGSTOP), ("permit_node", signal.SIGKILL)]


@pytest.fixture(scope="module")
def run(install_space, tmp_path_factory, params):
    """The faults of :data:`FAULTS` in turn; (results, watched, params)."""
    rig = KillRig(params, bundled_bag("paper_cycle"), unique_namespace(),
                  tmp_path_factory.mktemp("permit"), install_space=install_space)
    results = []
    try:
        rig.start()
        for name, kind in FAULTS:
            # No process but the faulty one is ever started again: a restarted node
            # that gets no input leaves the permit false, and the test fails here.
            assert rig.wait_permitted(90.0), f"no permit before {kind.name} of {name}\n" \
                + rig.logs()
            results.append(rig.fault(name, kind))
            rig.recover(name, kind)
        assert rig.wait_permitted(90.0), "no permit after the faults\n" + rig.logs()
        assert rig.full_restarts == 0
        # One more lift-off of the cycle, watched without faults (the cycle is 25 s).
        rig.spin_until(lambda: False, 26.0)
    finally:
        rig.close()
    return results, rig.seen


def test_the_relay_opens_within_half_a_second_of_every_fault(run, params):
    results, _ = run
    bound = max(params.deadline, params.input_timeout) + params.deadline / 10.0
    assert [(r.node, r.signal_name) for r in results] == [(n, k.name) for n, k in FAULTS]
    for result in results:
        print(f"{result.signal_name} {result.node}: relay open after "
              f"{result.relay_open * 1e3:.0f} ms, permit False after "
              f"{result.permit_drop * 1e3:.0f} ms (QoS bound {bound * 1e3:.0f} ms)")
        assert result.relay_open <= REQUIRED, result
        if result.node != "permit_node":   # a dead permit_node sends no False
            assert result.permit_drop <= REQUIRED, result


def test_a_plain_subscriber_gets_the_deadline_and_liveliness_events(run):
    results, seen = run
    checked = 0
    for result in results:
        if result.node != "wheel_load_node":
            continue
        print(f"{result.signal_name} wheel_load_node: deadline missed after "
              f"{result.deadline_missed * 1e3:.0f} ms, liveliness lost after "
              f"{result.liveliness_lost * 1e3:.0f} ms")
        assert result.deadline_missed <= REQUIRED, result
        assert result.liveliness_lost <= REQUIRED, (result, seen.liveliness)
        checked += 1
    assert checked == 2


def test_the_permit_is_never_true_while_the_truth_has_a_wheel_at_the_limit(run, params):
    _, seen = run
    truth_stamps = np.array([stamp for _, stamp, _, _ in seen.truth])
    force = np.array([f for _, _, f, _ in seen.truth])
    torque = np.array([m for _, _, _, m in seen.truth])
    q = np.stack(wheel_loads(params, tuple(force.T), tuple(torque.T), NUMPY).q, axis=1)
    low = {float(s) for s in truth_stamps[~(q > params.min_wheel_load).all(axis=1)]}
    permit_times = np.array([t for t, _ in seen.permit])
    permit_values = [value for _, value in seen.permit]
    checked = 0
    for received, stamp, lift_off in seen.state:
        if stamp not in low:
            continue
        latest = int(np.searchsorted(permit_times, received, side="right")) - 1
        assert latest >= 0 and permit_values[latest] is False, (
            f"permit True while the truth has a wheel at the limit (stamp {stamp:.3f})")
        assert lift_off == 1.0
        checked += 1
    print(f"{checked} samples with a true wheel load at or below the limit, "
          f"{len(low)} in the truth received; the permit was False at every one")
    assert checked > 0
