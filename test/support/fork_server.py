# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""A process that imports a node's module once and then forks a fresh node process from
itself on request: the test of SIGKILL at random moments starts the node 50 times, and
a new interpreter would spend most of each round importing rclpy and numpy.

    python fork_server.py railload_ros.nodes.logbook_node

prints ``ready``, then reads one JSON line a node, ``{"log": path, "args": [...]}``, forks,
and prints the child's pid.  The child sends its stdout and stderr to ``log`` and runs
``module.main(args)`` (rclpy is initialised only there, after the fork).  Children are
reaped by the system (SIGCHLD ignored), so a killed one disappears at once.  Closing
its standard input ends the server; the test kills the children itself.
"""

from __future__ import annotations

import importlib
import json
import os
import signal
import sys


def main() -> int:
    """Serve forks until standard input closes."""
    # numpy's OpenBLAS starts worker threads at import; a fork copies only this thread,
    # and a child's first BLAS call would wait for the missing workers for ever.
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[name] = "1"
    module = importlib.import_module(sys.argv[1])
    signal.signal(signal.SIGCHLD, signal.SIG_IGN)
    print("ready", flush=True)
    for line in sys.stdin:
        request = json.loads(line)
        pid = os.fork()
        if pid == 0:
            log = os.open(request["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(log, 1)
            os.dup2(log, 2)
            os.close(0)
            signal.signal(signal.SIGCHLD, signal.SIG_DFL)
            code = 1
            try:
                code = int(module.main(request["args"]) or 0)
            finally:
                os._exit(code)
        print(pid, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
