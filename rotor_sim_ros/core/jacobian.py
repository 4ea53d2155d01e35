"""Jacobian of the right-hand side of eq (23), for the linearly implicit integrator.

With ``y = [u, v]`` and ``f = [v, a(u, v)]`` the Jacobian is ``[[0, I], [J_p, J_v]]`` with
``J_p = ∂a/∂u`` and ``J_v = ∂a/∂v``.  The linear structure (``−A_K``, ``−(A_C + Ω A_G)``,
linear bearings, pivot and centering springs) is exact; the film terms come from the *same*
film kernels that :func:`.dynamics.rhs` calls:

* velocity derivatives exactly, by one extra solve per rate with the cavitated set of the
  evaluation (:func:`.tilting_pad.pad_velocity_derivatives`,
  :func:`.squeeze_film.damper_velocity_derivatives`: the pressure is linear in the rates);
* position derivatives by forward differences, perturbing one input of every bearing, pad or
  damper at a time (the films are independent of each other, so two evaluations per input kind
  give every block): pad outputs ``(F_x, F_y, F_p, M_p, F_t)`` against the journal ``(X, Y)``
  relative to the housing and the pad's ``(δ, γ)``; damper force against the housing ``(x, y)``.

:func:`assemble_jacobian` chains them through the journal map ``T_j`` and the force inputs
``B_j`` and forms ``S = I − hγ J_v − (hγ)² J_p``, whose inverse solves the stage equations
``(I − hγ J) k = r`` as ``k_v = S⁻¹ (r_v + hγ J_p r_u)``, ``k_u = r_u + hγ k_v``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._jit import njit
from .dynamics import (DD_C, DD_K, DD_MASS, PD_COS, PD_CPIV, PD_CROT, PD_I, PD_KPIV, PD_KROT,
                       PD_M, PD_SIN, SystemArrays, Workspace, speed_at)
from .squeeze_film import damper_films, damper_velocity_derivatives
from .tilting_pad import R_FP, R_FT, R_FX, R_FY, R_MP, pad_films, pad_velocity_derivatives

FD_RELATIVE_STEP = 1e-4
"""Forward-difference step of the position derivatives, as a fraction of the clearance."""

PAD_OUT = (R_FX, R_FY, R_FP, R_MP, R_FT)


class JacobianWork(NamedTuple):
    """Arrays of the Jacobian and its scratch space."""

    Jp: np.ndarray
    Jv: np.ndarray
    Sm: np.ndarray
    Sinv: np.ndarray
    Fp: np.ndarray        # (2 n_supports, n_u) support-force derivatives w.r.t. u
    Fv: np.ndarray        # … and w.r.t. v
    Dr: np.ndarray        # (n_pads, 5, 4) pad outputs vs journal (X, Y, Ẋ, Ẏ)
    Ds: np.ndarray        # (n_pads, 5, 4) pad outputs vs (δ, γ, δ̇, γ̇)
    Dv: np.ndarray        # (n_pads, 5, 4) velocity derivatives (Ẋ, Ẏ, δ̇, γ̇)
    Dd: np.ndarray        # (n_dampers, 2, 4) damper force vs housing (x, y, ẋ, ẏ)
    Ddv: np.ndarray       # (n_dampers, 2, 2) damper velocity derivatives
    journal: np.ndarray
    pads: np.ndarray
    housing: np.ndarray
    pad_base: np.ndarray
    pad_pert: np.ndarray
    dmp_base: np.ndarray
    dmp_pert: np.ndarray
    pressure: np.ndarray
    dmp_pressure: np.ndarray
    fixed: np.ndarray
    dmp_fixed: np.ndarray
    row: np.ndarray
    valid: np.ndarray     # [0] = 1 once assembled


def make_jacobian_work(S: SystemArrays, W: Workspace) -> JacobianWork:
    """Allocate the Jacobian arrays for system ``S``."""
    n_pads = S.pad_dyn.shape[0]
    n_dmp = S.damper_dyn.shape[0]
    nu = S.n_q + 2 * n_pads + 2 * n_dmp
    ns2 = S.Tj.shape[0]
    return JacobianWork(
        Jp=np.zeros((nu, nu)), Jv=np.zeros((nu, nu)), Sm=np.zeros((nu, nu)),
        Sinv=np.zeros((nu, nu)), Fp=np.zeros((ns2, nu)), Fv=np.zeros((ns2, nu)),
        Dr=np.zeros((n_pads, 5, 4)), Ds=np.zeros((n_pads, 5, 4)), Dv=np.zeros((n_pads, 5, 4)),
        Dd=np.zeros((n_dmp, 2, 4)), Ddv=np.zeros((n_dmp, 2, 2)),
        journal=np.zeros_like(W.journal), pads=np.zeros_like(W.pads),
        housing=np.zeros_like(W.housing), pad_base=np.zeros_like(W.pad_res),
        pad_pert=np.zeros_like(W.pad_res), dmp_base=np.zeros_like(W.dmp_res),
        dmp_pert=np.zeros_like(W.dmp_res), pressure=np.zeros_like(W.pad_pressure),
        dmp_pressure=np.zeros_like(W.dmp_pressure), fixed=np.zeros_like(W.pad_fixed),
        dmp_fixed=np.zeros_like(W.dmp_fixed), row=np.zeros(nu),
        valid=np.zeros(1, dtype=np.int64))


@njit
def film_derivatives(om, S, W, J):
    """Film derivatives at the film inputs left in ``W`` by the last :func:`.dynamics.rhs`
    call (whose results ``W.pad_res`` / ``W.dmp_res`` are the base point)."""
    n_pads = S.pad_dyn.shape[0]
    n_dmp = S.damper_dyn.shape[0]
    if n_pads > 0:
        J.pad_base[:, :] = W.pad_res
        J.fixed[:] = W.pad_fixed
        pad_velocity_derivatives(W.journal, W.pads, om, S.pad_params, S.pad_bearing,
                                 S.pad_node_off, S.pad_trig, S.pad_weights, J.fixed, J.Dv,
                                 J.pressure, W.pad_work)
        for k in range(n_pads):
            for o in range(5):
                J.Dr[k, o, 2] = J.Dv[k, o, 0]
                J.Dr[k, o, 3] = J.Dv[k, o, 1]
                J.Ds[k, o, 2] = J.Dv[k, o, 2]
                J.Ds[k, o, 3] = J.Dv[k, o, 3]
        for kind in range(2):
            for c in range(2):
                J.journal[:, :] = W.journal
                J.pads[:, :] = W.pads
                if kind == 0:
                    for b in range(J.journal.shape[0]):
                        cp = S.pad_params[np.argmax(S.pad_bearing == b), 1]
                        J.journal[b, c] += FD_RELATIVE_STEP * cp
                else:
                    for k in range(n_pads):
                        step = FD_RELATIVE_STEP * S.pad_params[k, 1]
                        if c == 0:
                            step /= S.pad_params[k, 2]
                        J.pads[k, c] += step
                pad_films(J.journal, J.pads, om, S.pad_params, S.pad_bearing, S.pad_node_off,
                          S.pad_trig, S.pad_weights, J.pad_pert, J.pressure, W.pad_work,
                          J.fixed)
                for k in range(n_pads):
                    if kind == 0:
                        b = S.pad_bearing[k]
                        eps = J.journal[b, c] - W.journal[b, c]
                    else:
                        eps = J.pads[k, c] - W.pads[k, c]
                    for o in range(5):
                        d = (J.pad_pert[k, PAD_OUT[o]] - J.pad_base[k, PAD_OUT[o]]) / eps
                        if kind == 0:
                            J.Dr[k, o, c] = d
                        else:
                            J.Ds[k, o, c] = d
    if n_dmp > 0:
        J.dmp_base[:, :] = W.dmp_res
        J.dmp_fixed[:] = W.dmp_fixed
        damper_velocity_derivatives(W.housing, S.dmp_params, S.dmp_node_off, S.dmp_trig,
                                    S.dmp_weights, J.dmp_fixed, J.Ddv, J.dmp_pressure,
                                    W.dmp_work)
        for d in range(n_dmp):
            for o in range(2):
                J.Dd[d, o, 2] = J.Ddv[d, o, 0]
                J.Dd[d, o, 3] = J.Ddv[d, o, 1]
        for c in range(2):
            J.housing[:, :] = W.housing
            for d in range(n_dmp):
                J.housing[d, c] += FD_RELATIVE_STEP * S.dmp_params[d, 0]
            damper_films(J.housing, S.dmp_params, S.dmp_node_off, S.dmp_trig, S.dmp_weights,
                         J.dmp_pert, J.dmp_pressure, W.dmp_work, J.dmp_fixed)
            for d in range(n_dmp):
                eps = J.housing[d, c] - W.housing[d, c]
                for o in range(2):
                    J.Dd[d, o, c] = (J.dmp_pert[d, o] - J.dmp_base[d, o]) / eps


@njit
def assemble_jacobian(t, S, W, J, ctrl, hg):
    """Fill ``J.Jp``, ``J.Jv`` at the state of the last ``rhs`` call and ``J.Sinv`` for the
    stage equations with ``hg = h γ``."""
    nq = S.n_q
    n_pads = S.pad_dyn.shape[0]
    n_dmp = S.damper_dyn.shape[0]
    h0 = nq + 2 * n_pads
    nu = h0 + 2 * n_dmp
    ns2 = S.Tj.shape[0]
    _, om, _ = speed_at(t, ctrl)
    film_derivatives(om, S, W, J)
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
    for k in range(n_pads):
        b = S.pad_bearing[k]
        s = S.brg_support[b]
        d = S.brg_damper[b]
        pd = S.pad_dyn[k]
        ip = nq + 2 * k
        for o in range(5):
            for which in range(2):
                # derivative of pad output o w.r.t. u (which = 0) or v (which = 1)
                dx = J.Dr[k, o, 2 * which]
                dy = J.Dr[k, o, 2 * which + 1]
                for c in range(nu):
                    row[c] = 0.0
                for c in range(nq):
                    row[c] = dx * S.Tj[2 * s, c] + dy * S.Tj[2 * s + 1, c]
                if d >= 0:
                    row[h0 + 2 * d] -= dx
                    row[h0 + 2 * d + 1] -= dy
                row[ip] += J.Ds[k, o, 2 * which]
                row[ip + 1] += J.Ds[k, o, 2 * which + 1]
                target = Jp if which == 0 else Jv
                if o < 2:
                    F = Fp if which == 0 else Fv
                    for c in range(nu):
                        F[2 * s + o, c] += row[c]
                elif o == 2:
                    for c in range(nu):
                        target[ip + 1, c] += row[c] / pd[PD_M]
                elif o == 3:
                    for c in range(nu):
                        target[ip, c] += row[c] / pd[PD_I]
                elif d >= 0:
                    ih = h0 + 2 * d
                    m_h = S.damper_dyn[d, DD_MASS]
                    for c in range(nu):
                        target[ih, c] -= pd[PD_SIN] * row[c] / m_h
                        target[ih + 1, c] += pd[PD_COS] * row[c] / m_h
        Jp[ip, ip] -= pd[PD_KROT] / pd[PD_I]
        Jv[ip, ip] -= pd[PD_CROT] / pd[PD_I]
        Jp[ip + 1, ip + 1] -= pd[PD_KPIV] / pd[PD_M]
        Jv[ip + 1, ip + 1] -= pd[PD_CPIV] / pd[PD_M]
        if d >= 0:
            ih = h0 + 2 * d
            m_h = S.damper_dyn[d, DD_MASS]
            Jp[ih, ip + 1] += pd[PD_KPIV] * pd[PD_COS] / m_h
            Jp[ih + 1, ip + 1] += pd[PD_KPIV] * pd[PD_SIN] / m_h
            Jv[ih, ip + 1] += pd[PD_CPIV] * pd[PD_COS] / m_h
            Jv[ih + 1, ip + 1] += pd[PD_CPIV] * pd[PD_SIN] / m_h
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
                Jp[ih + a, ih + c] += J.Dd[d, a, c] / dd[DD_MASS]
                Jv[ih + a, ih + c] += J.Dd[d, a, 2 + c] / dd[DD_MASS]
            Jp[ih + a, ih + a] -= dd[DD_K] / dd[DD_MASS]
            Jv[ih + a, ih + a] -= dd[DD_C] / dd[DD_MASS]
    Sm = J.Sm
    for r in range(nu):
        for c in range(nu):
            Sm[r, c] = -hg * Jv[r, c] - hg * hg * Jp[r, c]
        Sm[r, r] += 1.0
    J.Sinv[:, :] = np.linalg.inv(Sm)


@njit
def solve_stage(J, hg, r, k, nu):
    """Solve ``(I − hγ J) k = r`` with the factor of :func:`assemble_jacobian`."""
    tmp = J.row
    for i in range(nu):
        acc = r[nu + i]
        for c in range(nu):
            acc += hg * J.Jp[i, c] * r[c]
        tmp[i] = acc
    for i in range(nu):
        acc = 0.0
        for c in range(nu):
            acc += J.Sinv[i, c] * tmp[c]
        k[nu + i] = acc
    for i in range(nu):
        k[i] = r[i] + hg * k[nu + i]


@njit
def jacobian_times(J, z, out, nu):
    """``out = J z`` with ``J = [[0, I], [J_p, J_v]]``."""
    for i in range(nu):
        out[i] = z[nu + i]
        acc = 0.0
        for c in range(nu):
            acc += J.Jp[i, c] * z[c] + J.Jv[i, c] * z[nu + c]
        out[nu + i] = acc
