# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The figures of a soak run (tools/soak.py): the offline chain's alarm transitions it is
held against, which samples came through the suite, py-spy's busiest functions, and the
text report."""

from __future__ import annotations

import os
from pathlib import Path


def offline_chain(bag: Path, params):
    """(stamps, lift_off) of the bag by the offline chain (Chain.batch causal on the
    offline join), from its first sample and from ``start`` on (see below)."""
    from railload_ros.analysis.sensor_arrays import arrays_from_recording
    from railload_ros.bagio.reader import read_sensor_recording
    from railload_ros.core.chain import Chain

    stamps, strokes, pressures = arrays_from_recording(read_sensor_recording(bag), params)
    chain = Chain(params)

    def lift_off(start: int = 0):
        return chain.batch(stamps[start:], strokes[start:], pressures[start:],
                           causal=True).lift_off

    return stamps, lift_off


def through(out_stamps: list[tuple[int, int]], stamps) -> dict:
    """Which samples came through the suite: passes over the bag, the first and the last
    sample seen, the ones missing in between."""
    index = {round(float(t), 6): i for i, t in enumerate(stamps)}
    seen = []           # (pass, index) in arrival order
    current = 0
    previous = -1
    for sec, nanosec in out_stamps:
        i = index.get(round(sec + nanosec * 1e-9, 6))
        if i is None:
            continue
        if i <= previous:
            current += 1
        seen.append((current, i))
        previous = i
    if not seen:
        return {"seen": 0}
    count = len(stamps)
    (first_pass, first), (last_pass, last) = seen[0], seen[-1]
    expected = (last_pass - first_pass) * count + last - first + 1
    missing = expected - len(set(seen))
    # Runs of missing samples: a few long ones are stalls, many short ones throughput.
    gaps = []
    where = []          # (pass, first missing index, its time into the bag [s])
    for (pass_a, a), (pass_b, b) in zip(seen[:-1], seen[1:]):
        step = (pass_b - pass_a) * count + b - a
        if step > 1:
            gaps.append(step - 1)
            after = (a + 1) % count
            where.append((pass_a + (a + 1) // count, after,
                          round(float(stamps[after] - stamps[0]), 3)))
    return {"seen": len(seen), "first index": first, "last index": last,
            "passes seen": last_pass - first_pass, "expected": expected,
            "missing": missing, "duplicates": len(seen) - len(set(seen)),
            "gaps": len(gaps), "longest gap": max(gaps, default=0),
            "gaps of 1-9, 10-99, 100+ samples": [sum(1 for g in gaps if g < 10),
                                                  sum(1 for g in gaps if 10 <= g < 100),
                                                  sum(1 for g in gaps if g >= 100)],
            "gaps at (pass, index, s into the bag)": where[:20],
            "pairs": seen}


def expected_transitions(stamps, lift_off, first: int, played: int) -> list[tuple]:
    """The alarm changes the offline chain makes over ``played`` samples of the bag played
    over and over, the first pass from index ``first`` (where the suite began to hear):
    (value, sample stamp [s]).  Every pass starts unprimed (alarm raised)."""
    count = len(stamps)
    first_pass = lift_off(first)
    full = lift_off(0) if played > count - first else None
    out: list[tuple] = []
    state = True                         # the alarm starts raised
    for k in range(played):
        position = first + k
        i = position % count
        value = bool(first_pass[i - first] if position < count else full[i])
        if value != state:
            out.append((value, round(float(stamps[i]), 6)))
            state = value
    return out


def top_functions(path: Path, count: int = 12) -> dict:
    """From py-spy's collapsed stacks: the share of samples in which each function is on
    the stack (inclusive) and on top (self), the largest first."""
    inclusive: dict[str, int] = {}
    own: dict[str, int] = {}
    total = 0
    if not path.is_file():
        return {}
    for line in path.read_text().splitlines():
        stack, _, weight = line.rpartition(" ")
        if not stack:
            continue
        samples = int(weight)
        total += samples
        frames = [frame.split(" (")[0] + " " + frame.rsplit("/", 1)[-1].rstrip(")")
                  .split(":")[0] for frame in stack.split(";")]
        for frame in set(frames):
            inclusive[frame] = inclusive.get(frame, 0) + samples
        own[frames[-1]] = own.get(frames[-1], 0) + samples
    if not total:
        return {}
    top = sorted(inclusive, key=inclusive.get, reverse=True)[:count]
    return {"samples": total,
            "inclusive [%]": {f: round(100 * inclusive[f] / total, 1) for f in top},
            "self [%]": {f: round(100 * own[f] / total, 1)
                         for f in sorted(own, key=own.get, reverse=True)[:count]}}


def first_difference(live: list, expected: list) -> dict | None:
    for index, (a, b) in enumerate(zip(live, expected)):
        if a != b:
            return {"index": index, "live": a, "offline": b}
    if len(live) != len(expected):
        index = min(len(live), len(expected))
        return {"index": index, "live": live[index] if index < len(live) else None,
                "offline": expected[index] if index < len(expected) else None}
    return None


def format_report(report: dict) -> str:
    lines = [f"soak: {report['duration']:g} s at {report['rate']:g} Hz, "
             f"{report['passes']} full passes over a {report['cycles']}-cycle bag; load "
             f"average of the machine {report['load average at start']:.2f} at the start, "
             f"{report['load average at end']:.2f} at the end ({os.cpu_count()} cores)"]
    lines.append("messages (strokes samples), as the nodes count them:")
    for name, value in report["messages"].items():
        lines.append(f"  {name:38s} {value:9d}   short of bag_replay's by "
                     f"{report['lost'][name]}")
    dropped = report['unpaired inputs dropped']
    lines.append(f"  wheel_load_node unpaired inputs dropped {dropped:7d}")
    came = report["through the suite"]
    lines.append(f"through the suite (wheel/a/load stamps): {came.get('seen', 0)} samples; "
                 f"{came.get('before the suite listened', 0)} sent before it listened "
                 f"(discovery); {came.get('missing', '?')} missing after the first one seen; "
                 f"{came.get('duplicates', '?')} duplicated; "
                 f"{came.get('sent after the last seen', '?')} on their way at the stop")
    if came.get("gaps"):
        lines.append(f"  the missing ones in {came['gaps']} gaps, the longest "
                     f"{came['longest gap']} samples; gaps of 1-9, 10-99, 100+ samples: "
                     f"{came['gaps of 1-9, 10-99, 100+ samples']}")
    places = came.get("gaps at (pass, index, s into the bag)")
    if places:
        lines.append("  where (pass, sample, s into the bag): "
                     + ", ".join(f"({p}, {i}, {t:g})" for p, i, t in places))
    behind = report["replay behind [s]"]
    lines.append(f"bag_replay behind the recorded timing: {behind['at the end']:.3f} s at "
                 f"the end, {behind['worst']:.3f} s at worst")
    lines.append(f"ingest_node: {report['ingest invalid samples']} invalid samples, "
                 f"{report['ingest time resets']} time resets (loops)")
    lines.append("node               RSS start   RSS end   growth    CPU")
    for node, figures in report["nodes"].items():
        lines.append(f"  {node:16s} {figures['rss start [MiB]']:7.1f} MiB "
                     f"{figures['rss end [MiB]']:7.1f} MiB {figures['rss growth [MiB]']:+6.2f}"
                     f" MiB {figures['cpu [% of a core]']:5.1f} %")
    delay = report.get("scheduling delay") or {}
    if delay:
        lines.append(f"scheduling delay of a 1 ms sleep meanwhile: p99 {delay['p99 [ms]']:.1f} "
                     f"ms, p99.9 {delay['p99.9 [ms]']:.1f} ms, max {delay['max [ms]']:.0f} ms, "
                     f"{delay['over 50 ms']} wake-ups over 50 ms late")
    t = report["transitions"]
    lines.append(f"alarm transitions: live {t['live']}, offline {t['offline']}"
                 + ("" if t["first difference"] is None
                    else f", first difference {t['first difference']}"))
    for node, profile in report.get("profile", {}).items():
        if profile:
            lines.append(f"profile of {node} ({profile['samples']} samples), self time:")
            for frame, share in list(profile["self [%]"].items())[:8]:
                lines.append(f"  {share:5.1f} %  {frame}")
    lines.append(f"no loss: {report['no loss']}; RSS growth < 5 MiB: {report['rss ok']}; "
                 f"transitions match: {report['transitions match']}"
                 + (f"; DIED: {report['died']}" if report.get("died") else ""))
    return "\n".join(lines)
