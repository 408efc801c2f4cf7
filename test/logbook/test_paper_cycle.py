# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The paper cycle replayed through the suite with logbook_node and cab_display_node:

* ``railload logbook`` lists the alarm of 2.3-3.3 s with its wheel and smallest Q (held
  to the offline chain, Chain.batch causal, on the same recording) and ``--csv`` writes
  the same records; the weighed cycle is in it;
* the cab page in headless Chromium shows, for the stamp it names, the wheel loads, the
  alarm and the payload the topics carried at that stamp; a screenshot during the alarm;
* once the suite is killed the page shows NO DATA within 0.5 s (the bound of issue 24).
"""

from __future__ import annotations

import csv
import io
from collections import defaultdict
import math
import os
import re
import shutil
import signal
import threading
import time

import pytest

pytest.importorskip("rclpy")
pytest.importorskip("websocket")

from geometry_msgs.msg import InertiaStamped, WrenchStamped  # noqa: E402
from railload_msgs.msg import AlarmState  # noqa: E402

from support.bags import bundled_bag  # noqa: E402
from support.cab_browser import Browser, chromium_path, shown  # noqa: E402
from support.failsafe_rig import LOADED_SUITE, flat_with, params_file  # noqa: E402
from support.failsafe_rig import unique_namespace  # noqa: E402
from railload_ros.nodes.alarm_state import INDEX, state_rows  # noqa: E402
from railload_ros.nodes.messages import stamp_key, stamp_seconds  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.timing]

#: The bound of issue 24: NO DATA within this long after the suite is gone [s].
NO_DATA_BOUND = 0.5
#: Where the screenshot of the page during the alarm goes besides tmp_path (docs/).
SCREENSHOT_VARIABLE = "RAILLOAD_CAB_SCREENSHOT"


def _key_text(key) -> str:
    return f"{key[0]}.{key[1]:09d}"


def _during_lift_off(view: dict) -> bool:
    """The page shows the lift-off alarm (not an unknown load) with every wheel load."""
    return (view["alarm"] == "LIFT-OFF ALARM" and view["freshness"] == "live"
            and all(q is not None for q in view["q"].values())
            and view["detail"].startswith(("lift off", "tipping")))


@pytest.fixture
def browser(tmp_path):
    if chromium_path() is None:
        pytest.fail("chromium is not installed (make chromium, or apt-get install chromium)")
    started = Browser(tmp_path / "chromium")
    try:
        yield started
    finally:
        started.close()


def test_the_logbook_and_the_cab_page_of_a_replayed_paper_cycle(processes, harness,
                                                                 browser, tmp_path,
                                                                 flat_params, railload):
    from railload_ros.analysis.sensor_arrays import load_recording
    from railload_ros.core.chain import Chain
    from railload_ros.core.params import params_from_flat

    bag = bundled_bag("paper_cycle")
    flat = flat_with(flat_params, **LOADED_SUITE)
    path = params_file(tmp_path / "params.yaml", flat)
    namespace = unique_namespace()
    folder = tmp_path / "logbook"
    ros = ["--ros-args", "--params-file", str(path), "-r", f"__ns:={namespace}"]
    logbook = processes.start("logbook_node", *ros, "-p", f"folder:={folder}")
    cab = processes.start("cab_display_node", *ros, "-p", "address:=127.0.0.1",
                          "-p", "port:=0")
    assert processes.wait_for_line("cab_display_node", "cab display ready at", 60.0), \
        processes.summary()
    port = int(re.search(r"http://127\.0\.0\.1:(\d+)/",
                         processes.log("cab_display_node")).group(1))
    # The page before the suite runs (wheel_load_node's lift_off heartbeat, True from its
    # start on, makes the page live as soon as the cab hears it).
    browser.open(f"http://127.0.0.1:{port}/")
    assert harness.spin_until(lambda: browser.evaluate("document.readyState") == "complete",
                              timeout=30.0)
    assert shown(browser)["alarm"] == "NO DATA"   # nothing from the suite yet
    suite = [processes.start(name, *ros)
             for name in ("ingest_node", "dynamics_node", "wheel_load_node", "permit_node")]
    assert processes.wait_for_line("logbook_node", "logbook_node ready", 60.0)

    # What the topics carry, by stamp.
    # (a stamp may come twice: the input watchdog sends the last sample's stamp again
    # with the load unknown)
    loads = {w: defaultdict(list) for w in "abcd"}
    subscriptions = []
    for wheel in "abcd":
        subscriptions.append(harness.driver.create_subscription(
            WrenchStamped, f"{namespace}/wheel/{wheel}/load",
            lambda m, w=wheel: loads[w][stamp_key(m.header.stamp)].append(
                -m.wrench.force.z), 5000))
    states, payloads = defaultdict(list), {}
    subscriptions.append(harness.driver.create_subscription(
        AlarmState, f"{namespace}/alarm/state",
        lambda m: states[stamp_key(m.header.stamp)].append(state_rows([m])[0].tolist()),
        5000))
    subscriptions.append(harness.driver.create_subscription(
        InertiaStamped, f"{namespace}/payload",
        lambda m: payloads.__setitem__(stamp_seconds(m.header.stamp), m.inertia.m), 1000))
    assert harness.spin_until(lambda: all(s.get_publisher_count() >= 1
                                          for s in subscriptions), timeout=60.0), \
        "this process did not meet the suite's outputs"
    # Every link inside the suite in this process's graph before the replay: a topic,
    # its subscribers (the suite's nodes, the page's, this process's).
    links = {"joint_states": 1, "load/total": 1, "load/static": 1, "wheel/a/load": 2,
             "alarm/state": 4, "payload": 3, "motion_permit": 2}

    def linked() -> dict[str, tuple[int, int]]:
        return {topic: (harness.driver.count_publishers(f"{namespace}/{topic}"),
                        harness.driver.count_subscribers(f"{namespace}/{topic}"))
                for topic in links}
    assert harness.spin_until(lambda: all(
        publishers >= 1 and subscribers >= links[topic]
        for topic, (publishers, subscribers) in linked().items()), timeout=60.0), linked()

    # Making the docs' screenshot: half speed, two seconds of lift-off to catch.
    rate = 0.5 if os.environ.get(SCREENSHOT_VARIABLE) else 1.0
    player = processes.start("bag_replay", *ros, "-p", f"bag_path:={bag}", "-p", f"rate:={rate}",
                             "-p", "wait_for_subscribers:=60.0")   # ingest_node's
    views = []
    screenshot = tmp_path / "cab_display.png"
    screenshot_held = False
    # The harness spins in a thread of its own, so that this process keeps up with the
    # topics while it waits for the browser.
    spinning = threading.Event()
    spinning.set()

    def spin():
        while spinning.is_set():
            harness.executor.spin_once(timeout_sec=0.01)

    spinner = threading.Thread(target=spin, daemon=True)
    spinner.start()
    while player.poll() is None:
        time.sleep(0.05)
        view = shown(browser)
        views.append(view)
        if not screenshot_held and _during_lift_off(view):
            browser.screenshot(screenshot)
            # held once the page still shows it after the capture (else the next one)
            screenshot_held = _during_lift_off(shown(browser))
    assert player.returncode == 0, processes.summary()
    assert "fewer than" not in processes.log("bag_replay"), processes.summary()
    time.sleep(1.0)   # the last messages to this process
    spinning.clear()
    spinner.join()

    # The page against the topics at the stamp it shows.
    live = [v for v in views if v["freshness"] == "live" and v["stamp"]]
    from collections import Counter
    assert len(live) >= 20, (f"{len(live)} live views of {len(views)}: ", Counter(
        (v["freshness"], bool(v["stamp"]), v["alarm"]) for v in views))
    checked = alarms = unheard = 0
    for view in live:
        sec, nanosec = (int(part) for part in view["stamp"].split("."))
        key = (sec, nanosec)
        if key not in states or any(key not in loads[w] for w in "abcd"):
            unheard += 1    # a sample this process lost (counted, bounded below)
            continue
        for wheel in "abcd":
            shown_q = view["q"][wheel.upper()]
            assert any(shown_q == pytest.approx(q, abs=50.0) for q in loads[wheel][key]), \
                (wheel, view, loads[wheel][key])
        raised = [state[INDEX["lift_off"]] >= 0.5 for state in states[key]]
        if all(raised):
            assert view["alarm"] == "LIFT-OFF ALARM", (view, states[key])
            alarms += 1
        if view["alarm"] == "SAFE":    # never SAFE on a sample that raised the alarm
            assert not all(raised), (view, states[key])
        if view["payload_stamp"]:
            mass = payloads[float(view["payload_stamp"])]
            if math.isfinite(mass):
                assert view["payload_kg"] == pytest.approx(mass, abs=0.5)
        checked += 1
    assert unheard <= checked // 10, (
        f"{unheard} shown stamps not heard, {checked} checked; heard {len(states)} states, "
        f"{[len(loads[w]) for w in 'abcd']} wheel loads")
    assert alarms >= 1, "the page never showed the lift-off alarm"
    assert any(v["alarm"] == "SAFE" for v in live)
    assert any(v["payload_kg"] and v["payload_kg"] > 500 for v in live)
    # The screenshot is for the docs, not a check: on a busy machine the page may not be
    # looked at within the second of the lift-off.
    if screenshot.exists() and os.environ.get(SCREENSHOT_VARIABLE):
        shutil.copyfile(screenshot, os.environ[SCREENSHOT_VARIABLE])

    # The suite killed: NO DATA within the bound, by the page's own clock and ours.
    # The page notes (data-nodata-since, its Date.now()) when it turned to NO DATA; this
    # process's clock is the same computer's.
    for process in suite:
        os.killpg(process.pid, signal.SIGKILL)
    killed = time.time()
    while shown(browser)["alarm"] != "NO DATA":
        assert time.time() - killed < 3.0, "the page still shows the suite's state"
        time.sleep(0.01)
    first_no_data = float(browser.evaluate("document.body.dataset.nodataSince")) / 1e3 \
        - killed
    assert 0.0 <= first_no_data <= NO_DATA_BOUND, first_no_data
    # the figure of docs/logbook.md (the railload fixture captures this test's output)
    (tmp_path / "no_data_after_kill.txt").write_text(f"{first_no_data:.3f}\n")
    assert processes.stop(cab) == 0, processes.summary()
    assert processes.stop(logbook) == 0, processes.summary()

    # The logbook: the lift-off alarm as the offline chain has it.
    params = params_from_flat(flat)
    stamps, strokes, pressures = load_recording(bag, params)
    batch = Chain(params).batch(stamps, strokes, pressures, causal=True)
    lifted = batch.lift_off.astype(bool)
    t0 = float(stamps[0])
    edges = [i for i in range(1, len(stamps)) if lifted[i] != lifted[i - 1]]
    start, end = next((a, b) for a, b in zip(edges, edges[1:])
                      if lifted[a] and stamps[a] - t0 > 1.0)
    assert stamps[start] - t0 == pytest.approx(2.3, abs=0.05)
    assert stamps[end] - t0 == pytest.approx(3.3, abs=0.05)
    q = batch.q
    listing = railload("logbook", str(folder), "--kind", "alarm_end")
    assert listing.returncode == 0, listing.stderr
    exported = railload("logbook", str(folder), "--kind", "alarm_end", "--csv", "-")
    assert exported.returncode == 0, exported.stderr
    rows = list(csv.DictReader(io.StringIO(exported.stdout)))
    lines = listing.stdout.splitlines()
    assert [int(r["seq"]) for r in rows] == [int(line.split()[0][1:]) for line in lines]
    # The lift-off episode (a loaded machine may add episodes of unknown load).
    (row,) = [r for r in rows if "lift_off" in r["reasons"].split(",")]
    assert float(row["start"]) == pytest.approx(float(stamps[start]), abs=1e-3)
    assert float(row["end"]) == pytest.approx(float(stamps[end]), abs=1e-3)
    line = next(line for line in lines if line.startswith(f"#{row['seq']} "))
    assert f"wheel={row['wheel']}" in line and "min_q=" in line
    window = q[start:end]
    assert float(row["min_q"]) == pytest.approx(float(window.min()), abs=1.0)
    assert row["wheel"] == "ABCD"[int(window.min(axis=0).argmin())]
    # ... and the weighed cycle of the paper's 900 kg
    cycles = railload("logbook", str(folder), "--kind", "cycle", "--csv", "-")
    (cycle,) = list(csv.DictReader(io.StringIO(cycles.stdout)))
    assert float(cycle["payload"]) == pytest.approx(900.0, abs=45.0)
    assert railload("logbook", str(folder), "--verify").returncode == 0
