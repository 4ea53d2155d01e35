"""A simulator run: the chunk loop's state, shared by the node and ``rotor-sim simulate``.

One chunk is: integrate ``n_steps`` steps (a contact or numerical failure keeps the partial
chunk), resample, pack every output stream (with the ``packer`` the caller gives: the ROS
message packing lives in :mod:`rotor_sim_ros.messages`, not here); then, once the caller has
published or written the messages, account for it — the last sample time, the pacing, the
scenario events the chunk applied (live controls and ``last_event``) and the failure.  The
status (:meth:`Run.status`) is plain data that the callers turn into their diagnostics, so a
bag holds what the node publishes for the same model and seed.  ROS-free.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Protocol

from . import run_config
from .controls import Controls, format_unbalance, per_node
from .failures import FailureEvent, SimulationFailure
from .ground_truth import chunk_truth, contact_summary
from .model import Model
from .output import OutputStage
from .pacing import Pacer, fmt_measure
from .scenario import Event, Scenario
from .simulation import Chunk, Simulation

OK, WARN, ERROR = 0, 1, 2
"""Status levels (the values of ``diagnostic_msgs/DiagnosticStatus``)."""


class Packer(Protocol):
    """Turns an output chunk into ``(topic, message)`` pairs; counts the chunks it packed."""

    sequence: int

    def pack(self, chunk: Chunk) -> list[tuple[str, object]]:
        """Return the messages of one output chunk."""


@dataclass
class ChunkResult:
    """One computed chunk: its messages, output samples, failure and compute time (s).

    ``out`` is the chunk at the output sampling, ``raw`` the same span at the integrator rate
    (``None`` when no step was taken), ``truth`` its ground truth
    (:func:`~.ground_truth.chunk_truth`, ``None`` without output samples); ``phases`` splits
    the compute time into ``integrate``, ``resample`` and ``pack`` (s); :meth:`Run.record` adds
    ``publish``.
    """

    messages: list[tuple[str, object]]
    out: Chunk | None
    failure: FailureEvent | None
    compute_time: float
    events: list[tuple[float, Event]]
    phases: dict[str, float]
    raw: Chunk | None = None
    truth: dict | None = None


@dataclass(frozen=True)
class RunStatus:
    """The state of a run as diagnostics report it: level, one-line message, key/values."""

    level: int
    message: str
    values: dict[str, object] = field(default_factory=dict)


class Run:
    """The run state of a simulator: controls, pacing and counters around a simulation.

    ``chunk_duration`` (s) is rounded to whole integrator steps; ``real_time_factor`` is the
    pacing target (0: as fast as possible); ``packer`` makes the messages of each chunk.
    ``stage`` ``None`` keeps the integrator's own sampling (``out`` is ``raw``): what offline
    analyses of integrator-rate samples use (the paper study).
    """

    def __init__(self, sim: Simulation, stage: OutputStage | None, packer: Packer,
                 chunk_duration: float, real_time_factor: float = 0.0):
        self.sim, self.stage, self.packer = sim, stage, packer
        self.nodes = tuple(int(n) for n in sim.system.unbalance_nodes)
        self.n_steps = max(1, round(chunk_duration / sim.dt))
        self.chunk_sim_time = self.n_steps * sim.dt
        self.model_controls = Controls(*per_node(sim.unbalance, self.nodes),
                                       sim.initial_speed)
        self.initial = self.controls = self.model_controls
        self.speed_rate = 0.0
        self.pacer = Pacer(real_time_factor, self.chunk_sim_time)
        self.started = time.monotonic()
        self.failure: FailureEvent | None = None
        self.last_event = "none"
        self.contact = "none"
        self.last_sample_time = 0.0
        self.chunks = 0
        self.first_latency: float | None = None
        self._computed = time.perf_counter()

    def start_with(self, controls: Controls, speed_rate: float) -> None:
        """Start (and restart after every reset) from ``controls`` instead of the model's.

        An unbalance that differs is applied at once, a speed as a ramp at ``speed_rate``.
        """
        self.initial, self.speed_rate = controls, speed_rate
        self._apply_initial()

    def _apply_initial(self) -> None:
        start, model = self.initial, self.model_controls
        changed = {"unbalance"} if (start.magnitudes, start.phases_deg) != (
            model.magnitudes, model.phases_deg) else set()
        changed |= {"speed"} if start.speed != model.speed else set()
        self.set_controls(start, changed, self.speed_rate)

    def start(self, now: float) -> None:
        """Start the run's wall clock (monotonic, s): the first chunk's latency counts from it."""
        self.started = now
        self.pacer.restart(now, self.sim.t)

    def compute(self, n_steps: int | None = None) -> ChunkResult:
        """Integrate, resample and pack one chunk (the state is updated by :meth:`record`).

        ``n_steps``: integrator steps of this chunk (default: the configured chunk).
        """
        sim = self.sim
        by_name = {e.name: e for e in sim.pending_events}  # names are unique in a scenario
        start = time.perf_counter()
        failure = None
        try:
            chunk: Chunk | None = sim.advance(self.n_steps if n_steps is None else n_steps)
        except SimulationFailure as exc:
            failure, chunk = exc.event, exc.partial
        integrated = time.perf_counter()
        raw = chunk if chunk is not None and chunk.n else None
        out = self.stage.process(raw) if raw is not None and self.stage is not None else raw
        truth = chunk_truth(raw, sim, out.first_index, out.n) if out is not None and out.n \
            else None
        resampled = time.perf_counter()
        messages = self.packer.pack(out) if out is not None else []
        packed = time.perf_counter()
        events = [(t, by_name[name]) for t, name in (chunk.events if chunk is not None else ())]
        phases = {"integrate": integrated - start, "resample": resampled - integrated,
                  "pack": packed - resampled}
        self._computed = packed
        return ChunkResult(messages, out, failure, packed - start, events, phases, raw, truth)

    def record(self, result: ChunkResult, now: float) -> None:
        """Account for a chunk published (or written) at wall time ``now`` (monotonic, s).

        The time from the end of :meth:`compute` to this call is the chunk's ``publish`` phase.
        The first published chunk includes loading the compiled kernels: pacing is measured
        from it on.
        """
        result.phases["publish"] = max(time.perf_counter() - self._computed, 0.0)
        if result.messages:
            self.last_sample_time = self.sample_time(result.out)
            self.chunks += 1
        if self.first_latency is None and result.messages:
            self.first_latency = now - self.started
            self.pacer.restart(now, self.sim.t)
        else:
            self.pacer.record(now, self.sim.t, result.compute_time, result.phases)
        for t, event in result.events:
            self.event_applied(event, t, "scheduled")
        if result.messages:
            self.contact = contact_summary(result.truth)
        if result.failure is not None:
            self.failure = result.failure

    def sample_time(self, out: Chunk) -> float:
        """Sim time of the last sample of an output chunk, s."""
        if self.stage is None or self.stage.samples_per_rev is None:
            return (out.first_index + out.n - 1) * out.dt
        names = [c.name for c in self.stage.channels["keyphasor"]]
        return float(out.data["keyphasor"][names.index("sample_time"), -1])

    def event_applied(self, event: Event, t: float, how: str) -> None:
        """Track an applied scenario event (``how``: scheduled, triggered) in the controls."""
        c = self.controls
        if event.set_unbalance is not None:
            mags, phases = per_node(event.set_unbalance, self.nodes)
            c = replace(c, magnitudes=mags, phases_deg=phases)
        if event.set_speed is not None:
            c = replace(c, speed=float(event.set_speed[0]))
        self.controls = c
        self.last_event = f"{event.name} at t = {t:.6f} s ({how})"

    def set_controls(self, controls: Controls, changed: set[str], speed_rate: float) -> None:
        """Apply live controls; ``changed`` names what changed (``unbalance``, ``speed``)."""
        if "unbalance" in changed:
            self.sim.set_unbalance(controls.unbalance(self.nodes))
        if "speed" in changed:
            self.sim.set_speed(controls.speed, speed_rate)
        self.controls = controls

    def reset(self, now: float) -> None:
        """Back to the initial state at t = 0 (simulation, filters, controls, failure)."""
        self.sim.reset()
        if self.stage is not None:
            self.stage.reset()
        self.failure, self.last_event, self.contact = None, "none", "none"
        self._apply_initial()
        self.last_sample_time = 0.0
        self.pacer.restart(now, 0.0)

    def status(self, error: str | None = None, paused: bool = False,
               waiting: str | None = None) -> RunStatus:
        """Return the run's status (``docs/topics.md``, diagnostics).

        ``error``: an internal error that stopped the run; ``paused``: the run is paused;
        ``waiting``: why the first chunk waits (for subscribers).
        """
        pacer = self.pacer
        failed = self.failure is not None or error is not None
        state = "failed" if failed else "paused" if paused else \
            "waiting" if waiting else "running"
        achieved = pacer.achieved()
        if self.failure is not None:
            level, message = ERROR, f"simulation failed: {self.failure.describe()}"
        elif error is not None:
            level, message = ERROR, f"internal error: {error}"
        elif paused:
            level, message = OK, f"paused at t = {self.last_sample_time:.3f} s"
        elif waiting:
            level, message = OK, waiting
        elif pacer.behind:
            level, message = WARN, (
                f"cannot keep up: real-time factor {achieved:.2f} of target {pacer.target:g} "
                f"(chunks of {self.chunk_sim_time:g} s take on average "
                f"{pacer.phase_text()})")
        elif self.contact != "none":
            level, message = WARN, (f"in contact at t = {self.last_sample_time:.3f} s: "
                                    f"{self.contact}")
        elif self.chunks == 0:
            level, message = OK, "computing the first chunk"
        else:
            level, message = OK, (f"running at t = {self.last_sample_time:.3f} s, real-time "
                                  f"factor {fmt_measure(achieved, '.2f')}")
        return RunStatus(level, message, self.status_values(state))

    def status_values(self, state: str) -> dict[str, object]:
        """Return the key/values of the status (``docs/topics.md``, diagnostics)."""
        sim, pacer, controls = self.sim, self.pacer, self.controls
        speed = sim.speed
        values = {
            "state": state,
            "sim_time": f"{self.last_sample_time:.6f}",
            "integrator_time": f"{sim.t:.6f}",
            "real_time_factor": fmt_measure(pacer.achieved(), ".3f"),
            "target_real_time_factor": f"{pacer.target:g}",
            "chunk_compute_time": fmt_measure(pacer.compute[-1] if pacer.compute else math.nan,
                                              ".4f"),
            "chunk_compute_time_mean": fmt_measure(pacer.mean_compute_time(), ".4f"),
            "capacity_real_time_factor": fmt_measure(pacer.capacity(), ".3f"),
            **{f"chunk_{p}_time_mean": fmt_measure(v, ".4f")
               for p, v in pacer.mean_phases().items()},
            "chunk_duration": f"{self.chunk_sim_time:.6g}",
            "chunks_published": self.chunks,
            "sequence": self.packer.sequence,
            "first_chunk_latency": fmt_measure(self.first_latency, ".3f"),
            "model": sim.model.name,
            "scenario": sim.scenario.name if sim.scenario else "none",
            "method": sim.method,
            "dt": f"{sim.dt:.6g}",
            "tolerance": f"{sim.tolerance:.3g}" if sim.tolerance is not None else "none",
            "speed": f"{speed:.4f}",
            "speed_rpm": f"{speed * 30.0 / math.pi:.1f}",
            "target_speed": f"{controls.speed:.4f}",
            "unbalance": format_unbalance(self.nodes, controls),
            "pending_events": ", ".join(f"{e.name} at {e.time:g} s"
                                        for e in sim.pending_events) or "none",
            "last_event": self.last_event,
            "contact": self.contact,
        }
        failure = self.failure
        if failure is not None:
            values.update(failure=failure.kind, failure_time=f"{failure.time:.6f}",
                          failure_location=failure.location,
                          failure_min_film=f"{failure.min_film:.6g}")
        return values



def open_run(model: Model, scenario: Scenario | None, config: run_config.RunConfig,
             make_packer: Callable[[OutputStage], Packer], labels: dict[str, str],
             history: int = 0) -> Run:
    """Set up a run of ``model`` (and ``scenario``) with ``config``, checked before it starts.

    ``make_packer`` builds the message packing for the output stage; ``labels`` names the
    settings in the caller's words (``dt``, ``sample_rate``, ``samples_per_rev``,
    ``chunk_duration``) and ``history`` is the chunks a publisher keeps
    (:func:`~.run_config.check_run`).  Raises :class:`~.run_config.RunConfigError`.
    """
    label = labels.get("tolerance", "tolerance")
    run_config.check("tolerance", config.tolerance, label)
    tolerance = None
    if config.method in run_config.TOLERANCE_METHODS:
        tolerance = config.tolerance
    elif config.tolerance != run_config.default("tolerance"):
        raise run_config.RunConfigError(
            f"{label} = {config.tolerance:g}: method {config.method!r} has no error tolerance "
            f"(only {', '.join(run_config.TOLERANCE_METHODS)})")
    try:
        sim = Simulation(model, scenario, method=config.method, dt=config.dt or None,
                         seed=config.seed, tolerance=tolerance)
    except ValueError as exc:
        raise run_config.RunConfigError(f"{labels['dt']} or model {model.name!r}: "
                                        f"{exc}") from None
    try:
        if config.samples_per_rev > 0:
            stage = OutputStage(sim, None, samples_per_rev=config.samples_per_rev)
        else:
            stage = OutputStage(sim, config.sample_rate)
    except ValueError as exc:
        label = labels["samples_per_rev" if config.samples_per_rev > 0 else "sample_rate"]
        raise run_config.RunConfigError(f"{label}: {exc}") from None
    run = Run(sim, stage, make_packer(stage), config.chunk_duration, config.real_time_factor)
    run_config.check_run(stage, run.n_steps, labels, history)
    return run
