# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""nodes/runtime.py: the Fast DDS profile of the nodes (none for the recorder), and the
DDS participant of an in-process test."""

from __future__ import annotations

import argparse

import pytest

pytest.importorskip("rclpy")

from railload_ros.nodes.ingest import IngestNode  # noqa: E402

pytestmark = pytest.mark.ros


def _memory_policies(xml: str) -> dict[str, str]:
    """{'subscriber' | 'publisher': historyMemoryPolicy} of a profile's default profiles."""
    import xml.etree.ElementTree as ElementTree
    namespace = "{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}"
    profiles = ElementTree.fromstring(xml).find(f"{namespace}profiles")
    return {element.tag.removeprefix(namespace):
            element.find(f"{namespace}historyMemoryPolicy").text
            for element in profiles if element.get("is_default_profile") == "true"}


def test_the_nodes_run_under_the_profile_and_the_recorder_under_rmw_defaults(
        tmp_path, monkeypatch):
    """Nodes: FASTDDS_PROFILE (DYNAMIC readers: bounded memory under oversized
    messages; a 0.1 s heartbeat).  railload record: no profile, with which its reader
    of lift_off gets the latched state at matching (runtime.LATCHED_READER_PROFILE)."""
    from railload_ros.cli import record as record_cli
    from railload_ros.nodes import runtime

    assert _memory_policies(runtime.FASTDDS_PROFILE) == {
        "subscriber": "DYNAMIC", "publisher": "PREALLOCATED_WITH_REALLOC"}
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    environ: dict = {}
    path = runtime.use_fastdds_profile(environ)
    assert environ["FASTRTPS_DEFAULT_PROFILES_FILE"] == path
    assert environ["RMW_FASTRTPS_USE_QOS_FROM_XML"] == "1"
    assert open(path).read() == runtime.FASTDDS_PROFILE
    assert runtime.use_fastdds_profile(environ) == ""   # the environment's choice stays
    other: dict = {}
    assert open(runtime.use_fastdds_profile(other, profile="<dds/>")).read() == "<dds/>"

    # railload record runs through record.run_recorder, which sets no profile: neither
    # run_node (with its FASTDDS_PROFILE default) nor use_fastdds_profile is called.
    from railload_ros.nodes import record as record_node

    calls = []
    monkeypatch.setattr(runtime, "run_node", lambda *a, **kw: calls.append("run_node") or 0)
    monkeypatch.setattr(runtime, "use_fastdds_profile",
                        lambda *a, **kw: calls.append("use_fastdds_profile") or "")
    monkeypatch.setattr(record_node, "run_recorder",
                        lambda factory: calls.append("run_recorder") or 0)
    args = argparse.Namespace(out=str(tmp_path / "bag"), topics=None, storage="mcap",
                              duration=None, namespace=None)
    assert record_cli.run(args) == 0
    assert calls == ["run_recorder"] and runtime.LATCHED_READER_PROFILE is None
    assert "use_fastdds_profile" not in record_node.__dict__


def _udp_sockets() -> int:
    """UDP sockets this process holds (a Fast DDS participant opens several)."""
    import os
    inodes = set()
    for name in os.listdir("/proc/self/fd"):
        try:
            target = os.readlink(f"/proc/self/fd/{name}")
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    udp = set()
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            with open(table) as handle:
                udp |= {line.split()[9] for line in handle.readlines()[1:]}
        except OSError:
            continue
    return len(inodes & udp)


def test_an_ended_in_process_test_leaves_no_dds_participant_behind(harness):
    """The harness frees its context's participant when it closes: the in-process tests
    of a whole session must not pile participants up in the pytest process (beyond 32
    on the domain, processes started later stop discovering each other)."""
    Harness = type(harness)
    before = _udp_sockets()
    for _ in range(3):
        world = Harness()
        world.add(IngestNode(context=world.context))
        world.spin_for(0.05)
        assert _udp_sockets() > before      # the participant is there while it runs
        world.close()
        assert _udp_sockets() == before


def _announcement_period(rtps, namespace: str) -> float:
    """The participant's announcement period in a profile's ``rtps`` element [s]."""
    announcement = rtps.find(f"{namespace}builtin/{namespace}discovery_config/"
                             f"{namespace}leaseAnnouncement")
    return (int(announcement.find(f"{namespace}sec").text)
            + int(announcement.find(f"{namespace}nanosec").text) * 1e-9)


def test_the_nodes_talk_over_udp_only_with_the_reach_the_environment_asks():
    """No shared memory (a restarted reader can get nothing over it: use_udp_transport);
    LOCALHOST stays loopback-only, SUBNET gets UDPv4, and a user's choice stays."""
    import xml.etree.ElementTree as ElementTree

    from railload_ros.nodes import runtime

    environ = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    participant = runtime.use_udp_transport(environ)
    assert environ == {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}
    namespace = "{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}"
    for profile in (runtime.FASTDDS_PROFILE, None):
        tree = ElementTree.fromstring(runtime.with_participant(profile, participant))
        transport = tree.find(f"{namespace}profiles/{namespace}transport_descriptors/"
                              f"{namespace}transport_descriptor")
        assert transport.find(f"{namespace}type").text == "UDPv4"
        assert [a.text for a in transport.iter(f"{namespace}address")] == ["127.0.0.1"]
        rtps = tree.find(f"{namespace}profiles/{namespace}participant/{namespace}rtps")
        assert rtps.find(f"{namespace}useBuiltinTransports").text == "false"
        assert _announcement_period(rtps, namespace) == pytest.approx(runtime.ANNOUNCEMENT_PERIOD)
        if profile is not None:   # the publisher and subscriber profiles are kept
            kept = [e.tag.removeprefix(namespace) for e in tree.find(f"{namespace}profiles")
                    if e.tag.endswith(("publisher", "subscriber"))]
            assert sorted(kept) == ["publisher", "subscriber"]
    environ = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}
    participant = runtime.use_udp_transport(environ)
    assert environ["FASTDDS_BUILTIN_TRANSPORTS"] == "UDPv4"
    tree = ElementTree.fromstring(runtime.with_participant(None, participant))
    rtps = tree.find(f"{namespace}profiles/{namespace}participant/{namespace}rtps")
    assert _announcement_period(rtps, namespace) == pytest.approx(runtime.ANNOUNCEMENT_PERIOD)
    for mine in ({runtime.TRANSPORT_SWITCH: "shm"}, {"FASTDDS_BUILTIN_TRANSPORTS": "SHM"},
                 {"FASTRTPS_DEFAULT_PROFILES_FILE": "/x.xml"},
                 {"RMW_IMPLEMENTATION": "rmw_cyclonedds_cpp"}):
        environ = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", **mine}
        before = dict(environ)
        assert runtime.use_udp_transport(environ) == "" and environ == before


def test_a_new_publisher_makes_a_subscribing_node_announce_its_subscriptions_again(harness):
    """A suite node's subscription matched with a publisher of another participant (a
    process started again) makes and destroys a passing subscription
    (runtime.DiscoveryNudge: the new endpoint goes out with a discovery heartbeat, so
    the new participant asks at once for the subscriptions it missed); a publisher that
    goes away does not; the node keeps only its own subscriptions."""
    from dataclasses import dataclass

    import rclpy
    from rclpy.context import Context
    from sensor_msgs.msg import JointState

    from railload_ros.nodes.qos import sensor_qos
    from railload_ros.nodes.runtime import NUDGE_TOPIC, make_executor

    node = harness.add(IngestNode(context=harness.context))
    own = sorted(s.topic_name for s in node.subscriptions)
    assert node.discovery_nudge.count == 0
    other = Context()
    rclpy.init(context=other)
    try:
        executor = make_executor(other)
        sensor = rclpy.create_node("restarted_sensor", context=other)
        executor.add_node(sensor)
        sensor.create_publisher(JointState, "strokes", sensor_qos())

        def nudged() -> bool:
            executor.spin_once(timeout_sec=0.0)
            return node.discovery_nudge.count >= 1

        assert harness.spin_until(nudged, 10.0)
        sensor.destroy_node()
        executor.shutdown()
    finally:
        other.try_shutdown()
    assert sorted(s.topic_name for s in node.subscriptions) == own
    assert not any(NUDGE_TOPIC in s.topic_name for s in node.subscriptions)

    @dataclass
    class Status:
        current_count_change: int

    count = node.discovery_nudge.count
    node.discovery_nudge.matched(Status(current_count_change=-1))
    assert node.discovery_nudge.count == count


def test_no_discovery_nudge_on_a_subscription_with_a_liveliness_lease():
    """rmw_fastrtps 8.4 can deadlock a subscription with a matched event and a
    liveliness lease (nodes.parameters.nudges_safely): the heartbeat QoS of lift_off
    and motion_permit gets no nudge, the outputs' and the sensors' QoS do."""
    from railload_ros.core.params import load_params
    from railload_ros.nodes.heartbeat import heartbeat_qos
    from railload_ros.nodes.parameters import nudges_safely
    from railload_ros.nodes.qos import latched_qos, output_qos, sensor_qos

    assert not nudges_safely(heartbeat_qos(load_params()))
    assert all(nudges_safely(q) for q in (output_qos(), sensor_qos(), latched_qos(), 10))
