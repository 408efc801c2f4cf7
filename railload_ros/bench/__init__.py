# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The speed figures of ``railload bench`` (``make bench``), and the process runner.

:mod:`.figures` is the table: which module measures which figures, in the order they
are printed.  The measuring modules:

* :mod:`.core_speed`: the chain on arrays and the live path, in this process;
* :mod:`.read`: rosbags' raw iteration against ``read_sensor_recording``;
* :mod:`.analyze`: ``railload analyze`` against rosbags' raw iteration;
* :mod:`.calibrate`: ``railload calibrate`` on 5 minutes of 100 Hz recordings;
* :mod:`.fleet`: the archive analysis on 2 Dask workers against 1;
* :mod:`.pipeline`: the node processes' lossless rate, latency and CPU against bare
  relays, by trials (:mod:`.trial`) of the processes and helpers of :mod:`.relay`;
* :mod:`.permit_drop`: how fast the motion permit drops when a node is killed.

:mod:`.bags` writes the sensor bag the read and pipeline benchmarks play;
:mod:`.processes` starts installed executables in process groups of their own (the
benchmarks, ``tools/soak.py`` and the end-to-end tests use it).
"""
