"""Finite-length squeeze-film damper (paper Appendix A).

The bearing housing inside the damper is a 2-DOF mass ``(x_sd, y_sd)``.  The 360° film does
not rotate (``ω = 0``) and is laminar; with ``h̄ = h/Cd`` and dimensional time,

    h̄ = 1 − X̄ cos θ − Ȳ sin θ                                    (A5)
    ∂h̄/∂t = −Ẋ/Cd cos θ − Ẏ/Cd sin θ                 (A6, sign fixed: docs/model.md)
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
from .damper_faults import DF_FILM, healthy_dampers
from .film import (
    CAVITATION_MODELS,
    N_FACTOR_ROWS,
    N_SOLVER_ROWS,
    T_COS,
    T_SIN,
    W_COS,
    W_SIN,
    WORK_DH,
    WORK_DIA,
    WORK_H,
    WORK_HT,
    WORK_RHS,
    WORK_SUB,
    WORK_SUP,
    FilmKernel,
    assemble_laminar_matrix,
    assemble_load,
    axial_factors,
    element_weights,
    factor_fixed_set,
    solve_factored,
    solve_film,
    subtract_laminar_matrix_change,
)
from .tilting_pad import SolidContact, floor_film, solid_params, solid_threshold

# Layout of the damper kernels (the scratch ``work`` rows are :mod:`.film`'s ``WORK_*``; the
# nodal tables hold film's rows (cos θ, sin θ) only).
# columns of the per-damper parameter table
# (D_CONTACT: the contact threshold, m; D_KC, D_CC, D_SOLID: the solid contact as on a pad,
# :func:`.tilting_pad.solid_params`, without friction)
D_CD, D_DTH, D_B1, D_B2, D_AXIAL, D_CAV, D_CONTACT, D_KC, D_CC, D_SOLID = range(10)
N_DAMPER_PARAMS = 10
# columns of the per-damper result table; the first N_DAMPER_OUTPUTS are the film's outputs,
# the rows of damper_film_derivatives
DAMPER_FX, DAMPER_FY, DAMPER_HMIN, DAMPER_ITER = range(4)
N_DAMPER_RESULTS = 4
N_DAMPER_OUTPUTS = 2
# inputs of damper_film_derivatives (its columns): positions, then their rates from DAMPER_RATE
DAMPER_X, DAMPER_Y = range(2)
DAMPER_RATE = 2
N_DAMPER_INPUTS = 4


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
    n_elements: int = 120
    axial_exponent: float = 2.0
    cavitation: str = "reynolds"
    centering_stiffness: float = 0.0
    centering_damping: float = 0.0
    contact_threshold: float = 0.0
    contact: SolidContact | None = None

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


class DamperFilmKernel(FilmKernel):
    """Flat arrays describing a list of dampers for :func:`damper_films`.

    One film per damper (:class:`.film.FilmKernel`).
    """

    def __init__(self, dampers: tuple[SqueezeFilmDamper, ...]):
        rows, trig, weights, theta, unit = [], [], [], [], []
        for d in dampers:
            b1, b2, ax_frac = axial_factors(d.axial_exponent)
            th = d.node_angles()
            r = d.radius
            scale = r * d.length * ax_frac * d.viscosity * r * r / d.clearance**2
            rows.append([d.clearance, th[1] - th[0], b1, b2, 3.0 * (d.diameter / d.length) ** 2,
                         CAVITATION_MODELS[d.cavitation], d.contact_threshold] + solid_params(
                             d.contact, d.clearance, d.viscosity * r * r / d.clearance**2,
                             d.axial_exponent, friction=False))
            trig.append(np.stack([np.cos(th), np.sin(th)]))
            weights.append(element_weights(th, [np.cos, np.sin], periodic=True) * scale)
            theta.append(th)
            unit.append(d.viscosity * r * r / d.clearance**2)
        super().__init__(rows, N_DAMPER_PARAMS, trig, weights, theta, unit)
        self.dampers = dampers
        self.damage = healthy_dampers(len(rows))
        """The dampers' fault state (:mod:`.damper_faults`) of the evaluations: healthy."""

    @property
    def n_dampers(self) -> int:
        """Number of dampers (films)."""
        return self.n_films

    def args(self) -> tuple:
        """Return the constant arguments of :func:`damper_films`, in order."""
        return (self.params, self.node_off, self.trig, self.weights, self.damage)

    def evaluate(self, housing: np.ndarray) -> DamperForces:
        """Evaluate all dampers for housing states ``(n_dampers, 4)``."""
        res, pres = self.buffers(N_DAMPER_RESULTS)
        damper_films(np.ascontiguousarray(housing, dtype=float), *self.args(), res, pres,
                     self.work, self.fixed)
        return DamperForces(res[:, DAMPER_FX], res[:, DAMPER_FY], res[:, DAMPER_HMIN],
                            list(self.theta), self.pressures(pres))


@njit
def damper_film_geometry(k, housing, params, node_off, trig, work):
    """Film thickness and its rate on damper ``k``.

    ``h̄`` and ``∂h̄/∂t`` (eqs (A5), (A6)) in ``work[WORK_H]`` and ``work[WORK_HT]`` at its
    nodes; returns the smallest ``h̄``.  The
    journal does not spin in the damper (``ω = 0``), so ``∂h̄/∂θ`` (eq (A7)) has no wedge load
    to make.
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
        c = trig[T_COS, o0 + i]
        s = trig[T_SIN, o0 + i]
        work[WORK_H, i] = 1.0 - x * c - y * s
        work[WORK_HT, i] = -xd * c - yd * s
        hmin = min(hmin, work[WORK_H, i])
    return hmin


@njit
def damper_outputs(weights, o0, nn, p, out):
    """Integrate a nodal pressure field of a damper into ``out = (F_x, F_y)``.

    The force on the housing (minus eqs (A8)–(A9)) of the field ``p`` on nodes ``o0 … o0+nn``.
    """
    fx = 0.0
    fy = 0.0
    for i in range(nn):
        fx -= weights[W_COS, o0 + i] * p[i]
        fy -= weights[W_SIN, o0 + i] * p[i]
    out[DAMPER_FX] = fx
    out[DAMPER_FY] = fy


@njit
def damper_films(housing, params, node_off, trig, weights, damage, out, pressure, work, fixed):
    """Batched damper films (eqs (A4)–(A9)).

    ``housing[d] = (x, y, ẋ, ẏ)`` relative to the casing.  Writes ``out[d] = (Fx, Fy, h_min,
    iterations)`` (force on the housing) and nodal ``p̃``; a closed film (``h̄ ≤ 0``) gives zero
    force and its non-positive ``h_min``.  The fluid film's force is times the damper's film
    factor ``damage[d, DF_FILM]`` (:mod:`.damper_faults`: a starved film), the lining's in
    solid contact is not.
    """
    # a damper's land is a full circle: its film is periodic (a typed bool, not the literal
    # True, so that the film solvers compiled for the pads serve the dampers too)
    periodic = bool(1)
    for k in range(params.shape[0]):
        cd = params[k, D_CD]
        o0 = node_off[k]
        nn = node_off[k + 1] - o0
        hmin = damper_film_geometry(k, housing, params, node_off, trig, work)
        h, ht = work[WORK_H, :nn], work[WORK_HT, :nn]
        out[k, DAMPER_HMIN] = hmin * cd
        p = pressure[o0:o0 + nn]
        touch = solid_threshold(params[k, D_CONTACT] / cd)
        solid = params[k, D_SOLID] > 0.0 and hmin <= touch
        if solid:
            floor_film(h, touch)
        elif hmin <= 0.0:
            for i in range(nn):
                p[i] = 0.0
            out[k, DAMPER_FX] = 0.0
            out[k, DAMPER_FY] = 0.0
            out[k, DAMPER_ITER] = 0.0
            continue
        sub = work[WORK_SUB, :nn]
        dia = work[WORK_DIA, :nn]
        sup = work[WORK_SUP, :nn]
        rhs = work[WORK_RHS, :nn]
        assemble_load(ht, params[k, D_DTH], params[k, D_B2], periodic, rhs)  # ω = 0: squeeze only
        assemble_laminar_matrix(h, params[k, D_DTH], params[k, D_B1], params[k, D_AXIAL], periodic,
                                sub, dia, sup)
        it = solve_film(sub, dia, sup, rhs, periodic, int(params[k, D_CAV]), p, fixed[o0:o0 + nn],
                        work[:N_SOLVER_ROWS, :nn])
        damper_outputs(weights, o0, nn, p, out[k, :N_DAMPER_OUTPUTS])
        out[k, DAMPER_FX] *= damage[k, DF_FILM]
        out[k, DAMPER_FY] *= damage[k, DF_FILM]
        out[k, DAMPER_ITER] = it
        if solid:
            # the housing on the damper wall: the contact pressure of the unfloored film
            damper_film_geometry(k, housing, params, node_off, trig, work)
            thr = touch
            pc = work[WORK_RHS, :nn]
            for i in range(nn):
                pen = thr - h[i]
                pc[i] = 0.0
                if pen > 0.0:
                    pc[i] = params[k, D_KC] * pen + params[k, D_CC] * max(-ht[i], 0.0)
            c = work[WORK_DIA, :N_DAMPER_OUTPUTS]
            damper_outputs(weights, o0, nn, pc, c)
            out[k, DAMPER_FX] += c[0]
            out[k, DAMPER_FY] += c[1]


@njit
def damper_film_derivatives(housing, params, node_off, trig, weights, damage, fixed, out,
                            pressure, work):
    """Exact derivatives of the damper force for the cavitated set.

    Exact derivatives of the damper force ``(F_x, F_y)`` for the cavitated set ``fixed`` of
    the last :func:`damper_films` call: ``out[d, o, c]`` for ``c = (x, y, ẋ, ẏ)`` — as
    :func:`.tilting_pad.pad_film_derivatives` with eqs (A5), (A6), laminar (``h̄³/12``) and
    without the wedge term of eq (A7) (``ω = 0``); the fluid film's times its film factor.
    """
    # a damper's land is a full circle: its film is periodic (a typed bool, not the literal
    # True, so that the film solvers compiled for the pads serve the dampers too)
    periodic = bool(1)
    for k in range(params.shape[0]):
        cd = params[k, D_CD]
        dth = params[k, D_DTH]
        b1 = params[k, D_B1]
        b2 = params[k, D_B2]
        axial = params[k, D_AXIAL]
        o0 = node_off[k]
        nn = node_off[k + 1] - o0
        hmin = damper_film_geometry(k, housing, params, node_off, trig, work)
        h, ht = work[WORK_H, :nn], work[WORK_HT, :nn]
        for o in range(N_DAMPER_OUTPUTS):
            for c in range(N_DAMPER_INPUTS):
                out[k, o, c] = 0.0
        thr = solid_threshold(params[k, D_CONTACT] / cd)
        solid = params[k, D_SOLID] > 0.0 and hmin <= thr
        floored = work[N_FACTOR_ROWS, :nn]   # a solver row free here: 1 where h̄ is held
        if solid:
            # on the damper wall: the film as damper_films solved it, held at the touching
            # thickness where a position no longer moves it, then the lining
            for i in range(nn):
                floored[i] = 1.0 if h[i] < thr else 0.0
            floor_film(h, thr)
        elif hmin <= 0.0:
            continue
        sub = work[WORK_SUB, :nn]
        dia = work[WORK_DIA, :nn]
        sup = work[WORK_SUP, :nn]
        rhs = work[WORK_RHS, :nn]
        assemble_load(ht, dth, b2, periodic, rhs)
        assemble_laminar_matrix(h, dth, b1, axial, periodic, sub, dia, sup)
        fx_set = fixed[o0:o0 + nn]
        fac = work[:N_FACTOR_ROWS, :nn]
        factor_fixed_set(sub, dia, sup, fx_set, periodic, fac)
        p0 = pressure[o0:o0 + nn]
        solve_factored(fac, rhs, fx_set, periodic, p0)
        dp = work[WORK_DH, :nn]     # the damper has no wedge term: the row is free
        s_h = work[WORK_HT, :nn]    # ∂h̄/∂t is not needed any more: the sensitivity of h̄ or ḣ
        for c in range(N_DAMPER_INPUTS):
            # x, y move h̄ (eq (A5)), ẋ, ẏ move ∂h̄/∂t (eq (A6)) by −(cos θ, sin θ)/Cd
            for i in range(nn):
                s_h[i] = -trig[T_COS + c % DAMPER_RATE, o0 + i] / cd
                if solid and c < DAMPER_RATE and floored[i] > 0.0:
                    s_h[i] = 0.0
            if c < DAMPER_RATE:
                # ω = 0: no wedge load; only the matrix changes
                for i in range(nn):
                    rhs[i] = 0.0
                subtract_laminar_matrix_change(h, s_h, p0, dth, b1, axial, periodic, rhs)
            else:
                assemble_load(s_h, dth, b2, periodic, rhs)
            solve_factored(fac, rhs, fx_set, periodic, dp)
            damper_outputs(weights, o0, nn, dp, out[k, :, c])
            out[k, 0, c] *= damage[k, DF_FILM]
            out[k, 1, c] *= damage[k, DF_FILM]
        if solid:
            _damper_contact_derivatives(k, housing, params, node_off, trig, weights, work, out,
                                        thr)


@njit
def _damper_contact_derivatives(k, housing, params, node_off, trig, weights, work, out, thr):
    """Add the lining's stiffness and damping of damper ``k`` on its wall to ``out[k]``."""
    cd = params[k, D_CD]
    o0 = node_off[k]
    nn = node_off[k + 1] - o0
    damper_film_geometry(k, housing, params, node_off, trig, work)
    h, ht = work[WORK_H, :nn], work[WORK_HT, :nn]
    dp = work[WORK_RHS, :nn]
    c2 = work[WORK_DIA, :N_DAMPER_OUTPUTS]
    for col in range(N_DAMPER_INPUTS):
        for i in range(nn):
            s_hi = -trig[T_COS + col % DAMPER_RATE, o0 + i] / cd
            dp[i] = 0.0
            if thr - h[i] > 0.0:
                if col < DAMPER_RATE:
                    dp[i] = -params[k, D_KC] * s_hi
                elif -ht[i] > 0.0:
                    dp[i] = -params[k, D_CC] * s_hi
        damper_outputs(weights, o0, nn, dp, c2)
        out[k, 0, col] += c2[0]
        out[k, 1, col] += c2[1]
