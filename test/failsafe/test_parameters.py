# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Case 11: a bad parameter file; setting a read-only parameter at run time.

A parameter file with a missing key, a value of the wrong type, a negative mass, a rod
as wide as its piston or a wheelbase L <= 0 stops the node before it creates a single
publisher (so it cannot publish anything): in-process the constructor raises the
ParameterError naming the parameter; as a process the node exits with code 2 and one
line naming it.  A read-only (geometry) parameter set at run time, through the
parameter service as ``ros2 param set`` does, is refused, and the node goes on
computing with the value it had.

Already covered elsewhere and not repeated here: a missing ``boom.mass`` for the three
executables (test/nodes/test_suite_e2e.py::test_a_bad_parameter_file_stops_the_node_
with_one_line), several bad values on IngestNode and run-time validation of tunable
parameters (test/nodes/test_node_parameters.py).
"""

from __future__ import annotations

import pytest

pytest.importorskip("rclpy")

from rclpy.node import Node  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402

from support.failsafe_rig import flat_with, params_file, status_prefix  # noqa: E402
from support.failsafe_rig import unique_namespace  # noqa: E402
from railload_ros.core.params import ParameterError  # noqa: E402
from railload_ros.nodes.dynamics import DynamicsNode  # noqa: E402
from railload_ros.nodes.ingest import IngestNode  # noqa: E402
from railload_ros.nodes.parameters import machine_parameter_overrides  # noqa: E402
from railload_ros.nodes.wheel_load import WheelLoadNode  # noqa: E402

pytestmark = pytest.mark.ros

NODES = {"ingest_node": IngestNode, "dynamics_node": DynamicsNode,
         "wheel_load_node": WheelLoadNode}

#: (problem id, changes to the bundled file, the parameter the error must name).
PROBLEMS = [
    ("missing", {"alarm__min_wheel_load": None}, "alarm.min_wheel_load"),
    ("wrong_type", {"boom__mass": "heavy"}, "boom.mass"),
    ("negative_mass", {"stick__mass": -280.0}, "stick.mass"),
    ("rod_as_wide_as_piston", {"boom_cylinder__rod_diameter": 0.115},
     "boom_cylinder.rod_diameter"),
    ("wheelbase_zero", {"support__wheelbase": 0.0}, "support.wheelbase"),
    ("wheelbase_negative", {"support__wheelbase": -4.61}, "support.wheelbase"),
]


@pytest.mark.parametrize("node_name", NODES)
@pytest.mark.parametrize("problem, changes, named", PROBLEMS, ids=[p[0] for p in PROBLEMS])
def test_case11_a_bad_parameter_stops_the_node_before_any_publisher(
        harness, flat_params, monkeypatch, node_name, problem, changes, named):
    created = []
    real = Node.create_publisher

    def recording(self, *args, **kwargs):
        created.append(args[1] if len(args) > 1 else kwargs.get("topic"))
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Node, "create_publisher", recording)
    overrides = machine_parameter_overrides(flat_with(flat_params, **changes))
    with pytest.raises(ParameterError) as caught:
        NODES[node_name](context=harness.context, parameter_overrides=overrides)
    message = str(caught.value)
    assert f"'{named}'" in message and "\n" not in message
    assert caught.value.railload_logged
    # rclpy's own parameter-events publisher comes with every Node (nothing is declared,
    # so it publishes nothing either).
    ours = [topic for topic in created if topic != "/parameter_events"]
    assert ours == [], f"{node_name} created publishers {ours} before refusing"


@pytest.mark.slow
@pytest.mark.parametrize("problem, changes, named", PROBLEMS[1:],
                         ids=[p[0] for p in PROBLEMS[1:]])
def test_case11_the_executable_exits_2_with_one_line(processes, harness, tmp_path,
                                                     flat_params, problem, changes, named):
    from diagnostic_msgs.msg import DiagnosticArray
    from std_msgs.msg import Bool

    from railload_ros.nodes.qos import latched_qos

    node_name = list(NODES)[[p[0] for p in PROBLEMS].index(problem) % len(NODES)]
    namespace = unique_namespace()
    heard = []
    harness.driver.create_subscription(
        DiagnosticArray, "/diagnostics",
        lambda a: heard.extend(s for s in a.status
                               if s.name.startswith(status_prefix(namespace))), 10)
    alarms = []
    harness.driver.create_subscription(Bool, f"{namespace}/lift_off", alarms.append,
                                       latched_qos())
    path = params_file(tmp_path / f"{problem}.yaml", flat_with(flat_params, **changes))
    process = processes.start(node_name, "--ros-args", "--params-file", str(path),
                              "-r", f"__ns:={namespace}")
    deadline_ok = harness.spin_until(lambda: process.poll() is not None, timeout=30.0)
    assert deadline_ok, processes.summary()
    harness.spin_for(0.5)
    assert process.returncode == 2
    lines = processes.log(node_name).strip().splitlines()
    assert len(lines) == 1, lines
    assert f"'{named}'" in lines[0] and "Traceback" not in lines[0]
    assert heard == [] and alarms == []


READ_ONLY = [("support.wheelbase", 5.0), ("boom.mass", 2000.0),
             ("boom_cylinder.rod_diameter", 0.05), ("bucket.length", 2.0)]


def test_case11_read_only_parameters_are_refused_at_run_time(suite, harness):
    from rclpy.parameter_client import AsyncParameterClient

    suite.until_clear()
    q_before = suite.samples[-1].wheels.q
    for node in (suite.ingest, suite.dynamics, suite.wheels):
        client = AsyncParameterClient(harness.driver, node.get_fully_qualified_name())
        assert harness.spin_until(lambda: client.services_are_ready(), timeout=5.0)
        for name, value in READ_ONLY:
            before = node.get_parameter(name).value
            future = client.set_parameters([Parameter(name, value=value)])
            assert harness.spin_until(future.done, timeout=5.0)
            (result,) = future.result().results
            assert not result.successful, f"{node.get_name()} accepted {name} = {value}"
            assert "read-only" in result.reason.lower() or "read only" in result.reason.lower()
            assert node.get_parameter(name).value == before
        assert node.params.wheelbase != 5.0
    # ... and the suite computes on as before.
    suite.feed(20)
    assert not suite.samples[-1].lift_off
    assert suite.samples[-1].wheels.q == pytest.approx(q_before, rel=0.2)
