# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""launch/railload.launch.py: read with ast (launch is not needed), built if launch is there.

The static checks follow what the launch file hands to launch_ros: which executables of
which package it starts, with which parameter file, in which namespace, and which
arguments a user can set.
"""

from __future__ import annotations

import ast
import importlib.util
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent
LAUNCH_FILE = REPO_ROOT / "launch" / "railload.launch.py"
PACKAGE = "railload_ros"
SUITE = ("ingest_node", "dynamics_node", "wheel_load_node")
ARGUMENTS = ("namespace", "params_file", "bag", "frame_prefix", "use_sim_time", "respawn")


@pytest.fixture(scope="module")
def tree() -> ast.Module:
    return ast.parse(LAUNCH_FILE.read_text(encoding="utf-8"), filename=str(LAUNCH_FILE))


def _module_constants(tree: ast.Module) -> dict[str, object]:
    """Module-level ``NAME = <literal>`` assignments."""
    constants = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and len(node.targets) == 1 \
                and isinstance(node.targets[0], ast.Name):
            try:
                constants[node.targets[0].id] = ast.literal_eval(node.value)
            except ValueError:
                pass
    return constants


def _value(node: ast.AST, tree: ast.Module):
    """A literal, or a module constant by name (None if neither)."""
    if isinstance(node, ast.Name):
        return _module_constants(tree).get(node.id)
    try:
        return ast.literal_eval(node)
    except ValueError:
        return None


def _calls(tree: ast.Module, name: str) -> list[ast.Call]:
    return [node for node in ast.walk(tree) if isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name) and node.func.id == name]


def _keyword(call: ast.Call, name: str) -> ast.AST | None:
    return next((k.value for k in call.keywords if k.arg == name), None)


def _executables(call: ast.Call, tree: ast.Module) -> list[str]:
    """The executable(s) of one Node(...): a literal, or the loop variable of the
    comprehension the call sits in."""
    node = _keyword(call, "executable")
    value = _value(node, tree)
    if isinstance(value, str):
        return [value]
    assert isinstance(node, ast.Name), ast.dump(node)
    for comprehension in ast.walk(tree):
        if isinstance(comprehension, (ast.ListComp, ast.GeneratorExp)) \
                and any(c is call for c in ast.walk(comprehension.elt)):
            for generator in comprehension.generators:
                if isinstance(generator.target, ast.Name) and generator.target.id == node.id:
                    return list(_value(generator.iter, tree))
    raise AssertionError(f"cannot resolve executable {node.id}")


def _package_nodes(tree: ast.Module) -> dict[str, ast.Call]:
    """Executable -> its Node(...) call, for the nodes of this package."""
    nodes = {}
    for call in _calls(tree, "Node"):
        if _value(_keyword(call, "package"), tree) == PACKAGE:
            for executable in _executables(call, tree):
                nodes[executable] = call
    return nodes


def _arguments(tree: ast.Module) -> dict[str, ast.Call]:
    return {_value(call.args[0], tree): call for call in _calls(tree, "DeclareLaunchArgument")}


def _names_launch_configuration(node: ast.AST, name: str, tree: ast.Module) -> bool:
    """``node`` is LaunchConfiguration(name) or a local variable assigned from it."""
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) \
            and node.func.id == "LaunchConfiguration":
        return _value(node.args[0], tree) == name
    if isinstance(node, ast.Name):
        for assign in ast.walk(tree):
            if isinstance(assign, ast.Assign) and any(
                    isinstance(t, ast.Name) and t.id == node.id for t in assign.targets):
                return _names_launch_configuration(assign.value, name, tree)
    return False


def test_it_is_a_launch_file(tree):
    functions = [n.name for n in tree.body if isinstance(n, ast.FunctionDef)]
    assert "generate_launch_description" in functions
    imported = {alias.name for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)
                for alias in node.names}
    assert {"LaunchDescription", "DeclareLaunchArgument", "LaunchConfiguration",
            "PathJoinSubstitution", "Node", "FindPackageShare"} <= imported


def test_starts_the_suite_and_the_replay_of_this_package(tree, console_scripts):
    nodes = _package_nodes(tree)
    assert set(SUITE) <= set(nodes)
    assert "bag_replay" in nodes
    assert set(nodes) <= set(console_scripts), "every executable is a console script"


def test_every_node_gets_the_parameter_file_and_the_namespace(tree):
    for executable, call in _package_nodes(tree).items():
        parameters = _keyword(call, "parameters")
        assert isinstance(parameters, ast.List), executable
        assert _names_launch_configuration(parameters.elts[0], "params_file", tree), executable
        assert _names_launch_configuration(_keyword(call, "namespace"), "namespace", tree), \
            executable


def test_default_parameter_file_is_the_installed_config(tree):
    default = _keyword(_arguments(tree)["params_file"], "default_value")
    assert isinstance(default, ast.Call) and default.func.id == "PathJoinSubstitution"
    parts = default.args[0].elts
    assert isinstance(parts[0], ast.Call) and parts[0].func.id == "FindPackageShare"
    assert _value(parts[0].args[0], tree) == PACKAGE
    assert [_value(p, tree) for p in parts[1:]] == ["config", "excavator_17t.yaml"]
    assert (REPO_ROOT / "config" / "excavator_17t.yaml").is_file()


def test_arguments_namespace_and_bag_default_to_empty(tree):
    arguments = _arguments(tree)
    assert set(ARGUMENTS) <= set(arguments)
    for name in ("namespace", "bag"):
        assert _value(_keyword(arguments[name], "default_value"), tree) == ""
    for name, call in arguments.items():
        assert _value(_keyword(call, "description"), tree), f"{name} has a description"


def test_replay_runs_only_with_a_bag_and_gets_its_path(tree):
    replay = _package_nodes(tree)["bag_replay"]
    condition = _keyword(replay, "condition")
    assert condition is not None
    assert any(_names_launch_configuration(n, "bag", tree) for n in ast.walk(condition))
    assert "bag_path" in ast.unparse(_keyword(replay, "parameters"))
    for executable in SUITE:   # the compute nodes always run
        assert _keyword(_package_nodes(tree)[executable], "condition") is None


def test_robot_state_publisher_is_optional_and_gets_the_urdf(tree):
    publishers = [call for call in _calls(tree, "Node")
                  if _value(_keyword(call, "package"), tree) == "robot_state_publisher"]
    assert len(publishers) == 1
    call = publishers[0]
    assert _keyword(call, "condition") is not None
    text = ast.unparse(call) + ast.unparse(tree)
    assert "robot_description" in ast.unparse(_keyword(call, "parameters"))
    assert "'railload'" in text and "urdf --params" in text
    assert "' --frame-prefix='" in text and "' --parent-frame='" in text


def _dict_keys(node: ast.AST, tree: ast.Module) -> set[str]:
    """Keys of a dict literal, or of the dict a local name was assigned (``**`` too)."""
    if isinstance(node, ast.Name):
        for assign in ast.walk(tree):
            if isinstance(assign, ast.Assign) and any(
                    isinstance(t, ast.Name) and t.id == node.id for t in assign.targets):
                return _dict_keys(assign.value, tree)
        return set()
    if not isinstance(node, ast.Dict):
        return set()
    keys = set()
    for key, value in zip(node.keys, node.values):
        keys |= _dict_keys(value, tree) if key is None else {_value(key, tree)}
    return keys


def test_every_node_gets_the_frame_prefix_and_use_sim_time(tree):
    publishers = [call for call in _calls(tree, "Node")
                  if _value(_keyword(call, "package"), tree) == "robot_state_publisher"]
    for call in [*_package_nodes(tree).values(), *publishers]:
        keys = set()
        for item in _keyword(call, "parameters").elts:
            keys |= _dict_keys(item, tree)
        assert "use_sim_time" in keys, ast.unparse(call)[:80]
        if call in publishers:
            # The prefix is in the URDF's link names: a frame_prefix here would double it.
            assert "frame_prefix" not in keys, ast.unparse(call)[:80]
        elif call is not _package_nodes(tree)["bag_replay"]:
            assert "frame_prefix" in keys, ast.unparse(call)[:80]


def test_every_node_of_the_package_respawns_when_asked(tree):
    assert _value(_keyword(_arguments(tree)["respawn"], "default_value"), tree) == "false"
    for executable, call in _package_nodes(tree).items():
        if executable == "bag_replay":   # ends with its bag: respawned, it would replay
            assert not [k for k in call.keywords if k.arg is None or "respawn" in k.arg]
            continue
        spread = [k.value for k in call.keywords if k.arg is None]
        assert len(spread) == 1, executable
        (mapping,) = [a.value for a in ast.walk(tree) if isinstance(a, ast.Assign)
                      and any(isinstance(t, ast.Name) and t.id == spread[0].id
                              for t in a.targets)]
        values = dict(zip((_value(k, tree) for k in mapping.keys), mapping.values))
        assert _names_launch_configuration(values["respawn"], "respawn", tree), executable
        assert 0.0 < _value(values["respawn_delay"], tree) <= 1.0, executable


def test_the_fastdds_profile_can_be_turned_off_from_the_launch(tree):
    (call,) = _calls(tree, "SetEnvironmentVariable")
    assert _value(call.args[0], tree) == "RAILLOAD_FASTDDS_PROFILE"
    from railload_ros.nodes.runtime import PROFILE_SWITCH
    assert PROFILE_SWITCH == "RAILLOAD_FASTDDS_PROFILE"
    assert _names_launch_configuration(call.args[1], "fastdds_profile", tree)


def test_builds_the_launch_description_if_launch_is_installed():
    # Not importorskip("launch"): the repository's launch/ folder imports as an empty
    # namespace package from the source tree.
    try:
        from launch import LaunchDescription
        from launch_ros.actions import Node
    except ImportError:
        pytest.skip("ROS 2 launch and launch_ros are not installed here")

    spec = importlib.util.spec_from_file_location("railload_launch", LAUNCH_FILE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    description = module.generate_launch_description()
    assert isinstance(description, LaunchDescription)
    declared = {argument.name for argument in description.get_launch_arguments()}
    assert set(ARGUMENTS) <= declared
    nodes = [entity for entity in description.entities if isinstance(entity, Node)]
    assert len(nodes) == len(SUITE) + 3   # markers, replay, robot_state_publisher
