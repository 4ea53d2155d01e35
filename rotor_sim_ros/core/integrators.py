"""Fixed-step time integrators of the system ODE ``ẏ = f(t, y)`` (:func:`.dynamics.rhs`).

The interface follows ``scipy.integrate.OdeSolver``: an integrator exposes ``t``, ``y``,
``status`` (``"running"`` or ``"failed"``), ``message``, ``nfev`` and ``step()``; on top of
that :meth:`Integrator.advance` runs many steps in one compiled loop and records, at the start
of every step ``n`` (time ``t_n = t_origin + n·dt``, computed from the step count so chunks
never accumulate round-off), the linear outputs ``O y_n`` and the film results of the first
stage (the forces at ``y_n``).  Running ``N`` steps in chunks gives bit-for-bit the states and
records of one run of ``N`` steps.

Each step checks the films: a film thickness at or below its contact threshold in any stage
(the contact margin of :func:`.dynamics.rhs` at or below 0),
a non-finite state or a state component beyond ``DIVERGENCE_LIMIT`` stops the integrator
(``status = "failed"``) without taking the step.  State components below ``FLUSH_BELOW`` are
set to zero (they would otherwise become slow subnormal numbers).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from ._jit import njit
from .dynamics import Workspace, rhs
from .jacobian import (
    assemble_jacobian,
    jacobian_times,
    make_jacobian_work,
    solve_stage,
    stage_matrix,
)
from .squeeze_film import D_CD
from .tilting_pad import P_ARM, P_CP

OK, CONTACT, NON_FINITE, DIVERGED = 0, 1, 2, 3
JAC_KEEP, JAC_ASSEMBLE, JAC_RESIZE = 0, 1, 2
"""What a Rosenbrock-W step does with the Jacobian first: keep it and its stage matrix,
assemble it afresh at the step's state, or keep it and form its stage matrix for the step's
size (:func:`.jacobian.stage_matrix`)."""
SPLIT_SAFETY = 0.8
"""A rejected step's first sub-step is the longest of ``dt / 2, dt / 4, …`` whose error,
scaled from the rejected step's as ``h³`` (the embedded estimate's order), is below this."""
DIVERGENCE_LIMIT = 1.0e3
FLUSH_BELOW = 1.0e-100
"""State components smaller than this (SI) are set to zero after each step: decaying motions
(an unloaded pad's tilt, say) would otherwise reach subnormal numbers, whose arithmetic is two
orders of magnitude slower; physically they are zero."""


@dataclass(frozen=True)
class StepFailure:
    """Why and where an integrator stopped.

    Why and where an integrator stopped: ``code`` (``CONTACT``, ``NON_FINITE``,
    ``DIVERGED``), the time ``t`` of the offending state or stage and the smallest relative
    film thickness met in that evaluation.
    """

    code: int
    t: float
    h_min_relative: float


@njit
def _check(y):
    """Classify a new state (``OK``, ``NON_FINITE``, ``DIVERGED``).

    Components below :data:`FLUSH_BELOW` are flushed to zero.
    """
    for i in range(y.shape[0]):
        v = y[i]
        if not np.isfinite(v):
            return NON_FINITE
        a = abs(v)
        if a > DIVERGENCE_LIMIT:
            return DIVERGED
        if a < FLUSH_BELOW:
            y[i] = 0.0
    return OK


@njit
def _record(n, y, W, o_ptr, o_idx, o_val, rec_lin, rec_pad, rec_dmp, rec_flt):
    for r in range(rec_lin.shape[1]):
        acc = 0.0
        for j in range(o_ptr[r], o_ptr[r + 1]):
            acc += o_val[j] * y[o_idx[j]]
        rec_lin[n, r] = acc
    for k in range(rec_pad.shape[1]):
        for c in range(rec_pad.shape[2]):
            rec_pad[n, k, c] = W.pad_res[k, c]
    for d in range(rec_dmp.shape[1]):
        for c in range(rec_dmp.shape[2]):
            rec_dmp[n, d, c] = W.dmp_res[d, c]
    for f in range(rec_flt.shape[1]):
        for c in range(rec_flt.shape[2]):
            rec_flt[n, f, c] = W.flt_res[f, c]


@njit
def _rk4_stages(t, h, y, S, W, ctrl, unb, stage):
    """Stages 2–4 of a classical RK4 step of ``h`` from ``(t, y)``, given ``k1`` in ``stage[0]``.

    Writes ``y + h/6 (k1 + 2 k2 + 2 k3 + k4)`` into ``stage[4]`` (``k2 … k4`` in
    ``stage[1:4]``).  Returns ``(ok, t_stage, h_min)``; ``ok`` is false if a stage closed a
    film (at ``t_stage``, smallest relative film ``h_min``).
    """
    k1, k2, k3, k4, yt = stage[0], stage[1], stage[2], stage[3], stage[4]
    n_y = y.shape[0]
    for i in range(n_y):
        yt[i] = y[i] + 0.5 * h * k1[i]
    hm = rhs(t + 0.5 * h, yt, k2, S, W, ctrl, unb)
    if hm <= 0.0:
        return False, t + 0.5 * h, hm
    for i in range(n_y):
        yt[i] = y[i] + 0.5 * h * k2[i]
    hm = rhs(t + 0.5 * h, yt, k3, S, W, ctrl, unb)
    if hm <= 0.0:
        return False, t + 0.5 * h, hm
    for i in range(n_y):
        yt[i] = y[i] + h * k3[i]
    hm = rhs(t + h, yt, k4, S, W, ctrl, unb)
    if hm <= 0.0:
        return False, t + h, hm
    for i in range(n_y):
        yt[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return True, t + h, 1.0


@njit
def rk4_advance(n_steps, i0, t_origin, dt, y, S, W, ctrl, unb, o_ptr, o_idx, o_val,
                rec_lin, rec_pad, rec_dmp, rec_flt, stage):
    """Classical 4th-order Runge–Kutta, ``n_steps`` steps from step index ``i0``.

    Returns ``(steps_done, code, t_fail, h_min_relative)``; ``y`` is advanced in place.
    ``stage`` is a ``(5, n_y)`` scratch array.
    """
    yt = stage[4]
    n_y = y.shape[0]
    for n in range(n_steps):
        t = t_origin + (i0 + n) * dt
        h = rhs(t, y, stage[0], S, W, ctrl, unb)
        if h <= 0.0:
            return n, CONTACT, t, h
        _record(n, y, W, o_ptr, o_idx, o_val, rec_lin, rec_pad, rec_dmp, rec_flt)
        ok, t_stage, h = _rk4_stages(t, dt, y, S, W, ctrl, unb, stage)
        if not ok:
            return n, CONTACT, t_stage, h
        code = _check(yt)
        if code != OK:
            return n, code, t + dt, 1.0
        for i in range(n_y):
            y[i] = yt[i]
    return n_steps, OK, t_origin + (i0 + n_steps) * dt, 1.0


@dataclass
class Records:
    """Per-step records of an :meth:`Integrator.advance` call.

    Per-step records of an :meth:`Integrator.advance` call: ``lin[n]`` = ``O y_n``,
    ``pads[n, k]`` and ``dampers[n, d]`` the film result tables at ``y_n``, ``faults[n, f]``
    the fault results (:mod:`.fault_kernels`).
    """

    lin: np.ndarray
    pads: np.ndarray
    dampers: np.ndarray
    faults: np.ndarray


class Integrator(ABC):
    """Base class of the fixed-step integrators (OdeSolver-shaped).

    Parameters
    ----------
    system_arrays, workspace
        The system's :class:`~.dynamics.SystemArrays` and a :class:`~.dynamics.Workspace`.
    t_origin, step_index, y0, dt
        The state ``y0`` is at ``t_origin + step_index · dt``.
    ctrl, unbalance
        Speed segment and unbalance table (arrays, may be changed between calls).
    observation
        CSR triple ``(indptr, indices, data)`` of the recorded linear outputs ``O``.

    """

    name = "base"
    order = 0
    n_stages = 0

    def __init__(self, system_arrays, workspace: Workspace, t_origin: float, step_index: int,
                 y0: np.ndarray, dt: float, ctrl: np.ndarray, unbalance: np.ndarray,
                 observation: tuple[np.ndarray, np.ndarray, np.ndarray]):
        if not dt > 0:
            raise ValueError(f"dt = {dt}: must be > 0 s")
        self.S = system_arrays
        self.W = workspace
        self.t_origin = float(t_origin)
        self.step_index = int(step_index)
        self.y = np.array(y0, dtype=float)
        self.dt = float(dt)
        self.ctrl = ctrl
        self.unbalance = unbalance
        self.obs = observation
        self.status = "running"
        self.message = ""
        self.failure: StepFailure | None = None
        self.nfev = 0
        self._stage = np.zeros((5, self.y.size))

    @property
    def t(self) -> float:
        """Current time, s."""
        return self.t_origin + self.step_index * self.dt

    @abstractmethod
    def _run(self, n_steps, rec_lin, rec_pad, rec_dmp, rec_flt):
        """Run the compiled loop; returns ``(steps_done, code, t_fail, h_min_relative)``."""

    def advance(self, n_steps: int) -> Records:
        """Take up to ``n_steps`` steps.

        Take up to ``n_steps`` steps; returns the records of the steps taken (fewer if the
        integrator failed, see :attr:`failure`).
        """
        if self.status != "running":
            raise RuntimeError(f"integrator is {self.status}: {self.message}")
        n_lin = len(self.obs[0]) - 1
        rec_lin = np.zeros((n_steps, n_lin))
        rec_pad = np.zeros((n_steps,) + self.W.pad_res.shape)
        rec_dmp = np.zeros((n_steps,) + self.W.dmp_res.shape)
        rec_flt = np.zeros((n_steps,) + self.W.flt_res.shape)
        done, code, t_fail, h = self._run(n_steps, rec_lin, rec_pad, rec_dmp, rec_flt)
        self.step_index += done
        self.nfev += done * self.n_stages
        if code != OK:
            self.status = "failed"
            self.failure = StepFailure(int(code), float(t_fail), float(h))
            self.message = {CONTACT: "film closed", NON_FINITE: "non-finite state",
                            DIVERGED: "state diverged"}[int(code)]
        return Records(rec_lin[:done], rec_pad[:done], rec_dmp[:done], rec_flt[:done])

    def step(self) -> None:
        """Take one step (``scipy.integrate.OdeSolver.step`` semantics)."""
        self.advance(1)


class RK4(Integrator):
    """The paper's method: classical 4th-order Runge–Kutta with a fixed step."""

    name = "rk4"
    order = 4
    n_stages = 4

    def _run(self, n_steps, rec_lin, rec_pad, rec_dmp, rec_flt):
        return rk4_advance(n_steps, self.step_index, self.t_origin, self.dt, self.y, self.S,
                           self.W, self.ctrl, self.unbalance, *self.obs,
                           rec_lin, rec_pad, rec_dmp, rec_flt, self._stage)


# ROS34PW2 (Rang & Angermann, BIT 45 (2005) 761-787): 4 stages, order 3 for any W, L-stable,
# stiffly accurate.  Hairer–Wanner form: (I − h γ J) k_i = h f(t + α_i h, y + Σ α_ij k_j)
# + h J Σ γ_ij k_j,  y₁ = y + Σ b_i k_i.
ROSW_GAMMA = 0.435866521508459
ROSW_ALPHA = np.array([[0.0, 0.0, 0.0, 0.0],
                       [0.87173304301691801, 0.0, 0.0, 0.0],
                       [0.84457060015369423, -0.11299064236484185, 0.0, 0.0],
                       [0.0, 0.0, 1.0, 0.0]])
ROSW_GAMMA_IJ = np.array([[0.0, 0.0, 0.0, 0.0],
                          [-0.87173304301691801, 0.0, 0.0, 0.0],
                          [-0.90338057013044082, 0.054180672388095326, 0.0, 0.0],
                          [0.24212380706095346, -1.2232505839045147, 0.54526025533510214, 0.0]])
ROSW_B = np.array([0.24212380706095346, -1.2232505839045147, 1.5452602553351020,
                   0.435866521508459])
ROSW_BHAT = np.array([0.37810903145819369, -0.096042292212423178, 0.5, 0.2179332607542295])


@njit
def _embedded_error(ks, b, bhat, j):
    """Component ``j`` of the step's error estimate ``Σ (b_i − b̂_i) k_i`` (order 3 − 2)."""
    return ((b[0] - bhat[0]) * ks[0, j] + (b[1] - bhat[1]) * ks[1, j]
            + (b[2] - bhat[2]) * ks[2, j] + (b[3] - bhat[3]) * ks[3, j])


@njit
def _rosw_step(t, h, y, y_out, S, W, ctrl, unb, J, alpha, gam, b, bhat, g, stage,
               scale, record_n, o_ptr, o_idx, o_val, rec_lin, rec_pad, rec_dmp, rec_flt, jac):
    """One ROS34PW2 step of size ``h`` from ``(t, y)`` into ``y_out``.

    ``jac`` (:data:`JAC_KEEP`, :data:`JAC_ASSEMBLE`, :data:`JAC_RESIZE`) says what is done
    with the Jacobian first; records the outputs at ``y`` (first
    stage) when ``record_n >= 0``.  Returns ``(ok, error_norm, t_stage, h_min)``: ``ok`` is
    false if a stage met a closed film; ``error_norm`` is the largest embedded error estimate of
    the film-relevant DOFs (journals, pads, housings), positions and velocities, each over its
    ``scale`` (:meth:`ROSW._error_scale`; 1 = the tolerance);
    ``h_min`` the thinnest relative film met in the stages.
    """
    n_y = y.shape[0]
    nu = n_y // 2
    hg = h * g
    h_film = 1e300
    ks = stage[:4]
    yt = stage[4]
    f = stage[5]
    corr = stage[6]
    jc = stage[7]
    r = stage[8]
    for i in range(4):
        for j in range(n_y):
            yt[j] = y[j]
            corr[j] = 0.0
        for m in range(i):
            a = alpha[i, m]
            gg = gam[i, m]
            for j in range(n_y):
                yt[j] += a * ks[m, j]
                corr[j] += gg * ks[m, j]
        ti = t + (alpha[i, 0] + alpha[i, 1] + alpha[i, 2] + alpha[i, 3]) * h
        hm = rhs(ti, yt, f, S, W, ctrl, unb)
        if hm <= 0.0:
            return False, 0.0, ti, hm
        h_film = min(h_film, hm)
        if i == 0:
            if record_n >= 0:
                _record(record_n, y, W, o_ptr, o_idx, o_val, rec_lin, rec_pad, rec_dmp, rec_flt)
            if jac == JAC_ASSEMBLE:
                assemble_jacobian(t, y, S, W, J, ctrl, hg)
            elif jac == JAC_RESIZE:
                stage_matrix(J, hg)
            for j in range(n_y):
                r[j] = h * f[j]
        else:
            jacobian_times(J, corr, jc, nu)
            for j in range(n_y):
                r[j] = h * (f[j] + jc[j])
        solve_stage(J, hg, r, ks[i], nu)
    for j in range(n_y):
        y_out[j] = y[j] + b[0] * ks[0, j] + b[1] * ks[1, j] + b[2] * ks[2, j] + b[3] * ks[3, j]
    # embedded error of the film-relevant DOFs (support nodes via T_j, pads, housings), their
    # positions against the scales' first half and their velocities against the second
    err = 0.0
    nq = S.n_q
    n_sup2 = S.Tj.shape[0]
    n_pos = scale.shape[0] // 2
    for rr in range(n_sup2):
        ep = 0.0
        ev = 0.0
        for c in range(nq):
            ep += S.Tj[rr, c] * _embedded_error(ks, b, bhat, c)
            ev += S.Tj[rr, c] * _embedded_error(ks, b, bhat, nu + c)
        err = max(err, abs(ep) / scale[rr], abs(ev) / scale[n_pos + rr])
    for j in range(nq, nu):
        i = n_sup2 + j - nq
        err = max(err, abs(_embedded_error(ks, b, bhat, j)) / scale[i],
                  abs(_embedded_error(ks, b, bhat, nu + j)) / scale[n_pos + i])
    return True, err, t, h_film


RK4_FALLBACK_SUBSTEPS = 512
"""RK4 sub-steps of a grid step the Rosenbrock-W sub-stepping cannot resolve."""


@njit
def _rk4_substeps(t, dt, m, y, y_out, S, W, ctrl, unb, stage):
    """Classical RK4 over ``[t, t + dt]`` in ``m`` sub-steps from ``y`` into ``y_out``.

    Returns ``(ok, t_stage, h_min)``; ``ok`` is false if a stage closed a film.
    """
    yt = stage[4]
    n_y = y.shape[0]
    h = dt / m
    for i in range(n_y):
        y_out[i] = y[i]
    for sub in range(m):
        ts = t + sub * h
        hm = rhs(ts, y_out, stage[0], S, W, ctrl, unb)
        if hm <= 0.0:
            return False, ts, hm
        ok, t_stage, hm = _rk4_stages(ts, h, y_out, S, W, ctrl, unb, stage)
        if not ok:
            return False, t_stage, hm
        for i in range(n_y):
            y_out[i] = yt[i]
    return True, t + dt, 1.0


@njit
def _rosw_substeps(t, dt, err, assembled, y, y_out, S, W, ctrl, unb, J, alpha, gam, b, bhat,
                   g, stage, scale, max_split, o_ptr, o_idx, o_val, rec_lin, rec_pad, rec_dmp,
                   rec_flt, ysub, stats):
    """Redo the rejected grid step ``[t, t + dt]`` from ``y`` in sub-steps into ``y_out``.

    The sub-steps lie on a binary grid of ``dt / max_split``.  The first is the longest of
    ``dt / 2, dt / 4, …`` whose error, scaled from the rejected step's ``err`` (0 when its
    stages closed a film) as ``h³``, stays below :data:`SPLIT_SAFETY`.  A sub-step whose error
    estimate exceeds 1 or whose stages close a film is retried as two halves; an accepted one
    is followed by one twice as long where the binary grid allows (its start a multiple of that
    length), so only the part of the grid step that holds the transient (an impact, a pad
    loading) is refined.  Each sub-step length has its own stage matrix: the Jacobian is
    assembled afresh whenever the length changes, or only resized if it was assembled at the
    same state (a rejected sub-step's, or ``y`` when ``assembled``: the grid step's); the next
    grid step assembles it afresh.  A sub-step still rejected at
    ``dt / max_split`` is taken with ``RK4_FALLBACK_SUBSTEPS / max_split`` explicit RK4 steps.
    Returns ``(ok, t_fail, h_min)``: ``ok`` false only if a film closed (contact at
    ``t_fail``).
    """
    n_y = y.shape[0]
    unit = dt / max_split
    unrecorded = np.int64(-1)
    ycur = ysub[1]
    for j in range(n_y):
        ycur[j] = y[j]
    p = 0
    length = max_split // 2 if max_split > 1 else 1
    while length > 1 and err * (length / max_split) ** 3 > SPLIT_SAFETY:
        length //= 2
    assembled_for = np.int64(0)
    assembled_at = np.int64(0) if assembled else np.int64(-1)
    while p < max_split:
        ts = t + p * unit
        h = length * unit
        jac = JAC_KEEP
        if length != assembled_for:
            # assembled at this very state (the grid step's, or a rejected sub-step's): resize
            jac = JAC_RESIZE if assembled_at == p else JAC_ASSEMBLE
            assembled_for = length
            assembled_at = p
        ok, e, tf, hm = _rosw_step(ts, h, ycur, y_out, S, W, ctrl, unb, J, alpha, gam, b, bhat,
                                   g, stage, scale, unrecorded, o_ptr, o_idx, o_val, rec_lin,
                                   rec_pad, rec_dmp, rec_flt, jac)
        stats[1] += 1
        if not ok and tf == ts:
            return False, tf, hm
        if ok and e <= 1.0:
            for j in range(n_y):
                ycur[j] = y_out[j]
            p += length
            if p % (2 * length) == 0 and 2 * length <= max_split // 2:
                length *= 2
        elif length > 1:
            length //= 2
        else:
            # the linearly implicit sub-steps cannot meet the tolerance or their stages
            # overshoot through a film (a film at the edge of closing, a housing landing on its
            # damper film, a lining taking a pad's load): explicit RK4 at a tiny step instead,
            # which follows such transients
            ok, tf, hm = _rk4_substeps(ts, h, RK4_FALLBACK_SUBSTEPS // max_split, ycur, y_out,
                                       S, W, ctrl, unb, stage)
            stats[1] += RK4_FALLBACK_SUBSTEPS // max_split
            if not ok:
                return False, tf, hm
            stats[2] += 1
            for j in range(n_y):
                ycur[j] = y_out[j]
            p += length
            assembled_for = 0
    for j in range(n_y):
        y_out[j] = ycur[j]
    J.valid[0] = 0
    return True, t + dt, 1.0


@njit
def rosw_advance(n_steps, i0, t_origin, dt, y, S, W, ctrl, unb, o_ptr, o_idx, o_val,
                 rec_lin, rec_pad, rec_dmp, rec_flt, stage, J, jac_interval, alpha, gam, b, bhat, g,
                 scale, max_split, ysub, stats):
    """ROS34PW2 Rosenbrock-W steps on the fixed output grid ``t_n = t_origin + n·dt``.

    The Jacobian is refreshed every ``jac_interval`` grid steps (counted from step 0, so
    chunking does not change the refresh points; a new integrator also refreshes at once).  A
    step whose embedded error estimate exceeds 1 (in units of ``scale``) or whose stages meet a
    closed film is redone from the same state in sub-steps (:func:`_rosw_substeps`: halved
    where rejected, down to ``dt / max_split``, then explicit RK4); only the grid states are
    recorded, so the output stays uniform.  ``stats[0]`` counts split steps, ``stats[1]``
    sub-steps tried, ``stats[2]`` RK4 fallbacks taken (``J.assemblies[0]`` the Jacobian's).
    Same returns and records as :func:`rk4_advance`.
    """
    n_y = y.shape[0]
    for n in range(n_steps):
        t = t_origin + (i0 + n) * dt
        jac = JAC_KEEP
        if (i0 + n) % jac_interval == 0 or J.valid[0] == 0:
            jac = JAC_ASSEMBLE
        ok, err, tf, hm = _rosw_step(t, dt, y, ysub[0], S, W, ctrl, unb, J, alpha,
                                     gam, b, bhat, g, stage, scale, n, o_ptr, o_idx, o_val,
                                     rec_lin, rec_pad, rec_dmp, rec_flt, jac)
        J.valid[0] = 1
        if not ok and tf == t:
            return n, CONTACT, tf, hm
        if not ok or err > 1.0:
            stats[0] += 1
            ok, tf, hm = _rosw_substeps(t, dt, err if ok else 0.0, jac == JAC_ASSEMBLE, y,
                                        ysub[0], S, W, ctrl, unb,
                                        J, alpha, gam, b, bhat, g, stage, scale, max_split,
                                        o_ptr, o_idx, o_val, rec_lin, rec_pad, rec_dmp, rec_flt,
                                        ysub, stats)
            if not ok:
                return n, CONTACT, tf, hm
        code = _check(ysub[0])
        if code != OK:
            return n, code, t + dt, 1.0
        for j in range(n_y):
            y[j] = ysub[0, j]
    return n_steps, OK, t_origin + (i0 + n_steps) * dt, 1.0


class ROSW(Integrator):
    """The fast method: Rosenbrock-W ROS34PW2 with error-controlled sub-stepping.

    Order 3 with any Jacobian approximation and L-stable, so the stiff pad and film modes
    (rates up to ~10⁵–10⁶ s⁻¹) do not limit the step; the film Jacobian is refreshed every
    ``jac_interval`` steps.  Each grid step whose embedded error on the film DOFs exceeds
    ``tolerance`` × clearance in a position or ``tolerance`` × clearance per grid step in a
    velocity (or whose stages close a film) is redone in sub-steps, halved
    where they are rejected down to ``dt / max_split`` (a power of 2), so fast transients (a
    pad loading, a housing landing on its squeeze film, an impact) are resolved where they
    happen while the grid — and the output — stays uniform; a sub-step that cannot be resolved
    falls back to explicit RK4 at a tiny step (never accepted beyond tolerance).  Runs
    on a Craig–Bampton shaft basis by default.
    """

    name = "rosw"
    order = 3
    n_stages = 4
    default_dt = 1.0 / 6400.0
    default_tolerance = 1e-3

    def __init__(self, system_arrays, workspace, *args, jac_interval: int = 2,
                 tolerance: float = default_tolerance, max_split: int = 64, **kwargs):
        super().__init__(system_arrays, workspace, *args, **kwargs)
        if jac_interval < 1:
            raise ValueError(f"jac_interval = {jac_interval}: must be >= 1")
        if not (1 <= max_split <= RK4_FALLBACK_SUBSTEPS and max_split & (max_split - 1) == 0):
            raise ValueError(f"max_split = {max_split}: must be a power of 2 from 1 to "
                             f"{RK4_FALLBACK_SUBSTEPS}")
        self.jac_interval = int(jac_interval)
        self.max_split = int(max_split)
        self.J = make_jacobian_work(system_arrays, workspace)
        self._stage = np.zeros((9, self.y.size))
        self._ysub = np.zeros((2, self.y.size))
        self.stats = np.zeros(3, dtype=np.int64)
        self.tolerance = tolerance

    @property
    def tolerance(self) -> float:
        """Error tolerance per step, a fraction of each film's clearance (settable)."""
        return self._tolerance

    @tolerance.setter
    def tolerance(self, value: float) -> None:
        if not value > 0:
            raise ValueError(f"tolerance = {value}: must be > 0")
        self._tolerance = float(value)
        self._scale = self._error_scale()

    def _error_scale(self) -> np.ndarray:
        """Error scale of the film-relevant DOFs: their positions, then their velocities.

        Positions: tolerance × the film clearance (support ``x, y`` rows, pad ``δ`` in rad via
        ``Cp/R``, pad ``γ``, housing ``x, y``).  Velocities: the same per grid step ``dt``,
        the velocity error that moves the film by the position's scale within one step.  A
        film force that switches (a pad loading or unloading, a pedestal landing on its stop)
        has a kink that the velocity's error estimate shows and the position's barely does
        (the position is one integration further from the force): without the velocities a
        step across such a kink was accepted beyond the tolerance.
        """
        S = self.S
        n_sup = S.Tj.shape[0] // 2
        cp_of = np.full(n_sup, np.inf)
        for b, s_idx in enumerate(S.brg_support):
            cp_of[s_idx] = S.pad_params[np.flatnonzero(S.pad_bearing == b)[0], P_CP]
        finite = cp_of[np.isfinite(cp_of)]
        default = finite.min() if finite.size else 1e-4
        cp_of[~np.isfinite(cp_of)] = default
        scale = [c for c in cp_of for _ in (0, 1)]
        for k in range(S.pad_dyn.shape[0]):
            cp, r = S.pad_params[k, P_CP], S.pad_params[k, P_ARM]
            scale += [cp / r, cp]
        for d in range(S.damper_dyn.shape[0]):
            scale += [S.dmp_params[d, D_CD]] * 2
        scale = self.tolerance * np.array(scale, dtype=float)
        return np.concatenate([scale, scale / self.dt])

    def _run(self, n_steps, rec_lin, rec_pad, rec_dmp, rec_flt):
        return rosw_advance(n_steps, self.step_index, self.t_origin, self.dt, self.y, self.S,
                            self.W, self.ctrl, self.unbalance, *self.obs,
                            rec_lin, rec_pad, rec_dmp, rec_flt, self._stage, self.J,
                            self.jac_interval,
                            ROSW_ALPHA, ROSW_GAMMA_IJ, ROSW_B, ROSW_BHAT, ROSW_GAMMA,
                            self._scale, self.max_split, self._ysub, self.stats)
