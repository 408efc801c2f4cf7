# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The README and the docs against the code: topics, parameters, tables and commands.

The README is the landing page (at most :data:`README_LIMIT` bytes); the tables it does
not hold live in docs/ and are checked there.  Every topic a node publishes or
subscribes to is in the README's topic tables and back; every parameter a node declares
is in docs/parameters.md and back; the machine-parameter table there is exactly what
tools/readme_tables.py generates from config/excavator_17t.yaml; every relative link of
the README and the docs leads to a file; and the example commands of docs/offline.md
work as written.
"""

from __future__ import annotations

import gc
import re
import shlex
import sys
from pathlib import Path

import pytest

from railload_ros.core.names import PRESSURE_LINES, WHEELS

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text()
DOCS = REPO / "docs"
PARAMETERS_DOC = (DOCS / "parameters.md").read_text()
OFFLINE_DOC = (DOCS / "offline.md").read_text()
#: The landing page stays short: install, run, topics, links.
README_LIMIT = 12 * 1024
sys.path.insert(0, str(REPO / "tools"))
import readme_tables  # noqa: E402

from support.cli import run_in_process  # noqa: E402

#: Topics and parameters every rclpy node has, not ours to document.
ROS_OWN_TOPICS = {"/rosout", "/parameter_events"}
ROS_OWN_PARAMETERS = {"use_sim_time", "start_type_description_service"}


def _section(title: str, text: str = README) -> str:
    """The text (README by default) from the heading ``title`` to the next heading of
    its level."""
    match = re.search(rf"^(#+) {re.escape(title)}\s*$", text, flags=re.M)
    assert match, f"no section '{title}'"
    level = len(match.group(1))
    rest = text[match.end():]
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


def test_the_readme_is_a_landing_page():
    size = len(README.encode("utf-8"))
    assert size <= README_LIMIT, f"README.md is {size} bytes, more than {README_LIMIT}"
    for section in ("Quick start", "Install on a real ROS 2 Jazzy machine", "Run it",
                    "Topics and frames", "Development and tests"):
        assert _section(section).strip(), section


#: The tables the README does not hold, and where they are (each one checked below or
#: by its own test).
MOVED_TABLES = {
    "docs/parameters.md": ("Parameters of the machine (`config/excavator_17t.yaml`)",
                           "bag_replay parameters", "Node parameters"),
    "docs/what_happens_when.md": (),
    "docs/performance.md": (),
    "docs/offline.md": ("Offline tools (`railload`)",),
    "docs/interfaces.md": ("Inputs", "Outputs"),
}


def test_every_table_the_readme_drops_is_reachable_from_it():
    for doc, sections in MOVED_TABLES.items():
        assert f"]({doc})" in README, f"README does not link {doc}"
        text = (REPO / doc).read_text()
        assert re.search(r"^\|.*\|$", text, flags=re.M), f"{doc} has no table"
        for title in sections:
            assert re.search(r"^\| ", _section(title, text), flags=re.M), (doc, title)


def _relative_links(text: str) -> list[str]:
    links = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", text)
    return [link for link in links if not re.match(r"^[a-z]+:", link)]


def test_every_relative_link_of_the_readme_and_the_docs_leads_to_a_file():
    for path in [REPO / "README.md", *sorted(DOCS.glob("*.md"))]:
        for link in _relative_links(path.read_text()):
            assert (path.parent / link).exists(), f"{path.relative_to(REPO)}: {link}"


def test_the_parameter_table_is_generated_from_the_yaml():
    assert readme_tables.block() in PARAMETERS_DOC, (
        "docs/parameters.md's parameter table is stale: run PYTHONPATH=. python "
        "tools/readme_tables.py --write")


@pytest.fixture(scope="module")
def suite_nodes():
    """The nodes, in-process in a private context (bag_replay not started)."""
    rclpy = pytest.importorskip("rclpy")
    from rclpy.context import Context

    from railload_ros.nodes.dynamics import DynamicsNode
    from railload_ros.nodes.ingest import IngestNode
    from railload_ros.nodes.markers import MarkersNode
    from railload_ros.nodes.permit_node import PermitNode
    from railload_ros.nodes.replay import BagReplayNode
    from railload_ros.nodes.wheel_load import WheelLoadNode

    context = Context()
    rclpy.init(context=context)
    nodes = []
    try:
        nodes = [IngestNode(context=context), DynamicsNode(context=context),
                 WheelLoadNode(context=context), MarkersNode(context=context),
                 PermitNode(context=context),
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
        gc.collect()  # frees the DDS participant now (see test/support/ros_harness.py)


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
def test_every_parameter_in_the_code_is_in_the_docs_and_back(suite_nodes):
    in_code = set()
    for node in suite_nodes:
        in_code |= {name for name in node._parameters if name not in ROS_OWN_PARAMETERS}
    in_docs = set()
    for title in MOVED_TABLES["docs/parameters.md"]:
        in_docs |= _first_column(_section(title, PARAMETERS_DOC))
    assert in_code - in_docs == set(), "parameters docs/parameters.md does not describe"
    assert in_docs - in_code == set(), "parameters docs/parameters.md names but no node has"


def _example_commands() -> list[str]:
    """The shell block after 'For example' in the offline-tools section of the docs."""
    text = _section("Offline tools (`railload`)", OFFLINE_DOC)
    block = re.search(r"For example.*?```sh\n(.*?)```", text, flags=re.S)
    assert block, "README has no example block of railload commands"
    return [line for line in block.group(1).splitlines() if line.strip()]


@pytest.mark.slow
def test_the_readme_example_commands_work_as_written(tmp_path, monkeypatch, capfd):
    """Run the documented railload examples in order, as written (``main(argv)`` in this
    process; the installed executable: test/cli/test_installed_commands.py), in a fresh
    folder that holds the bundled bags (the commands' relative paths)."""
    (tmp_path / "bags").symlink_to(REPO / "bags")
    monkeypatch.chdir(tmp_path)
    for command in _example_commands():
        words = shlex.split(command)
        assert words[0] == "railload"
        done = run_in_process(capfd, *words[1:])
        assert done.returncode == 0, f"{command}\n{done.stderr[-2000:]}"
    assert (tmp_path / "out" / "paper_cycle.csv").stat().st_size > 100_000
    assert (tmp_path / "out" / "figures" / "cycle.png").is_file()
    assert (tmp_path / "out" / "excavator.urdf").read_text().startswith("<?xml")


def test_the_readme_names_both_commands_first():
    quick = _section("Quick start")
    assert "make demo" in quick and "make test" in quick
    assert README.index("make demo") < README.index("## What it does")
