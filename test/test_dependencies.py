# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""package.xml declares every dependency the package imports or launches.

rosdep installs what package.xml names and nothing else, so an import without a
declared key works here (the venv has everything) and fails on a clean Jazzy machine.
The imports are read from the source (ast): every ``import`` of the package and of the
launch file, module level or inside a function, maps through :data:`MODULE_KEYS` to the
rosdep key that provides it; the standard library is left out
(``sys.stdlib_module_names``).
"""

from __future__ import annotations

import ast
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
PACKAGE = "railload_ros"

#: Top-level Python module -> the rosdep key that installs it.  A new import needs a row
#: here and the key in package.xml.
MODULE_KEYS = {
    "rclpy": "rclpy",
    "builtin_interfaces": "builtin_interfaces",
    "rcl_interfaces": "rcl_interfaces",
    "std_msgs": "std_msgs",
    "sensor_msgs": "sensor_msgs",
    "geometry_msgs": "geometry_msgs",
    "diagnostic_msgs": "diagnostic_msgs",
    "visualization_msgs": "visualization_msgs",
    "rosgraph_msgs": "rosgraph_msgs",
    # the interface package beside this one (railload_msgs/ in the repository)
    "railload_msgs": "railload_msgs",
    "std_srvs": "std_srvs",
    "ament_index_python": "ament_index_python",
    "launch": "launch",
    "launch_ros": "launch_ros",
    "numpy": "python3-numpy",
    "yaml": "python3-yaml",
    "scipy": "python3-scipy",
    "matplotlib": "python3-matplotlib",
    "rosbags": "python3-rosbags-pip",
    # installed by pip together with rosbags (its own requirements); imported only to
    # catch its errors and for typing on Python < 3.11
    "apsw": "python3-rosbags-pip",
    "typing_extensions": "python3-rosbags-pip",
    "tqdm": "python3-tqdm",
}

#: Imports of offline tools that a monitor install must not be made to carry: the fleet
#: analysis on Dask with its Parquet tables (no rosdep key exists for them) and the
#: independent simulator's Pinocchio (rosdep key ``pinocchio``, a test_depend).  Each is
#: a pip extra of setup.py (``pip install .[fleet]``, docs/install.md), allowed only in
#: the package that needs it; the ``railload`` command names what is missing.
PIP_EXTRAS = {"distributed": "fleet", "dask": "fleet", "pyarrow": "fleet",
              "pinocchio": "sim"}
PIP_NAMES = {"pinocchio": "pin"}
EXTRA_PACKAGES = {"fleet": "railload_ros/fleet/", "sim": "railload_ros/synth/truth/"}

#: The compute nodes must run from Debian packages alone (no pip rule, no plotting).
COMPUTE_NODES = ("railload_ros.nodes.ingest", "railload_ros.nodes.dynamics",
                 "railload_ros.nodes.wheel_load")
NOT_FOR_COMPUTE_NODES = {"python3-matplotlib"}
#: The CDR modules that decode and encode bags in bulk (numpy, rosbags' typestore).
BAG_COLUMN_MODULES = ("railload_ros.cdr.groups", "railload_ros.cdr.columns",
                      "railload_ros.cdr.encode")


def _sources() -> list[Path]:
    return sorted((REPO_ROOT / PACKAGE).rglob("*.py")) + sorted(
        (REPO_ROOT / "launch").glob("*.launch.py"))


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(REPO_ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imported_modules(path: Path) -> set[str]:
    """Absolute module names imported anywhere in ``path`` (``from a.b import c`` gives
    ``a.b`` and ``a.b.c``, since c may be a module)."""
    names = set()
    package = _module_name(path).rsplit(".", 1)[0] if path.name != "__init__.py" \
        else _module_name(path)
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            names.add(base)
            names.update(f"{base}.{alias.name}" for alias in node.names)
    return names


def external_tops(names: set[str]) -> set[str]:
    """Top-level names of ``names`` outside the standard library and this package."""
    return {name.split(".")[0] for name in names} - set(sys.stdlib_module_names) - {PACKAGE}


def declared_keys() -> set[str]:
    root = ET.parse(REPO_ROOT / "package.xml").getroot()
    return {e.text.strip() for tag in ("exec_depend", "depend") for e in root.findall(tag)}


def launched_packages() -> set[str]:
    """``package=`` of every Node(...) in the launch files (other than this package)."""
    packages = set()
    for path in (REPO_ROOT / "launch").glob("*.launch.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "Node":
                for keyword in node.keywords:
                    if keyword.arg == "package" and isinstance(keyword.value, ast.Constant):
                        packages.add(keyword.value.value)
    return packages - {PACKAGE}


def _module_file(name: str) -> Path | None:
    base = REPO_ROOT.joinpath(*name.split("."))
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def import_closure(start: tuple[str, ...]) -> tuple[set[str], set[str]]:
    """(modules of this package, external top-level names) reachable from ``start``
    through the static imports, lazy ones inside functions included, and the
    ``__init__`` of every package on the way."""
    seen: set[str] = set()
    external: set[str] = set()
    todo = list(start)
    while todo:
        name = todo.pop()
        path = _module_file(name)
        if name in seen or path is None:
            continue
        seen.add(name)
        parts = name.split(".")
        todo += [".".join(parts[:i]) for i in range(1, len(parts))]
        imported = imported_modules(path)
        external |= external_tops(imported)
        todo += [module for module in imported if module.split(".")[0] == PACKAGE]
    return seen, external


def test_every_import_maps_to_a_declared_rosdep_key():
    declared = declared_keys()
    unmapped, undeclared = [], []
    for path in _sources():
        where = path.relative_to(REPO_ROOT)
        for top in sorted(external_tops(imported_modules(path))):
            extra = PIP_EXTRAS.get(top)
            if extra is not None and where.as_posix().startswith(EXTRA_PACKAGES[extra]):
                continue
            key = MODULE_KEYS.get(top)
            if key is None:
                unmapped.append(f"{where}: {top}")
            elif key not in declared:
                undeclared.append(f"{where}: {top} -> {key}")
    assert not unmapped, ("imports without a rosdep key in MODULE_KEYS (add the row and "
                          "the key to package.xml):\n" + "\n".join(unmapped))
    assert not undeclared, "keys missing from package.xml:\n" + "\n".join(undeclared)


def test_every_launched_package_is_declared():
    launched = launched_packages()
    assert "robot_state_publisher" in launched
    assert launched <= declared_keys(), sorted(launched - declared_keys())


def test_every_declared_key_is_used():
    used = {MODULE_KEYS[top] for path in _sources()
            for top in external_tops(imported_modules(path)) if top in MODULE_KEYS}
    unused = declared_keys() - used - launched_packages()
    assert not unused, f"declared in package.xml but neither imported nor launched: {unused}"


def test_rclpy_has_the_events_executor_floor():
    root = ET.parse(REPO_ROOT / "package.xml").getroot()
    rclpy = [e for e in root.findall("exec_depend") if e.text.strip() == "rclpy"]
    assert len(rclpy) == 1
    floor = tuple(int(part) for part in rclpy[0].get("version_gte", "0").split("."))
    assert floor >= (7, 1, 4)


def test_compute_nodes_run_from_debian_packages_alone():
    modules, external = import_closure(COMPUTE_NODES)
    assert set(COMPUTE_NODES) <= modules
    keys = {MODULE_KEYS[top] for top in external}
    pip_keys = {key for key in keys if key.endswith("-pip")}
    assert not pip_keys, f"the compute nodes reach pip-only dependencies: {pip_keys}"
    assert not keys & NOT_FOR_COMPUTE_NODES
    assert not any(module.startswith(f"{PACKAGE}.bagio.") and module != f"{PACKAGE}.bagio.errors"
                   for module in modules), sorted(modules)
    # They read CDR one message at a time (cdr.layout, cdr.single); the bag columns,
    # which fall back on rosbags' typestore, stay out.
    assert {f"{PACKAGE}.cdr.layout", f"{PACKAGE}.cdr.single"} <= modules
    assert not modules & set(BAG_COLUMN_MODULES), sorted(modules)


def test_bag_replay_and_the_cli_are_where_rosbags_is_used():
    """The closure check above would pass vacuously if it missed imports: it must find
    rosbags from bag_replay."""
    _, external = import_closure(("railload_ros.nodes.replay",))
    assert "rosbags" in external


def test_the_pip_extras_are_declared_in_setup_py_and_documented():
    """What rosdep cannot install is named where a user looks for it: setup.py's
    extras_require (``pip install .[fleet]``) and docs/install.md."""
    tree = ast.parse((REPO_ROOT / "setup.py").read_text(encoding="utf-8"))
    extras = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.keyword) and node.arg == "extras_require":
            extras = ast.literal_eval(node.value)
    install = (REPO_ROOT / "docs" / "install.md").read_text(encoding="utf-8")
    for top, extra in PIP_EXTRAS.items():
        name = PIP_NAMES.get(top, top)
        wanted = [req for req in extras.get(extra, []) if req.split("[")[0].split("=")[0]
                  .split(">")[0].strip() == name]
        assert wanted, f"setup.py extras_require[{extra!r}] lacks {name}"
        assert top.lower() in install.lower(), f"docs/install.md does not name {top}"


def test_the_railload_command_names_a_missing_extra(monkeypatch, capsys):
    """Without the extra a command that needs it says what to install, no traceback."""
    import builtins

    from railload_ros.cli import main as cli

    assert set(PIP_EXTRAS) <= set(cli.OPTIONAL_PACKAGES)
    real_import = builtins.__import__

    def no_pinocchio(name, *args, **kwargs):
        if name.split(".")[0] == "pinocchio":
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return real_import(name, *args, **kwargs)

    for module in [m for m in sys.modules if m.startswith(("pinocchio", "railload_ros.synth"))]:
        monkeypatch.delitem(sys.modules, module)
    monkeypatch.setattr(builtins, "__import__", no_pinocchio)
    monkeypatch.setattr(sys, "argv", [sys.argv[0]])
    status = cli.main(["synth", "--out", "/nonexistent/never_written"])
    assert status == 2
    err = capsys.readouterr().err
    assert "needs pinocchio" in err and "pip install pin" in err
