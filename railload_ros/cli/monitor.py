# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``railload monitor``: the whole live suite in one process, with a terminal view.

The suite is :class:`railload_ros.nodes.composed_suite.ComposedSuite`: ingest_node,
dynamics_node, wheel_load_node (and bag_replay when a BAG is given) on one context and
one executor, on their normal topics, so ``ros2 topic echo`` and ``railload record`` see
the outputs (under ``--namespace`` if given).  The view is filled from the wheel_load
node's in-process sample listeners (:attr:`WheelLoadNode.sample_listeners`) and redrawn
a few times per second (the view section below); colours only on a terminal.  This
module parses the arguments, checks them, runs the loop and draws the view.

With BAG the monitor ends, exit code 0, once the replay is over and every strokes
sample of the bag has been through the chain, with a final frame and a one-line
summary (samples, lift-off alarms, min Q per wheel).  Without BAG it works on the live
topics until Ctrl-C / SIGTERM (or, with ``--until-end``, until the input stops).
A missing or damaged bag and an invalid parameter file are refused before ROS starts:
one line on stderr, exit code 2; so is a suite already running in the namespace (it
would publish every output a second time), at the start or as soon as it shows up.
SIGINT and SIGTERM end it cleanly: the final frame, the summary, exit code 0.

The replay plays only the sensor topics of the bag (``strokes``, ``pressure/*``; a bag
recorded under a namespace is remapped into the suite's).  ``--wait-for-subscribers``
holds it back until another process (``railload record``) listens to ``strokes`` and to
every output, so that a recording started before the monitor gets the whole run.

The view: what it keeps of the samples and how it draws them; no ROS, no curses.

:class:`Tally` counts the processed samples (alarms, min Q per wheel, the summary line);
:func:`view_state` makes the :class:`ViewState` of the latest one.  :func:`render` turns
a :class:`ViewState` into lines: a header, the alarm and its reason, one bar per wheel
(vertical load Q against its static load and the alarm limit), the lateral load, Y/Q
against Nadal's limit, dQ/Q, and the stability margin.  :class:`Screen` redraws them in
place with ANSI escapes; tests read the same lines from a pseudo-terminal or a tmux pane.
"""

from __future__ import annotations

import argparse
import math
import shutil
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

if TYPE_CHECKING:
    from railload_ros.nodes.composed_suite import ComposedSuite


WHEEL_NAMES = ("A", "B", "C", "D")
WHEEL_PLACES = ("rear left", "rear right", "front left", "front right")

RED = "\x1b[1;37;41m"
GREEN = "\x1b[1;30;42m"
YELLOW = "\x1b[1;30;43m"
RESET = "\x1b[0m"
CLEAR = "\x1b[2J"
HOME = "\x1b[H"
ERASE_LINE = "\x1b[K"
ERASE_BELOW = "\x1b[J"
HIDE_CURSOR = "\x1b[?25l"
SHOW_CURSOR = "\x1b[?25h"


@dataclass
class ViewState:
    """What the view shows; NaN = not known yet."""

    title: str = "railload monitor"
    source: str = "live topics"
    stamp: float = math.nan            # seconds since the first sample
    rate: float = math.nan             # input samples per second
    q: list = field(default_factory=lambda: [math.nan] * 4)          # [N]
    static_q: list = field(default_factory=lambda: [math.nan] * 4)   # [N]
    y: list = field(default_factory=lambda: [math.nan] * 4)          # [N]
    y_over_q: list = field(default_factory=lambda: [math.nan] * 4)
    unloading: list = field(default_factory=lambda: [math.nan] * 4)
    margin: float = math.nan           # [m]
    lift_off: bool = True
    reason: str = "waiting for data"
    samples: int = 0
    finished: bool = False
    footer: list = field(default_factory=list)   # further lines under the frame


def _bar(value: float, static: float, limit: float, full_scale: float, width: int) -> str:
    """A bar of ``width`` cells: '#' up to Q, '|' at the static load, '!' at the limit."""
    cells = [" "] * width

    def cell(x: float) -> int:
        return min(width - 1, max(0, int(round(x / full_scale * (width - 1)))))

    if math.isfinite(value):
        for i in range(cell(max(value, 0.0)) + (1 if value > 0 else 0)):
            cells[i] = "#"
    else:
        cells = list(("?" * width))
    if math.isfinite(static):
        cells[cell(static)] = "|"
    cells[cell(limit)] = "!"
    return "".join(cells)


def _num(value: float, scale: float = 1.0, digits: int = 1, width: int = 7) -> str:
    if value is None or not math.isfinite(value):
        return "inf".rjust(width) if value == math.inf else "--".rjust(width)
    return f"{value / scale:{width}.{digits}f}"


def render(state: ViewState, *, limit: float, nadal: float, full_scale: float,
           width: int = 80, color: bool = False) -> list[str]:
    """The lines of one frame.

    Args:
        state: what to show.
        limit: alarm.min_wheel_load [N] (marked '!' on the bars).
        nadal: Nadal's limit of Y/Q.
        full_scale: the load at the right end of the bars [N].
        width: terminal columns.
        color: ANSI colours for the alarm line.
    """
    bar_width = max(10, width - 52)
    stamp = "--" if not math.isfinite(state.stamp) else f"{state.stamp:8.2f} s"
    rate = "" if not math.isfinite(state.rate) else f"  {state.rate:5.0f} Hz"
    lines = [f"{state.title}  [{state.source}]  t = {stamp}{rate}  samples {state.samples}"]
    if state.lift_off:
        alarm = f"LIFT-OFF ALARM: {state.reason}"[:width - 1]
        lines.append((RED + alarm.ljust(width - 1) + RESET) if color else alarm)
    else:
        ok = f"ok: {state.reason}"[:width - 1]
        lines.append((GREEN + ok.ljust(width - 1) + RESET) if color else ok)
    lines.append(f"wheel          Q kN  static  0{' ' * (bar_width - 6)}{full_scale / 1e3:4.0f}"
                 f"  Y kN   Y/Q  dQ/Q")
    for k in range(4):
        ratio = state.y_over_q[k]
        flag = "*" if math.isfinite(ratio) and ratio > nadal or ratio == math.inf else " "
        row = (f"{WHEEL_NAMES[k]} {WHEEL_PLACES[k]:<11}{_num(state.q[k], 1e3)}"
               f"{_num(state.static_q[k], 1e3)}  "
               f"{_bar(state.q[k], state.static_q[k], limit, full_scale, bar_width)}"
               f"{_num(state.y[k], 1e3, 1, 6)}{_num(ratio, 1.0, 2, 6)}{flag}"
               f"{_num(state.unloading[k], 1.0, 2, 5)}")[:width - 1]
        if color and math.isfinite(state.q[k]) and not state.q[k] > limit:
            row = RED + row + RESET  # this wheel is at or below the alarm limit
        lines.append(row)
    margin = "--" if not math.isfinite(state.margin) else f"{state.margin:+.3f} m"
    lines.append(f"stability margin {margin}  limit '!' {limit / 1e3:.1f} kN  static '|'  "
                 f"Nadal '*' Y/Q > {nadal:.2f}")
    if state.finished:
        lines.append("replay finished")
    lines.extend(state.footer)
    # Coloured lines are cut to the width above; the escapes take no columns.
    return [line if line.startswith("\x1b") else line[:width - 1] for line in lines]


@dataclass
class Tally:
    """What the monitor keeps of the processed samples (no ROS; fed one Sample at a time).

    ``alarm_stamps`` are the stamps at which the alarm went from clear to raised: the
    raised state before the first clear (filters not primed) is no lift-off alarm.
    """

    samples: int = 0
    known: int = 0
    first_stamp: float = math.nan
    last_stamp: float = math.nan
    min_q: list = field(default_factory=lambda: [math.inf] * 4)
    min_q_stamp: list = field(default_factory=lambda: [math.nan] * 4)
    alarm_stamps: list = field(default_factory=list)
    latest: Any = None
    #: Why the alarm was last raised from clear (kept while it is held).
    raised_reason: str = ""
    #: The alarm changed since the view last looked (it then draws at once).
    changed: bool = False
    _previous_alarm: bool | None = None

    def add(self, sample: Any) -> None:
        """Count one :class:`railload_ros.nodes.wheel_load.Sample`."""
        stamp = sample.stamp.sec + sample.stamp.nanosec * 1e-9
        if self.samples == 0:
            self.first_stamp = stamp
        self.samples += 1
        self.last_stamp = stamp
        self.latest = sample
        if sample.known:
            self.known += 1
            for k, q in enumerate(sample.wheels.q):
                if q < self.min_q[k]:
                    self.min_q[k] = q
                    self.min_q_stamp[k] = stamp
        if sample.lift_off and self._previous_alarm is False:
            self.alarm_stamps.append(stamp)
            self.raised_reason = sample.reason
        if bool(sample.lift_off) != self._previous_alarm:
            self.changed = True
        self._previous_alarm = bool(sample.lift_off)

    def since_start(self, stamp: float) -> float:
        """Seconds from the first sample to ``stamp``."""
        return stamp - self.first_stamp

    def summary(self, expected: int | None = None) -> str:
        """The one-line summary: samples, lift-off alarms, min Q per wheel."""
        count = f"{self.samples}" if expected is None else f"{self.samples}/{expected}"
        alarms = len(self.alarm_stamps)
        when = ", ".join(f"{self.since_start(t):.2f} s" for t in self.alarm_stamps[:5])
        when += ", ..." if alarms > 5 else ""
        text = (f"railload monitor: {count} samples ({self.known} with known loads), "
                f"{alarms} lift-off alarm{'' if alarms == 1 else 's'}"
                f"{f' (at {when})' if alarms else ''}, min Q: ")
        parts = []
        for k, wheel in enumerate("ABCD"):
            if math.isfinite(self.min_q[k]):
                parts.append(f"{wheel} {self.min_q[k] / 1e3:.2f} kN at "
                             f"{self.since_start(self.min_q_stamp[k]):.2f} s")
            else:
                parts.append(f"{wheel} --")
        return text + ", ".join(parts)


def view_state(tally: Tally, *, source: str, rate: float, stale_reason: str | None,
               waiting: str) -> ViewState:
    """The view of the latest sample.

    Args:
        tally: the samples so far.
        source: what feeds the suite (shown in the header).
        rate: samples per second through the chain.
        stale_reason: the watchdog's reason while the input is stale (None: fresh).
        waiting: the reason shown before the first sample.
    """
    state = ViewState(source=source, rate=rate, samples=tally.samples)
    sample = tally.latest
    if sample is None:
        state.reason = waiting
        return state
    state.stamp = tally.since_start(tally.last_stamp)
    if sample.known:
        wheels = sample.wheels
        state.q = list(wheels.q)
        state.static_q = list(wheels.static_q)
        state.y = list(wheels.y)
        state.y_over_q = list(wheels.y_over_q)
        state.unloading = list(wheels.unloading)
        state.margin = wheels.margin
    state.lift_off = bool(sample.lift_off)
    state.reason = sample.reason
    if state.lift_off and tally.alarm_stamps and sample.reason != tally.raised_reason:
        # Held (e.g. recovering): first what raised it, however briefly that lasted.
        state.reason = (f"{tally.raised_reason} (at "
                        f"{tally.since_start(tally.alarm_stamps[-1]):.2f} s; now "
                        f"{sample.reason})")
    if stale_reason is not None:
        state.lift_off, state.reason = True, stale_reason
    return state


class Screen:
    """Draws frames in place: home, the lines (each erased to its end), erase below."""

    def __init__(self, stream: TextIO, params: Any, nadal: float):
        self.stream = stream
        self.tty = bool(getattr(stream, "isatty", lambda: False)())
        self.limit = params.min_wheel_load
        self.nadal = nadal
        nominal = params.nominal_wheel_load
        self.full_scale = math.ceil(2.2 * nominal / 1e4) * 1e4
        self.started = False

    def width(self) -> int:
        columns = shutil.get_terminal_size(fallback=(100, 24)).columns
        return max(70, min(columns, 120))

    def draw(self, state: ViewState) -> None:
        lines = render(state, limit=self.limit, nadal=self.nadal, full_scale=self.full_scale,
                       width=self.width(), color=self.tty)
        head = HOME
        if not self.started:
            head = (HIDE_CURSOR if self.tty else "") + CLEAR + HOME
            self.started = True
        self.stream.write(head + "".join(line + ERASE_LINE + "\n" for line in lines)
                          + ERASE_BELOW)
        self.stream.flush()

    def close(self) -> None:
        if self.started and self.tty:
            self.stream.write(SHOW_CURSOR)
            self.stream.flush()


EXAMPLES = """\
examples:
  railload monitor bags/paper_cycle                  # replay as recorded, with the view
  railload monitor bags/paper_cycle --rate 4         # four times the recorded speed
  railload monitor bags/paper_cycle --namespace /excavator_7 --params my_machine.yaml
  railload monitor                                   # live strokes and pressure/* topics
  railload monitor --namespace /excavator_7 --until-end --no-view

  # record what the monitor publishes (start the recorder first):
  railload record out/cycle &  railload monitor bags/paper_cycle --wait-for-subscribers 30
"""

#: Seconds between two frames of the view.
FRAME_PERIOD = 0.2
#: After the replay: how long to wait for samples still on their way [s].
DRAIN_TIMEOUT = 3.0
#: Without BAG and with --until-end: the input has ended after this long without a sample.
END_QUIET = 2.0
#: Without BAG: how long to look for a suite already running in the namespace [s].
PROBE_WAIT = 1.5
#: How often the ROS graph is checked for a second suite in the namespace [s].
GRAPH_CHECK = 1.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``railload monitor``."""
    parser.add_argument("bag", metavar="BAG", nargs="?", default=None,
                        help="rosbag2 folder (MCAP or sqlite3) to replay through the suite; "
                             "without it the suite works on the live topics")
    parser.add_argument("--params", metavar="FILE", default=None,
                        help="parameter file (default: the bundled config/excavator_17t.yaml)")
    parser.add_argument("--rate", type=float, default=1.0, metavar="R",
                        help="replay speed, 1 = as recorded (default 1)")
    parser.add_argument("--namespace", metavar="NS", default=None,
                        help="namespace of the machine's topics, e.g. /excavator_7 (default: "
                             "the root, or the namespace the bag was recorded in)")
    parser.add_argument("--no-view", action="store_true",
                        help="no terminal view: the nodes' log lines and the summary only")
    parser.add_argument("--until-end", action="store_true",
                        help="end when the input ends: without BAG, once samples came in and "
                             f"then none for {END_QUIET:g} s (with BAG this is always so)")
    parser.add_argument("--wait-for-subscribers", type=float, default=0.0, metavar="S",
                        help="with BAG: before playing, wait up to S seconds until another "
                             "process (e.g. 'railload record') subscribes to strokes and to "
                             "every output topic, so that it sees the whole replay (default 0)")


class StopSignals:
    """SIGINT and SIGTERM set :attr:`event`: the loops end, then the final frame and the
    summary are shown and the nodes destroyed.  A second signal raises KeyboardInterrupt.

    (rclpy's own handlers would shut the context down and raise KeyboardInterrupt at a
    moment of their choosing, possibly in the middle of the final frame.)
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.event = threading.Event()
        self._previous: dict[int, Any] = {}

    def install(self) -> None:
        """Take over SIGINT and SIGTERM (from the main thread only)."""
        if threading.current_thread() is threading.main_thread():
            for sig in self.SIGNALS:
                self._previous[sig] = signal.signal(sig, self._handle)

    def _handle(self, signum: int, frame: Any) -> None:
        if self.event.is_set():
            raise KeyboardInterrupt
        self.event.set()

    def restore(self) -> None:
        """The handlers from before."""
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous.clear()


# ----------------------------------------------------------------------------- checks
def normalized_namespace(text: str | None) -> str:
    """``/excavator_7`` for ``excavator_7``, ``/excavator_7/`` ...; ``''`` for the root."""
    from railload_ros.cli.main import CommandError

    if not text or not text.strip("/"):
        return ""
    namespace = "/" + text.strip("/")
    from rclpy.exceptions import InvalidNamespaceException
    from rclpy.validate_namespace import validate_namespace
    try:
        validate_namespace(namespace)
    except InvalidNamespaceException as error:
        reason = str(error).splitlines()[0].rstrip(" :")
        raise CommandError(f"invalid --namespace '{text}': {reason}") from None
    return namespace


@dataclass
class Setup:
    """Everything checked before ROS starts."""

    params: Any
    params_path: Path | None
    namespace: str
    bag: Path | None = None
    bag_prefix: str = ""
    expected: int | None = None
    bag_topics: tuple = ()


def check_arguments(args: argparse.Namespace) -> Setup:
    """Validate the parameter file, the bag and the options (one-line errors).

    Raises:
        CommandError, ParameterError, BagError: what the dispatcher reports in one line.
    """
    from railload_ros.cli.main import CommandError
    from railload_ros.core.params import load_params

    if not 0.01 <= args.rate <= 100.0:
        raise CommandError(f"--rate must be within [0.01, 100], got {args.rate:g}")
    if not args.wait_for_subscribers >= 0.0:
        raise CommandError(f"--wait-for-subscribers must be >= 0, got "
                           f"{args.wait_for_subscribers:g}")
    if args.wait_for_subscribers and args.bag is None:
        raise CommandError("--wait-for-subscribers needs a BAG to replay")
    params_path = Path(args.params) if args.params else None
    if params_path is not None and not params_path.is_file():
        raise CommandError(f"parameter file '{params_path}' does not exist")
    params = load_params(params_path)
    namespace = normalized_namespace(args.namespace)
    setup = Setup(params, params_path, namespace)
    if args.bag is None:
        return setup
    from railload_ros.bagio.info import bag_info
    from railload_ros.bagio.reader import read_sensor_recording
    # Reading the sensors finds missing topics, wrong types and damaged data before
    # anything plays; the strokes count tells when every sample has been through.
    recording = read_sensor_recording(args.bag)
    if recording.n_strokes == 0:
        raise CommandError(f"bag '{args.bag}' has no strokes message")
    info = bag_info(args.bag)
    setup.bag = Path(args.bag)
    setup.bag_prefix = recording.namespace
    setup.expected = recording.n_strokes
    setup.bag_topics = tuple(info.topics)
    if not namespace and recording.namespace:
        setup.namespace = "/" + recording.namespace.strip("/")
    return setup


# ----------------------------------------------------------------------------- run
def _source_label(setup: Setup, rate: float) -> str:
    where = setup.namespace or "/"
    if setup.bag is None:
        return f"live topics {where}"
    speed = "" if rate == 1.0 else f" at {rate:g}x"
    return f"bag {setup.bag.name}{speed} -> {where}"


def already_running(name: str, namespace: str) -> str:
    """The error text for a suite node found running in the namespace."""
    return (f"{name} already runs in {namespace or '/'}: a second suite there would "
            f"publish every output twice (stop it, or use another --namespace)")


#: Outcomes of the spin.
COMPLETE, INCOMPLETE, ENDED = "complete", "incomplete", "ended"


def run(args: argparse.Namespace) -> int:
    """Run the suite (and the replay) with the view; the exit code."""
    from railload_ros.cli.main import CommandError

    setup = check_arguments(args)

    import rclpy
    from rclpy.context import Context
    from rclpy.executors import ExternalShutdownException
    from rclpy.signals import SignalHandlerOptions

    from railload_ros.bagio.errors import BagError
    from railload_ros.core.params import ParameterError
    from railload_ros.nodes.composed_suite import ComposedSuite, running_suite_node
    from railload_ros.nodes.runtime import NodeStartupError

    view = not args.no_view
    context = Context()
    ros_args = ["railload_monitor"]
    if view:  # the nodes' log lines would scroll the view away; they still go to the log
        ros_args += ["--ros-args", "--disable-stdout-logs"]
    signals = StopSignals()
    rclpy.init(args=ros_args, context=context,
               signal_handler_options=SignalHandlerOptions.NO)
    signals.install()
    suite = None
    screen = None
    tally = Tally()
    code = 0
    try:
        if setup.bag is None:
            other = running_suite_node(context, setup.namespace, PROBE_WAIT, signals.event)
            if other:
                raise CommandError(already_running(other, setup.namespace))
        try:
            suite = ComposedSuite(context, namespace=setup.namespace,
                                  params_path=setup.params_path, bag=setup.bag,
                                  bag_namespace=setup.bag_prefix, bag_topics=setup.bag_topics,
                                  rate=args.rate, stop=signals.event)
        except (ParameterError, BagError, NodeStartupError) as error:
            raise CommandError(str(error).splitlines()[0]) from None
        suite.wheel_load.sample_listeners.append(tally.add)
        screen = Screen(sys.stdout, setup.params, suite.wheel_load.model.nadal)
        source = _source_label(setup, args.rate)
        if setup.bag is None:
            waiting = (f"waiting for {setup.namespace or ''}/strokes and "
                       f"{setup.namespace or ''}/pressure/*")
        else:
            waiting = "waiting for the replay to start"
        next_frame = [0.0]

        def frame(*, force: bool = False, finished: bool = False, footer=()) -> None:
            now = time.monotonic()
            if not view or (not force and not tally.changed and now < next_frame[0]):
                return
            tally.changed = False  # an alarm change is drawn at once
            next_frame[0] = now + FRAME_PERIOD
            node = suite.wheel_load
            stale = node.alarm_reason if (node.stale and tally.samples and not finished) \
                else None
            state = view_state(tally, source=source, rate=node.meter.rate(),
                               stale_reason=stale, waiting=waiting)
            state.finished = finished
            state.footer = list(footer)
            screen.draw(state)

        warning = ""
        outcome = None
        try:
            if suite.replay is not None:
                if args.wait_for_subscribers > 0:
                    waiting = "waiting for another process to subscribe"
                warning = suite.start_replay(args.wait_for_subscribers, frame)
                waiting = "waiting for the first sample"
                if warning and not view:
                    print(f"railload monitor: warning: {warning}", file=sys.stderr)
            outcome = _spin(suite, setup, tally, args, frame)
        except (KeyboardInterrupt, ExternalShutdownException):
            outcome = None
        if not context.ok() or signals.event.is_set():
            outcome = None  # stopped by SIGINT / SIGTERM
        footer = {None: ["stopped"], ENDED: ["input ended"]}.get(outcome, [])
        if warning:
            footer.append(f"note: {warning}")
        frame(force=True, finished=outcome == COMPLETE, footer=footer)
        if view:
            screen.close()
            screen = None
        print(tally.summary(setup.expected), flush=True)
        if suite.replay is not None and suite.replay.exit_code:
            print(f"railload monitor: error: the replay of '{setup.bag}' failed (see the "
                  f"log of bag_replay)", file=sys.stderr)
            code = suite.replay.exit_code
        elif outcome == INCOMPLETE:
            lost = setup.expected - tally.samples
            print(f"railload monitor: error: {lost} of the bag's {setup.expected} samples "
                  f"did not reach the wheel loads ({suite.stage_counts()}; the machine is "
                  f"too busy for --rate {args.rate:g}?)", file=sys.stderr)
            code = 1
    except KeyboardInterrupt:
        code = 0
    finally:
        if screen is not None:
            screen.close()
        if suite is not None:
            suite.close()
        rclpy.try_shutdown(context=context)
        signals.restore()  # the demo runs further commands in this process
    return code


def _spin(suite: ComposedSuite, setup: Setup, tally: Tally, args: argparse.Namespace,
          frame) -> str:
    """Spin until the end of the replay (COMPLETE: every sample processed, INCOMPLETE)
    or, with --until-end and no replay, of the input (ENDED).

    Raises:
        ExternalShutdownException: SIGINT / SIGTERM (see :meth:`ComposedSuite.spin_once`).
    """
    from rclpy.executors import ExternalShutdownException

    from railload_ros.cli.main import CommandError

    context = suite.context
    replay = suite.replay
    drain_deadline = None
    progress = 0
    next_check = time.monotonic() + GRAPH_CHECK
    while context.ok():
        suite.spin_once()
        frame()
        if time.monotonic() >= next_check:
            next_check = time.monotonic() + GRAPH_CHECK
            other = suite.duplicate_node()
            if other:
                raise CommandError(already_running(other, setup.namespace))
        if replay is not None:
            if not replay.finished():
                continue
            if tally.samples >= setup.expected:
                return COMPLETE
            if replay.exit_code:
                return INCOMPLETE
            now = time.monotonic()
            if drain_deadline is None or tally.samples != progress:
                drain_deadline, progress = now + DRAIN_TIMEOUT, tally.samples
            elif now >= drain_deadline:
                return INCOMPLETE
        elif args.until_end and tally.samples and \
                suite.wheel_load.meter.age() > END_QUIET:
            return ENDED
    raise ExternalShutdownException()
