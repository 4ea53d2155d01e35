"""Reproduction of the paper's Section VI with the reconstructed compressor.

Runs the paper's CASE 1 (16x API unbalance at t = 3.0 s, tilting-pad bearings only) and
CASE 2 (32x at t = 0.2 s, with and without the Table 2 squeeze-film dampers), checks the
contact times against the time step, runs the variants that decide whether a pad touches the
journal, prints the tables of ``docs/paper_reproduction.md`` and writes its figures::

    python scripts/paper_study.py [--quick] [--out docs/figures/paper] [--only PART ...]

``--quick`` shortens every run (smoke test, about 1.3 min, figures to /tmp/paper_study_quick);
the parts are ``case1``, ``steps1``, ``variants1``, ``checks1``, ``through1``, ``case2``,
``steps2``, ``variants2``, ``checks2``, ``through2`` (all of them: about 21 min on 2 shared
cores).  A run in which a journal or housing moves by more than half its clearance between two
recorded samples is labelled NOT PHYSICAL (a fast-method step accepted beyond its tolerance).

Building blocks (imported by ``test/test_paper_study.py``):

====================  ===========================================================================
``pad_thickness``     model with every pad ``thickness`` thick (mass, inertia from the geometry)
``bearing_options``   model with bearing fields replaced (cavitation, turbulence, pivot force)
``preload``           model with preload ``m`` at the same bearing clearance ``Cb`` (``Cp`` grows)
``pad_support``       model with the pads' tilt stiffness and/or damping replaced
``unbalance_phase``   scenario with the unbalance of one node turned by a phase (every table)
``unbalance_scale``   scenario with its unbalance steps scaled
``event_time``        scenario with its (single) unbalance step moved
``record_all_nodes``  model that records the ``x, y`` of every shaft node
``run``               one run: statistics of the whole run, a resampled window, the raw tail
``pad_film``          eq (7) film thickness along a pad from recorded journal and pad states
``contact_location``  where the film closed: pad, leading/trailing edge or interior
``closing_mechanism`` the touching pad's last loaded instant and eq (5) wedge/squeeze terms
====================  ===========================================================================

Everything is SI inside; figures use µm, mrad, N, Hz.  Nodes are 0-based (paper node - 1).
"""

from __future__ import annotations

import argparse
import inspect
import math
import sys
import time
from collections import deque
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from rotor_sim_ros.core.failures import FailureEvent, SimulationFailure
from rotor_sim_ros.core.model import Model, Unbalance
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.output import OutputStage
from rotor_sim_ros.core.scenario import Scenario
from rotor_sim_ros.core.scenariofile import load_scenario
from rotor_sim_ros.core.simulation import Chunk, Simulation, unbalance_scaled
from rotor_sim_ros.core.tilting_pad import (
    STEEL_DENSITY,
    Pad,
    PadFilmKernel,
    TiltingPadBearing,
    pad_mass_properties,
)
from rotor_sim_ros.monitoring.spectrum import make_window, power_spectrum
from rotor_sim_ros.paths import resolve_model, resolve_scenario

UM = 1e6
DISK4, DISK5 = 13, 17          # paper disks #4 and #5 (0-based nodes)
JUMP_LIMIT = 0.5
"""Largest plausible change of a journal (over Cb) or housing (over Cd) between two recorded
samples: 0.5 clearance in one 156 µs step is a speed of about 0.5–1.6 m/s, far beyond the
orbits here (≤ 0.2 m/s).  A larger jump marks a numerically failed step."""


# -- variants ----------------------------------------------------------------------------------
def _map_bearings(model: Model, fn) -> Model:
    """Model with ``fn(bearing)`` applied to every tilting-pad bearing."""
    supports = tuple(replace(s, tilting_pad=fn(s.tilting_pad)) if s.tilting_pad is not None
                     else s for s in model.supports)
    return replace(model, supports=supports)


def _pads_from_geometry(brg: TiltingPadBearing, thickness: float,
                        density: float = STEEL_DENSITY) -> tuple[Pad, ...]:
    pads = []
    for p in brg.pads:
        mass, inertia = pad_mass_properties(brg.radius, brg.pad_clearance, brg.length, p.arc,
                                            p.offset, thickness, density)
        pads.append(replace(p, mass=mass, inertia=inertia))
    return tuple(pads)


def pad_thickness(model: Model, thickness: float, density: float = STEEL_DENSITY) -> Model:
    """Model whose pads are ``thickness`` (m) thick steel pads (``pad_mass_properties``).

    Parameters
    ----------
    model : Model
        The machine.
    thickness : float
        Radial pad thickness, m (the shipped models use 25.4 mm).
    density : float
        Pad material density, kg/m³.

    Returns
    -------
    Model
        The model with every pad's mass and inertia about the pivot replaced.

    """
    return _map_bearings(model, lambda b: replace(b, pads=_pads_from_geometry(b, thickness,
                                                                              density)))


def bearing_options(model: Model, **changes) -> Model:
    """Model with ``TiltingPadBearing`` fields replaced in every bearing.

    Parameters
    ----------
    model : Model
        The machine.
    **changes
        Fields of :class:`TiltingPadBearing`, e.g. ``cavitation="gumbel"``,
        ``turbulence=False``, ``pivot_force="projected"``.

    Returns
    -------
    Model
        The modified model.

    """
    return _map_bearings(model, lambda b: replace(b, **changes))


def preload(model: Model, m: float, thickness: float = 0.0254) -> Model:
    """Model with pad preload ``m`` at the same bearing clearance ``Cb``.

    The assembled clearance ``Cb`` (what the journal can travel) is kept and the pad
    clearance becomes ``Cp = Cb / (1 − m)``; pad mass and inertia are recomputed for the new
    pad bore.

    Parameters
    ----------
    model : Model
        The machine (its bearings' ``Cb`` is kept).
    m : float
        Preload ``1 − Cb/Cp`` in [0, 1).
    thickness : float
        Pad thickness for the mass properties, m.

    Returns
    -------
    Model
        The modified model.

    """
    def one(b: TiltingPadBearing) -> TiltingPadBearing:
        cp = b.bearing_clearance / (1.0 - m)
        b = replace(b, pad_clearance=cp, pads=tuple(replace(p, preload=m) for p in b.pads))
        return replace(b, pads=_pads_from_geometry(b, thickness))

    return _map_bearings(model, one)


def pad_support(model: Model, rot_stiffness: float | None = None,
                rot_damping: float | None = None) -> Model:
    """Model with the pads' rotational (tilt) stiffness and/or damping replaced.

    Parameters
    ----------
    model : Model
        The machine (Table 1: 226 N·m/rad and 0.226 N·m·s/rad).
    rot_stiffness : float, optional
        Pad rotational stiffness, N·m/rad (``None``: unchanged).
    rot_damping : float, optional
        Pad rotational damping, N·m·s/rad (``None``: unchanged).

    Returns
    -------
    Model
        The modified model.

    """
    changes = {}
    if rot_stiffness is not None:
        changes["rot_stiffness"] = float(rot_stiffness)
    if rot_damping is not None:
        changes["rot_damping"] = float(rot_damping)
    return _map_bearings(model, lambda b: replace(
        b, pads=tuple(replace(p, **changes) for p in b.pads)))


def record_all_nodes(model: Model) -> Model:
    """Model that records the ``x, y`` of every shaft node (orbits along the rotor).

    Parameters
    ----------
    model : Model
        The machine.

    Returns
    -------
    Model
        The model with ``record_nodes`` set to every node.

    """
    return replace(model, record_nodes=tuple(range(len(model.rotor.nodes_z))))


def _turn(table, node: int, phase: float):
    if table is None:
        return None
    return tuple(Unbalance(u.node, u.magnitude, u.phase + phase) if u.node == node else u
                 for u in table)


def unbalance_phase(scenario: Scenario, node: int, phase: float) -> Scenario:
    """Scenario with the unbalance at ``node`` turned by ``phase`` (rad) in every table.

    Parameters
    ----------
    scenario : Scenario
        The run.
    node : int
        Node (0-based) whose unbalance is turned, e.g. ``DISK5``.
    phase : float
        Added phase, rad (``math.pi``: disks #4 and #5 180° apart).

    Returns
    -------
    Scenario
        The modified scenario (initial unbalance and every event).

    """
    events = tuple(replace(e, set_unbalance=_turn(e.set_unbalance, node, phase))
                   for e in scenario.events)
    return replace(scenario, unbalance=_turn(scenario.unbalance, node, phase), events=events)


def unbalance_scale(scenario: Scenario, factor: float) -> Scenario:
    """Scenario whose unbalance steps (events) are multiplied by ``factor``.

    Parameters
    ----------
    scenario : Scenario
        The run.
    factor : float
        Multiplier of every event's unbalance magnitudes (the initial unbalance is kept).

    Returns
    -------
    Scenario
        The modified scenario.

    """
    events = tuple(replace(e, set_unbalance=unbalance_scaled(e.set_unbalance, factor))
                   if e.set_unbalance is not None else e for e in scenario.events)
    return replace(scenario, events=events)


def event_time(scenario: Scenario, t: float) -> Scenario:
    """Scenario with its single event moved to time ``t`` (s); ``t = 0`` starts with it.

    Parameters
    ----------
    scenario : Scenario
        A run with exactly one event.
    t : float
        New event time, s.

    Returns
    -------
    Scenario
        The modified scenario.

    """
    if len(scenario.events) != 1:
        raise ValueError(f"scenario {scenario.name!r} has {len(scenario.events)} events, not 1")
    ev = scenario.events[0]
    if t <= 0.0:
        return replace(scenario, unbalance=ev.set_unbalance, events=())
    return replace(scenario, events=(replace(ev, time=t),))


def load_case(name: str) -> tuple[Model, Scenario]:
    """Model and scenario of a shipped scenario (e.g. ``case1_16x``), all nodes recorded.

    Parameters
    ----------
    name : str
        Shipped scenario name.

    Returns
    -------
    tuple of (Model, Scenario)
        The scenario's model (recording every node) and the scenario.

    """
    scenario = load_scenario(resolve_scenario(name), resolve_model)
    return record_all_nodes(load_model(scenario.model)), scenario


# -- runs --------------------------------------------------------------------------------------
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


def _index(channels, name: str) -> int:
    return [c.name for c in channels].index(name)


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
    n_chunk = max(int(round(chunk / sim.dt)), 1)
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
        n = min(n_chunk, n_total - sim.step_index)
        try:
            c = sim.advance(n)
        except SimulationFailure as exc:
            failure, c = exc.event, exc.partial
        if c is not None and c.n:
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
        keep = (win.times >= window[0] - 1e-12) & (win.times <= window[1] + 1e-12)
        first = win.first_index + int(np.argmax(keep)) if np.any(keep) else win.first_index
        win = Chunk(first, win.dt, {g: v[:, keep] for g, v in win.data.items()}, win.events)
    raw = Chunk.concatenate(list(raw_tail)) if raw_tail else None
    if raw is not None:
        keep = raw.times >= raw.times[-1] - tail
        first = raw.first_index + int(np.argmax(keep))
        raw = Chunk(first, raw.dt, {g: v[:, keep] for g, v in raw.data.items()}, raw.events)
    return RunResult(label or scenario.name, method, sim.dt, failure, sim.t,
                     time.perf_counter() - wall0, stats, win, raw, sim.channels, model)


# -- film shape and contact location -----------------------------------------------------------
def pad_film(bearing: TiltingPadBearing, pad: int, x: ArrayLike, y: ArrayLike,
             tilt: ArrayLike, pivot: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Film thickness along one pad, eq (7) (:meth:`PadFilmKernel.geometry`), dimensional.

    Parameters
    ----------
    bearing : TiltingPadBearing
        The bearing.
    pad : int
        Pad number, 1-based.
    x, y : float or array_like
        Journal centre relative to the housing, m (one state, or one per sample).
    tilt, pivot : float or array_like
        Pad tilt δ (rad) and pivot displacement γ (m), broadcast against ``x``.

    Returns
    -------
    tuple of ndarray
        Node angles θ (rad in [0, 2π), leading to trailing edge) and film thickness h (m),
        of shape ``x.shape + θ.shape``.

    """
    x, y, tilt, pivot = np.broadcast_arrays(x, y, tilt, pivot)
    kernel = PadFilmKernel((bearing,))
    pads = np.zeros((len(bearing.pads), 4))
    films = []
    for state in np.stack([x, y, tilt, pivot], axis=-1).reshape(-1, 4):
        pads[pad - 1, :2] = state[2:]
        th, h, _, _ = kernel.geometry([state[0], state[1], 0.0, 0.0], pads)[pad - 1]
        films.append(h)
    return th, np.reshape(films, x.shape + th.shape)


def pad_state(result: RunResult, chunk: Chunk, support: str, pad: int) -> dict:
    """Journal and pad channels of one pad from a recorded chunk (arrays over samples)."""
    ch = result.channels
    base = f"{support}_pad{pad}_"
    out = {"t": chunk.times,
           "x": chunk.data["journal"][_index(ch["journal"], f"{support}_x")],
           "y": chunk.data["journal"][_index(ch["journal"], f"{support}_y")]}
    for key in ("tilt", "pivot", "force"):
        out[key] = chunk.data["pads"][_index(ch["pads"], base + key)]
    return out


def contact_location(result: RunResult) -> dict | None:
    """Where the film closed, from the last raw sample before the contact (eq (7)).

    Parameters
    ----------
    result : RunResult
        A run that ended in a contact.

    Returns
    -------
    dict or None
        ``support``, ``pad``, ``edge`` (``"leading"``, ``"trailing"`` or ``"interior"``),
        ``theta_deg`` of the thinnest node, ``h_lead``, ``h_trail`` (m) at that sample, its
        time, the tilt and pivot there and ``lead_at_min_pct``: the minimum's position along
        the arc (0 leading, 100 trailing).  ``None`` for a run without contact.

    """
    f = result.failure
    if f is None or f.element != "pad" or result.tail is None:
        return None
    sup = next(s for s in result.model.supports if s.name == f.support)
    st = pad_state(result, result.tail, f.support, f.pad)
    i = -1
    th, h = pad_film(sup.tilting_pad, f.pad, st["x"][i], st["y"][i], st["tilt"][i],
                     st["pivot"][i])
    k = int(np.argmin(h))
    edge = "leading" if k == 0 else "trailing" if k == len(h) - 1 else "interior"
    return {"support": f.support, "pad": f.pad, "edge": edge,
            "theta_deg": math.degrees(th[k]) % 360.0, "h_lead": float(h[0]),
            "h_trail": float(h[-1]), "t": float(st["t"][i]), "tilt": float(st["tilt"][i]),
            "pivot": float(st["pivot"][i]), "lead_at_min_pct": 100.0 * k / (len(h) - 1)}


def closing_mechanism(result: RunResult) -> dict | None:
    """How the touching pad closed: its last loaded instant and the film terms at the end.

    The rates come from finite differences of the raw tail.  At the thinnest node of the last
    sample the load of eq (5) is ``−(½ ω ∂h̄/∂θ + ∂h̄/∂t)`` (wedge and squeeze, 1/s; eqs (9), (8)
    by :meth:`PadFilmKernel.geometry`); the film can only build pressure where it is positive.

    Parameters
    ----------
    result : RunResult
        A run that ended in a pad contact.

    Returns
    -------
    dict or None
        ``t_unloaded`` (last sample with ``F_p > 0``, s), ``tilt_unloaded`` (rad),
        ``rate_unloaded`` and ``rate_end`` (tilt rate, rad/s), ``tilt_end`` (rad), ``wedge``
        and ``squeeze`` (the two terms at the thinnest node, 1/s), ``edge_speed`` (m/s, the
        film's rate of change there, negative when closing), ``free_swing`` (rad: the tilt
        amplitude of a free pad leaving the load with that rate, ``|δ̇|/ω_n``).

    """
    c = contact_location(result)
    if c is None:
        return None
    sup = next(s for s in result.model.supports if s.name == c["support"])
    brg = sup.tilting_pad
    pad = brg.pads[c["pad"] - 1]
    st = pad_state(result, result.tail, c["support"], c["pad"])
    t = st["t"]
    rate = {k: np.gradient(st[k], t) for k in ("x", "y", "tilt", "pivot")}
    loaded = np.flatnonzero(st["force"] > 0.0)
    i_u = int(loaded[-1]) if loaded.size else 0
    i = -1
    pads = np.zeros((len(brg.pads), 4))
    pads[c["pad"] - 1] = st["tilt"][i], st["pivot"][i], rate["tilt"][i], rate["pivot"][i]
    _, h, dh_dth, dh_dt = PadFilmKernel((brg,)).geometry(
        [st["x"][i], st["y"][i], rate["x"][i], rate["y"][i]], pads)[c["pad"] - 1]
    k = int(np.argmin(h))
    wn = math.sqrt(pad.rot_stiffness / pad.inertia)
    return {"t_unloaded": float(t[i_u]), "tilt_unloaded": float(st["tilt"][i_u]),
            "rate_unloaded": float(rate["tilt"][i_u]), "tilt_end": float(st["tilt"][i]),
            "rate_end": float(rate["tilt"][i]),
            "wedge": 0.5 * result.model.speed * float(dh_dth[k]), "squeeze": float(dh_dt[k]),
            "edge_speed": float(dh_dt[k]) * brg.pad_clearance,
            "free_swing": abs(float(rate["tilt"][i_u])) / wn, "omega_n": wn}


def describe_closing(result: RunResult) -> str:
    """One paragraph on :func:`closing_mechanism` (empty for a run without pad contact)."""
    c, k = contact_location(result), closing_mechanism(result)
    if k is None:
        return ""
    return (f"pad {c['pad']} of '{c['support']}' last carried load at {k['t_unloaded']:.5f} s "
            f"(tilt {k['tilt_unloaded'] * 1e3:.2f} mrad, tilt rate "
            f"{k['rate_unloaded']:.2f} rad/s; a free pad, ω_n = {k['omega_n']:.0f} rad/s, "
            f"would swing {k['free_swing'] * 1e3:.1f} mrad), then moved unloaded to "
            f"{k['tilt_end'] * 1e3:.2f} mrad at {k['rate_end']:.2f} rad/s; at its thinnest "
            f"node the wedge term ½ω∂h̄/∂θ = {k['wedge']:.0f} 1/s against the squeeze term "
            f"∂h̄/∂t = {k['squeeze']:.0f} 1/s (film closing at "
            f"{-k['edge_speed'] * 1e3:.1f} mm/s): load −(sum) = "
            f"{-(k['wedge'] + k['squeeze']):.0f} 1/s "
            + ("≤ 0, so no film pressure resists the closing" if k['wedge'] + k['squeeze'] >= 0
               else "> 0: squeeze pressure, too little to stop it"))


# -- spectra -----------------------------------------------------------------------------------
def amplitude_spectrum(x: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided 0-pk amplitude spectrum (Hann window, mean removed).

    Parameters
    ----------
    x : ndarray
        Samples.
    dt : float
        Sample interval, s.

    Returns
    -------
    tuple of ndarray
        Frequencies (Hz) and 0-pk amplitudes (unit of ``x``).

    """
    x = np.asarray(x, float)
    spec = power_spectrum(x - x.mean(), make_window("hann", x.size), dt)
    return spec.frequencies, spec.amplitude("peak")


def spectral_peaks(f: np.ndarray, a: np.ndarray, n: int = 8, fmin: float = 2.0,
                   rel: float = 0.02) -> list[tuple[float, float]]:
    """Largest local maxima of an amplitude spectrum.

    Parameters
    ----------
    f, a : ndarray
        Frequencies (Hz) and amplitudes.
    n : int
        Number of peaks returned at most.
    fmin : float
        Lines below ``fmin`` (Hz) are ignored (DC, drift).
    rel : float
        Peaks below ``rel`` × the largest are ignored.

    Returns
    -------
    list of (float, float)
        ``(frequency Hz, amplitude)``, largest first.

    """
    sel = np.flatnonzero((f >= fmin)[1:-1]) + 1
    peaks = [k for k in sel if a[k] >= a[k - 1] and a[k] >= a[k + 1]]
    if not peaks:
        return []
    top = max(a[k] for k in peaks)
    peaks = sorted((k for k in peaks if a[k] >= rel * top), key=lambda k: -a[k])[:n]
    return [(float(f[k]), float(a[k])) for k in peaks]


def order_amplitude(f: np.ndarray, a: np.ndarray, order: float, speed_hz: float) -> float:
    """Largest amplitude within ±2 lines of ``order`` × the running speed."""
    k = int(round(order * speed_hz / (f[1] - f[0])))
    return float(a[max(k - 2, 0):k + 3].max())


def nonsync_ratio(f: np.ndarray, a: np.ndarray, speed_hz: float) -> tuple[float, float]:
    """Largest non-synchronous peak relative to 1X, and its frequency.

    Lines within ±3 % of any integer order (1X, 2X, ...) and below 2 Hz are excluded.

    Parameters
    ----------
    f, a : ndarray
        Frequencies (Hz) and amplitudes.
    speed_hz : float
        Running speed, Hz.

    Returns
    -------
    tuple of float
        ``(ratio to the 1X amplitude, frequency Hz)``.

    """
    order = f / speed_hz
    near = np.abs(order - np.round(order)) < 0.03
    mask = (f > 2.0) & ~(near & (np.round(order) >= 1))
    if not np.any(mask):
        return 0.0, math.nan
    k = int(np.argmax(np.where(mask, a, -1.0)))
    return float(a[k] / order_amplitude(f, a, 1.0, speed_hz)), float(f[k])


def per_revolution(t: np.ndarray, x: np.ndarray, y: np.ndarray, t_from: float,
                   speed_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Largest orbit radius about the orbit's own centre in each revolution after ``t_from``.

    Parameters
    ----------
    t, x, y : ndarray
        Times (s) and orbit coordinates.
    t_from : float
        Start of the first revolution, s.
    speed_hz : float
        Running speed, Hz.

    Returns
    -------
    tuple of ndarray
        Start time of each complete revolution and its largest radius about the mean of
        that revolution.

    """
    period = 1.0 / speed_hz
    n = int(math.floor((t[-1] - t_from) / period + 1e-9))
    starts, radius = [], []
    for i in range(n):
        sel = (t >= t_from + i * period) & (t < t_from + (i + 1) * period)
        if np.count_nonzero(sel) < 4:
            continue
        xs, ys = x[sel], y[sel]
        starts.append(t_from + i * period)
        radius.append(float(np.hypot(xs - xs.mean(), ys - ys.mean()).max()))
    return np.array(starts), np.array(radius)


def settling_time(starts: np.ndarray, metric: np.ndarray, t_event: float, tol: float = 0.05,
                  final: float = 0.1) -> float | None:
    """Time after ``t_event`` from which a per-revolution metric stays within ``tol``.

    The reference is the mean over the last ``final`` seconds; the settling time is the start
    of the first revolution after which every revolution is within ``tol`` (relative) of it.

    Parameters
    ----------
    starts, metric : ndarray
        Revolution start times (s) and the metric per revolution.
    t_event : float
        The unbalance step, s.
    tol : float
        Relative band.
    final : float
        Length of the reference at the end, s.

    Returns
    -------
    float or None
        Seconds after the step, or ``None`` if the last ``final`` seconds themselves leave
        the band (no steady state within the run).

    """
    if metric.size < 4:
        return None
    ref_sel = starts >= starts[-1] - final
    ref = float(metric[ref_sel].mean())
    bad = np.abs(metric - ref) > tol * ref
    if np.any(bad[ref_sel]):
        return None
    if not np.any(bad):
        return float(starts[0] - t_event)
    last_bad = int(np.flatnonzero(bad)[-1])
    return float(starts[last_bad + 1] - t_event)


# -- figures -----------------------------------------------------------------------------------
def _figure(width: float, height: float):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _save(fig, out: Path, name: str, written: list[Path], dpi: int = 90) -> None:
    out.mkdir(parents=True, exist_ok=True)
    path = out / name
    fig.savefig(path, dpi=dpi)
    written.append(path)


def _circle(ax, radius: float, label: str, style: str = "-", color: str = "tab:red") -> None:
    th = np.linspace(0.0, 2.0 * math.pi, 361)
    ax.plot(radius * UM * np.cos(th), radius * UM * np.sin(th), style, color=color, lw=1.0,
            label=label)


def _orbit_ax(ax, x, y, title: str, lw: float = 0.6, label: str = "orbit") -> None:
    ax.plot(np.asarray(x) * UM, np.asarray(y) * UM, lw=lw, label=label)
    ax.set_xlabel("x (horizontal), µm")
    ax.set_ylabel("y (vertical, up), µm")
    ax.set_title(title, fontsize="small")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.3)


def _orders(ax, fmax: float, speed_hz: float) -> None:
    for order in (0.5, 1.0, 2.0, 3.0, 4.0, 5.0):
        if order * speed_hz < fmax:
            ax.axvline(order * speed_hz, color="0.5", ls=":", lw=0.8)
            ax.text(order * speed_hz, 0.98, f" {order:g}X", transform=ax.get_xaxis_transform(),
                    va="top", fontsize="x-small", color="0.3")


def _spectrum_ax(ax, x, dt, scale: float, ylabel: str, label: str, fmax: float,
                 speed_hz: float, log: bool = False) -> None:
    f, a = amplitude_spectrum(x, dt)
    sel = f <= fmax
    ax.plot(f[sel], a[sel] * scale, lw=0.8, label=label)
    if log:
        ax.set_yscale("log")
    ax.set_xlim(0.0, fmax)
    ax.set_xlabel("frequency, Hz")
    ax.set_ylabel(ylabel)
    ax.grid(True, lw=0.3)
    _orders(ax, fmax, speed_hz)


def _ch(result: RunResult, chunk: Chunk, group: str, name: str) -> np.ndarray:
    return chunk.data[group][_index(result.channels[group], name)]


def fig_contact(result: RunResult, t_event: float, title: str):
    """Draw the pads of the touching bearing from the step to the contact (eq (7)).

    Parameters
    ----------
    result : RunResult
        A run that ended in a pad contact (its raw tail must cover the step).
    t_event : float
        Time of the unbalance step, s.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Journal orbit and film profiles (left), pad force, tilt, leading- and trailing-edge
        film of every pad of the bearing (right).

    """
    f = result.failure
    sup = next(s for s in result.model.supports if s.name == f.support)
    brg = sup.tilting_pad
    tail = result.tail
    sel = tail.times >= t_event - 0.0015
    chunk = Chunk(tail.first_index + int(np.argmax(sel)), tail.dt,
                  {g: v[:, sel] for g, v in tail.data.items()})
    fig = _figure(12.0, 10.0)
    gs = fig.add_gridspec(5, 2, width_ratios=(1.0, 1.35))
    ax = fig.add_subplot(gs[0:3, 0])
    x = _ch(result, chunk, "journal", f"{f.support}_x")
    y = _ch(result, chunk, "journal", f"{f.support}_y")
    _circle(ax, brg.bearing_clearance, f"Cb = {brg.bearing_clearance * UM:.1f} µm")
    _orbit_ax(ax, x, y, f"journal in bearing '{f.support}', {chunk.times[0]:.4f}–"
              f"{chunk.times[-1]:.4f} s")
    ax.plot(x[-1] * UM, y[-1] * UM, "s", color="k", ms=4, label="last sample")
    rp = 1.08 * brg.bearing_clearance * UM
    for k, p in enumerate(brg.pads, start=1):
        th = brg.node_angles(p)
        ax.plot(rp * np.cos(th), rp * np.sin(th), color="0.5", lw=2.5, alpha=0.5)
        ax.text(1.15 * rp * math.cos(p.pivot_angle), 1.15 * rp * math.sin(p.pivot_angle),
                f"pad {k}", fontsize="x-small", ha="center", va="center")
    ax.legend(fontsize="x-small", loc="lower left")
    ax2 = fig.add_subplot(gs[3:5, 0])
    st = pad_state(result, chunk, f.support, f.pad)
    n = st["t"].size
    idx = [min(int(frac * (n - 1)), n - 1) for frac in (0.5, 0.75, 0.9, 1.0)]
    th, films = pad_film(brg, f.pad, st["x"][idx], st["y"][idx], st["tilt"][idx],
                         st["pivot"][idx])
    for i, h in zip(idx, films, strict=True):
        ax2.plot(np.degrees(th), h * UM, label=f"t = {st['t'][i]:.5f} s")
    p = brg.pads[f.pad - 1]
    ax2.axvline(math.degrees(p.pivot_angle), color="0.5", ls=":", lw=0.8)
    ax2.text(math.degrees(p.leading_edge), 0.0, " leading edge", fontsize="x-small",
             va="bottom")
    ax2.set_xlabel("θ (from +x towards +y), deg; rotation →")
    ax2.set_ylabel("film thickness h, µm (eq 7)")
    ax2.set_title(f"film along pad {f.pad} ('{f.support}') before the contact",
                  fontsize="small")
    ax2.set_ylim(bottom=0.0)
    ax2.grid(True, lw=0.3)
    ax2.legend(fontsize="x-small")
    rows = (("force", "pivot force F_p, kN", 1e-3), ("tilt", "tilt δ, mrad", 1e3),
            ("pivot", "pivot γ, µm", UM), ("h_lead", "leading-edge film, µm", UM),
            ("h_trail", "trailing-edge film, µm", UM))
    axes = [fig.add_subplot(gs[i, 1]) for i in range(5)]
    t_ms = (chunk.times - t_event) * 1e3
    for k in range(1, len(brg.pads) + 1):
        st = pad_state(result, chunk, f.support, k)
        _, h = pad_film(brg, k, st["x"], st["y"], st["tilt"], st["pivot"])
        st["h_lead"], st["h_trail"] = h[:, 0], h[:, -1]
        for ax3, (key, label, scale) in zip(axes, rows, strict=True):
            ax3.plot(t_ms, st[key] * scale, lw=0.9, label=f"pad {k}",
                     ls="-" if k == f.pad else "--")
            ax3.set_ylabel(label, fontsize="small")
    for ax3 in axes:
        ax3.grid(True, lw=0.3)
        ax3.set_xlabel(f"time after the step at {t_event:g} s, ms")
    axes[0].legend(fontsize="x-small", ncols=4)
    fig.suptitle(title, fontsize="medium")
    return fig


def fig_step_convergence(runs: list[RunResult], t_event: float, title: str):
    """Plot the smallest pad film vs time after the step, for several methods and steps.

    The two bearings of the (mirror-symmetric) compressor behave alike; the smallest film
    over all pads of both is drawn.

    Parameters
    ----------
    runs : list of RunResult
        Runs of one case with different methods/steps (raw tails covering the step).
    t_event : float
        Time of the unbalance step, s.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The smallest pad film (µm) vs ms after the step.

    """
    fig = _figure(8.0, 4.2)
    ax = fig.add_subplot()
    for r in runs:
        tail = r.tail
        h = tail.data["pads"][4::5].min(axis=0)
        lab = f"{r.method} {r.dt * 1e6:.3g} µs"
        if r.failure is not None:
            lab += (f": contact {1e3 * (r.failure.time - t_event):.2f} ms, "
                    f"{r.failure.location}")
        ax.plot((tail.times - t_event) * 1e3, h * UM, lw=0.9, label=lab)
    ax.set_xlabel("time after the step, ms")
    ax.set_ylabel("smallest pad film (both bearings), µm")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize="x-small")
    ax.set_title(title, fontsize="small")
    return fig


def fig_rotor_orbits(panels: list[tuple[RunResult, float, float, str]], title: str):
    """Draw the orbits of every shaft node along the rotor (3-D, the paper's Figs. 11, 17).

    Parameters
    ----------
    panels : list of tuple
        ``(result, t0, t1, subtitle)`` per axes: a run whose window holds every node
        (:func:`record_all_nodes`) and the time span drawn (s).
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The orbits, absolute (static sag included), µm, against the axial position.

    """
    fig = _figure(7.0 * len(panels), 5.5)
    for i, (result, t0, t1, sub) in enumerate(panels):
        w = result.window
        sel = (w.times >= t0) & (w.times <= t1)
        z = np.asarray(result.model.rotor.nodes_z)
        ax = fig.add_subplot(1, len(panels), i + 1, projection="3d")
        for n in range(z.size):
            x = _ch(result, w, "nodes", f"node{n}_x")[sel] * UM
            y = _ch(result, w, "nodes", f"node{n}_y")[sel] * UM
            ax.plot(np.full(x.size, z[n]), x, y, lw=0.6)
        for s in result.model.supports:
            ax.text(z[s.node], 0, 0, f"{s.name}\n(node {s.node + 1})", fontsize="x-small")
        for d in result.model.rotor.disks:
            ax.plot([z[d.node]], [0.0], [0.0], "k.", ms=3)
        ax.set_xlabel("z, m")
        ax.set_ylabel("x, µm")
        ax.set_zlabel("y (up), µm")
        ax.set_title(sub, fontsize="small")
    fig.suptitle(title, fontsize="medium")
    return fig


def fig_orbits(panels: list[dict], title: str, width: float = 11.0, cols: int | None = None):
    """Draw orbits in a grid; each panel: ``x, y, title``, optional ``circle, circle_label``.

    Parameters
    ----------
    panels : list of dict
        One dict per axes.
    title : str
        Figure title.
    width : float
        Figure width, inches.
    cols : int, optional
        Columns (default: all panels in one row).

    Returns
    -------
    matplotlib.figure.Figure
        The orbits (µm).

    """
    cols = cols or len(panels)
    rows = math.ceil(len(panels) / cols)
    fig = _figure(width, rows * (width / cols) + 0.8)
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax, p in zip(axes, panels, strict=False):
        if p.get("circle"):
            _circle(ax, p["circle"], p.get("circle_label", ""))
        _orbit_ax(ax, p["x"], p["y"], p["title"])
        if p.get("circle"):
            ax.legend(fontsize="x-small", loc="upper right")
    fig.suptitle(title, fontsize="medium")
    return fig


def fig_spectra(rows: list[dict], title: str, speed_hz: float):
    """Stacked amplitude spectra; each row: ``x, dt, scale, ylabel, label`` (+ ``log``).

    Parameters
    ----------
    rows : list of dict
        One dict per axes (several signals per axes: ``x`` a list, ``label`` a list).
    title : str
        Figure title.
    speed_hz : float
        Running speed, Hz: the orders are marked up to 5.5 × it.

    Returns
    -------
    matplotlib.figure.Figure
        The spectra (Hann window, mean removed, scaling in the labels).

    """
    fmax = 5.5 * speed_hz
    fig = _figure(10.0, 2.4 * len(rows) + 0.8)
    axes = fig.subplots(len(rows), 1, squeeze=False)[:, 0]
    for ax, r in zip(axes, rows, strict=True):
        xs = r["x"] if isinstance(r["x"], list) else [r["x"]]
        labels = r["label"] if isinstance(r["label"], list) else [r["label"]]
        for x, lab in zip(xs, labels, strict=True):
            _spectrum_ax(ax, x, r["dt"], r["scale"], r["ylabel"], lab, fmax, speed_hz,
                         r.get("log", False))
        ax.legend(fontsize="x-small", loc="upper right")
        if r.get("title"):
            ax.set_title(r["title"], fontsize="small")
    fig.suptitle(title, fontsize="medium")
    return fig


def fig_histories(rows: list[dict], title: str):
    """Stacked time histories; each row: ``t, y`` (lists allowed), ``ylabel``, ``label``.

    Parameters
    ----------
    rows : list of dict
        One dict per axes.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The histories.

    """
    fig = _figure(10.0, 2.2 * len(rows) + 0.8)
    axes = fig.subplots(len(rows), 1, squeeze=False)[:, 0]
    for ax, r in zip(axes, rows, strict=True):
        ys = r["y"] if isinstance(r["y"], list) else [r["y"]]
        labels = r["label"] if isinstance(r["label"], list) else [r["label"]]
        for y, lab in zip(ys, labels, strict=True):
            ax.plot(r["t"], y, lw=0.7, label=lab)
        ax.set_xlabel(r.get("xlabel", "time, s"))
        ax.set_ylabel(r["ylabel"])
        ax.grid(True, lw=0.3)
        ax.legend(fontsize="x-small", loc="upper right")
        if r.get("title"):
            ax.set_title(r["title"], fontsize="small")
    fig.suptitle(title, fontsize="medium")
    return fig


# -- the study ---------------------------------------------------------------------------------
FIG_VARIANT = "preload 0.25 (same Cb)"
"""The variant that feeds the paper-figure analogues: it runs through CASE 1 and CASE 2 with
the dampers and touches in CASE 2 without them, as the paper reports."""
TILT_VARIANT = "pad tilt stiffness ×10"
"""The other variant that runs through CASE 1 and CASE 2 with the dampers (numbers only)."""


def fig_variant(model: Model) -> Model:
    """Apply the figure variant (:data:`FIG_VARIANT`): preload 0.25 at the same ``Cb``."""
    return preload(model, 0.25)


def tilt_variant(model: Model) -> Model:
    """Apply :data:`TILT_VARIANT`: pad tilt stiffness 2260 N·m/rad (10 × Table 1)."""
    return pad_support(model, rot_stiffness=2260.0)


def figure_window(t_event: float, t_end: float) -> dict:
    """Window of the runs that feed the figures: from 0.05 s before the step, at 6400 Hz.

    :func:`part_variants` records it for :data:`FIG_VARIANT` and :data:`TILT_VARIANT`, so
    the figure parts reuse those runs.
    """
    return {"window": (t_event - 0.05, t_end), "fs": 6400.0}


@dataclass
class Study:
    """Output directory, mode, the runs done so far and the report lines."""

    out: Path
    quick: bool
    figures: list[Path] = field(default_factory=list)
    runs: dict = field(default_factory=dict)

    def run(self, model: Model, scenario: Scenario, *args, label: str, **options) -> RunResult:
        """:func:`run`, computed once per distinct run; a repeat is the first result relabelled.

        Runs are deterministic: a run is keyed on every argument of :func:`run` (defaults
        filled in, and the model's ``source``, which model equality ignores) but ``label`` and
        ``progress``.  A repeated run keeps the wall time of the first.
        """
        bound = inspect.signature(run).bind(model, scenario, *args, **options)
        bound.apply_defaults()
        key = (model.source,) + tuple(v for k, v in bound.arguments.items()
                                           if k not in ("label", "progress"))
        if key not in self.runs:
            self.runs[key] = run(model, scenario, *args, label=label, **options)
        return replace(self.runs[key], label=label)

    def emit(self, line: str = "") -> None:
        """Print one report line."""
        print(line, flush=True)

    def table(self, header: list[str], rows: list[list[str]]) -> None:
        """Print a markdown table."""
        self.emit("| " + " | ".join(header) + " |")
        self.emit("|" + "|".join("---" for _ in header) + "|")
        for r in rows:
            self.emit("| " + " | ".join(r) + " |")
        self.emit()


def _outcome(r: RunResult, t_event: float) -> list[str]:
    """Table cells: outcome, where, max orbit, min film, wall."""
    s = r.stats
    if r.failure is None:
        what = f"runs through ({r.t_last:g} s)"
        where = "—"
        film = f"{s.get('pad_hmin', np.nan) * UM:.1f}"
    else:
        dt_ms = 1e3 * (r.failure.time - t_event)
        what = (f"contact at {r.failure.time:.5f} s ({dt_ms:.2f} ms, "
                f"{dt_ms * 1e-3 * r.speed_hz:.2f} rev after the step)")
        c = contact_location(r)
        where = (f"{r.failure.location}, {c['edge']} edge (θ = {c['theta_deg']:.1f}°)" if c
                 else r.failure.location)
        film = "0 (contact)"
    if r.suspect:
        what += (f" — NOT PHYSICAL: a recorded step moved a journal/housing by "
                 f"{100 * s['jump_max']:.0f} % of its clearance (fast-method step accepted "
                 "beyond its error tolerance)")
    return [what, where, f"{100 * s.get('orbit_max', np.nan):.0f}", film,
            f"{r.wall:.0f}"]


def case1_model(study: Study) -> tuple[Model, Scenario, float]:
    """CASE 1 model and scenario (quick: the step at 0.3 s) and the step time."""
    model, sc = load_case("case1_16x")
    if study.quick:
        sc = event_time(sc, 0.3)
    return model, sc, sc.events[0].time


def case2_model(dampers: bool) -> tuple[Model, Scenario, float]:
    """CASE 2 model and scenario with or without the dampers, and the step time."""
    model, sc = load_case("case2_32x_sfd" if dampers else "case2_32x_tpb")
    return model, sc, sc.events[0].time


def case1_variants(model: Model, sc: Scenario) -> list[tuple[str, Model, Scenario]]:
    """List the CASE 1 variants of the contact study: ``(label, model, scenario)``.

    Parameters
    ----------
    model, sc : Model, Scenario
        The paper-exact CASE 1.

    Returns
    -------
    list of tuple
        Label, model and scenario of each variant (the first is the paper-exact case).

    """
    return [
        ("as in the paper (25.4 mm pads)", model, sc),
        ("pads 12.7 mm thick", pad_thickness(model, 0.0127), sc),
        ("pads 50.8 mm thick", pad_thickness(model, 0.0508), sc),
        ("Gümbel cavitation", bearing_options(model, cavitation="gumbel"), sc),
        ("disks #4, #5 180° apart", model, unbalance_phase(sc, DISK5, math.pi)),
        ("3.28e-2 kg·m total (half per disk)", model, unbalance_scale(sc, 0.5)),
        ("step 6× API per disk (1.23e-2)", model, unbalance_scale(sc, 0.375)),
        ("projected pivot force", bearing_options(model, pivot_force="projected"), sc),
        ("laminar (no turbulence)", bearing_options(model, turbulence=False), sc),
        ("preload 0.1 (same Cb)", preload(model, 0.1), sc),
        (FIG_VARIANT, fig_variant(model), sc),
        ("pad tilt damping ×100", pad_support(model, rot_damping=22.6), sc),
        ("pad tilt stiffness ×3", pad_support(model, rot_stiffness=678.0), sc),
        ("pad tilt stiffness ×5", pad_support(model, rot_stiffness=1130.0), sc),
        (TILT_VARIANT, tilt_variant(model), sc),
        ("with the Table 2 dampers", record_all_nodes(load_model(resolve_model(
            "compressor8_tpb_sfd"))), sc),
    ]


def case2_variants(model: Model, sc: Scenario) -> list[tuple[str, Model, Scenario]]:
    """List the CASE 2 (with dampers) variants: ``(label, model, scenario)``.

    Parameters
    ----------
    model, sc : Model, Scenario
        The paper-exact CASE 2 with dampers.

    Returns
    -------
    list of tuple
        Label, model and scenario of each variant (the first is the paper-exact case).

    """
    return [
        ("as in the paper (step at 0.2 s)", model, sc),
        ("32× from t = 0 (housings centred)", model, event_time(sc, 0.0)),
        ("step at 1.0 s (housings settled)", model, event_time(sc, 1.0)),
        ("pads 12.7 mm thick", pad_thickness(model, 0.0127), sc),
        ("pads 50.8 mm thick", pad_thickness(model, 0.0508), sc),
        ("Gümbel cavitation", bearing_options(model, cavitation="gumbel"), sc),
        ("disks #4, #5 180° apart", model, unbalance_phase(sc, DISK5, math.pi)),
        ("6.56e-2 kg·m total (half per disk)", model, unbalance_scale(sc, 0.5)),
        ("projected pivot force", bearing_options(model, pivot_force="projected"), sc),
        (FIG_VARIANT, fig_variant(model), sc),
        ("pad tilt stiffness ×5", pad_support(model, rot_stiffness=1130.0), sc),
        (TILT_VARIANT, tilt_variant(model), sc),
    ]


def _variant_end(sc: Scenario, post: float) -> float:
    return (sc.events[0].time if sc.events else 0.0) + post


def part_case1(study: Study) -> None:
    """CASE 1 as in the paper, fast method over the paper's 9 s (or until contact)."""
    model, sc, te = case1_model(study)
    t_end = te + (0.06 if study.quick else 6.0)
    study.emit(f"## CASE 1 as in the paper (rosw, step at {te:g} s, to {t_end:g} s)\n")
    r = study.run(model, sc, "rosw", t_end=t_end, label="CASE 1 rosw")
    study.table(["run", "outcome", "where", "max orbit % Cb", "min film µm", "wall s"],
                [[r.label] + _outcome(r, te)])
    c = contact_location(r)
    if c:
        study.emit(f"last sample before the contact, t = {c['t']:.5f} s: pad {c['pad']} tilt "
                   f"{c['tilt'] * 1e3:.2f} mrad, pivot {c['pivot'] * UM:.2f} µm, film "
                   f"{c['h_lead'] * UM:.1f} µm at the leading edge and "
                   f"{c['h_trail'] * UM:.1f} µm at the trailing edge")
        study.emit(describe_closing(r) + "\n")
        _save(fig_contact(r, te, f"CASE 1 as in the paper (fast method): pads of bearing "
                          f"'{c['support']}' from the 16× step to the contact"),
              study.out, "case1_contact.png", study.figures)


def part_steps(study: Study, case: str) -> None:
    """Contact time of a paper-exact case vs the RK4 step (and the fast method)."""
    if case == "case1":
        model, sc, te = case1_model(study)
        dts = [8e-6, 4e-6] if study.quick else [8e-6, 4e-6, 2e-6, 1e-6]
        cases = [("CASE 1", model, sc)]
    else:
        dts = [8e-6, 4e-6] if study.quick else [8e-6, 4e-6, 2e-6, 1e-6, 5e-7]
        m_t, s_t, te = case2_model(False)
        m_s, s_s, _ = case2_model(True)
        cases = [("CASE 2 TPB only", m_t, s_t), ("CASE 2 TPB + SFD", m_s, s_s)]
    study.emit(f"## {case.upper()}: contact vs time step (RK4 from t = 0, full 144/140-DOF "
               f"model; rosw for comparison)\n")
    rows = []
    for name, model, sc in cases:
        runs = [study.run(model, sc, "rosw", t_end=te + 0.1, label=f"{name} rosw")]
        for dt in dts:
            if "TPB only" in name and dt < 1e-6:
                continue
            runs.append(study.run(model, sc, "rk4", dt, t_end=te + 0.1, tail=0.02,
                                  label=f"{name} rk4 {dt * 1e6:g} µs", progress=True))
        for r in runs:
            rows.append([name, f"{r.method} {r.dt * 1e6:.3g} µs"] + _outcome(r, te))
            study.emit(f"  {r.describe()}")
            if r.failure is not None:
                study.emit(f"    {describe_closing(r)}")
        tag = {"CASE 1": "case1", "CASE 2 TPB only": "case2_tpb",
               "CASE 2 TPB + SFD": "case2_sfd"}[name]
        _save(fig_step_convergence(runs, te, f"{name}: smallest pad film after the step, "
                                   "RK4 steps and the fast method"),
              study.out, f"{tag}_steps.png", study.figures)
    study.table(["case", "method", "outcome", "where", "max orbit % Cb", "min film µm",
                 "wall s"], rows)


def part_variants(study: Study, case: str) -> None:
    """Run the variants that decide the contact, with the fast method."""
    if case == "case1":
        model, sc, te = case1_model(study)
        variants = case1_variants(model, sc)
        post = 0.06 if study.quick else 6.0
        if study.quick:
            variants = variants[:3]
    else:
        model, sc, te = case2_model(True)
        variants = case2_variants(model, sc)
        post = 0.06 if study.quick else 0.8
        if study.quick:
            variants = variants[:3]
        m_t, s_t, _ = case2_model(False)
        variants += [("TPB only, as in the paper", m_t, s_t),
                     (f"TPB only, {FIG_VARIANT}", fig_variant(m_t), s_t),
                     (f"TPB only, {TILT_VARIANT}", tilt_variant(m_t), s_t)]
    study.emit(f"## {case.upper()} variants (rosw, {post:g} s after the step)\n")
    rows = []
    for label, m, s in variants:
        t_ev = s.events[0].time if s.events else 0.0
        t_end = _variant_end(s, post)
        figure = figure_window(t_ev, t_end) if label.endswith((FIG_VARIANT, TILT_VARIANT)) \
            else {}
        r = study.run(m, s, "rosw", t_end=t_end, label=label, **figure)
        rows.append([label] + _outcome(r, t_ev) + (
            [f"{r.stats['sfd_hmin'] * UM:.0f}"] if "sfd_hmin" in r.stats else ["—"]))
        study.emit(f"  {r.describe()}")
    study.emit()
    study.table(["variant", "outcome", "where", "max orbit % Cb", "min pad film µm", "wall s",
                 "min SFD film µm"], rows)


def part_checks(study: Study, case: str) -> None:
    """RK4 (2 µs) against the fast method for the deciding variants, short API pre-phase."""
    te = 0.3 if study.quick else 0.6
    post = 0.03 if study.quick else 0.3
    dt = 4e-6 if study.quick else (2e-6 if case == "case1" else 1e-6)
    if case == "case1":
        model, sc, _ = case1_model(study)
        sc = event_time(sc, te)
        variants = case1_variants(model, sc)
        keep = ("as in the paper (25.4 mm pads)", "pad tilt stiffness ×5", TILT_VARIANT,
                FIG_VARIANT, "step 6× API per disk (1.23e-2)")
    else:
        model, sc, _ = case2_model(True)
        m_t, s_t, _ = case2_model(False)
        te = sc.events[0].time
        variants = case2_variants(model, sc) + [
            (f"TPB only, {FIG_VARIANT}", fig_variant(m_t), s_t)]
        keep = (FIG_VARIANT, TILT_VARIANT, f"TPB only, {FIG_VARIANT}")
    variants = [v for v in variants if v[0] in keep][: 2 if study.quick else None]
    study.emit(f"## {case.upper()}: RK4 {dt * 1e6:g} µs vs rosw for the deciding variants "
               f"(step at {te:g} s, {post:g} s after it)\n")
    rows = []
    for label, m, s in variants:
        for method, step in (("rosw", None), ("rk4", dt)):
            r = study.run(m, s, method, step, t_end=te + post, label=label, progress=True)
            rows.append([label, f"{r.method} {r.dt * 1e6:.3g} µs"] + _outcome(r, te))
    if case == "case1" and not study.quick:
        # the CASE 1 variant with the dampers, where the fast method failed: the reference
        # from t = 0 (the housings sink onto the damper bottom during the 3 s pre-phase)
        model, sc, te0 = case1_model(study)
        m = record_all_nodes(load_model(resolve_model("compressor8_tpb_sfd")))
        for method, step in (("rosw", None), ("rk4", dt)):
            r = study.run(m, sc, method, step, t_end=te0 + 0.1,
                          label="with the Table 2 dampers", progress=True)
            rows.append([f"with the Table 2 dampers (step at {te0:g} s)",
                         f"{r.method} {r.dt * 1e6:.3g} µs"] + _outcome(r, te0))
            study.emit(f"  {r.describe()}; smallest damper film "
                       f"{r.stats.get('sfd_hmin', 0) * UM:.2f} µm, largest one-step move "
                       f"{100 * r.stats.get('jump_max', 0):.0f} % of a clearance")
    study.table(["variant", "method", "outcome", "where", "max orbit % Cb", "min film µm",
                 "wall s"], rows)


def _spectrum_summary(x: np.ndarray, dt: float, scale: float, unit: str,
                      speed_hz: float) -> str:
    f, a = amplitude_spectrum(x, dt)
    ratio, fn = nonsync_ratio(f, a, speed_hz)
    peaks = ", ".join(f"{fp:.1f} Hz ({fp / speed_hz:.3f}X) {ap * scale:.3g}"
                      for fp, ap in spectral_peaks(f, a, n=6))
    amp = [order_amplitude(f, a, k, speed_hz) * scale for k in (1.0, 2.0, 3.0)]
    return (f"1X {amp[0]:.3g} {unit}, 2X {amp[1]:.3g}, 3X {amp[2]:.3g};"
            f" largest non-synchronous line {100 * ratio:.1f} % of 1X at {fn:.1f} Hz "
            f"({fn / speed_hz:.3f}X); peaks: {peaks}")


def _window(r: RunResult, t0: float, t1: float) -> Chunk:
    w = r.window
    sel = (w.times >= t0 - 1e-12) & (w.times <= t1 + 1e-12)
    return Chunk(w.first_index + int(np.argmax(sel)), w.dt, {g: v[:, sel] for g, v in
                                                             w.data.items()})


def whole_revolutions(chunk: Chunk, speed_hz: float) -> Chunk:
    """Keep the last whole number of revolutions of a uniformly sampled chunk.

    Spectra over whole revolutions put every running-speed order on a line (no scalloping).

    Parameters
    ----------
    chunk : Chunk
        Uniformly sampled record.
    speed_hz : float
        Running speed, Hz.

    Returns
    -------
    Chunk
        The chunk shortened at its start.

    """
    per_rev = 1.0 / (speed_hz * chunk.dt)
    n_rev = int(math.floor(chunk.n / per_rev + 1e-9))
    n = int(round(n_rev * per_rev))
    skip = chunk.n - n
    return Chunk(chunk.first_index + skip, chunk.dt, {g: v[:, skip:] for g, v in
                                                      chunk.data.items()}, chunk.events)


SETTLE_SIGNALS = (("journal", "{s}_x", "{s}_y", "journal orbit in '{s}' (relative to housing)"),
                  ("nodes", f"node{DISK5}_x", f"node{DISK5}_y", "disk #5 orbit (absolute)"),
                  ("dampers", "{s}_housing_x", "{s}_housing_y", "housing orbit in damper '{s}'"))


def _settle(study: Study, r: RunResult, te: float, support: str, label: str) -> tuple:
    """Print the per-revolution settling of the journal, disk #5 and (if any) the housing.

    Returns the journal's ``(starts, radius, settling time)``.
    """
    w = _window(r, te, r.t_last)
    first = None
    for group, cx, cy, what in SETTLE_SIGNALS:
        if not w.data[group].size:
            continue
        cx, cy, what = (c.format(s=support) for c in (cx, cy, what))
        starts, rad = per_revolution(w.times, _ch(r, w, group, cx), _ch(r, w, group, cy), te,
                                     r.speed_hz)
        ts = settling_time(starts, rad, te)
        tail = rad[starts >= starts[-1] - 0.1] if rad.size else rad
        study.emit(f"{label}: {what}, largest radius about its centre per revolution over the "
                   f"last 0.1 s {tail.min() * UM:.1f}–{tail.max() * UM:.1f} µm; within ±5 % of "
                   "its final mean " + (f"from {ts:.3f} s after the step" if ts is not None else
                                        "not reached (no steady state within the run)"))
        if first is None:
            first = (starts, rad, ts)
    return first


def part_through1(study: Study) -> None:
    """CASE 1 figures (paper Figs. 11–16) from the variant that runs through."""
    model, sc, te = case1_model(study)
    post = 0.12 if study.quick else 6.0
    t_end = te + post
    a0, a1 = (t_end - 2.0, t_end) if not study.quick else (te + 0.04, t_end)
    study.emit(f"## CASE 1 variants that run through (rosw, to {t_end:g} s; spectra "
               f"{a0:g}–{a1:g} s, the paper's 7–9 s)\n")
    runs = {}
    for label, m in ((FIG_VARIANT, fig_variant(model)), (TILT_VARIANT, tilt_variant(model))):
        r = study.run(m, sc, "rosw", t_end=t_end, label=label, **figure_window(te, t_end))
        runs[label] = r
        study.emit(f"{r.describe()}")
        if not r.through:
            continue
        w = whole_revolutions(_window(r, a0, a1), r.speed_hz)
        for sup in ("left", "right"):
            for comp in ("x", "y"):
                study.emit(f"  journal {sup}_{comp} (µm pk-pk): " + _spectrum_summary(
                    _ch(r, w, "journal", f"{sup}_{comp}"), w.dt, 2 * UM, "µm pk-pk",
                    r.speed_hz))
        study.emit("  shaft " + node_scan(r, w))
        study.emit("  disk #5 x (µm pk-pk): " + _spectrum_summary(
            _ch(r, w, "nodes", f"node{DISK5}_x"), w.dt, 2 * UM, "µm pk-pk", r.speed_hz))
        study.emit("  left pad 4 force (N 0-pk): " + _spectrum_summary(
            _ch(r, w, "pads", "left_pad4_force"), w.dt, 1.0, "N 0-pk", r.speed_hz))
        fp = _ch(r, w, "pads", "left_pad4_force")
        study.emit(f"  left pad 4 force {fp.min():.0f}–{fp.max():.0f} N, unloaded (F_p = 0) "
                   f"{100 * np.mean(fp <= 0.0):.1f} % of the time")
        _settle(study, r, te, "left", f"  {label}")
        study.emit()
    order = [v for v in (TILT_VARIANT, FIG_VARIANT) if runs[v].through]
    if not order:
        return
    name = "CASE 1 variants that run through, fast method"
    _save(fig_rotor_orbits([(runs[v], t_end - 3.0 / runs[v].speed_hz, t_end, v)
                            for v in order],
                           f"{name}: shaft orbits, last 3 revolutions before {t_end:g} s "
                           "(paper Fig. 11)"), study.out, "case1_fig11_rotor_orbits.png",
          study.figures, dpi=75)
    ws = {v: whole_revolutions(_window(runs[v], a0, a1), runs[v].speed_hz) for v in order}
    brg = runs[order[0]].model.supports[0].tilting_pad
    speed_hz = runs[order[0]].speed_hz
    panels = []
    for v in order:
        r, w = runs[v], ws[v]
        panels += [
            {"x": _ch(r, w, "nodes", f"node{DISK5}_x"), "y": _ch(r, w, "nodes", f"node{DISK5}_y"),
             "title": f"{v}: disk #5 (paper node {DISK5 + 1}), {a0:g}–{a1:g} s (Fig. 12)"},
            {"x": _ch(r, w, "journal", "left_x"), "y": _ch(r, w, "journal", "left_y"),
             "circle": brg.bearing_clearance,
             "circle_label": f"Cb = {brg.bearing_clearance * UM:.1f} µm",
             "title": f"{v}: journal in the left bearing (paper node 5) (Fig. 13)"}]
    _save(fig_orbits(panels, name, width=11.0, cols=2), study.out,
          "case1_fig12_13_orbits.png", study.figures)
    _save(fig_spectra([
        {"x": [_ch(runs[v], ws[v], "journal", "left_x"), _ch(runs[v], ws[v], "journal",
                                                             "left_y")],
         "dt": ws[v].dt, "scale": 2 * UM, "ylabel": "µm pk-pk (log)", "label": ["x", "y"],
         "log": True, "title": f"{v}: journal centre in the left bearing (relative to the "
                               "housing)"} for v in order],
        f"{name}: FFT of the shaft centre in the left bearing, {a0:g}–{a1:g} s, Hann window "
        "(paper Fig. 14)", speed_hz), study.out, "case1_fig14_journal_fft.png", study.figures)
    rows = []
    for v in order:
        r = runs[v]
        full = _window(r, te - 0.05, t_end)
        zw = _window(r, t_end - 0.05, t_end)
        rows += [
            {"t": full.times, "y": _ch(r, full, "pads", "left_pad4_force") * 1e-3,
             "ylabel": "F_p, kN", "label": "left pad 4",
             "title": f"{v}: pivot force of pad 4 (315°), left bearing, step at {te:g} s"},
            {"t": zw.times, "y": [_ch(r, zw, "pads", f"left_pad{k}_force") * 1e-3
                                  for k in range(1, 5)],
             "ylabel": "F_p, kN", "label": [f"pad {k}" for k in range(1, 5)],
             "title": f"{v}: all pads of the left bearing, last 0.05 s"}]
    _save(fig_histories(rows, f"{name}: bearing pad #4 time history (paper Fig. 15)"),
          study.out, "case1_fig15_pad4_history.png", study.figures)
    _save(fig_spectra([
        {"x": _ch(runs[v], ws[v], "pads", "left_pad4_force"), "dt": ws[v].dt, "scale": 1e-3,
         "ylabel": "kN 0-pk (log)", "label": "left pad 4 F_p", "log": True,
         "title": f"{v}: pivot force of pad 4, left bearing"} for v in order],
        f"{name}: FFT of bearing pad #4 force, {a0:g}–{a1:g} s, Hann window (paper Fig. 16)",
        speed_hz), study.out, "case1_fig16_pad4_force_fft.png", study.figures)


def part_case2(study: Study) -> None:
    """CASE 2 as in the paper, with and without dampers (fast method)."""
    rows = []
    for dampers in (False, True):
        model, sc, te = case2_model(dampers)
        name = "TPB + SFD" if dampers else "TPB only"
        r = study.run(model, sc, "rosw", t_end=te + (0.1 if study.quick else 0.8),
                      label=f"CASE 2 {name}")
        rows.append([f"CASE 2 {name}"] + _outcome(r, te))
        c = contact_location(r)
        if c:
            study.emit(f"CASE 2 {name}: " + describe_closing(r))
            _save(fig_contact(r, te, f"CASE 2 {name} as in the paper (fast method): pads of "
                              f"bearing '{c['support']}' from the 32× step to the contact"),
                  study.out, f"case2_{'sfd' if dampers else 'tpb'}_contact.png", study.figures)
    study.emit("## CASE 2 as in the paper (rosw)\n")
    study.table(["run", "outcome", "where", "max orbit % Cb", "min film µm", "wall s"], rows)
    # r: the run with the dampers (the last of the loop)
    if r.tail is not None and r.tail.data["dampers"].size:
        y = {sup: _ch(r, r.tail, "dampers", f"{sup}_housing_y")[0] for sup in ("left", "right")}
        h = _ch(r, r.tail, "dampers", "left_sfd_h_min")[0]
        cd = r.model.supports[0].damper.clearance
        study.emit(f"housings at the step: y = {y['left'] * UM:.0f} µm (left), "
                   f"{y['right'] * UM:.0f} µm (right); damper film {h * UM:.1f} µm of "
                   f"{cd * UM:.0f} µm\n")


def node_scan(r: RunResult, w: Chunk) -> str:
    """Summarise the spectra of every recorded shaft node: the worst non-synchronous and 2X.

    Parameters
    ----------
    r : RunResult
        A run recording every node.
    w : Chunk
        The analysis window (whole revolutions).

    Returns
    -------
    str
        The largest non-synchronous line and the largest 2X line relative to 1X over all
        nodes and both directions, with where they are.

    """
    worst, worst2 = (0.0, "", math.nan), (0.0, "")
    for c in r.channels["nodes"]:
        f, a = amplitude_spectrum(_ch(r, w, "nodes", c.name), w.dt)
        ratio, fn = nonsync_ratio(f, a, r.speed_hz)
        if ratio > worst[0]:
            worst = (ratio, c.name, fn)
        r2 = order_amplitude(f, a, 2.0, r.speed_hz) / order_amplitude(f, a, 1.0, r.speed_hz)
        if r2 > worst2[0]:
            worst2 = (r2, c.name)
    return (f"over all {len(r.channels['nodes']) // 2} shaft nodes: largest non-synchronous line "
            f"{100 * worst[0]:.1f} % of 1X ({worst[1]}, {worst[2]:.1f} Hz = "
            f"{worst[2] / r.speed_hz:.3f}X), largest 2X {100 * worst2[0]:.1f} % of 1X "
            f"({worst2[1]})")


def _through2_numbers(study: Study, r: RunResult, s0: float, t_end: float) -> Chunk:
    """Print the CASE 2 statement numbers of one run; returns its whole-revolution window."""
    study.emit(f"  {r.label}, {s0:g}–{t_end:g} s:")
    w = whole_revolutions(_window(r, s0, t_end), r.speed_hz)
    for lab, grp, ch, scale, unit in (
            ("journal right_x", "journal", "right_x", 2 * UM, "µm pk-pk"),
            ("disk #5 x", "nodes", f"node{DISK5}_x", 2 * UM, "µm pk-pk"),
            ("housing right_x", "dampers", "right_housing_x", 2 * UM, "µm pk-pk"),
            ("bearing force right_fx", "bearing", "right_fx", 1.0, "N 0-pk"),
            ("bearing force right_fy", "bearing", "right_fy", 1.0, "N 0-pk"),
            ("SFD force right_fx", "dampers", "right_sfd_fx", 1.0, "N 0-pk"),
            ("SFD force right_fy", "dampers", "right_sfd_fy", 1.0, "N 0-pk"),
            ("right pad 4 force", "pads", "right_pad4_force", 1.0, "N 0-pk"),
            ("right pad 4 pivot", "pads", "right_pad4_pivot", UM, "µm 0-pk"),
            ("right pad 4 tilt", "pads", "right_pad4_tilt", 1e3, "mrad 0-pk")):
        study.emit(f"  {lab}: " + _spectrum_summary(_ch(r, w, grp, ch), w.dt, scale, unit,
                                                    r.speed_hz))
    study.emit("  shaft " + node_scan(r, w))
    for sup in ("left", "right"):
        hx = _ch(r, w, "dampers", f"{sup}_housing_x")
        hy = _ch(r, w, "dampers", f"{sup}_housing_y")
        hm = _ch(r, w, "dampers", f"{sup}_sfd_h_min")
        cd = next(s for s in r.model.supports if s.name == sup).damper.clearance
        study.emit(f"  housing '{sup}' {s0:g}–{t_end:g} s: mean ({hx.mean() * UM:.0f}, "
                   f"{hy.mean() * UM:.0f}) µm, orbit radius about its mean up to "
                   f"{np.hypot(hx - hx.mean(), hy - hy.mean()).max() * UM:.0f} µm, lowest "
                   f"y {hy.min() * UM:.0f} µm, damper film ≥ {hm.min() * UM:.0f} µm of "
                   f"{cd * UM:.0f}")
    for k in range(1, 5):
        fp = _ch(r, w, "pads", f"right_pad{k}_force")
        gm = _ch(r, w, "pads", f"right_pad{k}_pivot")
        study.emit(f"  right pad {k}: F_p {fp.min():.0f}–{fp.max():.0f} N, unloaded "
                   f"{100 * np.mean(fp <= 0.0):.1f} % of the time; pivot "
                   f"{gm.min() * UM:.2f}–{gm.max() * UM:.2f} µm")
    study.emit()
    return w


def part_through2(study: Study) -> None:
    """CASE 2 figures (paper Figs. 17–24) from the variant that runs through."""
    model, sc, te = case2_model(True)
    m_t, s_t, _ = case2_model(False)
    t_end = te + (0.1 if study.quick else 0.8)
    s0 = te + (0.05 if study.quick else 0.3)
    study.emit(f"## CASE 2 figures: '{FIG_VARIANT}' with the dampers (rosw, to {t_end:g} s; "
               f"spectra {s0:g}–{t_end:g} s)\n")
    runs = {}
    for label, fn in ((FIG_VARIANT, fig_variant), (TILT_VARIANT, tilt_variant)):
        for lab, m, s in (("with SFD", fn(model), sc), ("TPB only", fn(m_t), s_t)):
            rr = study.run(m, s, "rosw", t_end=t_end, label=f"{label}, {lab}",
                           **figure_window(te, t_end))
            runs[(label, lab)] = rr
            study.emit(rr.describe())
    settle = {}
    for (label, lab), rr in runs.items():
        if rr.through:
            settle[(label, lab)] = _settle(study, rr, te, "right", f"  {label}, {lab}")
    for rr in (runs[(TILT_VARIANT, "with SFD")],):
        if rr.through:
            _through2_numbers(study, rr, s0, t_end)
    r = runs[(FIG_VARIANT, "with SFD")]
    if not r.through:
        return
    w = _through2_numbers(study, r, s0, t_end)
    snap = [(rr, te + 0.3 - 2.0 / rr.speed_hz, te + 0.3, f"{v}, with SFD")
            for v in (FIG_VARIANT, TILT_VARIANT)
            if (rr := runs[(v, "with SFD")]).through]
    _save(fig_rotor_orbits(snap,
                           f"CASE 2: shaft orbits, 2 revolutions before {te + 0.3:g} s (paper "
                           "Fig. 17 'at 0.5 s')"), study.out, "case2_fig17_rotor_orbits.png",
          study.figures, dpi=75)
    brg = r.model.supports[0].tilting_pad
    dmp = r.model.supports[0].damper
    full = _window(r, te, t_end)
    _save(fig_orbits([
        {"x": _ch(r, full, "journal", f"{sup}_x"), "y": _ch(r, full, "journal", f"{sup}_y"),
         "circle": brg.bearing_clearance,
         "circle_label": f"Cb = {brg.bearing_clearance * UM:.1f} µm",
         "title": f"journal in bearing '{sup}' (paper node {node}), {te:g}–{t_end:g} s"}
        for sup, node in (("left", 5), ("right", 27))],
        f"CASE 2 with SFD, {FIG_VARIANT}: bearing response (paper Fig. 18)"), study.out,
        "case2_fig18_journal_orbits.png", study.figures)
    panels = [{"x": _ch(r, full, "dampers", f"{sup}_housing_x"),
               "y": _ch(r, full, "dampers", f"{sup}_housing_y"), "circle": dmp.clearance,
               "circle_label": f"Cd = {dmp.clearance * UM:.0f} µm",
               "title": f"housing in damper '{sup}', {te:g}–{t_end:g} s"}
              for sup in ("left", "right")]
    panels += [{"x": _ch(r, w, "dampers", f"{sup}_housing_x"),
                "y": _ch(r, w, "dampers", f"{sup}_housing_y"),
                "title": f"detail, '{sup}', {s0:g}–{t_end:g} s"} for sup in ("left", "right")]
    _save(fig_orbits(panels, f"CASE 2 with SFD, {FIG_VARIANT}: housing orbits in the "
                     "dampers (paper Fig. 19)", width=14.0), study.out,
          "case2_fig19_housing_orbits.png", study.figures)
    _save(fig_spectra([
        {"x": [_ch(r, w, "bearing", "right_fx"), _ch(r, w, "bearing", "right_fy")],
         "dt": w.dt, "scale": 1e-3, "ylabel": "kN 0-pk", "label": ["F_x", "F_y"], "log": True,
         "title": "film force on the journal, right bearing (paper node 27) (paper Fig. 20)"},
        {"x": [_ch(r, w, "dampers", "right_sfd_fx"), _ch(r, w, "dampers", "right_sfd_fy")],
         "dt": w.dt, "scale": 1e-3, "ylabel": "kN 0-pk", "label": ["F_x", "F_y"], "log": True,
         "title": "squeeze-film force on the housing, right damper (paper Fig. 21)"}],
        f"CASE 2 with SFD, {FIG_VARIANT}: FFT of the nonlinear forces at paper node 27, "
        f"{s0:g}–{t_end:g} s, Hann window", r.speed_hz), study.out,
        "case2_fig20_21_force_fft.png",
        study.figures)
    _save(fig_spectra([
        {"x": _ch(r, w, "pads", "right_pad4_force"), "dt": w.dt, "scale": 1e-3,
         "ylabel": "kN 0-pk", "label": "F_p", "log": True,
         "title": "pivot force of pad 4 (paper Fig. 22)"},
        {"x": _ch(r, w, "pads", "right_pad4_pivot"), "dt": w.dt, "scale": UM,
         "ylabel": "µm 0-pk", "label": "γ", "log": True,
         "title": "pivot displacement of pad 4 (paper Fig. 23)"},
        {"x": _ch(r, w, "pads", "right_pad4_tilt"), "dt": w.dt, "scale": 1e3,
         "ylabel": "mrad 0-pk", "label": "δ", "log": True,
         "title": "tilt of pad 4 (paper Fig. 24)"}],
        f"CASE 2 with SFD, {FIG_VARIANT}: FFT of bearing pad #4 at paper node 27, "
        f"{s0:g}–{t_end:g} s, Hann window", r.speed_hz), study.out,
        "case2_fig22_24_pad4_fft.png",
        study.figures)
    z0 = t_end - 4.0 / r.speed_hz
    zw = _window(r, z0, t_end)
    _save(fig_histories([
        {"t": zw.times, "y": [_ch(r, zw, "pads", f"right_pad{k}_force") * 1e-3
                              for k in range(1, 5)],
         "ylabel": "F_p, kN", "label": [f"pad {k}" for k in range(1, 5)],
         "title": "pivot force (compression +), right bearing"},
        {"t": zw.times, "y": [_ch(r, zw, "pads", f"right_pad{k}_pivot") * UM
                              for k in range(1, 5)],
         "ylabel": "γ, µm", "label": [f"pad {k}" for k in range(1, 5)],
         "title": "pivot displacement"},
        {"t": zw.times, "y": [_ch(r, zw, "pads", f"right_pad{k}_tilt") * 1e3
                              for k in range(1, 5)],
         "ylabel": "δ, mrad", "label": [f"pad {k}" for k in range(1, 5)],
         "title": "tilt"},
        {"t": zw.times, "y": [_ch(r, zw, "bearing", "right_fx") * 1e-3,
                              _ch(r, zw, "bearing", "right_fy") * 1e-3,
                              _ch(r, zw, "dampers", "right_sfd_fx") * 1e-3,
                              _ch(r, zw, "dampers", "right_sfd_fy") * 1e-3],
         "ylabel": "kN", "label": ["bearing F_x", "bearing F_y", "SFD F_x", "SFD F_y"],
         "title": "film forces on the journal and on the housing"}],
        f"CASE 2 with SFD, {FIG_VARIANT}: right bearing (paper node 27), last 4 revolutions"),
        study.out, "case2_pads_history.png", study.figures)
    fig = _figure(10.0, 4.0)
    ax = fig.add_subplot()
    for (label, lab), (starts, rad, ts) in settle.items():
        ax.plot((starts - te) * 1e3, rad * UM, lw=0.9,
                label=f"{label}, {lab}" + (f": ±5 % from {ts * 1e3:.0f} ms" if ts else
                                           ": not within ±5 % at the end"))
    ax.set_xlabel("time after the 32× step, ms")
    ax.set_ylabel("largest orbit radius per revolution, µm")
    ax.set_title("CASE 2 variants that run through: journal orbit per revolution in the right "
                 "bearing (relative to the housing)", fontsize="small")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize="x-small")
    _save(fig, study.out, "case2_settling.png", study.figures)


PARTS = ("case1", "steps1", "variants1", "checks1", "through1", "case2", "steps2",
         "variants2", "checks2", "through2")


def main(argv: list[str] | None = None) -> int:
    """Command line entry point (see the module docstring)."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="short runs (smoke test)")
    ap.add_argument("--out", type=Path, default=None,
                    help="figure directory (default docs/figures/paper; quick: "
                         "/tmp/paper_study_quick)")
    ap.add_argument("--only", nargs="+", choices=PARTS, default=list(PARTS),
                    help="parts to run")
    args = ap.parse_args(argv)
    out = args.out or (Path("/tmp/paper_study_quick") if args.quick else
                       Path(__file__).resolve().parents[1] / "docs" / "figures" / "paper")
    study = Study(out, args.quick)
    import subprocess

    rev = subprocess.run(["git", "log", "-1", "--format=%h %cI", "--", "rotor_sim_ros/core"],
                         capture_output=True, text=True, cwd=Path(__file__).resolve().parents[1])
    study.emit(f"# paper_study ({'quick' if args.quick else 'full'}), core at "
               f"{rev.stdout.strip() or 'unknown'}\n")
    wall0 = time.perf_counter()
    for part in args.only:
        t0 = time.perf_counter()
        if part == "case1":
            part_case1(study)
        elif part in ("steps1", "steps2"):
            part_steps(study, "case1" if part == "steps1" else "case2")
        elif part in ("variants1", "variants2"):
            part_variants(study, "case1" if part == "variants1" else "case2")
        elif part in ("checks1", "checks2"):
            part_checks(study, "case1" if part == "checks1" else "case2")
        elif part == "through1":
            part_through1(study)
        elif part == "case2":
            part_case2(study)
        elif part == "through2":
            part_through2(study)
        study.emit(f"[{part}: {time.perf_counter() - t0:.0f} s wall]\n")
    for p in study.figures:
        study.emit(f"wrote {p} ({p.stat().st_size / 1024:.0f} kB)")
    study.emit(f"total wall {time.perf_counter() - wall0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
