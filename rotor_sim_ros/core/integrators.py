"""Fixed-step time integrators of the system ODE ``ẏ = f(t, y)`` (:func:`.dynamics.rhs`).

The interface follows ``scipy.integrate.OdeSolver``: an integrator exposes ``t``, ``y``,
``status`` (``"running"`` or ``"failed"``), ``message``, ``nfev`` and ``step()``; on top of
that :meth:`Integrator.advance` runs many steps in one compiled loop and records, at the start
of every step ``n`` (time ``t_n = t_origin + n·dt``, computed from the step count so chunks
never accumulate round-off), the linear outputs ``O y_n`` and the film results of the first
stage (the forces at ``y_n``).  Running ``N`` steps in chunks gives bit-for-bit the states and
records of one run of ``N`` steps.

Each step checks the films: a film thickness at or below the contact threshold in any stage,
a non-finite state or a state component beyond ``DIVERGENCE_LIMIT`` stops the integrator
(``status = "failed"``) without taking the step.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from ._jit import njit
from .dynamics import Workspace, rhs

OK, CONTACT, NON_FINITE, DIVERGED = 0, 1, 2, 3
DIVERGENCE_LIMIT = 1.0e3


@dataclass(frozen=True)
class StepFailure:
    """Why and where an integrator stopped: ``code`` (``CONTACT``, ``NON_FINITE``,
    ``DIVERGED``), the time ``t`` of the offending state or stage and the smallest relative
    film thickness met in that evaluation."""

    code: int
    t: float
    h_min_relative: float


@njit
def _check(y):
    for v in y:
        if not np.isfinite(v):
            return NON_FINITE
        if abs(v) > DIVERGENCE_LIMIT:
            return DIVERGED
    return OK


@njit
def _record(n, y, W, o_ptr, o_idx, o_val, rec_lin, rec_pad, rec_dmp):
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


@njit
def rk4_advance(n_steps, i0, t_origin, dt, y, S, W, ctrl, unb, threshold, o_ptr, o_idx, o_val,
                rec_lin, rec_pad, rec_dmp, stage):
    """Classical 4th-order Runge–Kutta, ``n_steps`` steps from step index ``i0``.

    Returns ``(steps_done, code, t_fail, h_min_relative)``; ``y`` is advanced in place.
    ``stage`` is a ``(5, n_y)`` scratch array.
    """
    k1, k2, k3, k4, yt = stage[0], stage[1], stage[2], stage[3], stage[4]
    n_y = y.shape[0]
    for n in range(n_steps):
        t = t_origin + (i0 + n) * dt
        h = rhs(t, y, k1, S, W, ctrl, unb)
        if h <= threshold:
            return n, CONTACT, t, h
        _record(n, y, W, o_ptr, o_idx, o_val, rec_lin, rec_pad, rec_dmp)
        for i in range(n_y):
            yt[i] = y[i] + 0.5 * dt * k1[i]
        h = rhs(t + 0.5 * dt, yt, k2, S, W, ctrl, unb)
        if h <= threshold:
            return n, CONTACT, t + 0.5 * dt, h
        for i in range(n_y):
            yt[i] = y[i] + 0.5 * dt * k2[i]
        h = rhs(t + 0.5 * dt, yt, k3, S, W, ctrl, unb)
        if h <= threshold:
            return n, CONTACT, t + 0.5 * dt, h
        for i in range(n_y):
            yt[i] = y[i] + dt * k3[i]
        h = rhs(t + dt, yt, k4, S, W, ctrl, unb)
        if h <= threshold:
            return n, CONTACT, t + dt, h
        for i in range(n_y):
            yt[i] = y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        code = _check(yt)
        if code != OK:
            return n, code, t + dt, 1.0
        for i in range(n_y):
            y[i] = yt[i]
    return n_steps, OK, t_origin + (i0 + n_steps) * dt, 1.0


@dataclass
class Records:
    """Per-step records of an :meth:`Integrator.advance` call: ``lin[n]`` = ``O y_n``,
    ``pads[n, k]`` and ``dampers[n, d]`` the film result tables at ``y_n``."""

    lin: np.ndarray
    pads: np.ndarray
    dampers: np.ndarray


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
    contact_threshold
        Relative film thickness at or below which a film counts as closed.
    """

    name = "base"
    order = 0
    n_stages = 0

    def __init__(self, system_arrays, workspace: Workspace, t_origin: float, step_index: int,
                 y0: np.ndarray, dt: float, ctrl: np.ndarray, unbalance: np.ndarray,
                 observation: tuple[np.ndarray, np.ndarray, np.ndarray],
                 contact_threshold: float = 0.0):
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
        self.threshold = float(contact_threshold)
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
    def _run(self, n_steps, rec_lin, rec_pad, rec_dmp):
        """Run the compiled loop; returns ``(steps_done, code, t_fail, h_min_relative)``."""

    def advance(self, n_steps: int) -> Records:
        """Take up to ``n_steps`` steps; returns the records of the steps taken (fewer if the
        integrator failed, see :attr:`failure`)."""
        if self.status != "running":
            raise RuntimeError(f"integrator is {self.status}: {self.message}")
        n_lin = len(self.obs[0]) - 1
        rec_lin = np.zeros((n_steps, n_lin))
        rec_pad = np.zeros((n_steps,) + self.W.pad_res.shape)
        rec_dmp = np.zeros((n_steps,) + self.W.dmp_res.shape)
        done, code, t_fail, h = self._run(n_steps, rec_lin, rec_pad, rec_dmp)
        self.step_index += done
        self.nfev += done * self.n_stages
        if code != OK:
            self.status = "failed"
            self.failure = StepFailure(int(code), float(t_fail), float(h))
            self.message = {CONTACT: "film closed", NON_FINITE: "non-finite state",
                            DIVERGED: "state diverged"}[int(code)]
        return Records(rec_lin[:done], rec_pad[:done], rec_dmp[:done])

    def step(self) -> None:
        """Take one step (``scipy.integrate.OdeSolver.step`` semantics)."""
        self.advance(1)


class RK4(Integrator):
    """The paper's method: classical 4th-order Runge–Kutta with a fixed step."""

    name = "rk4"
    order = 4
    n_stages = 4

    def _run(self, n_steps, rec_lin, rec_pad, rec_dmp):
        return rk4_advance(n_steps, self.step_index, self.t_origin, self.dt, self.y, self.S,
                           self.W, self.ctrl, self.unbalance, self.threshold, *self.obs,
                           rec_lin, rec_pad, rec_dmp, self._stage)
