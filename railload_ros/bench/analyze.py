# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""How fast ``railload analyze`` reads: its time against rosbags' raw iteration.

The issue's limit: analysing a 1 kHz, 4-cycle synthesized bag must take at most 1.5
times what rosbags needs just to iterate the same bag's raw messages (which any reader
pays).  :func:`measure` times both in one run, alternating, best of ``repeat``:

* ``raw_iteration_s``: ``for _ in reader.messages()`` over every message of the bag;
* ``analyze_s``: what ``railload analyze BAG`` does after start-up: read and decode
  the sensors (and the truth), join, run the chain, detect the phases, summarize,
  compare with the truth (if the bag has it) and format the report;

and, with ``cli=True``, the whole command as a process against a process that only
iterates (``cli_s``, ``cli_raw_s``, ``cli_ratio``: both pay the interpreter's start-up
and their imports, for the analysis mostly numpy, scipy.signal and rosbags); and the
stages of one analysis (``read_s``, ``join_s``, ``chain_s``, ``summary_s``) to
show where the time goes.  Without a bag it writes one with ``railload synth --rate
1000 --cycles 4`` (or, where the command is not installed, with the same synthesizer
in this process, :mod:`railload_ros.synth`) into a temporary folder.

``python -m railload_ros.bench.analyze [BAG]`` prints the result (with ``cli=True``)
as JSON.
"""

from __future__ import annotations

import gc
import importlib.util
import json
from os import PathLike
from pathlib import Path
import subprocess
import sys
import tempfile
import time

from railload_ros.analysis.bag_analysis import analyze
from railload_ros.analysis.phases import detect_phases
from railload_ros.analysis.sensor_arrays import arrays_from_recording
from railload_ros.analysis.report import format_report
from railload_ros.analysis.summary import summarize
from railload_ros.analysis.truth import compare, has_truth
from railload_ros.bagio.reader import read_sensor_recording
from railload_ros.core.chain import Chain
from railload_ros.core.params import load_params, MachineParams

from .read import iterate_raw

#: The issue's limit on analyze time / raw iteration time.
RATIO_LIMIT = 1.5


def write_synth_bag(path: str | PathLike[str], params: MachineParams | None = None, *,
                    rate_hz: float = 1000.0, cycles: int = 4) -> str:
    """Write the recording ``railload synth`` makes (every topic, the truth too);
    return how (``railload synth`` or ``railload_ros.synth``).

    Raises:
        RuntimeError: ``railload synth`` failed.
    """
    if importlib.util.find_spec("railload_ros.cli.synth") is not None:
        command = [sys.executable, "-m", "railload_ros.cli.main", "synth", "--out", str(path),
                   "--rate", f"{rate_hz:g}", "--cycles", str(cycles)]
        done = subprocess.run(command, capture_output=True, text=True, check=False)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(command)} failed: {done.stderr.strip()}")
        return "railload synth"
    from railload_ros.synth import synthesize, write_bag
    write_bag(synthesize(params or load_params(), rate=rate_hz, cycles=cycles), path)
    return "railload_ros.synth"


def _timed(func) -> float:
    gc.collect()
    start = time.perf_counter()
    func()
    return time.perf_counter() - start


def analyze_and_report(path: str | PathLike[str], params: MachineParams) -> str:
    """What ``railload analyze BAG`` computes after start-up."""
    analysis = analyze(path, params)
    if has_truth(analysis):
        compare(analysis)
    return format_report(analysis.summary)


def _process_seconds(code: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, *code], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def stages(path: str | PathLike[str], params: MachineParams) -> dict[str, float]:
    """Seconds of each stage of one analysis."""
    out = {}
    start = time.perf_counter()
    recording = read_sensor_recording(path)
    out["read_s"] = time.perf_counter() - start
    start = time.perf_counter()
    inputs = arrays_from_recording(recording, params)
    out["join_s"] = time.perf_counter() - start
    start = time.perf_counter()
    result = Chain(params).batch(inputs.stamps, inputs.strokes, inputs.pressures)
    out["chain_s"] = time.perf_counter() - start
    start = time.perf_counter()
    t = inputs.stamps - inputs.stamps[0]
    phases = detect_phases(t, result.theta, result.edge)
    format_report(summarize(result, t, phases, params))
    out["summary_s"] = time.perf_counter() - start
    return out


def measure(path: str | PathLike[str] | None = None, *, repeat: int = 3,
            params: MachineParams | None = None, cli: bool = False) -> dict:
    """Time raw iteration and the analysis of one bag (module docstring).

    Args:
        path: a bag; None: write the 1 kHz, 4-cycle benchmark bag in a temporary folder.
        repeat: runs of each (alternating); the fastest counts.
        params: the machine (default: the bundled parameter file).
        cli: also time the command and a raw-iterating process (once each).

    Returns:
        ``bag``, ``made_by``, ``messages``, ``samples``, ``raw_iteration_s``,
        ``analyze_s``, ``ratio`` (analyze / raw), ``limit``, ``ok`` and the ``stages``.
    """
    params = params or load_params()
    if path is None:
        with tempfile.TemporaryDirectory(prefix="railload_bench_") as folder:
            bag = Path(folder) / "bench_1khz_4cycles"
            made_by = write_synth_bag(bag, params)
            result = measure(bag, repeat=repeat, params=params, cli=cli)
            result["made_by"] = made_by
            result["bag"] = "(temporary) 1 kHz, 4 cycles"
            return result
    messages = iterate_raw(path)  # also warms the file cache
    analyze_and_report(path, params)
    raw = analysis = float("inf")
    for _ in range(repeat):
        raw = min(raw, _timed(lambda: iterate_raw(path)))
        analysis = min(analysis, _timed(lambda: analyze_and_report(path, params)))
    samples = read_sensor_recording(path).n_strokes
    ratio = analysis / raw
    result = {
        "bag": str(path), "made_by": "given", "messages": messages, "samples": samples,
        "raw_iteration_s": raw, "analyze_s": analysis, "ratio": ratio,
        "limit": RATIO_LIMIT, "ok": ratio <= RATIO_LIMIT, "stages": stages(path, params),
    }
    if cli:
        command = _process_seconds(["-m", "railload_ros.cli.main", "analyze", str(path)])
        iterate = _process_seconds(["-c", "import sys; from railload_ros.bench.read "
                                    "import iterate_raw; iterate_raw(sys.argv[1])", str(path)])
        result.update(cli_s=command, cli_raw_s=iterate, cli_ratio=command / iterate)
    return result


def figures(params: MachineParams) -> list[tuple[str, float, str, str]]:
    """The (name, value, unit, note) row of ``railload bench``."""
    result = measure(None, repeat=3, params=params)
    return [("analyze_vs_raw_read", result["ratio"], "",
             f"aim <= {RATIO_LIMIT:g}; analyze {result['analyze_s']:.2f} s, rosbags raw "
             f"{result['raw_iteration_s']:.2f} s, {result['messages']} messages")]


def main(argv: list[str] | None = None) -> int:
    """Print :func:`measure` of a bag (or of a new benchmark bag) as JSON."""
    args = sys.argv[1:] if argv is None else argv
    print(json.dumps(measure(args[0] if args else None, cli=True), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
