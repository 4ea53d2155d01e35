"""``rotor-sim``: offline simulation to ROS 2 MCAP bags, plots, modes and bearing coefficients.

Subcommands (``rotor-sim <command> --help`` for each; ``docs/offline.md``):

* ``simulate`` runs a model (and scenario) without a ROS graph and writes the topics the live
  simulator publishes to an MCAP bag, stamped with sim time;
* ``record`` writes the live simulator's topics from a running graph to such a bag;
* ``plot`` draws orbits, time histories, a spectrum and a waterfall from such a bag;
* ``modes`` prints the damped natural frequencies, log decrements and whirl directions;
* ``coefficients`` prints the 8 frequency-reduced coefficients of each tilting-pad bearing.

Exit codes: 0 success, 2 bad arguments / model / scenario / file, 3 the simulation stopped on
a contact or numerical failure (the bag holds everything up to it), 130 interrupted by SIGINT
and 143 by SIGTERM (the bag is closed properly and holds every chunk computed so far).
"""

from __future__ import annotations

import argparse
import json
import math
import re
import shutil
import signal
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..core import run_config
from .common import (
    DEFAULT_CHUNK_DURATION,
    DEFAULT_DURATION,
    DEFAULT_SAMPLE_RATE,
    EXIT_FAILURE,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_SIGNAL_BASE,
    EXIT_USAGE,
    UsageError,
)

METHOD_NAMES = ("rosw", "rk4")
"""The integration methods (the keys of :data:`rotor_sim_ros.core.simulation.METHODS`; listed
here so that ``--help`` and ``plot`` do not load the physics core)."""


# -- argument types -----------------------------------------------------------------------------

def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number")
    return value


def _positive(text: str) -> float:
    value = _number(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number > 0")
    return value


def _non_negative(text: str) -> float:
    value = _number(text)
    if not value >= 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number >= 0")
    return value


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


def _count(text: str) -> int:
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be >= 1")
    return value


def _setting(name: str):
    """Argument type of a run setting: a number inside its range (:mod:`~..core.run_config`).

    The message is the simulator node's for the same parameter.
    """
    setting = run_config.SETTINGS[name]
    parse = _integer if isinstance(setting.default, int) else _number

    def checked(text: str) -> float | int:
        value = parse(text)
        problem = setting.problem(value)
        if problem:
            raise argparse.ArgumentTypeError(f"{value:g}: {problem}")
        return value

    checked.__name__ = name  # argparse names the type in some messages
    return checked


def _bounded_count(lo: int, hi: int):
    """Argument type of an integer in ``[lo, hi]``."""
    def checked(text: str) -> int:
        value = _integer(text)
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"{value}: must be in [{lo}, {hi}]")
        return value

    return checked


_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|nan)$", re.IGNORECASE)


def join_negative_values(argv: Sequence[str]) -> list[str]:
    """Attach a negative number to the long option before it (``--dt -1e-6`` → ``--dt=-1e-6``).

    argparse takes ``-1e-6`` for an option (it knows only plain negative literals as values), so
    the option would be reported as missing its value instead of the value as out of range.
    """
    out: list[str] = []
    for token in argv:
        if out and _NEGATIVE_NUMBER.match(token) and out[-1].startswith("--") \
                and "=" not in out[-1]:
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out


# -- speed --------------------------------------------------------------------------------------

def _speed_arg(args: argparse.Namespace) -> float | None:
    if args.rpm is not None:
        return args.rpm * 2.0 * math.pi / 60.0
    return args.speed


# -- simulate -----------------------------------------------------------------------------------

NODE_NAME = "/simulator"
"""Fully qualified name of the live simulator node (the ``hardware_id`` of its status)."""
DATA_QOS_DEPTH = run_config.default("qos_depth")
"""History depth of the live node's data publishers (its ``qos_depth`` default)."""
RUN_LABELS = {"sample_rate": "--sample-rate", "samples_per_rev": "--samples-per-rev",
              "chunk_duration": "--chunk-duration"}
"""How the run settings are named on this command line (in check messages)."""
CLOCK_QOS_DEPTH = 1
DIAGNOSTICS_QOS_DEPTH = 10


def to_ns(t: float) -> int:
    """Return sim time ``t`` (s) in integer nanoseconds, as in ``builtin_interfaces/Time``."""
    from ..messages.diagnostics import time_message

    stamp = time_message(t)
    return stamp.sec * 1_000_000_000 + stamp.nanosec


@dataclass
class RunResult:
    """Outcome of :meth:`OfflineSimulator.run`."""

    status: str
    sim_time: float
    wall_time: float
    chunks: int
    counts: dict[str, int]
    failure: object | None = None
    signum: int | None = None


class _Interrupt:
    """SIGINT and SIGTERM handler for the run loops (``simulate``, ``record``).

    The first signal asks the loop to stop after the chunk in progress, so the bag is closed
    with every complete chunk and its result record; later signals only repeat the request
    (a compiled kernel cannot be interrupted anyway).  ``signum`` is the first signal received.
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.signum: int | None = None
        self._previous: dict[int, object] = {}

    @property
    def requested(self) -> bool:
        """Whether a stop was asked for."""
        return self.signum is not None

    def __enter__(self) -> _Interrupt:
        try:
            for sig in self.SIGNALS:
                self._previous[sig] = signal.signal(sig, self._handle)
        except ValueError:  # not the main thread: leave the handlers alone
            self._previous = {}
        return self

    def __exit__(self, *exc: object) -> None:
        for sig, previous in self._previous.items():
            signal.signal(sig, previous)

    def _handle(self, signum: int, frame: object) -> None:
        if self.signum is None:
            self.signum = signum


class OfflineSimulator:
    """The live simulator's publishing loop without a ROS graph, written to a bag.

    Per chunk of ``round(chunk_duration / dt)`` integrator steps, with the node's
    :class:`~rotor_sim_ros.messages.session.SimulatorSession` (pacing target 0: as fast as
    possible): every stream's message is written on ``/<topic>``, then ``/clock`` (the sim time
    of the chunk's last output sample), then one ``/diagnostics`` array with the simulator
    status (stamped with the sim time of the chunk end, which stands in for the node's
    clock).  The latched ``/<topic>/info`` descriptions come first, at time 0.  Every message
    of a chunk is logged at the sim time of the chunk's end (integer ns).
    """

    def __init__(self, model, scenario=None, method: str = "rosw", dt: float | None = None,
                 sample_rate: float = DEFAULT_SAMPLE_RATE,
                 chunk_duration: float = DEFAULT_CHUNK_DURATION, seed: int = 0):
        from ..core.output import OutputStage
        from ..core.simulation import Simulation
        from ..messages.session import SimulatorSession

        self.sim = Simulation(model, scenario, method=method, dt=dt, seed=seed)
        self.stage = OutputStage(self.sim, sample_rate)
        self.session = SimulatorSession(self.sim, self.stage, chunk_duration)

    def chunk_steps(self, duration: float) -> list[int]:
        """Integrator steps of each chunk to reach ``duration`` (s, rounded to whole steps).

        Whole chunks of the configured size, the last one shorter if ``duration`` is not a
        multiple of it.
        """
        total = max(1, round(duration / self.sim.dt))
        full, rest = divmod(total, self.session.n_steps)
        return [self.session.n_steps] * full + ([rest] if rest else [])

    def check(self, duration: float, out: Path) -> None:
        """Refuse, before any file is created, a run that cannot give what it is asked for.

        The sampling must pass the running speed's 2X and a chunk fit in memory
        (:func:`~..core.run_config.check_run`); ``duration`` must outlast the output filter's
        delay (else no sample is written); the bag's estimated size must fit on the disk.
        Raises :class:`UsageError` naming the argument.
        """
        stage = self.stage
        try:
            run_config.check_run(stage, self.session.n_steps, RUN_LABELS)
        except run_config.RunConfigError as exc:
            raise UsageError(str(exc)) from None
        first = stage.latency + stage.dt_out
        if duration < first:
            raise UsageError(
                f"--duration {duration:g} s: the output filter at --sample-rate "
                f"{stage.sample_rate:g} Hz delays the output by {stage.latency:.4g} s, so no "
                f"sample would be written; give at least {first:.4g} s")
        channels = sum(len(c) for c in stage.channels.values())
        size = run_config.BYTES * channels * duration * stage.sample_rate
        free = shutil.disk_usage(out.parent).free
        if size > free:
            raise UsageError(
                f"--duration {duration:g} s at --sample-rate {stage.sample_rate:g} Hz writes "
                f"about {size / 2**30:.3g} GiB of samples ({channels} channels); only "
                f"{free / 2**30:.3g} GiB are free in {out.parent}")

    def _register(self, bag) -> None:
        for name, msg_type, latched, depth in record_topics(
                data_topics=[s.topic for s in self.session.streams.streams]):
            bag.add_topic(name, msg_type, latched=latched, depth=depth)

    def run_metadata(self, duration: float, command: str) -> dict[str, str]:
        """Return the :data:`~rotor_sim_ros.tools.bag.RUN_METADATA` record of this run."""
        from importlib.metadata import PackageNotFoundError, version

        from .bag import model_summary

        sim = self.sim
        try:
            package = version("rotor_sim_ros")
        except PackageNotFoundError:
            package = "unknown"
        return {"model": sim.model.name, "model_source": sim.model.source,
                "scenario": sim.scenario.name if sim.scenario else "none",
                "method": sim.method, "integrator_dt": repr(sim.dt), "seed": str(sim.seed),
                "sample_rate": repr(self.stage.sample_rate),
                "chunk_duration": repr(self.session.chunk_sim_time),
                "chunk_steps": str(self.session.n_steps),
                "duration_requested": repr(duration), "command": command,
                "package_version": package, "time_base": "sim time, ns from t = 0",
                "model_summary": json.dumps(model_summary(sim.model), sort_keys=True)}

    def run(self, out: Path, duration: float, force: bool = False,
            progress: bool | None = None, stop=lambda: False, command: str = "") -> RunResult:
        """Simulate whole chunks until ``duration`` (s), a failure or ``stop()``.

        Writes ``out`` (refusing to replace it unless ``force``: :class:`FileExistsError`).
        """
        import time

        from ..messages.diagnostics import clock_message, diagnostic_array
        from .bag import RESULT_METADATA, RUN_METADATA, BagWriter
        from .progress import Progress

        sim, session = self.sim, self.session
        steps = self.chunk_steps(duration)
        meter = Progress(sum(steps) * sim.dt, enabled=progress)
        started = time.monotonic()
        session.start(started)
        status = "complete"
        with BagWriter(out, overwrite=force) as bag:
            bag.add_metadata(RUN_METADATA, self.run_metadata(duration, command))
            self._register(bag)
            for topic, msg in session.streams.info_messages():
                bag.write(f"/{topic}", msg, 0)
            try:
                for n_steps in steps:
                    if stop():
                        status = "interrupted"
                        break
                    result = session.compute(n_steps)
                    stamp = to_ns(sim.t)
                    for topic, msg in result.messages:
                        bag.write(f"/{topic}", msg, stamp)
                    if result.messages:
                        bag.write("/clock", clock_message(session.sample_time(result.out)),
                                  stamp)
                    session.record(result, time.monotonic())
                    bag.write("/diagnostics",
                              diagnostic_array(sim.t, [session.status(NODE_NAME)]), stamp)
                    bag.flush()
                    meter.update(sim.t)
                    if result.failure is not None:
                        status = "failed"
                        break
            except KeyboardInterrupt:
                status = "interrupted"
            wall = time.monotonic() - started
            failure = session.failure
            bag.add_metadata(RESULT_METADATA, {
                "status": status, "sim_time": repr(sim.t),
                "last_sample_time": repr(session.last_sample_time),
                "chunks": str(session.chunks), "wall_time_s": f"{wall:.3f}",
                "failure": failure.describe() if failure is not None else ""})
        meter.finish(sim.t)
        return RunResult(status, sim.t, wall, session.chunks, dict(bag.counts), failure)


def simulate_to_bag(model, scenario, out: Path, method: str = "rosw", dt: float | None = None,
                    duration: float = DEFAULT_DURATION, sample_rate: float = DEFAULT_SAMPLE_RATE,
                    chunk_duration: float = DEFAULT_CHUNK_DURATION, seed: int = 0,
                    force: bool = False, progress: bool | None = None,
                    command: str = "") -> RunResult:
    """Run the simulation offline and write the simulator's topics to an MCAP bag.

    SIGINT or SIGTERM stops the run after the chunk in progress (the bag is closed with
    everything so far). Raises :class:`UsageError` for parameters the core rejects or a run
    that cannot fit (:meth:`OfflineSimulator.check`), before any file is created, and
    :class:`FileExistsError` when ``out`` exists and ``force`` is false.
    """
    try:
        runner = OfflineSimulator(model, scenario, method=method, dt=dt, sample_rate=sample_rate,
                                  chunk_duration=chunk_duration, seed=seed)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    except RuntimeError as exc:
        raise UsageError(f"cannot set up model {model.name!r}: {exc}") from None
    runner.check(duration, out)
    with _Interrupt() as interrupt:
        result = runner.run(out, duration, force=force, progress=progress,
                            stop=lambda: interrupt.requested, command=command)
    result.signum = interrupt.signum
    return result


def _check_out(out: Path, force: bool) -> Path:
    """Validate the ``--out`` bag path (raises :class:`UsageError`)."""
    if out.suffix != ".mcap":
        raise UsageError(f"--out {out}: the file name must end in .mcap")
    if out.is_dir():
        raise UsageError(f"--out {out} is a directory; give a file name ending in .mcap")
    if not out.parent.is_dir():
        existing = next((p for p in out.parents if p.exists()), None)
        if existing is not None and not existing.is_dir():
            raise UsageError(f"--out {out}: {existing} is a file, not a directory")
        raise UsageError(f"--out {out}: directory {out.parent} does not exist")
    if out.exists() and not force:
        raise UsageError(f"--out {out} exists; refusing to overwrite it (use --force)")
    return out


def cmd_simulate(args: argparse.Namespace) -> int:
    """Run ``rotor-sim simulate``."""
    from .bag import BagError
    from .inputs import load_inputs

    model, scenario, notes = load_inputs(args.model, args.scenario)
    for note in notes:
        print(f"rotor-sim: note: {note}", file=sys.stderr)
    duration = args.duration if args.duration is not None else (
        scenario.duration if scenario is not None else DEFAULT_DURATION)
    out = _check_out(Path(args.out), args.force)
    try:
        result = simulate_to_bag(model, scenario, out, method=args.method, dt=args.dt,
                                 duration=duration, sample_rate=args.sample_rate,
                                 chunk_duration=args.chunk_duration, seed=args.seed,
                                 force=args.force, progress=args.progress,
                                 command=" ".join(["rotor-sim", *args.argv]))
    except FileExistsError:
        raise UsageError(f"--out {out} exists; refusing to overwrite it (use --force)") from None
    except (OSError, BagError) as exc:
        raise UsageError(f"--out {out}: {exc}") from None
    total = sum(result.counts.values())
    summary = (f"{out}: {total} messages, {result.chunks} chunks, sim time "
               f"{result.sim_time:.4f} s in {result.wall_time:.1f} s wall "
               f"(real-time factor {result.sim_time / max(result.wall_time, 1e-9):.3g})")
    if result.status == "failed":
        print(f"rotor-sim: simulation stopped: {result.failure.describe()}", file=sys.stderr)
        print(f"rotor-sim: wrote {summary}", file=sys.stderr)
        return EXIT_FAILURE
    if result.status == "interrupted":
        name = signal.Signals(result.signum).name if result.signum else "interrupt"
        print(f"rotor-sim: interrupted by {name}; wrote {summary}", file=sys.stderr)
        return EXIT_SIGNAL_BASE + result.signum if result.signum else EXIT_INTERRUPTED
    print(f"wrote {summary}")
    return EXIT_OK


# -- record -------------------------------------------------------------------------------------

def record_topics(namespace: str = "", data_topics: Sequence[str] | None = None
                  ) -> list[tuple[str, type, bool, int]]:
    """Return the simulator's topics as ``(name, type, latched, depth)``.

    ``data_topics``: the waveform topics (default: every output group's); they and their
    ``/info`` are under ``namespace``; ``/clock`` and ``/diagnostics`` are absolute.
    """
    from diagnostic_msgs.msg import DiagnosticArray
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64MultiArray, String

    from ..messages.streams import GROUP_TOPICS

    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    data = list(GROUP_TOPICS.values()) if data_topics is None else list(data_topics)
    topics = [(f"{ns}/{t}/info", String, True, 1) for t in data]
    topics += [(f"{ns}/{t}", Float64MultiArray, False, DATA_QOS_DEPTH) for t in data]
    topics += [("/clock", Clock, False, CLOCK_QOS_DEPTH),
               ("/diagnostics", DiagnosticArray, False, DIAGNOSTICS_QOS_DEPTH)]
    return topics


def cmd_record(args: argparse.Namespace) -> int:
    """Run ``rotor-sim record``."""
    import time

    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from rclpy.signals import SignalHandlerOptions

    from ..messages.qos import reliable
    from .bag import BagWriter

    out = _check_out(Path(args.out), args.force)
    topics = record_topics(args.namespace)
    context = rclpy.Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    counts: dict[str, int] = {}
    try:
        node = rclpy.create_node(
            "rotor_sim_recorder", context=context,
            parameter_overrides=[Parameter("use_sim_time", value=not args.system_time)])
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        clock = node.get_clock()
        with BagWriter(out, overwrite=args.force) as bag, _Interrupt() as interrupt:
            bag.add_metadata("rotor_sim_ros/record", {
                "time_base": "system time" if args.system_time else "sim time (/clock)",
                "namespace": args.namespace, "command": " ".join(["rotor-sim", *args.argv])})
            for name, msg_type, latched, depth in topics:
                bag.add_topic(name, msg_type, latched=latched, depth=depth)
                qos = reliable(depth, latched)

                def store(data: bytes, name: str = name) -> None:
                    bag.write_serialized(name, data, max(clock.now().nanoseconds, 0))

                node.create_subscription(msg_type, name, store, qos, raw=True)
            print(f"rotor-sim record: recording {len(topics)} topics to {out} "
                  f"({'system' if args.system_time else 'sim'} time); Ctrl-C to stop",
                  file=sys.stderr)
            end = time.monotonic() + args.duration if args.duration else math.inf
            try:
                while not interrupt.requested and time.monotonic() < end:
                    executor.spin_once(timeout_sec=min(0.1, max(end - time.monotonic(), 0)))
            except KeyboardInterrupt:
                pass
            counts = dict(bag.counts)
        executor.shutdown()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    got = ", ".join(f"{t} {n}" for t, n in counts.items() if n) or "no messages"
    print(f"wrote {out}: {sum(counts.values())} messages ({got})")
    return EXIT_OK


# -- plot ---------------------------------------------------------------------------------------

def cmd_plot(args: argparse.Namespace) -> int:
    """Run ``rotor-sim plot``."""
    from ..messages.waveform import LayoutError
    from .bag import BagError, MissingDataError, read_streams

    path = Path(args.bag)
    if not path.is_file():
        raise UsageError(f"bag {path} does not exist (or is not a file)")
    if args.t0 is not None and args.t1 is not None and args.t1 <= args.t0:
        raise UsageError(f"--t1 {args.t1} must be greater than --t0 {args.t0}")
    try:
        rec = read_streams(path, args.t0, args.t1)
    except (BagError, LayoutError) as exc:
        raise UsageError(str(exc)) from None
    if rec.truncated:
        print(f"rotor-sim plot: note: {rec.truncated}", file=sys.stderr)
    if not rec.streams:
        raise UsageError(f"{path}: no waveform topics (Float64MultiArray) in the bag")
    empty = [t for t, s in rec.streams.items() if s.data.shape[1] == 0]
    if len(empty) == len(rec.streams):
        raise UsageError(f"{path}: no samples in the selected time range")
    from .plots import PlotError, build_figures, save_figures

    try:
        figures = build_figures(rec, probe=args.probe)
    except (MissingDataError, PlotError) as exc:
        raise UsageError(str(exc)) from None
    try:
        written = save_figures(figures, args.out, dpi=args.dpi)
    except OSError as exc:
        raise UsageError(f"--out {args.out}: cannot write the figures: {exc}") from None
    for path_written in written:
        print(path_written)
    return EXIT_OK


# -- modes and coefficients ---------------------------------------------------------------------

def _system(args: argparse.Namespace):
    from ..core.system import RotorSystem
    from .inputs import load_inputs

    model, _, _ = load_inputs(args.model, None)
    return model, RotorSystem(model)


def cmd_modes(args: argparse.Namespace) -> int:
    """Run ``rotor-sim modes``."""
    from ..core.linearize import modal_analysis

    model, system = _system(args)
    try:
        modes = modal_analysis(system, speed=_speed_arg(args), n_modes=args.n_modes)
    except (ValueError, RuntimeError) as exc:  # numpy's LinAlgError is a ValueError
        raise UsageError(f"modal analysis of {model.name!r} failed: {exc}") from None
    if args.json:
        print(json.dumps(modes.as_dict(), indent=2))
        return EXIT_OK
    speed = modes.speed
    print(f"model {model.name}: damped modes at {speed:.2f} rad/s "
          f"({speed * 60 / (2 * math.pi):.0f} rpm), linearised about the static equilibrium")
    print(f"{'mode':>4}  {'f (Hz)':>10}  {'f (rpm)':>10}  {'order':>6}  {'log dec':>8}  "
          f"{'zeta':>7}  whirl")
    for i, (f, ld, z, w) in enumerate(zip(modes.frequency_hz, modes.log_decrement,
                                          modes.damping_ratio, modes.whirl, strict=True)):
        order = f * 2 * math.pi / speed if speed > 0 else float("nan")
        print(f"{i + 1:>4}  {f:>10.3f}  {f * 60:>10.1f}  {order:>6.3f}  {ld:>8.4f}  "
              f"{z:>7.4f}  {w}")
    if not len(modes.frequency):
        print("(no oscillatory modes found)")
    return EXIT_OK


def cmd_coefficients(args: argparse.Namespace) -> int:
    """Run ``rotor-sim coefficients``."""
    from ..core.linearize import bearing_coefficients

    model, system = _system(args)
    try:
        coefs = bearing_coefficients(system, speed=_speed_arg(args),
                                     whirl_ratio=args.whirl_ratio)
    except (ValueError, RuntimeError) as exc:
        raise UsageError(f"bearing coefficients of {model.name!r} failed: {exc}") from None
    if args.json:
        print(json.dumps([c.as_dict() for c in coefs], indent=2))
        return EXIT_OK
    if not coefs:
        print(f"model {model.name}: no tilting-pad bearings")
        return EXIT_OK
    for c in coefs:
        d = c.as_dict()
        print(f"bearing {c.support}: speed {c.speed:.2f} rad/s "
              f"({c.speed * 60 / (2 * math.pi):.0f} rpm), pads condensed at whirl "
              f"{c.whirl:.2f} rad/s; static film force on the journal "
              f"({c.load[0]:.4g}, {c.load[1]:.4g}) N")
        print(f"  {'':3}{'K (N/m)':^28}   {'C (N*s/m)':^28}".rstrip())
        print(f"  {'':3}{'x':>14}{'y':>14}   {'x':>14}{'y':>14}")
        for r in "xy":
            print(f"  {r:<3}{d['k' + r + 'x']:>14.5g}{d['k' + r + 'y']:>14.5g}   "
                  f"{d['c' + r + 'x']:>14.5g}{d['c' + r + 'y']:>14.5g}")
    print("force on the journal f = -K (x, y) - C (x', y'); rows/columns x (horizontal), "
          "y (vertical, up)")
    return EXIT_OK


# -- parser -------------------------------------------------------------------------------------

def build_parser() -> argparse.ArgumentParser:
    """Build the ``rotor-sim`` argument parser."""
    parser = argparse.ArgumentParser(
        prog="rotor-sim", description="Offline tools of rotor_sim_ros: simulate to ROS 2 MCAP "
        "bags, plot them, linear modes and bearing coefficients (docs/offline.md).",
        epilog="Exit codes: 0 ok, 2 bad arguments/model/scenario/file, 3 simulation stopped on "
        "contact or numerical failure, 130 interrupted.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    sim = sub.add_parser(
        "simulate", help="run a model offline and write the simulator's topics to an MCAP bag",
        description="Run MODEL (and SCENARIO) without a ROS graph and write exactly the topics "
        "the live simulator publishes (waveform topics, their latched /info, /clock, "
        "/diagnostics) to a ROS 2 MCAP bag. Every message is logged at the sim time of its "
        "chunk's end, so 'ros2 bag play --clock FILE.mcap' replays it in sim time.",
        epilog="MODEL and SCENARIO are shipped names (e.g. compressor8_tpb_sfd, case2_32x_sfd) "
        "or YAML files. Exit codes: 0 done, 2 bad arguments/model/scenario/output, 3 contact or "
        "numerical failure (bag closed with the valid data and an ERROR diagnostic), "
        "130 interrupted by SIGINT (bag closed with everything computed so far).")
    sim.add_argument("model", nargs="?", metavar="MODEL",
                     help="model name or file; may be omitted (or '-') when --scenario names "
                     "its model")
    sim.add_argument("--scenario", "-s", metavar="S",
                     help="scenario name or file (initial unbalance, timed events, duration)")
    sim.add_argument("--method", choices=METHOD_NAMES, default="rosw",
                     help="integrator: rosw (fast Rosenbrock-W, default) or rk4 (the paper's)")
    sim.add_argument("--dt", type=_positive, metavar="DT",
                     help="integrator step, s (default: 1/6400 for rosw, the model's for rk4)")
    sim.add_argument("--duration", "-t", type=_positive, metavar="T",
                     help=f"sim time to run, s (default: the scenario's, else "
                     f"{DEFAULT_DURATION:g})")
    sim.add_argument("--sample-rate", type=_setting("sample_rate"), default=DEFAULT_SAMPLE_RATE,
                     metavar="HZ",
                     help=f"output sample rate, Hz (default {DEFAULT_SAMPLE_RATE:g})")
    sim.add_argument("--chunk-duration", type=_setting("chunk_duration"),
                     default=DEFAULT_CHUNK_DURATION,
                     metavar="S", help=f"sim time per published chunk, s (default "
                     f"{DEFAULT_CHUNK_DURATION:g})")
    sim.add_argument("--seed", type=_setting("seed"), default=run_config.default("seed"),
                     metavar="N",
                     help="seed of the probe noise (default 0)")
    sim.add_argument("--out", "-o", required=True, metavar="FILE.mcap", help="bag file to write")
    sim.add_argument("--force", "-f", action="store_true",
                     help="overwrite FILE.mcap if it exists")
    sim.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                     help="show a progress line on stderr (default: only on a terminal)")
    sim.set_defaults(func=cmd_simulate)

    record = sub.add_parser(
        "record", help="record the live simulator's topics into an MCAP bag",
        description="Subscribe to the live simulator's topics (the waveform topics and their "
        "latched /info under NAMESPACE, /clock, /diagnostics) and write every message, as "
        "received, to a ROS 2 MCAP bag in the layout of 'rotor-sim simulate'. Messages are "
        "logged at the recorder's sim time (from /clock; latched descriptions received before "
        "the first /clock at 0) unless --system-time. Stops on Ctrl-C (exit 0) or after "
        "--duration seconds of wall time.")
    record.add_argument("--out", "-o", required=True, metavar="FILE.mcap",
                        help="bag file to write")
    record.add_argument("--force", "-f", action="store_true",
                        help="overwrite FILE.mcap if it exists")
    record.add_argument("--namespace", default="", metavar="NS",
                        help="namespace of the simulator's data topics (default: none)")
    record.add_argument("--duration", "-t", type=_positive, metavar="T",
                        help="stop after T seconds of wall time (default: at Ctrl-C)")
    record.add_argument("--system-time", action="store_true",
                        help="log messages at the system time instead of sim time")
    record.set_defaults(func=cmd_record)

    plot = sub.add_parser(
        "plot", help="draw orbits, time histories, spectrum and waterfall from a bag",
        description="Read a bag written by 'rotor-sim simulate' (or recorded from the live "
        "simulator) and write PNGs: bearing, node and damper-housing orbits with their "
        "clearance circles, probe, bearing-force and pad time histories, a probe spectrum and "
        "a waterfall. Prints the files written.")
    plot.add_argument("bag", metavar="FILE.mcap", help="the bag to read")
    plot.add_argument("--out", "-o", required=True, metavar="DIR",
                      help="directory for the PNGs (created if missing)")
    plot.add_argument("--probe", metavar="NAME",
                      help="probe for the spectrum and waterfall (default: the first)")
    plot.add_argument("--t0", type=_non_negative, metavar="T", help="start time, s")
    plot.add_argument("--t1", type=_positive, metavar="T", help="end time, s")
    plot.add_argument("--dpi", type=_bounded_count(10, 1200), default=110,
                      help="resolution, dots per inch, 10-1200 (default 110)")
    plot.set_defaults(func=cmd_plot)

    for name, func, what in (("modes", cmd_modes, "damped natural frequencies (Hz, rpm), log "
                              "decrements and whirl directions of the linearised system"),
                             ("coefficients", cmd_coefficients, "the 8 frequency-reduced "
                              "stiffness and damping coefficients of each tilting-pad bearing "
                              "(SI)")):
        p = sub.add_parser(name, help=what.split(" of ")[0] if name == "modes" else
                           "8 stiffness/damping coefficients per bearing",
                           description=f"Print {what}, about the static equilibrium at the "
                           "given speed (default: the model's).")
        p.add_argument("model", metavar="MODEL", help="model name or file")
        speed = p.add_mutually_exclusive_group()
        speed.add_argument("--speed", type=_positive, metavar="RAD_S",
                           help="shaft speed, rad/s")
        speed.add_argument("--rpm", type=_positive, metavar="N", help="shaft speed, rpm")
        p.add_argument("--json", action="store_true",
                       help="print the core's as_dict() data as JSON instead of a table")
        if name == "modes":
            p.add_argument("--n-modes", type=_count, default=12, metavar="N",
                           help="number of modes, lowest first (default 12)")
        else:
            p.add_argument("--whirl-ratio", type=_positive, default=1.0, metavar="R",
                           help="whirl frequency / shaft speed of the pad condensation "
                           "(default 1: synchronous)")
        p.set_defaults(func=func)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``rotor-sim`` command line; returns the exit code."""
    argv = join_negative_values(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2, message already printed)
        return int(exc.code) if isinstance(exc.code, int) else EXIT_USAGE
    args.argv = argv
    try:
        return args.func(args)
    except UsageError as exc:
        print(f"rotor-sim {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"rotor-sim {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
