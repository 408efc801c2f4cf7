"""The README against the code: topics, parameters, tables and commands.

Every topic a node publishes or subscribes to, and every parameter it declares, must be
in the README, and every topic and parameter the README names must exist in the code.
The machine-parameter table must be exactly what tools/readme_tables.py generates from
config/excavator_17t.yaml, and the README's example commands must work as written.
"""

from __future__ import annotations

import gc
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from railload_ros.core.names import PRESSURE_LINES, WHEELS

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text()
sys.path.insert(0, str(REPO / "tools"))
import readme_tables  # noqa: E402

#: Topics and parameters every rclpy node has, not ours to document.
ROS_OWN_TOPICS = {"/rosout", "/parameter_events"}
ROS_OWN_PARAMETERS = {"use_sim_time", "start_type_description_service"}


def _section(title: str) -> str:
    """The README text from the heading ``title`` to the next heading of its level."""
    match = re.search(rf"^(#+) {re.escape(title)}\s*$", README, flags=re.M)
    assert match, f"README has no section '{title}'"
    level = len(match.group(1))
    rest = README[match.end():]
    end = re.search(rf"^#{{1,{level}}} ", rest, flags=re.M)
    return rest[:end.start()] if end else rest


def _first_column(text: str) -> set[str]:
    """Backticked names in the first column of the markdown tables of ``text``."""
    names = set()
    for line in text.splitlines():
        match = re.match(r"^\| `([^`]+)` \|", line)
        if match:
            names.add(match.group(1))
    return names


def _expand(name: str) -> set[str]:
    """``pressure/<line>`` and ``wheel/<x>/...`` stand for one topic per line or wheel."""
    if "<line>" in name:
        return {name.replace("<line>", line) for line in PRESSURE_LINES}
    if "<x>" in name:
        return {name.replace("<x>", wheel) for wheel in WHEELS}
    return {name}


def _readme_topics() -> set[str]:
    names = set()
    for title in ("Subscribed topics", "Published topics"):
        for name in _first_column(_section(title)):
            names |= _expand(name)
    return {name.lstrip("/") if name != "/diagnostics" else name for name in names}


def test_the_what_happens_when_table_is_the_fail_safe_document():
    assert readme_tables.failsafe_block() in README, (
        "README's 'What happens when' section is stale: run PYTHONPATH=. python "
        "tools/readme_tables.py --write")


def test_the_parameter_table_is_generated_from_the_yaml():
    assert readme_tables.block() in README, (
        "README's parameter table is stale: run PYTHONPATH=. python tools/readme_tables.py "
        "--write")


@pytest.fixture(scope="module")
def suite_nodes():
    """The five nodes, in-process in a private context (bag_replay not started)."""
    rclpy = pytest.importorskip("rclpy")
    from rclpy.context import Context

    from railload_ros.nodes.dynamics import DynamicsNode
    from railload_ros.nodes.ingest import IngestNode
    from railload_ros.nodes.permit import PermitNode
    from railload_ros.nodes.replay import BagReplayNode
    from railload_ros.nodes.wheel_load import WheelLoadNode

    context = Context()
    rclpy.init(context=context)
    nodes = []
    try:
        nodes = [IngestNode(context=context), DynamicsNode(context=context),
                 WheelLoadNode(context=context), PermitNode(context=context),
                 BagReplayNode(context=context, autostart=False, parameter_overrides=[
                     rclpy.parameter.Parameter("bag_path", value=str(REPO / "bags" /
                                                                     "paper_cycle")),
                     rclpy.parameter.Parameter("play_truth", value=True)])]
        yield nodes
    finally:
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown(context=context)
        del nodes
        gc.collect()  # frees the DDS participant now (see test/nodes/conftest.py)


@pytest.mark.ros
def test_every_topic_in_the_code_is_in_the_readme_and_back(suite_nodes):
    in_code = set()
    for node in suite_nodes:
        for endpoint in list(node.publishers) + list(node.subscriptions):
            name = endpoint.topic_name
            if name not in ROS_OWN_TOPICS:
                in_code.add(name if name == "/diagnostics" else name.lstrip("/"))
    in_readme = _readme_topics()
    assert in_code - in_readme == set(), "topics the README does not describe"
    assert in_readme - in_code == set(), "topics the README names but no node has"


@pytest.mark.ros
def test_every_parameter_in_the_code_is_in_the_readme_and_back(suite_nodes):
    in_code = set()
    for node in suite_nodes:
        in_code |= {name for name in node._parameters if name not in ROS_OWN_PARAMETERS}
    in_readme = (_first_column(_section("Parameters of the machine "
                                        "(`config/excavator_17t.yaml`)"))
                 | _first_column(_section("bag_replay parameters")))
    assert in_code - in_readme == set(), "parameters the README does not describe"
    assert in_readme - in_code == set(), "parameters the README names but no node has"


def _example_commands() -> list[str]:
    """The shell block after 'For example' in the offline-tools section."""
    text = _section("Offline tools (`railload`)")
    block = re.search(r"For example.*?```sh\n(.*?)```", text, flags=re.S)
    assert block, "README has no example block of railload commands"
    return [line for line in block.group(1).splitlines() if line.strip()]


@pytest.mark.slow
def test_the_readme_example_commands_work_as_written(tmp_path, install_space, install_env):
    """Run the README's railload examples in order, as written, in a fresh folder that
    holds the bundled bags (the commands' relative paths)."""
    (tmp_path / "bags").symlink_to(REPO / "bags")
    env = dict(install_env)
    env["PATH"] = os.pathsep.join([str(install_space / "lib" / "railload_ros"),
                                   env.get("PATH", "")])
    for command in _example_commands():
        assert shlex.split(command)[0] == "railload"
        done = subprocess.run(command, shell=True, cwd=tmp_path, env=env,
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, f"{command}\n{done.stderr[-2000:]}"
    assert (tmp_path / "out" / "paper_cycle.csv").stat().st_size > 100_000
    assert (tmp_path / "out" / "figures" / "cycle.png").is_file()
    assert (tmp_path / "out" / "excavator.urdf").read_text().startswith("<?xml")


def test_the_readme_names_both_commands_first():
    quick = _section("Quick start")
    assert "make demo" in quick and "make test" in quick
    assert README.index("make demo") < README.index("## What it does")
