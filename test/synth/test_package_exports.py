# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The synthesizer's packages export their public names on first use (PEP 562): each name
must stay the object its module defines, whatever was imported before it.

A submodule named like an export would shadow it: the import system binds a loaded
submodule on its package, after the package's own ``__getattr__`` ran (a
``from railload_ros.synth import message_count, synthesize`` once gave the module
``synthesize`` instead of the function).
"""

from __future__ import annotations

import subprocess
import sys

import pytest

PACKAGES = ("railload_ros.synth", "railload_ros.synth.truth")

#: Every export looked up after every submodule of the package is loaded.
CHECK = """
import importlib, pkgutil, sys
package = importlib.import_module(sys.argv[1])
for info in pkgutil.iter_modules(package.__path__):
    importlib.import_module(f"{package.__name__}.{info.name}")
bad = [name for name, module in package._EXPORTS.items()
       if getattr(package, name) is not getattr(importlib.import_module(module), name)]
print(" ".join(bad))
"""


@pytest.mark.parametrize("package", PACKAGES)
def test_no_submodule_shadows_an_export(package):
    pytest.importorskip("pinocchio", reason="the synthesizer needs Pinocchio (pin)")
    done = subprocess.run([sys.executable, "-c", CHECK, package], capture_output=True,
                          text=True, timeout=120, check=True)
    assert done.stdout.split() == []


def test_a_from_import_of_several_names_gives_the_function():
    pytest.importorskip("pinocchio", reason="the synthesizer needs Pinocchio (pin)")
    code = ("from railload_ros.synth import message_count, synthesize, write_bag\n"
            "print(callable(synthesize), type(synthesize).__name__)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, check=True)
    assert done.stdout.split() == ["True", "function"]
