"""A simulator run: the chunk loop and its state, shared by the node and ``rotor-sim simulate``.

One chunk is: integrate ``n_steps`` steps (a contact or numerical failure keeps the partial
chunk), resample, pack every output stream; then, once the caller has published or written the
messages, account for it — the last sample time, the pacing, the scenario events the chunk
applied (live controls and ``last_event``) and the failure.  Both the live node and the
offline bag writer publish the same messages and the same ``/diagnostics`` status from this
state, so a bag equals what the node publishes for the same model and seed.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

from diagnostic_msgs.msg import DiagnosticStatus
from std_msgs.msg import Float64MultiArray

from ..core.failures import FailureEvent, SimulationFailure
from ..core.output import OutputStage
from ..core.scenario import Event
from ..core.simulation import Chunk, Simulation
from .diagnostics import ERROR, OK, WARN, simulator_status
from .status import Controls, Pacer, fmt_measure, per_node, simulator_values
from .streams import OutputStreams


@dataclass
class ChunkResult:
    """One computed chunk: its messages, output samples, failure and compute time (s).

    ``phases`` splits the compute time into ``integrate``, ``resample`` and ``pack`` (s).
    """

    messages: list[tuple[str, Float64MultiArray]]
    out: Chunk | None
    failure: FailureEvent | None
    compute_time: float
    events: list[tuple[float, Event]]
    phases: dict[str, float]


class SimulatorSession:
    """The run state of a simulator: streams, live controls, pacing and counters.

    ``chunk_duration`` (s) is rounded to whole integrator steps; ``real_time_factor`` is the
    pacing target (0: as fast as possible).
    """

    def __init__(self, sim: Simulation, stage: OutputStage, chunk_duration: float,
                 real_time_factor: float = 0.0):
        self.sim, self.stage = sim, stage
        self.streams = OutputStreams(stage)
        self.nodes = tuple(int(n) for n in sim.system.unbalance_nodes)
        self.n_steps = max(1, round(chunk_duration / sim.dt))
        self.chunk_sim_time = self.n_steps * sim.dt
        self.initial = Controls(*per_node(sim.unbalance, self.nodes), float(sim.model.speed))
        self.controls = self.initial
        self.pacer = Pacer(real_time_factor, self.chunk_sim_time)
        self.started = time.monotonic()
        self.failure: FailureEvent | None = None
        self.last_event = "none"
        self.last_sample_time = 0.0
        self.chunks = 0
        self.first_latency: float | None = None
        self._computed = time.perf_counter()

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
        out = self.stage.process(chunk) if chunk is not None and chunk.n else None
        resampled = time.perf_counter()
        messages = self.streams.pack(out) if out is not None else []
        packed = time.perf_counter()
        events = [(t, by_name[name]) for t, name in (chunk.events if chunk is not None else ())]
        phases = {"integrate": integrated - start, "resample": resampled - integrated,
                  "pack": packed - resampled}
        self._computed = packed
        return ChunkResult(messages, out, failure, packed - start, events, phases)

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
        if result.failure is not None:
            self.failure = result.failure

    def sample_time(self, out: Chunk) -> float:
        """Sim time of the last sample of an output chunk, s."""
        if self.stage.samples_per_rev is None:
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

    def reset(self, now: float) -> None:
        """Back to the initial state at t = 0 (simulation, filters, controls, failure)."""
        self.sim.reset()
        self.stage.reset()
        self.failure, self.last_event = None, "none"
        self.controls = self.initial
        self.last_sample_time = 0.0
        self.pacer.restart(now, 0.0)

    def status(self, hardware_id: str, error: str | None = None,
               paused: bool = False, waiting: str | None = None) -> DiagnosticStatus:
        """Build the simulator status (``docs/topics.md``, diagnostics) of the current state.

        ``error``: an internal error that stopped the run; ``paused``: the node is paused;
        ``waiting``: why the first chunk waits (for subscribers).
        """
        sim, pacer = self.sim, self.pacer
        failed = self.failure is not None or error is not None
        values = simulator_values(
            state="failed" if failed else "paused" if paused else
            "waiting" if waiting else "running",
            sample_time=self.last_sample_time, sim=sim, pacer=pacer,
            chunk_duration=self.chunk_sim_time, chunks=self.chunks,
            sequence=self.streams.sequence, first_latency=self.first_latency,
            scenario=sim.scenario, nodes=self.nodes, controls=self.controls,
            last_event=self.last_event, failure=self.failure)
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
        elif self.chunks == 0:
            level, message = OK, "computing the first chunk"
        else:
            level, message = OK, (f"running at t = {self.last_sample_time:.3f} s, real-time "
                                  f"factor {fmt_measure(achieved, '.2f')}")
        return simulator_status(sim.model.name, level, message, values, hardware_id)
