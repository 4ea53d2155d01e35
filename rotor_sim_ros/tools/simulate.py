"""``rotor-sim simulate``: the live simulator's publishing loop without a ROS graph, to a bag.

:class:`OfflineSimulator` runs the node's chunk loop (:class:`~rotor_sim_ros.core.run.Run`)
as fast as possible and writes every message the node would publish to an MCAP bag;
:func:`simulate_to_bag` adds the checks and the signal handling, :func:`cmd_simulate` the
command line.
"""

from __future__ import annotations

import argparse
import json
import shutil
import signal
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from ..core import run_config
from ..core.run import open_run
from ..messages.diagnostics import clock_message, diagnostic_array, run_status, time_message
from ..messages.ground_truth import (
    SCHEDULE_TOPIC,
    TRUTH_TOPIC,
    schedule_message,
    truth_message,
)
from ..messages.streams import OutputStreams
from .bag import RESULT_METADATA, RUN_METADATA, BagError, BagWriter, model_summary
from .bag_output import Interrupt, check_out, record_topics
from .common import (
    DEFAULT_CHUNK_DURATION,
    DEFAULT_DURATION,
    DEFAULT_SAMPLE_RATE,
    EXIT_FAILURE,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_SIGNAL_BASE,
    UsageError,
)
from .inputs import load_inputs
from .progress import Progress

NODE_NAME = "/simulator"
"""Fully qualified name of the live simulator node (the ``hardware_id`` of its status)."""
RUN_LABELS = {"dt": "--dt", "tolerance": "--tolerance", "sample_rate": "--sample-rate",
              "chunk_duration": "--chunk-duration"}
"""How the run settings are named on this command line (in check messages)."""


def to_ns(t: float) -> int:
    """Return sim time ``t`` (s) in integer nanoseconds, as in ``builtin_interfaces/Time``."""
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
    truths: list[dict] = field(default_factory=list)
    """The ground truth of every chunk written (the core's dicts), in order."""


class OfflineSimulator:
    """The live simulator's publishing loop without a ROS graph, written to a bag.

    Per chunk of ``round(chunk_duration / dt)`` integrator steps, with the node's
    :class:`~rotor_sim_ros.core.run.Run` (pacing target 0: as fast as possible; the sampling
    and the chunk are checked against the model by :func:`~rotor_sim_ros.core.run.open_run`,
    :class:`~rotor_sim_ros.core.run_config.RunConfigError` if they do not fit): every stream's
    message is written on ``/<topic>``, then the chunk's ``/ground_truth``, then ``/clock``
    (the sim time of the chunk's last output sample), then one ``/diagnostics`` array with the
    simulator status (stamped with the sim time of the chunk end, which stands in for the
    node's clock).  The latched ``/<topic>/info`` descriptions and ``/ground_truth/schedule``
    come first, at time 0.  Every message of a chunk is logged at the sim time of the chunk's
    end (integer ns).
    """

    def __init__(self, model, scenario=None, method: str = "rosw", dt: float | None = None,
                 sample_rate: float = DEFAULT_SAMPLE_RATE,
                 chunk_duration: float = DEFAULT_CHUNK_DURATION, seed: int = 0,
                 tolerance: float | None = None):
        config = run_config.RunConfig(
            method=method, dt=dt or 0.0, sample_rate=sample_rate, chunk_duration=chunk_duration,
            real_time_factor=0.0, seed=seed,
            tolerance=run_config.default("tolerance") if tolerance is None else tolerance)
        self.run_state = open_run(model, scenario, config, OutputStreams, RUN_LABELS)
        self.sim, self.stage = self.run_state.sim, self.run_state.stage

    def chunk_steps(self, duration: float) -> list[int]:
        """Integrator steps of each chunk to reach ``duration`` (s, rounded to whole steps).

        Whole chunks of the configured size, the last one shorter if ``duration`` is not a
        multiple of it.
        """
        total = max(1, round(duration / self.sim.dt))
        full, rest = divmod(total, self.run_state.n_steps)
        return [self.run_state.n_steps] * full + ([rest] if rest else [])

    def check(self, duration: float, out: Path) -> None:
        """Refuse, before any file is created, a run that cannot give what it is asked for.

        ``duration`` must outlast the output filter's delay (else no sample is written) and
        the bag's estimated size fit on the disk (the sampling and the chunk were checked when
        the run was set up).  Raises :class:`UsageError` naming the argument.
        """
        stage = self.stage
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
                data_topics=[s.topic for s in self.run_state.packer.streams]):
            bag.add_topic(name, msg_type, latched=latched, depth=depth)

    def run_metadata(self, duration: float, command: str) -> dict[str, str]:
        """Return the :data:`~rotor_sim_ros.tools.bag.RUN_METADATA` record of this run."""
        sim = self.sim
        try:
            package = version("rotor_sim_ros")
        except PackageNotFoundError:
            package = "unknown"
        return {"model": sim.model.name, "model_source": sim.model.source,
                "scenario": sim.scenario.name if sim.scenario else "none",
                "method": sim.method, "integrator_dt": repr(sim.dt),
                "tolerance": repr(sim.tolerance) if sim.tolerance is not None else "none",
                "seed": str(sim.seed),
                "sample_rate": repr(self.stage.sample_rate),
                "chunk_duration": repr(self.run_state.chunk_sim_time),
                "chunk_steps": str(self.run_state.n_steps),
                "duration_requested": repr(duration), "command": command,
                "package_version": package, "time_base": "sim time, ns from t = 0",
                "model_summary": json.dumps(model_summary(sim.model), sort_keys=True)}

    def run(self, out: Path, duration: float, force: bool = False,
            progress: bool | None = None, stop=lambda: False, command: str = "",
            latched: Sequence[tuple[str, object]] = ()) -> RunResult:
        """Simulate whole chunks until ``duration`` (s), a failure or ``stop()``.

        Writes ``out`` (refusing to replace it unless ``force``: :class:`FileExistsError`).
        ``latched``: further ``(topic, message)`` pairs recorded as latched topics at t = 0,
        after the descriptions (a sweep's ``/run_parameters``).
        """
        sim, state = self.sim, self.run_state
        steps = self.chunk_steps(duration)
        meter = Progress(sum(steps) * sim.dt, enabled=progress)
        started = time.monotonic()
        state.start(started)
        status = "complete"
        with BagWriter(out, overwrite=force) as bag:
            bag.add_metadata(RUN_METADATA, self.run_metadata(duration, command))
            self._register(bag)
            for topic, msg in state.packer.info_messages():
                bag.write(f"/{topic}", msg, 0)
            bag.write(f"/{SCHEDULE_TOPIC}", schedule_message(sim), 0)
            truths = []
            for topic, msg in latched:
                bag.add_topic(topic, type(msg), latched=True, depth=1)
                bag.write(topic, msg, 0)
            try:
                for n_steps in steps:
                    if stop():
                        status = "interrupted"
                        break
                    result = state.compute(n_steps)
                    stamp = to_ns(sim.t)
                    for topic, msg in result.messages:
                        bag.write(f"/{topic}", msg, stamp)
                    truth = truth_message(result)
                    if truth is not None:
                        bag.write(f"/{TRUTH_TOPIC}", truth, stamp)
                        truths.append(result.truth)
                    if result.messages:
                        bag.write("/clock", clock_message(state.sample_time(result.out)),
                                  stamp)
                    state.record(result, time.monotonic())
                    report = run_status(sim.model.name, state.status(), NODE_NAME)
                    bag.write("/diagnostics", diagnostic_array(sim.t, [report]), stamp)
                    bag.flush()
                    meter.update(sim.t)
                    if result.failure is not None:
                        status = "failed"
                        break
            except KeyboardInterrupt:
                status = "interrupted"
            wall = time.monotonic() - started
            failure = state.failure
            bag.add_metadata(RESULT_METADATA, {
                "status": status, "sim_time": repr(sim.t),
                "last_sample_time": repr(state.last_sample_time),
                "chunks": str(state.chunks), "wall_time_s": f"{wall:.3f}",
                "failure": failure.describe() if failure is not None else "",
                "failure_kind": failure.kind if failure is not None else "",
                "failure_time": repr(failure.time) if failure is not None else "",
                "failure_location": failure.location if failure is not None else ""})
        meter.finish(sim.t)
        return RunResult(status, sim.t, wall, state.chunks, dict(bag.counts), failure,
                         truths=truths)


def simulate_to_bag(model, scenario, out: Path, method: str = "rosw", dt: float | None = None,
                    duration: float = DEFAULT_DURATION, sample_rate: float = DEFAULT_SAMPLE_RATE,
                    chunk_duration: float = DEFAULT_CHUNK_DURATION, seed: int = 0,
                    force: bool = False, progress: bool | None = None,
                    command: str = "", tolerance: float | None = None) -> RunResult:
    """Run the simulation offline and write the simulator's topics to an MCAP bag.

    SIGINT or SIGTERM stops the run after the chunk in progress (the bag is closed with
    everything so far). Raises :class:`UsageError` for parameters the core rejects or a run
    that cannot fit (:meth:`OfflineSimulator.check`), before any file is created, and
    :class:`FileExistsError` when ``out`` exists and ``force`` is false.
    """
    try:
        runner = OfflineSimulator(model, scenario, method=method, dt=dt, sample_rate=sample_rate,
                                  chunk_duration=chunk_duration, seed=seed, tolerance=tolerance)
    except (ValueError, run_config.RunConfigError) as exc:
        raise UsageError(str(exc)) from None
    except RuntimeError as exc:
        raise UsageError(f"cannot set up model {model.name!r}: {exc}") from None
    runner.check(duration, out)
    with Interrupt() as interrupt:
        result = runner.run(out, duration, force=force, progress=progress,
                            stop=lambda: interrupt.requested, command=command)
    result.signum = interrupt.signum
    return result


def cmd_simulate(args: argparse.Namespace) -> int:
    """Run ``rotor-sim simulate``."""
    model, scenario, notes = load_inputs(args.model, args.scenario)
    for note in notes:
        print(f"rotor-sim: note: {note}", file=sys.stderr)
    duration = args.duration if args.duration is not None else (
        scenario.duration if scenario is not None else DEFAULT_DURATION)
    out = check_out(Path(args.out), args.force)
    try:
        result = simulate_to_bag(model, scenario, out, method=args.method, dt=args.dt,
                                 duration=duration, sample_rate=args.sample_rate,
                                 chunk_duration=args.chunk_duration, seed=args.seed,
                                 tolerance=args.tolerance,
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
