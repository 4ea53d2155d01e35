"""Finite-element solution of the reduced Reynolds equation, eq (5) and eq (A4).

Both the tilting pad and the squeeze-film damper solve, on ``θ``, the ordinary differential
equation obtained from eq (2) with the axial profile ``p = p_θ (1 − |z̄|ⁿ)`` of eq (4):

    d/dθ (B1 h̄³/kx dp̃/dθ) − 3 (D/L)² h̄³/kz p̃ = B2 (½ ω ∂h̄/∂θ + ∂h̄/∂t)

written with dimensional time so that the same kernel serves the pad (``ω`` = shaft speed) and
the damper (``ω = 0``, eq (A4)).  ``p̃ = ω p̄`` is the pressure scaled by ``μ R² / C²``
(``p = p̃ μ R² / C²``, with ``C = Cp`` on a pad and ``C = Cd`` in a damper), ``B1`` and ``B2``
are those of eq (6).

Discretisation: ``n_el`` linear elements of equal size ``Δθ``.  On a pad, element coefficients
are the mean of the nodal values of ``h̄³/kx`` and ``h̄³/kz`` (the Ng–Pan–Elrod factors vary
along the film); the leakage term and the load use the consistent (``Δθ/6 [2 1; 1 2]``) element
matrices.  The laminar damper film integrates ``h̄³`` exactly over each element with ``h̄``
linear (:func:`assemble_laminar_matrix`): the nodal mean overestimates the ``h̄³`` of a thin
film and costs the 360° film a finer mesh for the same accuracy.  The weak form is

    Σ_e ∫ B1 a p̃' w' + 3 (D/L)² c p̃ w dθ = −B2 ∫ (½ ω h̄' + ∂h̄/∂t) w dθ

so a converging film (``h̄' < 0``) builds positive pressure.  A pad has ``p̃ = 0`` at its two
edges (eq (3)); a damper is periodic, ``p̃(0) = p̃(2π)``, ``p̃'(0) = p̃'(2π)`` (eq (A2) as fixed by
project conventions, docs/model.md), which gives a cyclic tridiagonal system.

Cavitation (``CAV_*``): the default is the Reynolds (Swift–Stieber) condition as the linear
complementarity problem ``p̃ ≥ 0``, ``A p̃ − b ≥ 0``, ``p̃ᵀ(A p̃ − b) = 0``, solved exactly by a
primal–dual active-set iteration (finite for the M-matrix ``A``); the Gümbel option solves the
unconstrained problem and integrates the positive part only; ``CAV_NONE`` keeps the full film.

``CAV_NO_REFORMATION`` is the Reynolds condition without re-formation: the complementarity
solution, then every node after the film's first rupture is held at ``p̃ = 0``
(:func:`hold_after_rupture`).  On a pad the film runs from the leading edge, so the first
interior node held at zero ends it and the rest of the pad to the trailing edge stays
ruptured; a 360° damper has no leading edge, so the pressure zone holding the peak pressure
stays and every other zone (a re-formed film) is held at zero.  Holding a node at zero cuts the
tridiagonal chain, so the kept zone's pressures are those of the complementarity solution, and
the held set is what the exact derivatives use.
"""

from __future__ import annotations

import numpy as np

from ._jit import njit

CAV_REYNOLDS = 0
CAV_GUMBEL = 1
CAV_NONE = 2
CAV_NO_REFORMATION = 3
CAVITATION_MODELS = {"reynolds": CAV_REYNOLDS, "gumbel": CAV_GUMBEL, "none": CAV_NONE,
                     "reynolds_no_reformation": CAV_NO_REFORMATION}

MAX_ACTIVE_SET_ITERATIONS = 100

# Layout of a film kernel's scratch ``work`` (rows × the longest film's nodes), shared by the
# pad and damper kernels: rows 0 … 7 are the workspace of :func:`solve_film` (rows 0 … 4 also
# the factors of :func:`factor_fixed_set`), then the nodal film fields
N_SOLVER_ROWS = 8
N_FACTOR_ROWS = 5
(WORK_H,        # h̄
 WORK_DH,       # ∂h̄/∂θ; in the derivative kernels, once the film is solved: a column ∂p̃/∂x
 WORK_HT,       # ∂h̄/∂t (1/s); in the derivative kernels, then: the nodal sensitivity of h̄
                # (a position input) or of ∂h̄/∂t (a rate input)
 WORK_IKX,      # 1/kx (the laminar damper: 1/12 for both directions)
 WORK_IKZ,      # 1/kz
 WORK_SUB,      # the tridiagonal film matrix of assemble_matrix …
 WORK_DIA,
 WORK_SUP,
 WORK_RHS,      # … and its load
 WORK_DU,       # d(h̄³/kx)/dh̄
 WORK_DV,       # d(h̄³/kz)/dh̄
 WORK_RATE,     # a nodal film rate being assembled into a load
 ) = range(N_SOLVER_ROWS, N_SOLVER_ROWS + 12)
N_WORK_ROWS = N_SOLVER_ROWS + 12
# rows of the nodal tables of both kernels: ``trig`` starts (cos θ, sin θ), the force weights
# start with those of (cos θ, sin θ)
T_COS, T_SIN = 0, 1
W_COS, W_SIN = 0, 1


def axial_factors(n: float) -> tuple[float, float, float]:
    """``(B1, B2, ∫(1 − |z̄|ⁿ) dz / L)`` of eqs (4), (6): the weights of the axial profile."""
    return (n + 4.0) / (n + 3.0), (n + 1.0) / n, n / (n + 1.0)


@njit
def assemble_matrix(h, ikx, ikz, dth, b1, axial, periodic, sub, dia, sup):
    """Assemble the global tridiagonal matrix of eq (5) of the film on all ``nn`` nodes.

    ``h``: ``h̄`` at the nodes; ``ikx, ikz``: ``1/kx``, ``1/kz`` at the nodes;
    ``axial = 3 (D/L)²``.  Row ``i`` reads ``sub[i] p[i-1] + dia[i] p[i] + sup[i] p[i+1]``
    (indices cyclic when ``periodic``); its load is :func:`assemble_load` of the film rate.
    """
    nn = h.shape[0]
    n_el = nn if periodic else nn - 1
    for i in range(nn):
        sub[i] = 0.0
        dia[i] = 0.0
        sup[i] = 0.0
    w6 = dth / 6.0
    for e in range(n_el):
        i = e
        j = e + 1 if e + 1 < nn else 0
        hi3 = h[i] * h[i] * h[i]
        hj3 = h[j] * h[j] * h[j]
        a = b1 * 0.5 * (hi3 * ikx[i] + hj3 * ikx[j]) / dth
        c = axial * 0.5 * (hi3 * ikz[i] + hj3 * ikz[j]) * w6
        dia[i] += a + 2.0 * c
        dia[j] += a + 2.0 * c
        sup[i] += -a + c
        sub[j] += -a + c


@njit
def assemble_laminar_matrix(h, dth, b1, axial, periodic, sub, dia, sup):
    """Assemble eq (5)'s matrix of a laminar film (``kx = kz = 12``) by exact element integrals.

    With ``h̄`` linear on each element, ``h̄ = h_i N_i + h_j N_j``, the element matrices are
    integrated exactly instead of averaging the nodal ``h̄³``: the flow coefficient
    ``B1/(12 Δθ) ∫₀¹ h̄³ ds = B1/(12 Δθ) (h_i³ + h_i² h_j + h_i h_j² + h_j³)/4`` and the leakage
    block ``3 (D/L)² Δθ/12 ∫₀¹ h̄³ N_a N_b ds`` (:func:`_leakage_integrals`).
    """
    nn = h.shape[0]
    n_el = nn if periodic else nn - 1
    for i in range(nn):
        sub[i] = 0.0
        dia[i] = 0.0
        sup[i] = 0.0
    fa = b1 / (12.0 * dth)
    fc = axial * dth / 12.0
    for e in range(n_el):
        i = e
        j = e + 1 if e + 1 < nn else 0
        hi = h[i]
        hj = h[j]
        a = fa * 0.25 * (hi * hi * hi + hi * hi * hj + hi * hj * hj + hj * hj * hj)
        c_ii, c_ij, c_jj = _leakage_integrals(hi, hj)
        dia[i] += a + fc * c_ii
        dia[j] += a + fc * c_jj
        sup[i] += -a + fc * c_ij
        sub[j] += -a + fc * c_ij


@njit
def _leakage_integrals(hi, hj):
    """``∫₀¹ h³ N_a N_b ds`` for ``h = hi (1 − s) + hj s``: ``(ii, ij, jj)``.

    From ``∫₀¹ (1 − s)ᵃ sᵇ ds = a! b!/(a + b + 1)!`` on the expanded cube; a constant ``h``
    gives the consistent ``h³ [1/3 1/6; 1/6 1/3]``.
    """
    hi2 = hi * hi
    hj2 = hj * hj
    c_ii = hi2 * hi / 6.0 + hi2 * hj / 10.0 + hi * hj2 / 20.0 + hj2 * hj / 60.0
    c_ij = (hi2 * hi + hj2 * hj) / 30.0 + (hi2 * hj + hi * hj2) / 20.0
    c_jj = hj2 * hj / 6.0 + hj2 * hi / 10.0 + hj * hi2 / 20.0 + hi2 * hi / 60.0
    return c_ii, c_ij, c_jj


@njit
def subtract_laminar_matrix_change(h, s_h, p, dth, b1, axial, periodic, rhs):
    """Subtract ``(∂A/∂x) p`` of :func:`assemble_laminar_matrix` from ``rhs``.

    ``h``: the nodal ``h̄``; ``s_h``: its change per unit input.  The element integrals are
    differentiated exactly in ``h_i`` and ``h_j``.
    """
    nn = p.shape[0]
    n_el = nn if periodic else nn - 1
    fa = b1 / (12.0 * dth)
    fc = axial * dth / 12.0
    for e in range(n_el):
        i = e
        j = e + 1 if e + 1 < nn else 0
        hi = h[i]
        hj = h[j]
        si = s_h[i]
        sj = s_h[j]
        hi2 = hi * hi
        hj2 = hj * hj
        hij = hi * hj
        da = fa * 0.25 * ((3.0 * hi2 + 2.0 * hij + hj2) * si + (hi2 + 2.0 * hij + 3.0 * hj2) * sj)
        dc_ii = (hi2 / 2.0 + hij / 5.0 + hj2 / 20.0) * si + (hi2 + hij) / 10.0 * sj \
            + hj2 / 20.0 * sj
        dc_ij = (hi2 / 10.0 + (2.0 * hij + hj2) / 20.0) * si \
            + (hj2 / 10.0 + (hi2 + 2.0 * hij) / 20.0) * sj
        dc_jj = (hj2 / 2.0 + hij / 5.0 + hi2 / 20.0) * sj + (hj2 + hij) / 10.0 * si \
            + hi2 / 20.0 * si
        off = -da + fc * dc_ij
        rhs[i] -= (da + fc * dc_ii) * p[i] + off * p[j]
        rhs[j] -= off * p[i] + (da + fc * dc_jj) * p[j]


@njit
def assemble_load(ht, dth, b2, periodic, rhs):
    """Assemble the load vector of eq (5) for the nodal film rate ``ht``.

    ``ht = ½ ω ∂h̄/∂θ + ∂h̄/∂t`` (1/s) at the nodes: wedge and squeeze terms (a damper and the
    velocity derivatives have ``ω = 0``, the rate alone).
    """
    nn = ht.shape[0]
    n_el = nn if periodic else nn - 1
    w6 = dth / 6.0
    for i in range(nn):
        rhs[i] = 0.0
    for e in range(n_el):
        j = e + 1 if e + 1 < nn else 0
        rhs[e] -= b2 * w6 * (2.0 * ht[e] + ht[j])
        rhs[j] -= b2 * w6 * (ht[e] + 2.0 * ht[j])


@njit
def subtract_matrix_change(du, dv, s_h, p, dth, b1, axial, periodic, rhs):
    """Subtract the first-order change of eq (5)'s matrix times ``p`` from ``rhs``.

    ``du``, ``dv``: ``d(h̄³/kx)/dh̄`` and ``d(h̄³/kz)/dh̄`` at the nodes; ``s_h``: the nodal
    change of ``h̄`` per unit input.  With the element coefficients of :func:`assemble_matrix`,
    this is the ``−(∂A/∂x) p`` of ``∂p/∂x = A⁻¹ (∂b/∂x − (∂A/∂x) p)``.
    """
    nn = p.shape[0]
    n_el = nn if periodic else nn - 1
    w6 = dth / 6.0
    for e in range(n_el):
        j = e + 1 if e + 1 < nn else 0
        da = b1 * 0.5 * (du[e] * s_h[e] + du[j] * s_h[j]) / dth
        dc = axial * 0.5 * (dv[e] * s_h[e] + dv[j] * s_h[j]) * w6
        rhs[e] -= (da + 2.0 * dc) * p[e] + (-da + dc) * p[j]
        rhs[j] -= (-da + dc) * p[e] + (da + 2.0 * dc) * p[j]


@njit
def factor_fixed_set(sub, dia, sup, fixed, periodic, fac):
    """Factor the film system with the nodes of ``fixed`` held at zero.

    Factor the film system with the nodes of ``fixed`` held at ``p̃ = 0`` for repeated
    solves (:func:`solve_factored`); ``fac`` is ``(5, nn)``.

    Rows: masked sub-diagonal, Thomas pivots ``1/(d_i − a_i c'_{i−1})``, ``c'_i``, and for a
    periodic film the Sherman–Morrison vector ``z`` with ``fac[4, :2] = (β/γ, 1/(1 + z₀ +
    β z_{n−1}/γ))``.
    """
    n = dia.shape[0]
    a = fac[0]
    m = fac[1]
    cp = fac[2]
    beta = 0.0 if fixed[0] else sub[0]
    alpha = 0.0 if fixed[n - 1] else sup[n - 1]
    gamma = -1.0 if fixed[0] else -dia[0]
    for i in range(n):
        if fixed[i]:
            a[i] = 0.0
            d = 1.0
            c = 0.0
        else:
            a[i] = sub[i]
            d = dia[i]
            c = sup[i]
        if periodic and i == 0:
            d -= gamma
        if periodic and i == n - 1:
            d -= alpha * beta / gamma
        if i == 0:
            m[0] = 1.0 / d
        else:
            m[i] = 1.0 / (d - a[i] * cp[i - 1])
        cp[i] = c * m[i]
    if periodic:
        z = fac[3]
        z[0] = gamma * m[0]
        for i in range(1, n):
            u = alpha if i == n - 1 else 0.0
            z[i] = (u - a[i] * z[i - 1]) * m[i]
        for i in range(n - 2, -1, -1):
            z[i] -= cp[i] * z[i + 1]
        fac[4, 0] = beta / gamma
        fac[4, 1] = 1.0 / (1.0 + z[0] + beta * z[n - 1] / gamma)


@njit
def solve_factored(fac, rhs, fixed, periodic, x):
    """Solve with the factors of :func:`factor_fixed_set`.

    Solve with the factors of :func:`factor_fixed_set` (``rhs`` of fixed nodes ignored):
    with the final set of :func:`solve_film` this is the exact derivative of its solution
    along a change of the system.
    """
    n = rhs.shape[0]
    a = fac[0]
    m = fac[1]
    cp = fac[2]
    x[0] = 0.0 if fixed[0] else rhs[0] * m[0]
    for i in range(1, n):
        r = 0.0 if fixed[i] else rhs[i]
        x[i] = (r - a[i] * x[i - 1]) * m[i]
    for i in range(n - 2, -1, -1):
        x[i] -= cp[i] * x[i + 1]
    if periodic:
        z = fac[3]
        f = (x[0] + fac[4, 0] * x[n - 1]) * fac[4, 1]
        for i in range(n):
            x[i] -= f * z[i]
    for i in range(n):
        if fixed[i]:
            x[i] = 0.0


@njit
def solve_tridiagonal(sub, dia, sup, rhs, x, work):
    """Thomas algorithm for a tridiagonal system (no pivoting: the film matrix is SPD)."""
    n = dia.shape[0]
    work[0] = sup[0] / dia[0]
    x[0] = rhs[0] / dia[0]
    for i in range(1, n):
        m = 1.0 / (dia[i] - sub[i] * work[i - 1])
        work[i] = sup[i] * m
        x[i] = (rhs[i] - sub[i] * x[i - 1]) * m
    for i in range(n - 2, -1, -1):
        x[i] -= work[i] * x[i + 1]


@njit
def solve_cyclic(sub, dia, sup, rhs, x, work, z, u, dmod):
    """Cyclic tridiagonal solve by the Sherman–Morrison correction of two Thomas solves.

    The corners are ``A[0, n-1] = sub[0]`` and ``A[n-1, 0] = sup[n-1]``.
    """
    n = dia.shape[0]
    beta = sub[0]
    alpha = sup[n - 1]
    gamma = -dia[0]
    for i in range(n):
        dmod[i] = dia[i]
        u[i] = 0.0
    dmod[0] = dia[0] - gamma
    dmod[n - 1] = dia[n - 1] - alpha * beta / gamma
    u[0] = gamma
    u[n - 1] = alpha
    solve_tridiagonal(sub, dmod, sup, rhs, x, work)
    solve_tridiagonal(sub, dmod, sup, u, z, work)
    fact = (x[0] + beta * x[n - 1] / gamma) / (1.0 + z[0] + beta * z[n - 1] / gamma)
    for i in range(n):
        x[i] -= fact * z[i]


@njit
def _solve_masked(sub, dia, sup, rhs, fixed, periodic, p, w_sub, w_dia, w_sup, w_rhs, work,
                  z, u, dmod):
    """Solve the system with the rows of ``fixed`` nodes replaced by ``p = 0``."""
    n = dia.shape[0]
    # a periodic film with a node held at zero is an open chain starting after that node:
    # rotate it and solve one tridiagonal system instead of the cyclic one
    start = 0
    if periodic:
        for i in range(n):
            if fixed[i]:
                start = i
                break
        else:
            start = -1
    for i in range(n):
        j = i + start if i + start < n else i + start - n
        if start < 0:
            j = i
        if fixed[j]:
            w_sub[i] = 0.0
            w_dia[i] = 1.0
            w_sup[i] = 0.0
            w_rhs[i] = 0.0
        else:
            w_sub[i] = sub[j]
            w_dia[i] = dia[j]
            w_sup[i] = sup[j]
            w_rhs[i] = rhs[j]
    if start < 0:
        solve_cyclic(w_sub, w_dia, w_sup, w_rhs, p, work, z, u, dmod)
    elif start == 0:  # an open film, or a periodic one held at node 0: no rotation
        solve_tridiagonal(w_sub, w_dia, w_sup, w_rhs, p, work)
    else:
        solve_tridiagonal(w_sub, w_dia, w_sup, w_rhs, z, work)
        for i in range(n):
            j = i + start if i + start < n else i + start - n
            p[j] = z[i]
    for i in range(n):
        if fixed[i]:
            p[i] = 0.0


@njit
def no_positive_load(rhs, periodic):
    """Tell whether no free node (the pad edges are held) is loaded towards positive pressure."""
    n = rhs.shape[0]
    lo = 0 if periodic else 1
    hi = n if periodic else n - 1
    for i in range(lo, hi):
        if rhs[i] > 0.0:
            return False
    return True


@njit
def set_unloaded(rhs, periodic, p, fixed):
    """Set the solution of a film without positive load on an M-matrix: ``p̃ = 0``.

    The film matrix is an M-matrix (``A⁻¹ ≥ 0``), so a load with no positive entry has the
    complementarity solution ``p̃ = 0`` (and the unconstrained one ``≤ 0``, clipped to 0).
    Nodes without load (a film at rest) are left free in ``fixed``, so that the derivatives
    taken with this set keep the squeeze film of the first motion.
    """
    n = rhs.shape[0]
    for i in range(n):
        p[i] = 0.0
        fixed[i] = rhs[i] < 0.0 or (not periodic and (i == 0 or i == n - 1))


@njit
def _no_pressure(sup, rhs, periodic):
    """Tell whether the film carries no pressure at all.

    True when no free node is loaded towards positive pressure and the system is an
    M-matrix (non-positive off-diagonals), i.e. the film carries no pressure at all.
    """
    if not no_positive_load(rhs, periodic):
        return False
    for i in range(rhs.shape[0] if periodic else rhs.shape[0] - 1):
        if sup[i] > 0.0:
            return False
    return True


@njit
def solve_film(sub, dia, sup, rhs, periodic, cavitation, p, fixed, ws):
    """Solve the assembled film system for ``p̃`` with the chosen cavitation model.

    The two end nodes of a non-periodic (pad) film are the Dirichlet edges ``p̃ = 0``.
    ``fixed`` (bool, ``nn``) is the starting guess of the cavitated set (the result of the
    previous call on this film: a warm start) and is overwritten with the final set of nodes
    held at ``p̃ = 0``.  The active-set iteration ends at the unique solution of the
    complementarity problem whatever the start, so the warm start only saves iterations.
    ``ws`` is an ``(8, nn)`` workspace.  Returns the number of active-set
    iterations (0 without cavitation), or ``-1`` if the iteration did not settle.
    """
    n = dia.shape[0]
    w_sub, w_dia, w_sup, w_rhs, work, z, u, dmod = ws[0], ws[1], ws[2], ws[3], ws[4], ws[5], \
        ws[6], ws[7]
    if cavitation != CAV_NONE and _no_pressure(sup, rhs, periodic):
        set_unloaded(rhs, periodic, p, fixed)
        return 0
    complementarity = cavitation == CAV_REYNOLDS or cavitation == CAV_NO_REFORMATION
    if not complementarity:
        for i in range(n):
            fixed[i] = False
    if not periodic:
        fixed[0] = True
        fixed[n - 1] = True
    _solve_masked(sub, dia, sup, rhs, fixed, periodic, p, w_sub, w_dia, w_sup, w_rhs, work, z,
                  u, dmod)
    if not complementarity:
        if cavitation == CAV_GUMBEL:
            for i in range(n):
                if p[i] < 0.0:
                    p[i] = 0.0
        return 0
    for it in range(1, MAX_ACTIVE_SET_ITERATIONS + 1):
        changed = False
        for i in range(n):
            if not periodic and (i == 0 or i == n - 1):
                continue
            if fixed[i]:
                im = i - 1 if i > 0 else n - 1
                ip = i + 1 if i < n - 1 else 0
                lam = dia[i] * p[i] - rhs[i]
                if periodic or i > 0:
                    lam += sub[i] * p[im]
                if periodic or i < n - 1:
                    lam += sup[i] * p[ip]
                if lam < 0.0:
                    fixed[i] = False
                    changed = True
            elif p[i] < 0.0:
                fixed[i] = True
                changed = True
        if not changed:
            if cavitation == CAV_NO_REFORMATION:
                hold_after_rupture(p, fixed, periodic)
            return it
        _solve_masked(sub, dia, sup, rhs, fixed, periodic, p, w_sub, w_dia, w_sup, w_rhs, work,
                      z, u, dmod)
    return -1


@njit
def hold_after_rupture(p, fixed, periodic):
    """Hold at ``p̃ = 0`` every node after the film's first rupture (no re-formation).

    ``p``, ``fixed``: a complementarity solution and its set of nodes held at zero.  An open
    (pad) film from its leading edge (node 0): from the first interior node in ``fixed`` to the
    trailing edge.  A periodic (damper) film: every node outside the contiguous free zone that
    holds the largest pressure (all of them if no node carries pressure).
    """
    n = p.shape[0]
    if not periodic:
        cut = n
        for i in range(1, n - 1):
            if fixed[i]:
                cut = i
                break
        for i in range(cut, n):
            p[i] = 0.0
            fixed[i] = True
        return
    peak = -1
    any_held = False
    for i in range(n):
        any_held = any_held or fixed[i]
        if not fixed[i] and p[i] > 0.0 and (peak < 0 or p[i] > p[peak]):
            peak = i
    if not any_held:
        return  # the whole ring is one free zone
    if peak < 0:
        for i in range(n):
            p[i] = 0.0
            fixed[i] = True
        return
    # the free zone around the peak: walk forward and back to the first held node
    last = peak
    for step in range(1, n):
        j = (peak + step) % n
        if fixed[j]:
            break
        last = j
    first = peak
    for step in range(1, n):
        j = (peak - step) % n
        if fixed[j]:
            break
        first = j
    i = (last + 1) % n
    while i != first:
        p[i] = 0.0
        fixed[i] = True
        i = (i + 1) % n


class FilmKernel:
    """Flat arrays describing a batch of films for the compiled kernels.

    The part common to :class:`.tilting_pad.PadFilmKernel` and
    :class:`.squeeze_film.DamperFilmKernel`: ``params`` (a row of ``n_params`` per film),
    ``node_off`` (film ``k`` owns nodes ``node_off[k]:node_off[k+1]``), the contiguous nodal
    tables ``trig`` and ``weights`` (per film ``(rows, nn)``: trigonometric values and force
    weights of :func:`element_weights`), the scratch ``work`` (rows ``WORK_*``) and the
    cavitated-set flags ``fixed`` of every node.  ``theta`` are the node angles (rad) and
    ``pressure_unit`` the ``μ R²/C²`` (Pa) that turns a film's ``p̃`` into a pressure.
    """

    def __init__(self, params: list[list[float]], n_params: int, trig: list[np.ndarray],
                 weights: list[np.ndarray], theta: list[np.ndarray],
                 pressure_unit: list[float]):
        offs = np.cumsum([0] + [t.shape[1] for t in trig]).astype(np.int64)
        self.n_films = len(params)
        self.params = np.array(params, dtype=float).reshape(-1, n_params)
        self.node_off = offs
        self.trig = _concat_nodes(trig)
        self.weights = _concat_nodes(weights)
        self.work, self.fixed = scratch(offs, N_WORK_ROWS)
        self.slices = [slice(int(offs[k]), int(offs[k + 1])) for k in range(self.n_films)]
        self.theta = theta
        self._pressure_unit = pressure_unit

    def buffers(self, n_results: int) -> tuple[np.ndarray, np.ndarray]:
        """Zeroed kernel outputs: the result table ``(n_films, n_results)`` and nodal ``p̃``."""
        return np.zeros((self.n_films, n_results)), np.zeros(self.node_off[-1])

    def pressures(self, pressure: np.ndarray) -> list[np.ndarray]:
        """Nodal pressure (Pa) of every film from the kernel's nodal ``p̃``."""
        return [pressure[s] * u for s, u in zip(self.slices, self._pressure_unit, strict=True)]


def scratch(node_off: np.ndarray, n_work: int) -> tuple[np.ndarray, np.ndarray]:
    """Scratch ``work`` of ``n_work`` rows as long as the longest film, and node flags.

    The flags (``fixed``) hold the cavitated set of every node of the batch ``node_off``.
    """
    max_nn = int(np.max(np.diff(node_off))) if len(node_off) > 1 else 1
    return np.zeros((n_work, max_nn)), np.zeros(max(int(node_off[-1]), 1), dtype=np.bool_)


def _concat_nodes(blocks: list[np.ndarray]) -> np.ndarray:
    return np.ascontiguousarray(np.concatenate(blocks, axis=1)) if blocks else np.zeros((1, 0))


def element_weights(theta: np.ndarray, funcs: list, periodic: bool) -> np.ndarray:
    """Exact integrals ``∫ N_i(θ) g(θ) dθ`` of the nodal hat functions against each ``g``.

    Returns ``(len(funcs), nn)``: the force of a nodal pressure field ``p`` is ``W @ p``.
    """
    xg, wg = np.polynomial.legendre.leggauss(8)
    nn = len(theta)
    n_el = nn if periodic else nn - 1
    dth = theta[1] - theta[0]
    out = np.zeros((len(funcs), nn))
    for e in range(n_el):
        t0 = theta[0] + e * dth
        s = 0.5 * (xg + 1.0)
        t = t0 + s * dth
        j = (e + 1) % nn
        for k, g in enumerate(funcs):
            gv = g(t) * wg * 0.5 * dth
            out[k, e] += np.sum(gv * (1.0 - s))
            out[k, j] += np.sum(gv * s)
    return out
