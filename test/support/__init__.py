# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Plain helpers shared by the tests (no fixtures: those live in the conftest.py files).

Imported as ``from support.<module> import ...``: test/ is on sys.path because pytest
puts the folder of the rootdir conftest (test/conftest.py, in a folder without
__init__.py) there, both under ``python -m pytest`` and under ``colcon test``.

    bags                 bundled bags, the synthesized cycle and the broken bags
    ros_harness          an in-process ROS world (private context, executor, driver)
    synthetic            a small Chain-consistent motion and its sensor bag
    synthesis            helpers for the tests of railload_ros.synth
    failsafe_rig         the in-process suite of the fail-safe tests and its helpers
    alarm_margins        alarm decisions that no rounding could flip
    process_idle         waiting until a process stops using the CPU
    monitor_harness      railload monitor under a pseudo-terminal, subprocess helpers
    huge_publisher       a process publishing 16 MB strokes messages (python -m)
    cli                  the railload command run in the test's process
    install_space        what the colcon install space holds; building one
    same_bag             comparing a remade bag with a reference bag
    machines             the as-built test machine and free-air recordings
    reference_kinematics independent kinematics and dynamics for the core tests
    ingest_rig           ingest_node in-process, publishers of its inputs, its output
    live_vs_batch        a recording of the suite read back and held against the batch
    imports              the project's import graph from the syntax trees
    design_map           the layout of docs/design.md read as data
    fork_server          a process that forks logbook nodes on request (the SIGKILL test)
    cab_browser          headless Chromium over the DevTools protocol, the cab page read
"""
