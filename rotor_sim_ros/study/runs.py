"""One run of the study: integrate until the end or a film closing, keep statistics and records.

:func:`run` drives a :class:`~rotor_sim_ros.core.simulation.Simulation` chunk by chunk
through the core's run loop (:class:`~rotor_sim_ros.core.run.Run`, at the integrator's own
sampling and without messages) and returns a :class:`RunResult`: the contact (if any), the
extremes of the run, a resampled window and the raw tail at the integrator rate.  A run in
which a journal or housing moves by more than :data:`JUMP_LIMIT` of its clearance between two
recorded samples is :attr:`suspect` (labelled NOT PHYSICAL: a fast-method step accepted
beyond its tolerance).
"""

from __future__ import annotations

import math
import sys
import time
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from ..core.failures import FailureEvent
from ..core.model import Model
from ..core.output import OutputStage
from ..core.run import Run
from ..core.scenario import Scenario
from ..core.simulation import Chunk, Simulation

UM = 1e6
"""Micrometres per metre (SI inside, µm in the report and figures)."""
JUMP_LIMIT = 0.5
"""Largest plausible change of a journal (over Cb) or housing (over Cd) between two recorded
samples: 0.5 clearance in one 156 µs step is a speed of about 0.5–1.6 m/s, far beyond the
orbits here (≤ 0.2 m/s).  A larger jump marks a numerically failed step."""


class _NoMessages:
    """The study publishes nothing: a packer that makes no messages."""

    sequence = 0

    def pack(self, chunk: Chunk) -> list:
        """Return no messages."""
        return []


def select(chunk: Chunk, keep: np.ndarray) -> Chunk:
    """Part of a chunk: the samples where the boolean mask ``keep`` holds (contiguous)."""
    return Chunk(chunk.first_index + int(np.argmax(keep)), chunk.dt,
                 {g: v[:, keep] for g, v in chunk.data.items()}, chunk.events)


@dataclass
class RunResult:
    """One run: what happened, statistics, a resampled window and the raw tail.

    ``failure`` is the contact (or ``None``: ran through to the end); ``t_last`` the sim time
    reached; ``wall`` the wall time of the integration (s); ``stats`` the extremes after
    ``stats_from`` (journal orbit radius over ``Cb`` per bearing, minimum pad and damper film,
    minimum pivot force); ``window`` a :class:`Chunk` resampled to ``fs`` over the requested
    window; ``tail`` the last ``tail`` seconds at the integrator rate.
    """

    label: str
    method: str
    dt: float
    failure: FailureEvent | None
    t_last: float
    wall: float
    stats: dict
    window: Chunk | None
    tail: Chunk | None
    channels: dict
    model: Model = field(repr=False)

    @property
    def speed_hz(self) -> float:
        """Running speed of the run's model, Hz."""
        return self.model.speed / (2.0 * math.pi)

    @property
    def suspect(self) -> bool:
        """Whether a journal or housing moved by more than half its clearance in one step."""
        return self.stats.get("jump_max", 0.0) > JUMP_LIMIT

    @property
    def through(self) -> bool:
        """Whether the run reached its end without a film closing."""
        return self.failure is None

    def describe(self) -> str:
        """One line: contact or ran through, with the extremes."""
        what = (f"ran through to {self.t_last:.3f} s" if self.through else
                f"contact at {self.failure.time:.5f} s {self.failure.location}")
        s = self.stats
        if self.suspect:
            what += f" (NOT PHYSICAL: jump of {100 * self.stats['jump_max']:.0f} % clearance)"
        return (f"{self.label:<34s} {self.method}/{self.dt * 1e6:.3g}us: {what}; max orbit "
                f"{100 * s.get('orbit_max', np.nan):.0f} % Cb, min pad film "
                f"{s.get('pad_hmin', np.nan) * UM:.1f} um, wall {self.wall:.0f} s")

    def channel(self, chunk: Chunk, group: str, name: str) -> np.ndarray:
        """Return the samples of channel ``name`` of ``group`` (e.g. ``"journal"``)."""
        return chunk.data[group][[c.name for c in self.channels[group]].index(name)]

    def span(self, t0: float, t1: float) -> Chunk:
        """Return the part of the resampled window from ``t0`` to ``t1`` (s)."""
        w = self.window
        return select(w, (w.times >= t0 - 1e-12) & (w.times <= t1 + 1e-12))


def _update_jump(stats: dict, chunk: Chunk, sim: Simulation) -> None:
    """Largest change of a journal (over Cb) or housing (over Cd) between recorded samples."""
    m = sim.model
    scale = [s.tilting_pad.bearing_clearance for s in m.tilting_pad_supports for _ in (0, 1)]
    parts = [chunk.data["journal"] / np.array(scale)[:, None]]
    if chunk.data["dampers"].size:
        cd = np.array([s.damper.clearance for s in m.damper_supports for _ in (0, 1)])
        d = chunk.data["dampers"]
        idx = [5 * k + c for k in range(len(m.damper_supports)) for c in (0, 1)]
        parts.append(d[idx] / cd[:, None])
    x = np.vstack(parts)
    prev = stats.get("_last")
    if prev is not None and prev.shape[0] == x.shape[0]:
        x = np.hstack([prev[:, None], x])
    if x.shape[1] > 1:
        stats["jump_max"] = max(stats.get("jump_max", 0.0), float(np.abs(np.diff(x)).max()))
    stats["_last"] = x[:, -1].copy()


def _update_stats(stats: dict, chunk: Chunk, sim: Simulation, stats_from: float) -> None:
    """Fold a chunk into the running extremes after ``stats_from`` (orbit, films, forces)."""
    if chunk is None or chunk.n == 0:
        return
    _update_jump(stats, chunk, sim)
    sel = chunk.times >= stats_from - 1e-12
    if not np.any(sel):
        return
    m = sim.model
    j = chunk.data["journal"][:, sel]
    for b, s in enumerate(m.tilting_pad_supports):
        r = np.hypot(j[2 * b], j[2 * b + 1]) / s.tilting_pad.bearing_clearance
        key = f"orbit_{s.name}"
        stats[key] = max(stats.get(key, 0.0), float(r.max()))
        stats["orbit_max"] = max(stats.get("orbit_max", 0.0), float(r.max()))
    pads = chunk.data["pads"][:, sel]
    stats["pad_hmin"] = min(stats.get("pad_hmin", np.inf), float(pads[4::5].min()))
    stats["pivot_force_min"] = min(stats.get("pivot_force_min", np.inf), float(pads[2::5].min()))
    if chunk.data["dampers"].size:
        d = chunk.data["dampers"][:, sel]
        stats["sfd_hmin"] = min(stats.get("sfd_hmin", np.inf), float(d[4::5].min()))


def run(model: Model, scenario: Scenario, method: str = "rosw", dt: float | None = None,
        t_end: float = 1.0, window: tuple[float, float] | None = None, fs: float = 12800.0,
        tail: float = 0.02, stats_from: float | None = None, chunk: float = 0.01,
        label: str = "", progress: bool = False, basis: str | None = None) -> RunResult:
    """Integrate a scenario until ``t_end`` or a film closes.

    Parameters
    ----------
    model, scenario : Model, Scenario
        The machine and the run.
    method : str
        ``"rosw"`` (fast) or ``"rk4"`` (the paper's, full model).
    dt : float, optional
        Integrator step (default: the method's).
    t_end : float
        End time, s.
    window : tuple of float, optional
        ``(t0, t1)`` of the record kept in :attr:`RunResult.window`.
    fs : float
        Sample rate of the window, Hz.  At (or above) the integrator rate the integrator's own
        samples are kept; below it the window goes through the anti-aliased
        :class:`~rotor_sim_ros.core.output.OutputStage` (whose lowpass rings slightly at
        kinks such as a pad unloading: use the statistics, taken from the raw samples, for
        extremes).
    tail : float
        Length of the raw record kept at the end, s.
    stats_from : float, optional
        Start of the statistics (default: the first event, else 0).
    chunk : float
        Chunk length, s.
    label : str
        Name of the run in tables.
    progress : bool
        Print a line per simulated 0.5 s to stderr.
    basis : str, optional
        Structural basis (``"full"`` or ``"craig_bampton"``; default: the method's).

    Returns
    -------
    RunResult
        The outcome.

    """
    wall0 = time.perf_counter()
    sim = Simulation(model, scenario, method=method, dt=dt, basis=basis)
    if stats_from is None:
        stats_from = scenario.events[0].time if scenario.events else 0.0
    loop = Run(sim, None, _NoMessages(), chunk)
    n_chunk = loop.n_steps
    n_total = int(round(t_end / sim.dt))
    fs = min(fs, 1.0 / sim.dt)
    raw_rate = fs * sim.dt > 1.0 - 1e-9     # no decimation: keep the integrator's samples
    stage, win_parts = None, []
    margin = 0.005
    raw_tail: deque[Chunk] = deque()
    stats: dict = {}
    failure = None
    next_report = 0.5
    t_loop = time.perf_counter()
    while sim.step_index < n_total:
        result = loop.compute(min(n_chunk, n_total - sim.step_index))
        loop.record(result, time.monotonic())
        failure, c = result.failure, result.raw
        if c is not None:
            _update_stats(stats, c, sim, stats_from)
            raw_tail.append(c)
            while len(raw_tail) > 1 and raw_tail[-1].t0 - raw_tail[1].t0 >= tail:
                raw_tail.popleft()
            if window is not None and c.times[-1] >= window[0] - margin and \
                    c.t0 <= window[1] + margin:
                if raw_rate:
                    win_parts.append(c)
                else:
                    if stage is None:
                        stage = OutputStage(sim, sample_rate=fs)
                        stage.next_index = int(math.ceil(max(window[0], c.t0) * fs))
                    win_parts.append(stage.process(c))
        if failure is not None:
            break
        if progress and sim.t >= next_report:
            print(f"  {label}: t = {sim.t:.2f} s, wall {time.perf_counter() - t_loop:.0f} s",
                  file=sys.stderr, flush=True)
            next_report += 0.5
    win = None
    parts = [p for p in win_parts if p.n]
    if parts:
        win = Chunk.concatenate(parts)
        win = select(win, (win.times >= window[0] - 1e-12) & (win.times <= window[1] + 1e-12))
    raw = Chunk.concatenate(list(raw_tail)) if raw_tail else None
    if raw is not None:
        raw = select(raw, raw.times >= raw.times[-1] - tail)
    return RunResult(label or scenario.name, method, sim.dt, failure, sim.t,
                     time.perf_counter() - wall0, stats, win, raw, sim.channels, model)
