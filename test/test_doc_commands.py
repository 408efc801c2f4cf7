# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""No document calls a command that is not on the path of the install it describes.

Every shell block of README.md and docs/*.md (```sh, and the 4-space indented command
lines) is read command by command (split at ``&&``, ``||``, ``;``, ``|``, ``$(``; leading
``VAR=value`` and ``sudo`` skipped).  A block describes a ROS 2 Jazzy install after
``colcon build`` unless the line before it is ``<!-- install: repository -->`` (this
checkout with ``source .ci/env.sh``).  On a ROS install the commands are the system's,
ROS's and what ``source install/setup.bash`` puts on the PATH: ``railload`` is not there
(it is in ``lib/railload_ros``: ``ros2 run railload_ros railload``), nor anything of the
repository's ``.venv``.  ``ros2 run railload_ros X`` must name an installed executable and
``ros2 launch railload_ros F`` an installed launch file.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from support.install_space import console_script_names

REPO_ROOT = Path(__file__).resolve().parent.parent
DOCS = [REPO_ROOT / "README.md", *sorted((REPO_ROOT / "docs").glob("*.md"))]
REPOSITORY_MARK = "<!-- install: repository -->"

#: On the PATH of a Jazzy machine after `source /opt/ros/jazzy/setup.bash` and the
#: workspace's install/setup.bash: the shell's own, Debian's, ROS's tools.
ROS_INSTALL = {"sudo", "apt", "apt-get", "rosdep", "source", "mkdir", "cd", "git", "colcon",
               "ros2", "rviz2", "python3", "export", "echo", "for", "do", "done", "ls", "cat",
               "cp", "mv", "rm", "tar", "env", "set"}
#: Added in the repository after `source .ci/env.sh` (the .venv and install on PATH).
REPOSITORY = ROS_INSTALL | {"make", "python", "railload", "bash", "pytest"}
#: Words that start a command in an indented block (others there are prose or formulas).
COMMAND_WORDS = REPOSITORY | {"pip", "pip3", "ros2cli"}


def shell_blocks(path: Path) -> list[tuple[int, str, bool]]:
    """(first line number, text, describes the repository) of each shell block."""
    lines = path.read_text(encoding="utf-8").split("\n")
    blocks, fence, start, body = [], None, 0, []
    for number, line in enumerate(lines, 1):
        marked = number >= 2 and lines[number - 2].strip() == REPOSITORY_MARK
        if fence is None and line.startswith("```"):
            fence, start, body, repository = line[3:].strip(), number + 1, [], marked
            continue
        if fence is not None:
            if line.startswith("```"):
                if fence in ("sh", "bash", "shell", "console"):
                    blocks.append((start, "\n".join(body), repository))
                fence = None
            else:
                body.append(line)
            continue
        words = line.strip().split()
        if (line.startswith("    ") and words and not line.startswith("     ")
                and (words[0] in COMMAND_WORDS or "=" in words[0]
                     and words[0].split("=")[0].isupper())):
            text = line
            follow = number
            while text.endswith("\\") and follow < len(lines):
                text = text[:-1] + " " + lines[follow]
                follow += 1
            blocks.append((number, text, marked))
    return blocks


def commands(text: str) -> list[list[str]]:
    """The commands of a shell text: each as its words, comments and continuations out."""
    joined = re.sub(r"\\\n", " ", text)
    out = []
    for line in joined.split("\n"):
        line = re.sub(r"(^|\s)#.*$", "", line)
        line = line.replace("$(", " ; ").replace(")", " ; ").replace("`", " ; ")
        for part in re.split(r"&&|\|\||;|\|", line):
            try:
                words = shlex.split(part)
            except ValueError:
                words = part.split()
            while words and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*=.*", words[0]):
                words = words[1:]
            while words and words[0] in ("sudo", "env", "do", "then", "timeout"):
                words = words[1:]
            if words:
                out.append(words)
    return out


CASES = [(path, line, text, repository) for path in DOCS
         for line, text, repository in shell_blocks(path)]


def test_the_docs_have_shell_blocks_of_both_kinds():
    assert sum(1 for *_, repository in CASES if not repository) >= 10
    assert sum(1 for *_, repository in CASES if repository) >= 3


@pytest.mark.parametrize("path, line, text, repository", CASES,
                         ids=[f"{c[0].name}:{c[1]}" for c in CASES])
def test_every_command_is_on_the_path_of_its_install(path, line, text, repository):
    allowed = REPOSITORY if repository else ROS_INSTALL
    where = f"{path.relative_to(REPO_ROOT)}:{line}"
    if not repository:
        assert ".venv" not in text and ".ci/env.sh" not in text, \
            f"{where}: a ROS install has no .venv or .ci/env.sh of the repository"
    for words in commands(text):
        command = words[0]
        if command.startswith(("<", "-", "/")) or command in ("<this", "repository>"):
            continue
        assert command in allowed, (
            f"{where}: '{command}' is not on the PATH of "
            f"{'the repository' if repository else 'a ROS install'}"
            + ("; after colcon it is `ros2 run railload_ros railload`"
               if command == "railload" else ""))


@pytest.mark.parametrize("path, line, text, repository", CASES,
                         ids=[f"{c[0].name}:{c[1]}" for c in CASES])
def test_ros2_run_and_launch_name_what_the_package_installs(path, line, text, repository):
    executables = set(console_script_names(REPO_ROOT / "setup.py"))
    launch_files = {p.name for p in (REPO_ROOT / "launch").glob("*.launch.py")}
    for words in commands(text):
        if words[:2] == ["ros2", "run"] and len(words) > 3 and words[2] == "railload_ros":
            assert words[3] in executables, f"{path.name}:{line}: {words[3]}"
        if words[:2] == ["ros2", "launch"] and len(words) > 3 and words[2] == "railload_ros":
            assert words[3] in launch_files, f"{path.name}:{line}: {words[3]}"


def test_a_bare_railload_call_is_found():
    # The rule itself: a bare `railload` on a ROS install fails, `ros2 run ...` passes.
    assert [w[0] for w in commands("railload analyze x && ros2 run railload_ros railload")] \
        == ["railload", "ros2"]
    assert "railload" not in ROS_INSTALL
