"""Finite-length squeeze-film damper (paper Appendix A).

The bearing housing inside the damper is a 2-DOF mass ``(x_sd, y_sd)``.  The 360° film does
not rotate (``ω = 0``) and is laminar; with ``h̄ = h/Cd`` and dimensional time,

    h̄ = 1 − X̄ cos θ − Ȳ sin θ                                    (A5)
    ∂h̄/∂t = −Ẋ/Cd cos θ − Ẏ/Cd sin θ                 (A6, sign as fixed by CONVENTIONS)
    ∂h̄/∂θ = X̄ sin θ − Ȳ cos θ                                     (A7)

and eq (A4) is solved by :mod:`.film` on ``n_elements`` periodic elements (eq (A2) as
periodicity).  ``p = p̃ μ R²/Cd²`` (eq (A1) scaled with the damper clearance) and the force of
the film on the housing is minus eqs (A8)–(A9): ``F = −R L n/(n+1) ∫ p (cos θ, sin θ) dθ``.
Without cavitation (``cavitation="none"``) the film carries sub-ambient pressure (full film,
"2π film"); the Reynolds condition gives the "π film" of a circular centred orbit.
An optional centering spring adds ``−k x − c ẋ`` on the housing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._jit import njit
from .film import (
    CAVITATION_MODELS,
    assemble_load,
    assemble_matrix,
    axial_factors,
    element_weights,
    factor_fixed_set,
    pack_nodes,
    solve_factored,
    solve_film,
    subtract_matrix_change,
)

# per-damper parameter table
D_CD, D_DTH, D_B1, D_B2, D_AXIAL, D_CAV = range(6)
N_DAMPER_PARAMS = 6
# per-damper result table
R_FX, R_FY, R_HMIN, R_ITER = range(4)
DAMPER_WORK_ROWS = 18
"""Rows of the kernels' scratch ``work`` (see :func:`damper_film_derivatives`)."""
N_DAMPER_RESULTS = 4


@dataclass(frozen=True)
class SqueezeFilmDamper:
    """A squeeze-film damper around the housing of the bearing at shaft node ``node``.

    Table 2 is the paper's example (no centering spring).  ``housing_mass`` is the mass
    inside the damper; ``axial_exponent`` is ``n`` of eq (4).
    """

    node: int
    diameter: float
    length: float
    clearance: float
    viscosity: float
    housing_mass: float
    n_elements: int = 60
    axial_exponent: float = 2.0
    cavitation: str = "reynolds"
    centering_stiffness: float = 0.0
    centering_damping: float = 0.0

    @property
    def radius(self) -> float:
        """Damper journal (housing outer) radius R, m."""
        return 0.5 * self.diameter

    def node_angles(self) -> np.ndarray:
        """Return the ``n_elements`` node angles ``0, Δθ, …`` of the periodic mesh."""
        return np.arange(self.n_elements) * (2.0 * np.pi / self.n_elements)

    def forces(self, housing: np.ndarray) -> DamperForces:
        """Film force on the housing for ``housing = (x, y, ẋ, ẏ)`` (m, m/s)."""
        return DamperFilmKernel((self,)).evaluate(np.asarray(housing, float).reshape(1, 4))


@dataclass(frozen=True)
class DamperForces:
    """Damper film result per damper.

    Damper film result per damper: force on the housing (N), minimum film (m), nodal
    pressure (Pa) and node angles.
    """

    fx: np.ndarray
    fy: np.ndarray
    h_min: np.ndarray
    theta: list
    pressure: list


class DamperFilmKernel:
    """Flat arrays describing a list of dampers for :func:`damper_films`."""

    def __init__(self, dampers: tuple[SqueezeFilmDamper, ...]):
        rows, trig, weights, offs = [], [], [], [0]
        for d in dampers:
            b1, b2, ax_frac = axial_factors(d.axial_exponent)
            th = d.node_angles()
            r = d.radius
            scale = r * d.length * ax_frac * d.viscosity * r * r / d.clearance**2
            rows.append([d.clearance, th[1] - th[0], b1, b2, 3.0 * (d.diameter / d.length) ** 2,
                         CAVITATION_MODELS[d.cavitation]])
            trig.append(np.stack([np.cos(th), np.sin(th)]))
            weights.append(element_weights(th, [np.cos, np.sin], periodic=True) * scale)
            offs.append(offs[-1] + len(th))
        self.dampers = dampers
        self.n_dampers = len(rows)
        self.params = np.array(rows, dtype=float).reshape(-1, N_DAMPER_PARAMS)
        self.node_off, self.trig, self.weights, self.work, self.fixed = pack_nodes(
            trig, weights, offs, n_work=DAMPER_WORK_ROWS)
        self._theta = [d.node_angles() for d in dampers]

    def args(self) -> tuple:
        """Return the constant arguments of :func:`damper_films`, in order."""
        return (self.params, self.node_off, self.trig, self.weights)

    def evaluate(self, housing: np.ndarray) -> DamperForces:
        """Evaluate all dampers for housing states ``(n_dampers, 4)``."""
        res = np.zeros((self.n_dampers, N_DAMPER_RESULTS))
        pres = np.zeros(self.node_off[-1])
        damper_films(np.ascontiguousarray(housing, dtype=float), *self.args(), res, pres,
                     self.work, self.fixed)
        pressure = []
        for k, d in enumerate(self.dampers):
            s = slice(self.node_off[k], self.node_off[k + 1])
            pressure.append(pres[s] * d.viscosity * d.radius**2 / d.clearance**2)
        return DamperForces(res[:, R_FX], res[:, R_FY], res[:, R_HMIN], list(self._theta),
                            pressure)


@njit
def damper_film_geometry(k, housing, params, node_off, trig, work):
    """Film thickness and its rate on damper ``k``.

    ``h̄`` and ``∂h̄/∂t`` (eqs (A5), (A7)) in ``work[8]`` and ``work[10]``, and the laminar
    ``1/12`` in ``work[11]``, at its nodes; returns the smallest ``h̄``.  The journal does not
    spin in the damper (``ω = 0``), so ``∂h̄/∂θ`` (eq (A6)) has no wedge load to make.
    """
    cd = params[k, D_CD]
    x = housing[k, 0] / cd
    y = housing[k, 1] / cd
    xd = housing[k, 2] / cd
    yd = housing[k, 3] / cd
    o0 = node_off[k]
    nn = node_off[k + 1] - o0
    hmin = 1e300
    for i in range(nn):
        c = trig[0, o0 + i]
        s = trig[1, o0 + i]
        work[8, i] = 1.0 - x * c - y * s
        work[10, i] = -xd * c - yd * s
        work[11, i] = 1.0 / 12.0
        hmin = min(hmin, work[8, i])
    return hmin


@njit
def damper_outputs(weights, o0, nn, p, out):
    """Integrate a nodal pressure field of a damper into ``out = (F_x, F_y)``.

    The force on the housing (minus eqs (A8)–(A9)) of the field ``p`` on nodes ``o0 … o0+nn``.
    """
    fx = 0.0
    fy = 0.0
    for i in range(nn):
        fx -= weights[0, o0 + i] * p[i]
        fy -= weights[1, o0 + i] * p[i]
    out[0] = fx
    out[1] = fy


@njit
def damper_films(housing, params, node_off, trig, weights, out, pressure, work, fixed):
    """Batched damper films (eqs (A4)–(A9)).

    ``housing[d] = (x, y, ẋ, ẏ)`` relative to the casing.  Writes ``out[d] = (Fx, Fy, h_min,
    iterations)`` (force on the housing) and nodal ``p̃``; a closed film (``h̄ ≤ 0``) gives zero
    force and its non-positive ``h_min``.
    """
    for k in range(params.shape[0]):
        cd = params[k, D_CD]
        o0 = node_off[k]
        nn = node_off[k + 1] - o0
        hmin = damper_film_geometry(k, housing, params, node_off, trig, work)
        h, ht, ik = work[8, :nn], work[10, :nn], work[11, :nn]
        out[k, R_HMIN] = hmin * cd
        p = pressure[o0:o0 + nn]
        if hmin <= 0.0:
            for i in range(nn):
                p[i] = 0.0
            out[k, R_FX] = 0.0
            out[k, R_FY] = 0.0
            out[k, R_ITER] = 0.0
            continue
        sub = work[12, :nn]
        dia = work[13, :nn]
        sup = work[14, :nn]
        rhs = work[15, :nn]
        assemble_load(ht, params[k, D_DTH], params[k, D_B2], True, rhs)  # ω = 0: squeeze only
        assemble_matrix(h, ik, ik, params[k, D_DTH], params[k, D_B1], params[k, D_AXIAL], True,
                        sub, dia, sup)
        it = solve_film(sub, dia, sup, rhs, True, int(params[k, D_CAV]), p, fixed[o0:o0 + nn],
                        work[:8, :nn])
        damper_outputs(weights, o0, nn, p, out[k, :R_FY + 1])
        out[k, R_ITER] = it


@njit
def damper_film_derivatives(housing, params, node_off, trig, weights, fixed, out, pressure,
                            work):
    """Exact derivatives of the damper force for the cavitated set.

    Exact derivatives of the damper force ``(F_x, F_y)`` for the cavitated set ``fixed`` of
    the last :func:`damper_films` call: ``out[d, o, c]`` for ``c = (x, y, ẋ, ẏ)`` — as
    :func:`.tilting_pad.pad_film_derivatives` with eqs (A5)–(A7), laminar (``h̄³/12``).
    """
    for k in range(params.shape[0]):
        cd = params[k, D_CD]
        dth = params[k, D_DTH]
        b1 = params[k, D_B1]
        b2 = params[k, D_B2]
        axial = params[k, D_AXIAL]
        o0 = node_off[k]
        nn = node_off[k + 1] - o0
        hmin = damper_film_geometry(k, housing, params, node_off, trig, work)
        h, ht, ik = work[8, :nn], work[10, :nn], work[11, :nn]
        for o in range(2):
            for c in range(4):
                out[k, o, c] = 0.0
        if hmin <= 0.0:
            continue
        sub = work[12, :nn]
        dia = work[13, :nn]
        sup = work[14, :nn]
        rhs = work[15, :nn]
        dp = work[16, :nn]
        s_h = work[17, :nn]
        assemble_load(ht, dth, b2, True, rhs)
        assemble_matrix(h, ik, ik, dth, b1, axial, True, sub, dia, sup)
        fx_set = fixed[o0:o0 + nn]
        fac = work[:5, :nn]
        factor_fixed_set(sub, dia, sup, fx_set, True, fac)
        p0 = pressure[o0:o0 + nn]
        solve_factored(fac, rhs, fx_set, True, p0)
        du = work[5, :nn]
        for i in range(nn):
            du[i] = 0.25 * h[i] * h[i]  # d(h̄³/12)/dh̄
        for c in range(4):
            for i in range(nn):
                s_h[i] = -trig[c % 2, o0 + i] / cd
            if c < 2:
                # ω = 0: no wedge load; only the matrix changes
                for i in range(nn):
                    rhs[i] = 0.0
                subtract_matrix_change(du, du, s_h, p0, dth, b1, axial, True, rhs)
            else:
                assemble_load(s_h, dth, b2, True, rhs)
            solve_factored(fac, rhs, fx_set, True, dp)
            damper_outputs(weights, o0, nn, dp, out[k, :, c])
