"""Jacobian of the right-hand side of eq (23), for the linearly implicit integrator.

With ``y = [u, v]`` and ``f = [v, a(u, v)]`` the Jacobian is ``[[0, I], [J_p, J_v]]`` with
``J_p = ∂a/∂u`` and ``J_v = ∂a/∂v``.  The linear structure (``−A_K``, ``−(A_C + Ω A_G)``,
linear bearings, pivot and centering springs) is exact, and so are the film terms: for the
cavitated set of the evaluation, the film pressure solves a linear system, and
:func:`.tilting_pad.pad_film_derivatives` / :func:`.squeeze_film.damper_film_derivatives`
differentiate it with one extra solve per input (pad outputs ``(F_x, F_y, F_p, M_p, F_t)``
against the journal ``(X, Y, Ẋ, Ẏ)`` relative to the housing, and against the pad's
``(δ, γ, δ̇, γ̇)`` as combinations of those columns; damper force against the housing
``(x, y, ẋ, ẏ)``).

:func:`assemble_jacobian` chains them through the journal map ``T_j`` and the force inputs
``B_j`` and forms ``S = I − hγ J_v − (hγ)² J_p``, whose inverse solves the stage equations
``(I − hγ J) k = r`` as ``k_v = S⁻¹ (r_v + hγ J_p r_u)``, ``k_u = r_u + hγ k_v``.

The step's products (:func:`solve_stage`, :func:`jacobian_times`) use transposed copies of
``J_p``, ``J_v`` and ``S⁻¹``: a product then runs column by column, each row's sum in the same
order as a row-wise dot product but the rows independent of each other, so the compiler
vectorises it without reordering any sum (the kernels' floating-point flags forbid that).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._jit import njit
from .damper_faults import DF_CLOCK, DF_KLOCK
from .dynamics import (
    DD_AXX,
    DD_AXY,
    DD_AYY,
    DD_C,
    DD_K,
    PD_COS,
    PD_CPIV,
    PD_CROT,
    PD_DX,
    PD_DY,
    PD_HACC,
    PD_I,
    PD_KPIV,
    PD_KROT,
    PD_M,
    PD_SIN,
    SystemArrays,
    Workspace,
)
from .fault_kernels import fault_jacobian
from .pad_damage import DMG_KPIV
from .speed import speed_at
from .squeeze_film import (
    DAMPER_FX,
    DAMPER_RATE,
    DAMPER_X,
    N_DAMPER_INPUTS,
    N_DAMPER_OUTPUTS,
    damper_film_derivatives,
)
from .tilting_pad import (
    N_PAD_INPUTS,
    N_PAD_OUTPUTS,
    PAD_DELTA,
    PAD_FP,
    PAD_FX,
    PAD_FY,
    PAD_GAMMA,
    PAD_MP,
    PAD_RATE,
    PAD_X,
    PAD_Y,
    pad_film_derivatives,
)


class JacobianWork(NamedTuple):
    """Arrays of the Jacobian and its scratch space."""

    Jp: np.ndarray
    Jv: np.ndarray
    JpT: np.ndarray       # J_p transposed (the step's products)
    JvT: np.ndarray       # J_v transposed
    Sm: np.ndarray
    SinvT: np.ndarray     # S⁻¹ transposed
    Fp: np.ndarray        # (2 n_supports, n_u) support-force derivatives w.r.t. u
    Fv: np.ndarray        # … and w.r.t. v
    Dv: np.ndarray        # (n_films, 5, 8) vs (X, Y, δ, γ, Ẋ, Ẏ, δ̇, γ̇)
    Dd: np.ndarray        # (n_dampers, 2, 4) damper force vs housing (x, y, ẋ, ẏ)
    pressure: np.ndarray
    dmp_pressure: np.ndarray
    row: np.ndarray
    valid: np.ndarray     # [0] = 1 once assembled
    assemblies: np.ndarray  # [0] assemblies so far (all but the stage matrix: stage_matrix)


def make_jacobian_work(S: SystemArrays, W: Workspace) -> JacobianWork:
    """Allocate the Jacobian arrays for system ``S``."""
    n_pads = S.pad_dyn.shape[0]
    n_films = S.pad_params.shape[0]
    n_dmp = S.damper_dyn.shape[0]
    nu = S.n_q + 2 * n_pads + 2 * n_dmp
    ns2 = S.Tj.shape[0]
    return JacobianWork(
        Jp=np.zeros((nu, nu)), Jv=np.zeros((nu, nu)), JpT=np.zeros((nu, nu)),
        JvT=np.zeros((nu, nu)), Sm=np.zeros((nu, nu)), SinvT=np.zeros((nu, nu)),
        Fp=np.zeros((ns2, nu)), Fv=np.zeros((ns2, nu)),
        Dv=np.zeros((n_films, N_PAD_OUTPUTS, N_PAD_INPUTS)),
        Dd=np.zeros((n_dmp, N_DAMPER_OUTPUTS, N_DAMPER_INPUTS)),
        pressure=np.zeros_like(W.pad_pressure),
        dmp_pressure=np.zeros_like(W.dmp_pressure), row=np.zeros(nu),
        valid=np.zeros(1, dtype=np.int64), assemblies=np.zeros(1, dtype=np.int64))


@njit
def system_film_derivatives(om, S, W, J):
    """Compute the exact film derivatives of every pad and damper for the cavitated sets.

    Exact film derivatives (for the cavitated sets) at the film inputs left in ``W`` by the
    last :func:`.dynamics.rhs` call.
    """
    n_films = S.pad_params.shape[0]
    n_dmp = S.damper_dyn.shape[0]
    if n_films > 0:
        pad_film_derivatives(W.journal, W.pads, om, S.pad_params, S.pad_bearing,
                             S.pad_node_off, S.pad_trig, S.pad_weights, W.pad_dmg, W.pad_fixed,
                             J.Dv,
                             J.pressure, W.pad_work)
    if n_dmp > 0:
        damper_film_derivatives(W.housing, S.dmp_params, S.dmp_node_off, S.dmp_trig,
                                S.dmp_weights, W.dmp_dmg, W.dmp_fixed, J.Dd, J.dmp_pressure,
                                W.dmp_work)


@njit
def assemble_jacobian(t, y, S, W, J, ctrl, hg):
    """Assemble the Jacobian and the stage matrix inverse.

    Fill ``J.Jp``, ``J.Jv`` (and their transposes) at the state ``y`` of the last ``rhs`` call
    and ``J.SinvT`` for the stage equations with ``hg = h γ``.
    """
    nq = S.n_q
    n_pads = S.pad_dyn.shape[0]
    n_dmp = S.damper_dyn.shape[0]
    h0 = nq + 2 * n_pads
    nu = h0 + 2 * n_dmp
    ns2 = S.Tj.shape[0]
    _, om, _ = speed_at(t, ctrl)
    J.assemblies[0] += 1
    system_film_derivatives(om, S, W, J)
    Jp, Jv, row = J.Jp, J.Jv, J.row
    Jp[:, :] = 0.0
    Jv[:, :] = 0.0
    for r in range(nq):
        for c in range(nq):
            Jp[r, c] = -S.AK[r, c]
            Jv[r, c] = -(S.AC[r, c] + om * S.AG[r, c])
    # derivatives of the support forces f_j (rows of Fp, Fv) collected first
    Fp, Fv = J.Fp, J.Fv
    Fp[:, :] = 0.0
    Fv[:, :] = 0.0
    for i in range(S.lin_support.shape[0]):
        s = S.lin_support[i]
        kc = S.lin_kc[i]
        for a in range(2):
            for c in range(nq):
                Fp[2 * s + a, c] -= kc[2 * a] * S.Tj[2 * s, c] + kc[2 * a + 1] * S.Tj[2 * s + 1, c]
                Fv[2 * s + a, c] -= kc[4 + 2 * a] * S.Tj[2 * s, c] \
                    + kc[5 + 2 * a] * S.Tj[2 * s + 1, c]
    for k in range(S.pad_params.shape[0]):
        b = S.pad_bearing[k]
        s = S.brg_support[b]
        d = S.brg_damper[b]
        if k >= n_pads:
            # a fixed lobe of a journal bearing: its force on the journal only
            for o in (PAD_FX, PAD_FY):
                for c in range(nq):
                    tx = S.Tj[2 * s, c]
                    ty = S.Tj[2 * s + 1, c]
                    Fp[2 * s + o - PAD_FX, c] += J.Dv[k, o, PAD_X] * tx + J.Dv[k, o, PAD_Y] * ty
                    Fv[2 * s + o - PAD_FX, c] += J.Dv[k, o, PAD_RATE + PAD_X] * tx \
                        + J.Dv[k, o, PAD_RATE + PAD_Y] * ty
            continue
        pd = S.pad_dyn[k]
        ip = nq + 2 * k
        for o in range(N_PAD_OUTPUTS):
            for which in range(2):
                # derivative of pad output o w.r.t. u (which = 0) or v (which = 1): columns
                # (X, Y, δ, γ) of Dv, or their rates
                c0 = which * PAD_RATE
                dx = J.Dv[k, o, c0 + PAD_X]
                dy = J.Dv[k, o, c0 + PAD_Y]
                for c in range(nu):
                    row[c] = 0.0
                for c in range(nq):
                    row[c] = dx * S.Tj[2 * s, c] + dy * S.Tj[2 * s + 1, c]
                if d >= 0:
                    row[h0 + 2 * d] -= dx
                    row[h0 + 2 * d + 1] -= dy
                row[ip] += J.Dv[k, o, c0 + PAD_DELTA]
                row[ip + 1] += J.Dv[k, o, c0 + PAD_GAMMA]
                target = Jp if which == 0 else Jv
                if o == PAD_FX or o == PAD_FY:
                    F = Fp if which == 0 else Fv
                    for c in range(nu):
                        F[2 * s + o - PAD_FX, c] += row[c]
                elif o == PAD_FP:
                    for c in range(nu):
                        target[ip + 1, c] += row[c] / pd[PD_M]
                elif o == PAD_MP:
                    for c in range(nu):
                        target[ip, c] += row[c] / pd[PD_I]
                elif d >= 0:  # PAD_FT, carried to the housing (a force row until scaled)
                    ih = h0 + 2 * d
                    for c in range(nu):
                        target[ih, c] -= pd[PD_SIN] * row[c]
                        target[ih + 1, c] += pd[PD_COS] * row[c]
        Jp[ip, ip] -= pd[PD_KROT] / pd[PD_I]
        Jv[ip, ip] -= pd[PD_CROT] / pd[PD_I]
        kpiv = pd[PD_KPIV] * W.pad_dmg[k, DMG_KPIV]
        Jp[ip + 1, ip + 1] -= kpiv / pd[PD_M]
        Jv[ip + 1, ip + 1] -= pd[PD_CPIV] / pd[PD_M]
        if d >= 0:
            ih = h0 + 2 * d
            Jp[ih, ip + 1] += kpiv * pd[PD_COS]
            Jp[ih + 1, ip + 1] += kpiv * pd[PD_SIN]
            Jv[ih, ip + 1] += pd[PD_CPIV] * pd[PD_COS]
            Jv[ih + 1, ip + 1] += pd[PD_CPIV] * pd[PD_SIN]
    # structural rows: B_j times the support-force derivatives
    for r in range(nq):
        for a in range(ns2):
            g = S.Bj[r, a]
            if g == 0.0:
                continue
            for c in range(nu):
                Jp[r, c] += g * Fp[a, c]
                Jv[r, c] += g * Fv[a, c]
    for d in range(n_dmp):
        ih = h0 + 2 * d
        dd = S.damper_dyn[d]
        for a in range(2):
            for c in range(2):
                Jp[ih + a, ih + c] += J.Dd[d, DAMPER_FX + a, DAMPER_X + c]
                Jv[ih + a, ih + c] += J.Dd[d, DAMPER_FX + a, DAMPER_RATE + DAMPER_X + c]
            Jp[ih + a, ih + a] -= dd[DD_K] + W.dmp_dmg[d, DF_KLOCK]
            Jv[ih + a, ih + a] -= dd[DD_C] + W.dmp_dmg[d, DF_CLOCK]
        # the housing rows are force rows so far: times the inverse mass matrix
        for M in (Jp, Jv):
            for c in range(nu):
                fx = M[ih, c]
                fy = M[ih + 1, c]
                M[ih, c] = dd[DD_AXX] * fx + dd[DD_AXY] * fy
                M[ih + 1, c] = dd[DD_AXY] * fx + dd[DD_AYY] * fy
    # pads riding on an accelerating housing: b = −a_h in their body forces
    for k in range(n_pads):
        pd = S.pad_dyn[k]
        d = S.brg_damper[S.pad_bearing[k]]
        if pd[PD_HACC] == 0.0 or d < 0:
            continue
        ip = nq + 2 * k
        ih = h0 + 2 * d
        ratio = pd[PD_M] / pd[PD_I]
        for M in (Jp, Jv):
            for c in range(nu):
                ax = M[ih, c]
                ay = M[ih + 1, c]
                M[ip, c] -= ratio * (pd[PD_DX] * ay - pd[PD_DY] * ax)
                M[ip + 1, c] -= pd[PD_COS] * ax + pd[PD_SIN] * ay
    if S.flt_kind.shape[0] > 0:
        phi, _, _ = speed_at(t, ctrl)
        fault_jacobian(t, phi, om, y, nq, nu, S, W, Jp, Jv)
    for r in range(nu):
        for c in range(nu):
            J.JpT[c, r] = Jp[r, c]
            J.JvT[c, r] = Jv[r, c]
    stage_matrix(J, hg)


@njit
def stage_matrix(J, hg):
    """Form ``S = I − hγ J_v − (hγ)² J_p`` of the assembled ``J_p``, ``J_v`` and invert it.

    A Jacobian assembled for one step size serves another (``hg = h γ``) at the cost of this
    inverse alone.
    """
    nu = J.Sm.shape[0]
    Jp, Jv = J.Jp, J.Jv
    Sm = J.Sm
    for r in range(nu):
        for c in range(nu):
            Sm[r, c] = -hg * Jv[r, c] - hg * hg * Jp[r, c]
        Sm[r, r] += 1.0
    inv = np.linalg.inv(Sm)
    for r in range(nu):  # element-wise: no broadcasting code (and its messages) to compile
        for c in range(nu):
            J.SinvT[c, r] = inv[r, c]


@njit
def solve_stage(J, hg, r, k, nu):
    """Solve ``(I − hγ J) k = r`` with the factor of :func:`assemble_jacobian`."""
    tmp = J.row
    for i in range(nu):
        tmp[i] = r[nu + i]
        k[nu + i] = 0.0
    for c in range(nu):
        z = hg * r[c]
        for i in range(nu):
            tmp[i] += J.JpT[c, i] * z
    for c in range(nu):
        z = tmp[c]
        for i in range(nu):
            k[nu + i] += J.SinvT[c, i] * z
    for i in range(nu):
        k[i] = r[i] + hg * k[nu + i]


@njit
def jacobian_times(J, z, out, nu):
    """``out = J z`` with ``J = [[0, I], [J_p, J_v]]``."""
    for i in range(nu):
        out[i] = z[nu + i]
        out[nu + i] = 0.0
    for c in range(nu):
        zu = z[c]
        zv = z[nu + c]
        for i in range(nu):
            out[nu + i] += J.JpT[c, i] * zu + J.JvT[c, i] * zv
