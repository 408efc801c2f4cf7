# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload analyze``: the summary of a recorded cycle, and its CSV; or of an archive.

Runs the bag through the same core chain as the nodes (railload_ros.analysis) and
prints the peak wheel loads, the lift-off intervals, the stability margin, Y/Q against
Nadal's limit, the largest digging resistance, the inertial loads and the payload
estimate (forces in kN in the report; SI in the CSV and the JSON).  A bag made by the
synthesizer also gets the accuracy against its ground truth.

With ``--out DIR`` it analyses many bags (folders, trees, globs, list files) on a Dask
cluster instead (:mod:`railload_ros.fleet`): a Parquet table per bag and a summary table.
"""

from __future__ import annotations

import argparse
from pathlib import Path
import json
import math
import os
import sys
import textwrap

from railload_ros.analysis import (
    analyze,
    AnalysisError,
    compare,
    CONTRACT_COLUMNS,
    format_report,
    has_truth,
    match_intervals,
    write_csv,
)
from railload_ros.cli.main import CommandError
from railload_ros.cli.options import add_namespace, add_params
from railload_ros.core.params import load_params

EXAMPLES = """\
examples:
  railload analyze bags/paper_cycle
  railload analyze bags/paper_cycle --csv /tmp/paper_cycle.csv
  railload analyze bags/paper_cycle --causal --json > summary.json
  railload analyze my_bag --params config/excavator_17t.yaml --namespace excavator_7
  railload analyze archive/ --out out/fleet            # every bag under archive/, locally
  railload analyze 'archive/machine_0*/shift_*' bags.txt --out out/fleet \
      --scheduler tcp://10.0.0.5:8786                  # on a running Dask cluster

With --out: one Parquet table per bag (<out>/<bag's path in the archive>.parquet, every
sample, the CSV's columns) and <out>/summary.parquet (per bag and per work cycle), also
printed; a bag already done with the same bytes and parameter file is skipped, a bag
that cannot be analysed is reported and the others go on (see docs/fleet.md).

The CSV has one row per strokes sample; its leading columns are (SI units)
""" + textwrap.fill(" ".join(CONTRACT_COLUMNS), width=88, initial_indent="  ",
                    subsequent_indent="  ") + """
followed by further columns (see railload_ros/analysis/table.py).
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``railload analyze``."""
    parser.add_argument("bag", metavar="BAG", nargs="+",
                        help="rosbag2 folder (MCAP or sqlite3) with strokes and "
                        "pressure/<line> topics; with --out also folder trees, globs and "
                        "list files of bags")
    parser.add_argument("--csv", metavar="FILE", help="write one row per strokes sample")
    parser.add_argument("--causal", action="store_true",
                        help="rates by the live causal filter, so the result equals what "
                        "the nodes publish (default: the centred offline filter)")
    add_params(parser)
    add_namespace(parser)
    parser.add_argument("--json", action="store_true",
                        help="print the summary as JSON (SI units) instead of the report")
    fleet = parser.add_argument_group("many bags (on Dask)")
    fleet.add_argument("--out", metavar="DIR",
                       help="analyse every bag given into DIR (a Parquet table per bag and "
                       "summary.parquet)")
    fleet.add_argument("--scheduler", metavar="ADDRESS",
                       help="a running Dask scheduler, e.g. tcp://10.0.0.5:8786 (default: a "
                       "local cluster, a worker per core)")
    fleet.add_argument("--workers", type=int, metavar="N",
                       help="worker processes of the local cluster (default: one per core)")
    fleet.add_argument("--no-progress", action="store_true",
                       help="no progress bar (it shows only on a terminal anyway)")


def _truth_dict(analysis) -> dict | None:
    if not has_truth(analysis):
        return None
    truth = compare(analysis)
    match = match_intervals(analysis.summary.lift_off, truth.truth_lift_off)

    def error(item):
        return {"rms": item.rms, "peak": item.peak, "relative": item.relative,
                "samples": item.samples}

    return {
        "digging_force": error(truth.digging_force), "force": error(truth.force),
        "moment": error(truth.moment), "theta_rms": [float(v) for v in truth.theta_rms],
        "lift_off": [{"start": item.start, "end": item.end, "start_offset": start,
                      "end_offset": end}
                     for item, (start, end) in zip(truth.truth_lift_off, match.offsets)],
        "false_alarms": [{"start": item.start, "end": item.end}
                         for item in match.false_alarms],
        "merged": [{"start": item.start, "end": item.end,
                    "truth": [{"start": t.start, "end": t.end} for t in covered]}
                   for item, covered in match.merged],
    }


def _truth_lines(truth: dict) -> list[str]:
    lines = []
    for key, label, unit, scale in (("digging_force", "W  ", "kN", 1e3),
                                    ("force", "F_I", "kN", 1e3),
                                    ("moment", "M_I", "kN*m", 1e3)):
        item = truth[key]
        lines.append(f"  {label}  RMS error {item['rms'] / scale:7.2f} {unit:4s} = "
                     f"{100 * item['relative']:5.2f} % of the peak "
                     f"{item['peak'] / scale:.1f} {unit}")
    if truth["lift_off"]:
        for item in truth["lift_off"]:
            start, end = item["start_offset"], item["end_offset"]
            found = (f"analysis {1e3 * start:+.0f} ms / {1e3 * end:+.0f} ms"
                     if math.isfinite(start) else "not found by the analysis")
            lines.append(f"  lift-off {item['start']:7.2f} s - {item['end']:7.2f} s in the "
                         f"truth; {found}")
    else:
        lines.append("  lift-off none in the truth")
    for item in truth["false_alarms"]:
        lines.append(f"  lift-off {item['start']:7.2f} s - {item['end']:7.2f} s by the "
                     "analysis, none in the truth: a false alarm")
    for item in truth["merged"]:
        lines.append(f"  lift-off {item['start']:7.2f} s - {item['end']:7.2f} s by the "
                     f"analysis merges {len(item['truth'])} intervals of the truth")
    return lines


def _run_fleet(args: argparse.Namespace) -> int:
    from railload_ros.fleet import FleetInputError, format_fleet, run_fleet
    if args.csv:
        raise CommandError("--csv is for one bag; with --out every bag gets a Parquet table")
    if args.workers is not None and (args.workers < 1 or args.scheduler):
        raise CommandError("--workers needs a positive count and no --scheduler")
    try:
        result = run_fleet(args.bag, args.out, params=args.params, causal=args.causal,
                           namespace=args.namespace, scheduler=args.scheduler,
                           workers=args.workers, progress=False if args.no_progress else None)
    except (FleetInputError, OSError) as error:
        raise CommandError(str(error)) from None
    if args.json:
        _emit(json.dumps(_finite({"summary": str(result.summary_path),
                                  "rows": result.rows}), indent=2))
    else:
        _emit(format_fleet(result))
    return 1 if result.count("failed") else 0


def run(args: argparse.Namespace) -> int:
    """Analyse the bag; print the report or JSON; write the CSV if asked."""
    if args.out is not None:
        return _run_fleet(args)
    if args.scheduler or args.workers is not None:
        raise CommandError("--scheduler and --workers go with --out DIR (many bags)")
    if len(args.bag) > 1:
        raise CommandError(f"{len(args.bag)} bags given: several bags need --out DIR")
    args.bag = args.bag[0]
    params = load_params(args.params)
    try:
        analysis = analyze(args.bag, params, causal=args.causal, namespace=args.namespace)
    except AnalysisError as error:
        raise CommandError(str(error)) from None
    rows = None
    if args.csv:
        try:
            Path(args.csv).parent.mkdir(parents=True, exist_ok=True)
            rows = write_csv(args.csv, analysis)
        except OSError as error:
            raise CommandError(f"cannot write '{args.csv}': {error.strerror or error}"
                               ) from None
    truth = _truth_dict(analysis)
    if args.json:
        data = {"bag": str(args.bag), **analysis.summary.to_dict()}
        if truth is not None:
            data["truth"] = truth
        if rows is not None:
            data["csv"] = {"path": args.csv, "rows": rows}
        _emit(json.dumps(_finite(data), indent=2))
        return 0
    lines = [format_report(analysis.summary, title=f"railload analyze {args.bag}")]
    if truth is not None:
        lines.append("ground truth (truth/* topics of the bag):")
        lines.extend(_truth_lines(truth))
    if rows is not None:
        lines.append(f"csv          {rows} rows -> {args.csv}")
    _emit("\n".join(lines))
    return 0


def _emit(text: str) -> None:
    """Print to stdout; a reader that went away (``| head``) is not an error."""
    try:
        sys.stdout.write(text + "\n")
        sys.stdout.flush()
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())


def _finite(value):
    """NaN / inf -> None, recursively (JSON has no NaN)."""
    if isinstance(value, dict):
        return {key: _finite(item) for key, item in value.items()}
    if isinstance(value, list):
        return [_finite(item) for item in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
