# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload synth``: write a bag of what the 17 t machine's sensors record during a task.

The task is synthesized (railload_ros.synth), not measured: a prescribed C2-smooth
joint motion and a soil-resistance model go through the inverse dynamics and the
hydraulics to strokes and line pressures, with transducer noise, quantisation and
clock jitter; the ground truth is recorded next to them (truth/joint_states,
truth/digging_force, truth/load/total).  The synthesizer has its own model of the
machine (railload_ros/synth/truth, Pinocchio), not the monitor's: ``--truth FILE``
makes it simulate the machine in FILE, e.g. config/excavator_17t_as_built.yaml, with
the friction, inertia and transducer errors of FILE's ``truth:`` block, while whoever
analyses the bag keeps the nominal file.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
import time
from pathlib import Path

from railload_ros.cli.main import CommandError
from railload_ros.cli.options import add_params, add_sensor_rate

EXAMPLES = """\
examples:
  railload synth --out /tmp/paper_cycle
      the paper's task: one 25 s cycle at 100 Hz, MCAP, seed 0
  railload synth --out bags/safe_cycle --scenario safe --seed 0
      the same kind of work done gently (the alarm never fires)
  railload synth --out /tmp/bench --rate 1000 --cycles 4 --storage sqlite3
      a 100 s, 1 kHz recording for benchmarks
  railload synth --out /tmp/other --params my_machine.yaml --seed 7
  railload synth --out /tmp/as_built --truth config/excavator_17t_as_built.yaml
      the paper's task on a machine that is not its nominal file (masses, centres of
      mass, friction, cylinder and linkage inertia, transducer errors); analyse it
      with the nominal file to see how wrong the monitor is

scenarios:
  paper  digging 1.5 m below the rail that nearly tips the machine about the right
         rail (t = 2.5 s), abrupt lift (6 s), swing to 33 deg with an abrupt stop
         (14.5 s), unloading from about 4 m, return to the next digging plane
  safe   shallow digging with a moderate soil force, smaller bites, slow swing
  right_rail    the paper's task mirrored over the right rail (nearly tips about the
                left rail)
  wagon_ahead   a full bucket from a cut beside the track emptied over a wagon ahead
  wagon_behind  the same over a wagon behind (the load along the track)
  hook_lift     a 1.2 t rail bundle on a 1.2 m rope from the cutting edge: picked up,
                swung 60 deg (it swings as a pendulum), set down
  calibration_empty, calibration_half, calibration_full
                the calibration routine in free air with 0, 50, 100 % of a bucket

The bag holds /strokes, /pressure/<line> (8 lines; sensor-data QoS) and the ground
truth /truth/joint_states, /truth/digging_force, /truth/load/total (reliable); with
--member-imu /imu/boom, /imu/stick, /imu/bucket_link and /swing instead of /strokes.
The same arguments always give the same message payloads."""

#: Bags with more samples than this report their progress every 10 %.
PROGRESS_SAMPLES = 20_000


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``railload synth``."""
    from railload_ros.synth import SCENARIOS

    parser.add_argument("--out", required=True, metavar="PATH",
                        help="rosbag2 folder to create (must not exist)")
    parser.add_argument("--scenario", default="paper", choices=sorted(SCENARIOS),
                        help="the task (default: paper)")
    add_sensor_rate(parser)
    parser.add_argument("--cycles", type=int, default=1, metavar="N",
                        help="number of cycles back to back (25 s for paper; default: 1)")
    parser.add_argument("--seed", type=int, default=0, metavar="S",
                        help="seed of the sensor noise, jitter and delays (default: 0)")
    parser.add_argument("--storage", default="mcap", choices=("mcap", "sqlite3"),
                        help="rosbag2 storage (default: mcap)")
    parser.add_argument("--cant", type=float, default=None, metavar="DEG",
                        help="the track's cant where the machine stands, + = left rail "
                             "higher (default: the parameter file's)")
    parser.add_argument("--gradient", type=float, default=None, metavar="PERCENT",
                        help="the track's gradient, + = front higher (default: the file's)")
    parser.add_argument("--imu", action="store_true",
                        help="also record the undercarriage IMU on the topic imu")
    parser.add_argument("--member-imu", action="store_true",
                        help="a machine with member IMUs instead of stroke sensors: the "
                             "boom, stick and bucket-link IMUs on imu/<member>, the swing "
                             "encoder on swing, and no strokes topic")
    parser.add_argument("--with-strokes", action="store_true",
                        help="with --member-imu, keep the strokes topic too (a "
                             "calibration recording for the IMUs' mounting angles)")
    machine = parser.add_mutually_exclusive_group()
    add_params(machine, what="machine parameter file")
    machine.add_argument("--truth", default=None, metavar="FILE",
                         help="simulate the machine in FILE, with the effects of its "
                              "truth: block (friction, cylinder and linkage inertia, "
                              "transducer errors and timing, wheel contacts); analyse "
                              "the bag with the nominal file")


def run(args: argparse.Namespace) -> int:
    """Synthesize and write the bag; one line of summary on stdout."""
    from railload_ros.core.params import load_params
    from railload_ros.synth import message_count, synthesize, SynthesisError, write_bag
    from railload_ros.synth.truth import load_effects, TruthEffects

    out = Path(args.out)
    if out.exists() or out.is_symlink():
        raise CommandError(f"'{out}' exists already; not overwriting it")
    if not out.parent.is_dir():
        raise CommandError(f"'{out.parent}' is not a folder")
    truth = getattr(args, "truth", None)
    params = load_params(truth or args.params)
    effects = load_effects(truth) if truth else TruthEffects()
    cant, gradient = getattr(args, "cant", None), getattr(args, "gradient", None)
    if cant is not None or gradient is not None:
        from railload_ros.core.params import ParameterError
        from railload_ros.synth.imu import at_site
        try:
            params = at_site(params, params.cant if cant is None else math.radians(cant),
                             params.gradient if gradient is None else gradient / 100.0)
        except ParameterError as error:
            raise CommandError(f"--cant/--gradient: {error}") from None
    began = time.monotonic()
    try:
        synthesis = synthesize(params, scenario=args.scenario, rate=args.rate,
                               cycles=args.cycles, seed=args.seed, effects=effects)
    except SynthesisError as error:
        raise CommandError(str(error)) from None
    imu = None
    if getattr(args, "imu", False):
        from railload_ros.synth.imu import undercarriage_imu
        imu = undercarriage_imu(synthesis.truth.t, synthesis.start, params,
                                synthesis.contacts.deflection, seed=args.seed + 7)
    members = None
    if getattr(args, "member_imu", False):
        from railload_ros.synth.member_imu import member_imus
        members = member_imus(synthesis, seed=args.seed + 11)
    elif getattr(args, "with_strokes", False):
        raise CommandError("--with-strokes needs --member-imu")
    strokes = members is None or getattr(args, "with_strokes", False)
    report = _progress_printer(synthesis.count)
    try:
        written = write_bag(synthesis, out, storage=args.storage, progress=report, imu=imu,
                            members=members, strokes=strokes)
    except BaseException:
        if out.is_dir():  # the folder did not exist before: remove the broken bag
            shutil.rmtree(out, ignore_errors=True)
        raise
    assert written == message_count(synthesis, imu=imu, members=members, strokes=strokes)
    seconds = time.monotonic() - began
    print(f"railload synth: wrote {out} ({args.storage}): scenario {args.scenario}, "
          f"{synthesis.cycles} cycle(s), {synthesis.count} samples at {synthesis.rate:g} Hz, "
          f"{written} messages, seed {args.seed}"
          + (f", truth {truth}" if truth else "")
          + (f", cant {math.degrees(params.cant):g} deg, gradient {100 * params.gradient:g} %"
             if params.cant or params.gradient else "")
          + (", undercarriage IMU" if imu is not None else "")
          + ((", member IMUs and swing encoder" + ("" if strokes else ", no strokes"))
             if members is not None else "") + f", in {seconds:.1f} s")
    return 0


def _progress_printer(total: int):
    """Report every 10 % of a big bag on stderr (nothing for small ones)."""
    if total <= PROGRESS_SAMPLES:
        return None
    state = {"next": 10}

    def report(done: int, count: int) -> None:
        percent = 100 * done // count
        while percent >= state["next"] and state["next"] <= 100:
            print(f"railload synth: {state['next']} % ({done} of {count} samples)",
                  file=sys.stderr, flush=True)
            state["next"] += 10

    return report
