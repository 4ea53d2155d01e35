"""Chunked simulation of one machine: the driver of the integrators.

:class:`Simulation` owns the assembled system, the integrator, the speed and unbalance
controls and the scheduled events of a scenario.  :meth:`Simulation.advance` integrates a
number of steps and returns a :class:`Chunk` of every recorded output at the integrator rate;
chunks are contiguous (consecutive ``first_index``) and a run split into chunks gives
bit-for-bit the data of the same run done at once.  Events are applied at the first step
boundary at or after their time.

Output groups (channel names, SI units; ``docs/topics.md`` lists the topics built on them):

``probes``     displacement of each probe (m), ``x cos θ + y sin θ`` relative to its mount
``journal``    ``<support>_x``, ``<support>_y``: journal centre relative to the bearing housing
``bearing``    ``<support>_fx``, ``<support>_fy``: total film force on the journal (N)
``pads``       per pad ``<support>_pad<k>_`` ``tilt`` (rad), ``pivot`` (m), ``force`` (N, F_p),
               ``moment`` (N·m, M_p), ``h_min`` (m)
``dampers``    per damper ``<support>_housing_x``, ``_housing_y`` (m), ``_sfd_fx``, ``_sfd_fy``
               (N, film force on the housing), ``_sfd_h_min`` (m)
``nodes``      ``node<i>_x``, ``node<i>_y`` (m) of the recorded nodes
``keyphasor``  ``shaft_angle`` (rad, unwrapped; the once-per-turn pulse is at multiples of 2π)
               and ``shaft_speed`` (rad/s)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse

from . import integrators, run_config
from .equilibrium import static_equilibrium
from .failures import (
    CONTACT,
    DIVERGED,
    NON_FINITE,
    UNSTABLE_STEP,
    FailureEvent,
    SimulationFailure,
)
from .model import Model, Unbalance
from .pad_damage import DMG_SHARE
from .speed import SpeedSegment
from .squeeze_film import D_CD, D_CONTACT, D_SOLID, DAMPER_FX, DAMPER_FY, DAMPER_HMIN
from .stability import StabilityTable
from .system import Channel, RotorSystem
from .tilting_pad import P_CONTACT, P_CP, P_SOLID, PAD_FP, PAD_FX, PAD_FY, PAD_HMIN, PAD_MP

GROUPS = ("probes", "journal", "bearing", "pads", "dampers", "nodes", "keyphasor")
FILM_JUMP = 0.5
"""A film that closes after thinning by more than this fraction of its clearance within one
step, or that overshoots to below minus one clearance, was not resolved by the step: the
failure is an unstable step (too large for the model), not a physical contact."""


@dataclass
class Chunk:
    """Recorded outputs of consecutive integrator steps.

    Recorded outputs of consecutive integrator steps ``first_index … first_index + n − 1``
    (times ``index · dt``): ``data[group]`` is ``(channels, n)``; ``events`` lists
    ``(time, name)`` of the events applied during the chunk; ``faults`` is
    ``(n_faults, N_FAULT_RESULTS, n)``, every fault's severity, gap and force
    (:mod:`.fault_kernels`) at the integrator's samples (a resampled chunk has none).
    """

    first_index: int
    dt: float
    data: dict[str, np.ndarray]
    events: list[tuple[float, str]] = field(default_factory=list)
    faults: np.ndarray | None = None

    @property
    def n(self) -> int:
        """Number of samples."""
        return next(iter(self.data.values())).shape[1] if self.data else 0

    @property
    def t0(self) -> float:
        """Time of the first sample, s."""
        return self.first_index * self.dt

    @property
    def times(self) -> np.ndarray:
        """Time of every sample, s."""
        return (self.first_index + np.arange(self.n)) * self.dt

    @staticmethod
    def concatenate(chunks: list[Chunk]) -> Chunk:
        """Join contiguous chunks into one."""
        if not chunks:
            raise ValueError("no chunks to concatenate")
        for a, b in zip(chunks, chunks[1:], strict=False):
            if b.first_index != a.first_index + a.n:
                raise ValueError(f"chunks not contiguous at index {b.first_index}")
        data = {g: np.concatenate([c.data[g] for c in chunks], axis=1) for g in chunks[0].data}
        faults = None if any(c.faults is None for c in chunks) else \
            np.concatenate([c.faults for c in chunks], axis=2)
        return Chunk(chunks[0].first_index, chunks[0].dt, data,
                     [e for c in chunks for e in c.events], faults)


METHODS = {"rk4": (integrators.RK4, "full"), "rosw": (integrators.ROSW, "craig_bampton")}
"""Integration methods: name → (integrator class, default structural basis)."""


class Simulation:
    """A machine model being integrated, chunk by chunk.

    Parameters
    ----------
    model : Model
        The machine.
    scenario : Scenario, optional
        Initial unbalance (replacing the model's) and scheduled events.
    method : str
        Key of :data:`METHODS` (``"rk4"``: the paper's method).
    dt : float, optional
        Integrator step (default: the model's for RK4, the method's own otherwise).
    basis : str, optional
        Structural basis (``"full"`` or ``"craig_bampton"``); default per method.
    seed : int
        Seed of the probe noise (``model.probe_noise`` m RMS).
    tolerance : float, optional
        The fast method's error tolerance per step, a fraction of each film's clearance
        (:class:`~.integrators.ROSW`; default 1e-3).  Only ``"rosw"`` has one: ``"rk4"`` takes
        ``None``.

    """

    def __init__(self, model: Model, scenario=None, method: str = "rk4", dt: float | None = None,
                 basis: str | None = None, seed: int = 0,
                 max_frequency: float = 2.0 * np.pi * 2000, tolerance: float | None = None):
        if method not in METHODS:
            raise ValueError(f"method {method!r}: allowed {sorted(METHODS)}")
        self.model = model
        self.scenario = scenario
        self.method = method
        self.seed = int(seed)
        cls, default_basis = METHODS[method]
        self._integrator_cls = cls
        self.dt = float(dt if dt is not None else getattr(cls, "default_dt", None) or model.dt)
        if not 0.0 < self.dt <= 1e-3:
            raise ValueError(f"dt = {self.dt}: must be in (0, 1e-3] s")
        default_tol = getattr(cls, "default_tolerance", None)
        if tolerance is not None and default_tol is None:
            raise ValueError(f"tolerance = {tolerance:g}: method {method!r} has no error "
                             f"tolerance (only {', '.join(run_config.TOLERANCE_METHODS)})")
        self.tolerance = None if default_tol is None else float(
            tolerance if tolerance is not None else default_tol)
        events = tuple(scenario.events) if scenario is not None else ()
        self.initial_unbalance = scenario.initial_unbalance(model) if scenario is not None \
            else tuple(model.unbalance)
        nodes = [u.node for u in self.initial_unbalance]
        for ev in events:
            nodes += [u.node for u in (ev.set_unbalance or ())]
        self.faults = tuple(scenario.faults) if scenario is not None else ()
        self.system = RotorSystem(model, basis=basis or default_basis, max_frequency=max_frequency,
                                  unbalance_nodes=tuple(dict.fromkeys(nodes)),
                                  record_nodes=model.record_nodes, faults=self.faults)
        self.initial_speed = float(scenario.start_speed if scenario is not None and
                                   scenario.start_speed is not None else model.speed)
        self.equilibrium = static_equilibrium(self.system, speed=self.initial_speed)
        # the linear stability for the ground truth, where oil whirl and whip can happen
        self.stability = StabilityTable(self.system) if model.journal_supports else None
        self._events_all = tuple(sorted(events, key=lambda e: e.time))
        self.channels = self._channels()
        self._obs = self._observation()
        self.reset()

    # -- set-up ----------------------------------------------------------------------------
    def _channels(self) -> dict[str, tuple[Channel, ...]]:
        m = self.model
        ch: dict[str, list[Channel]] = {g: [] for g in GROUPS}
        for p in m.probes:
            ch["probes"].append(Channel(p.name, "m", "probes"))
        for s in m.film_supports:
            ch["journal"] += [Channel(f"{s.name}_x", "m", "journal"),
                              Channel(f"{s.name}_y", "m", "journal")]
            ch["bearing"] += [Channel(f"{s.name}_fx", "N", "bearing"),
                              Channel(f"{s.name}_fy", "N", "bearing")]
        for s in m.tilting_pad_supports:
            for k in range(len(s.tilting_pad.pads)):
                base = f"{s.name}_pad{k + 1}_"
                ch["pads"] += [Channel(base + "tilt", "rad", "pads"),
                               Channel(base + "pivot", "m", "pads"),
                               Channel(base + "force", "N", "pads"),
                               Channel(base + "moment", "N*m", "pads"),
                               Channel(base + "h_min", "m", "pads")]
        for s in m.damper_supports:
            ch["dampers"] += [Channel(f"{s.name}_housing_x", "m", "dampers"),
                              Channel(f"{s.name}_housing_y", "m", "dampers"),
                              Channel(f"{s.name}_sfd_fx", "N", "dampers"),
                              Channel(f"{s.name}_sfd_fy", "N", "dampers"),
                              Channel(f"{s.name}_sfd_h_min", "m", "dampers")]
        for n in self.system.record_nodes:
            ch["nodes"] += [Channel(f"node{n}_x", "m", "nodes"),
                            Channel(f"node{n}_y", "m", "nodes")]
        ch["keyphasor"] = [Channel("shaft_angle", "rad", "keyphasor"),
                           Channel("shaft_speed", "rad/s", "keyphasor")]
        return {g: tuple(v) for g, v in ch.items()}

    def _observation(self):
        """CSR matrix of the linear outputs (probes, journal, pad tilt/pivot, housing, nodes)."""
        sys_, m = self.system, self.model
        nq, ny = sys_.n_q, sys_.n_y
        rows = []
        dmp_names = [s.name for s in m.damper_supports]
        pedestal = {m.supports[s].name: dofs for s, dofs, _ in sys_.pedestals()}

        def housing_row(support_name: str, comp: int) -> np.ndarray:
            r = np.zeros(ny)
            if support_name in dmp_names:
                r[sys_.housing_index(dmp_names.index(support_name)) + comp] = 1.0
            elif support_name in pedestal:    # a loose pedestal (:mod:`.looseness`)
                r[:nq] = sys_.basis.T[pedestal[support_name][comp]]
            return r

        def node_row(node: int, comp: int) -> np.ndarray:
            r = np.zeros(ny)
            r[:nq] = sys_.basis.T[4 * node + comp]
            return r

        for p in m.probes:
            r = math.cos(p.angle) * node_row(p.node, 0) + math.sin(p.angle) * node_row(p.node, 1)
            if p.mount == "housing":
                r -= math.cos(p.angle) * housing_row(p.support, 0) + \
                    math.sin(p.angle) * housing_row(p.support, 1)
            rows.append(r)
        self._n_probe = len(m.probes)
        for s in m.film_supports:
            for c in (0, 1):
                rows.append(node_row(s.node, c) - housing_row(s.name, c))
        for k in range(sys_.n_pads):
            for c in (0, 1):
                r = np.zeros(ny)
                r[sys_.pad_index(k) + c] = 1.0
                rows.append(r)
        for d in range(sys_.n_dampers):
            for c in (0, 1):
                r = np.zeros(ny)
                r[sys_.housing_index(d) + c] = 1.0
                rows.append(r)
        for n in sys_.record_nodes:
            rows += [node_row(n, 0), node_row(n, 1)]
        O = scipy.sparse.csr_matrix(np.array(rows).reshape(-1, ny))
        O.eliminate_zeros()
        return (O.indptr.astype(np.int64), O.indices.astype(np.int64), O.data.astype(float))

    # -- control -----------------------------------------------------------------------------
    def reset(self) -> None:
        """Go back to the initial state.

        Back to the initial state: static equilibrium at ``t = 0``, initial speed and
        unbalance, all scenario events pending.
        """
        w0 = self.initial_speed
        self._speed = [SpeedSegment(0.0, 0.0, w0, 0.0, 0.0, w0)]
        self._ctrl = self._speed[-1].array()
        self._unb = self.system.unbalance_table(self.initial_unbalance)
        self.unbalance = tuple(self.initial_unbalance)
        self.pending_events = list(self._events_all)
        self.integrator = self._integrator_cls(
            self.system.arrays, self.system.workspace(), 0.0, 0, self.equilibrium.state, self.dt,
            self._ctrl, self._unb, self._obs,
            **({} if self.tolerance is None else {"tolerance": self.tolerance}))
        self.failure: FailureEvent | None = None
        self._rng = np.random.Generator(np.random.PCG64(self.seed))
        self._last_films = np.full(self.system.n_films + self.system.n_dampers, np.nan)

    @property
    def step_index(self) -> int:
        """Global index of the next step (= number of steps taken)."""
        return self.integrator.step_index

    @property
    def t(self) -> float:
        """Current sim time, s."""
        return self.integrator.t

    @property
    def state(self) -> np.ndarray:
        """Current state vector (a copy)."""
        return self.integrator.y.copy()

    @property
    def speed(self) -> float:
        """Current speed Ω, rad/s."""
        return float(self._speed[-1].state(self.t)[1])

    def set_unbalance(self, unbalance) -> None:
        """Replace the unbalance from the current step on.

        Replace the unbalance from the current step on (nodes must be known to the
        system: the model's and the scenario's).
        """
        self._unb[:] = self.system.unbalance_table(tuple(unbalance))
        self.unbalance = tuple(unbalance)

    def set_speed(self, target: float, rate: float) -> None:
        """Ramp the speed from now to ``target`` (rad/s) at ``rate`` (rad/s², > 0)."""
        if not target > 0 or not rate > 0:
            raise ValueError(f"speed {target} rad/s and rate {rate} rad/s² must be > 0")
        t = self.t
        phi, om, _ = self._speed[-1].state(t)
        phi, om = float(phi), float(om)
        dur = abs(target - om) / rate
        seg = SpeedSegment(t, phi, om, math.copysign(rate, target - om), t + dur, target)
        self._speed.append(seg)
        self._ctrl[:] = seg.array()

    def coast_down(self, target: float, windage: float) -> None:
        """Coast down from now to ``target`` (rad/s) with ``Ω̇ = −windage·Ω²`` (a trip).

        A rotor already at or below ``target`` (a live speed change before the trip) keeps
        its speed.
        """
        t = self.t
        phi, om, _ = self._speed[-1].state(t)
        phi, om = float(phi), float(om)
        seg = (SpeedSegment.coast_down(t, phi, om, windage, target) if target < om
               else SpeedSegment(t, phi, om, 0.0, t, om))
        self._speed.append(seg)
        self._ctrl[:] = seg.array()

    def apply_event(self, event) -> None:
        """Apply a scenario event now."""
        if event.set_unbalance is not None:
            self.set_unbalance(event.set_unbalance)
        if event.set_speed is not None:
            self.set_speed(*event.set_speed)
        if event.coast_down is not None:
            self.coast_down(*event.coast_down)

    def trigger_next_event(self):
        """Apply the next pending scenario event immediately; returns it (or ``None``)."""
        if not self.pending_events:
            return None
        ev = self.pending_events.pop(0)
        self.apply_event(ev)
        return ev

    def speed_state(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rotor angle φ (rad, unwrapped) and speed Ω (rad/s) at past or current ``times``."""
        times = np.asarray(times, dtype=float)
        phi = np.zeros_like(times)
        om = np.zeros_like(times)
        starts = np.array([s.t0 for s in self._speed])
        which = np.searchsorted(starts, times, side="right") - 1
        for i, seg in enumerate(self._speed):
            sel = which == i
            if np.any(sel):
                p, o, _ = seg.state(times[sel])
                phi[sel], om[sel] = p, o
        return phi, om

    def time_of_angle(self, angles: np.ndarray) -> np.ndarray:
        """Invert the rotor angle history: the times of given angles.

        Times (s) at which the rotor angle reaches ``angles`` (rad, increasing, within the
        speed history so far or its continuation at the current speed).
        """
        angles = np.asarray(angles, dtype=float)
        out = np.zeros_like(angles)
        starts = np.array([s.phi0 for s in self._speed])
        which = np.searchsorted(starts, angles, side="right") - 1
        for i, seg in enumerate(self._speed):
            sel = which == i
            if not np.any(sel):
                continue
            tau = seg.time_of_angle(angles[sel] - seg.phi0)
            out[sel] = seg.t0 + tau
        return out

    # -- integration -----------------------------------------------------------------------
    def advance(self, n_steps: int) -> Chunk:
        """Integrate ``n_steps`` steps and return their records.

        Raises :class:`~.failures.SimulationFailure` (with the valid part of the chunk) when a
        film closes or the state becomes non-finite; the simulation then stays stopped until
        :meth:`reset`.
        """
        if self.failure is not None:
            raise SimulationFailure(self.failure, None)
        if n_steps < 0:
            raise ValueError(f"n_steps = {n_steps}: must be >= 0")
        first = self.step_index
        end = first + n_steps
        parts, events = [], []
        while self.step_index < end:
            stop = end
            while self.pending_events:
                ev = self.pending_events[0]
                ev_step = max(int(math.ceil(ev.time / self.dt - 1e-9)), 0)
                if ev_step <= self.step_index:
                    self.pending_events.pop(0)
                    self.apply_event(ev)
                    events.append((self.t, ev.name))
                    continue
                stop = min(stop, ev_step)
                break
            part = self.integrator.advance(stop - self.step_index)
            parts.append(part)
            if part.lin.shape[0]:
                self._last_films = self._relative_films(part.pads[-1], part.dampers[-1])
            if self.integrator.status != "running":
                self.failure = self._failure_event()
                chunk = self._assemble(first, parts, events)
                raise SimulationFailure(self.failure, chunk)
        return self._assemble(first, parts, events)

    def _assemble(self, first: int, parts, events) -> Chunk:
        lin = np.concatenate([p.lin for p in parts], axis=0) if parts else \
            np.zeros((0, len(self._obs[0]) - 1))
        pad = np.concatenate([p.pads for p in parts], axis=0) if parts else \
            np.zeros((0,) + self.integrator.W.pad_res.shape)
        dmp = np.concatenate([p.dampers for p in parts], axis=0) if parts else \
            np.zeros((0,) + self.integrator.W.dmp_res.shape)
        n = lin.shape[0]
        sys_ = self.system
        data: dict[str, np.ndarray] = {}
        i = 0
        npr = self._n_probe
        probes = lin[:, i:i + npr].T.copy()
        if self.model.probe_noise > 0 and n:
            probes += self.model.probe_noise * self._rng.standard_normal((n, npr)).T
        data["probes"] = probes
        i += npr
        ntpb = len(self.model.film_supports)
        data["journal"] = lin[:, i:i + 2 * ntpb].T.copy()
        i += 2 * ntpb
        tiltpiv = lin[:, i:i + 2 * sys_.n_pads]
        i += 2 * sys_.n_pads
        housing = lin[:, i:i + 2 * sys_.n_dampers]
        i += 2 * sys_.n_dampers
        data["nodes"] = lin[:, i:].T.copy()
        brg = np.zeros((2 * ntpb, n))
        pads = np.zeros((5 * sys_.n_pads, n))
        for k in range(sys_.n_films):
            b = sys_.arrays.pad_bearing[k]
            brg[2 * b] += pad[:, k, PAD_FX]
            brg[2 * b + 1] += pad[:, k, PAD_FY]
        for k in range(sys_.n_pads):
            pads[5 * k] = tiltpiv[:, 2 * k]
            pads[5 * k + 1] = tiltpiv[:, 2 * k + 1]
            pads[5 * k + 2] = pad[:, k, PAD_FP]
            pads[5 * k + 3] = pad[:, k, PAD_MP]
            pads[5 * k + 4] = pad[:, k, PAD_HMIN]
        data["bearing"] = brg
        data["pads"] = pads
        dm = np.zeros((5 * sys_.n_dampers, n))
        for d in range(sys_.n_dampers):
            dm[5 * d] = housing[:, 2 * d]
            dm[5 * d + 1] = housing[:, 2 * d + 1]
            dm[5 * d + 2] = dmp[:, d, DAMPER_FX]
            dm[5 * d + 3] = dmp[:, d, DAMPER_FY]
            dm[5 * d + 4] = dmp[:, d, DAMPER_HMIN]
        data["dampers"] = dm
        phi, om = self.speed_state((first + np.arange(n)) * self.dt)
        data["keyphasor"] = np.vstack([phi, om])
        flt = np.concatenate([p.faults for p in parts], axis=0) if parts else \
            np.zeros((0,) + self.integrator.W.flt_res.shape)
        return Chunk(first, self.dt, data, events, np.ascontiguousarray(flt.transpose(1, 2, 0)))

    def _relative_films(self, pad_res: np.ndarray, dmp_res: np.ndarray) -> np.ndarray:
        """Minimum film of every pad and lobe, then every damper, over its clearance."""
        S = self.system.arrays
        return np.concatenate([pad_res[:, PAD_HMIN] / S.pad_params[:, P_CP],
                               dmp_res[:, DAMPER_HMIN] / S.dmp_params[:, D_CD]])

    def _failure_event(self) -> FailureEvent:
        """Describe the integrator's failure: what, when, the thinnest film and where.

        A film closing is a contact when the step resolved it; one that thinned by more than
        :data:`FILM_JUMP` of its clearance in one step, or overshot below minus a clearance,
        is reported as an unstable step.
        """
        f = self.integrator.failure
        kind = {integrators.CONTACT: CONTACT, integrators.NON_FINITE: NON_FINITE,
                integrators.DIVERGED: DIVERGED}[f.code]
        W, S = self.integrator.W, self.system.arrays
        films = self._relative_films(W.pad_res, W.dmp_res)
        names_tpb = [s.name for s in self.model.film_supports]
        names_dmp = [s.name for s in self.model.damper_supports]
        solid = np.concatenate([S.pad_params[:, P_SOLID], S.dmp_params[:, D_SOLID]]) > 0.0
        margins = np.where(solid, films + 1.0, films - np.concatenate(
            [S.pad_params[:, P_CONTACT] / S.pad_params[:, P_CP],
             S.dmp_params[:, D_CONTACT] / S.dmp_params[:, D_CD]]))
        margins[:self.system.n_films][W.pad_dmg[:, DMG_SHARE] == 0.0] = np.inf  # missing pads
        i = int(np.argmin(margins)) if films.size else -1
        where: tuple[str | None, str | None, int | None] = (None, None, None)
        clearance = math.nan
        if 0 <= i < self.system.n_films:
            b = int(S.pad_bearing[i])
            first_pad = int(np.flatnonzero(S.pad_bearing == b)[0])
            where = (names_tpb[b], "pad" if i < self.system.n_pads else "lobe",
                     i - first_pad + 1)
            clearance = S.pad_params[i, P_CP]
        elif i >= 0:
            d = i - self.system.n_films
            where = (names_dmp[d], "damper", None)
            clearance = S.dmp_params[d, D_CD]
        min_film = float(films[i] * clearance) if i >= 0 else math.nan
        before = float(self._last_films[i] * clearance) if i >= 0 else None
        if kind == CONTACT and (films[i] < -1.0 or self._last_films[i] - films[i] > FILM_JUMP
                                or solid[i]):
            kind = UNSTABLE_STEP
        if kind in (NON_FINITE, DIVERGED):
            return FailureEvent(kind, f.t, None, None, None, min_film, before, self.dt)
        return FailureEvent(kind, f.t, *where, min_film, before, self.dt)


def unbalance_scaled(unbalance, factor: float) -> tuple[Unbalance, ...]:
    """Return the unbalance list with every magnitude multiplied by ``factor``."""
    return tuple(Unbalance(u.node, u.magnitude * factor, u.phase) for u in unbalance)
