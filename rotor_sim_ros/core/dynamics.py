"""Right-hand side of the system equations of motion, eq (23), as one compiled kernel.

State ``y = [u, u̇]`` with ``u = [q, (δ, γ) per pad, (x_sd, y_sd) per damper]``.  The pad film
kernel also holds the fixed lobes of the journal bearings (:mod:`.journal_bearing`) after the
pads: films without degrees of freedom, their ``(δ, γ)`` held at zero.  ``q`` are the
structural coordinates of the linear rotor: its physical DOFs (``q = u_s``) or the coordinates
of a reduced basis ``u_s = T q`` (:mod:`.reduction`); the kernel only sees the matrices

    q̈ = −A_K q − (A_C + Ω A_G) q̇ + g a_g + B_j f_j + B_u f_u

with ``A_K = M⁻¹K``, ``A_C = M⁻¹C``, ``A_G = M⁻¹G``, ``a_g`` the acceleration of a unit-gravity
load, ``B_j`` the inputs of the support-node forces ``f_j`` (film bearings and linear bearings)
and ``B_u`` of the unbalance forces.  ``T_j`` gives the support-node displacements ``T_j q``.
Faults (:mod:`.fault_kernels`) add their forces to ``q̈``, offset bearing housings and damage
pads (:mod:`.pad_damage`: a pad's wear and film share in its film, ``k_piv`` times the damaged
pivot's factor wherever it appears below) and dampers (:mod:`.damper_faults`: the film force
times the starved film's factor, a lock's ``−k_ℓ (x_sd − x_ℓ) − c_ℓ ẋ_sd`` on the housing).

Pads (eq (24)) with their body forces: ``I_pad δ̈ = M_p − c_rot δ̇ − k_rot δ + m_pad (d × b)``
and ``m_pad γ̈ = F_p − c_piv γ̇ − k_piv γ + m_pad b·e_r``, where ``d`` is the pad's centre of
mass relative to its pivot point, ``e_r``/``e_t`` the radial/tangential unit vectors at the
pivot angle and ``b = −g ŷ − a_h`` the body force per unit mass in the housing's frame: the
pad's weight (``pad_weight``) and the inertial force of the housing's acceleration ``a_h``
(``housing_acceleration``); the paper's eq (23) has neither (``b = 0``).  A housing in a
damper, with ``m_t = Σ m_pad e_t e_tᵀ`` the pads' tangential inertia it carries when
``housing_acceleration`` is on:

    (m_h I + m_t) a_h = F_sfd + Σ_pads [(k_piv γ + c_piv γ̇) e_r + (F_t − m_pad g ŷ·e_t) e_t]
                        − k_c x_sd − c_c ẋ_sd − m_h g ŷ

(the weight term with ``pad_weight`` only): the pivot carries each pad's radial force through
its spring and its tangential force rigidly.
Unbalance ``U`` at phase ``φ_k`` on a rotor turned by ``φ(t)``:
``f_u = U (Ω² cos(φ + φ_k) + Ω̇ sin(φ + φ_k), Ω² sin(φ + φ_k) − Ω̇ cos(φ + φ_k))``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ._jit import njit
from .damper_faults import DF_CLOCK, DF_FX, DF_FY, DF_KLOCK, healthy_dampers
from .fault_kernels import N_FAULT_DOFS, N_FAULT_RESULTS, fault_forces, fault_offsets
from .film import N_WORK_ROWS, scratch
from .pad_damage import DMG_KPIV, DMG_SHARE, healthy_damage
from .speed import speed_at
from .squeeze_film import (
    D_CD,
    D_CONTACT,
    D_SOLID,
    DAMPER_FX,
    DAMPER_FY,
    DAMPER_HMIN,
    N_DAMPER_RESULTS,
    damper_films,
)
from .tilting_pad import (
    N_PAD_RESULTS,
    P_CONTACT,
    P_CP,
    P_SOLID,
    PAD_FP,
    PAD_FT,
    PAD_FX,
    PAD_FY,
    PAD_HMIN,
    PAD_MP,
    pad_films,
)

# pad dynamic parameters: columns of SystemArrays.pad_dyn
# (PD_WEIGHT, PD_HACC: 1 when the pad's weight / the housing's acceleration act on it;
# PD_DX, PD_DY: its centre of mass relative to the pivot point, m)
(PD_I, PD_M, PD_KROT, PD_CROT, PD_KPIV, PD_CPIV, PD_COS, PD_SIN, PD_WEIGHT, PD_HACC, PD_DX,
 PD_DY) = range(12)
N_PAD_DYN = 12
# damper dynamic parameters: columns of SystemArrays.damper_dyn (DD_AXX … DD_AYY: the inverse
# of the housing's mass matrix m_h I + m_t, symmetric)
DD_MASS, DD_K, DD_C, DD_SUPPORT, DD_AXX, DD_AXY, DD_AYY = range(7)
N_DAMPER_DYN = 7


class SystemArrays(NamedTuple):
    """Constant arrays of the assembled system (see module docstring)."""

    n_q: int
    AK: np.ndarray
    AC: np.ndarray
    AG: np.ndarray
    ag: np.ndarray
    Bj: np.ndarray
    Tj: np.ndarray
    Bu: np.ndarray
    gravity: float
    brg_support: np.ndarray      # support index of each film bearing (pads, then journals)
    brg_damper: np.ndarray       # damper index of each bearing, −1 if its housing is fixed
    pad_dyn: np.ndarray          # (n_pads, N_PAD_DYN), the films with DOFs come first
    damper_dyn: np.ndarray       # (n_dampers, N_DAMPER_DYN)
    lin_support: np.ndarray      # support index of each linear bearing
    lin_kc: np.ndarray           # (n_lin, 8): kxx kxy kyx kyy cxx cxy cyx cyy
    # pad-film kernel constants
    pad_params: np.ndarray
    pad_bearing: np.ndarray
    pad_node_off: np.ndarray
    pad_trig: np.ndarray
    pad_weights: np.ndarray
    # damper-film kernel constants
    dmp_params: np.ndarray
    dmp_node_off: np.ndarray
    dmp_trig: np.ndarray
    dmp_weights: np.ndarray
    # faults (:mod:`.fault_kernels`)
    flt_kind: np.ndarray
    flt_par: np.ndarray
    flt_sev: np.ndarray
    flt_T: np.ndarray
    flt_B: np.ndarray
    flt_K: np.ndarray
    flt_G: np.ndarray
    flt_sup: np.ndarray
    flt_pad: np.ndarray


class Workspace(NamedTuple):
    """Scratch arrays reused by every evaluation (one set per integrator)."""

    journal: np.ndarray
    pads: np.ndarray
    housing: np.ndarray
    pad_res: np.ndarray
    dmp_res: np.ndarray
    pad_pressure: np.ndarray
    dmp_pressure: np.ndarray
    pad_work: np.ndarray
    pad_fixed: np.ndarray
    dmp_work: np.ndarray
    dmp_fixed: np.ndarray
    js: np.ndarray
    jv: np.ndarray
    fj: np.ndarray
    fu: np.ndarray
    fq: np.ndarray          # fault accelerations of the structural coordinates
    offs: np.ndarray        # (n_supports, 2) housing offsets
    flt_res: np.ndarray     # (n_faults, N_FAULT_RESULTS)
    flt_u: np.ndarray
    flt_v: np.ndarray
    flt_f: np.ndarray
    flt_d: np.ndarray
    flt_dv: np.ndarray
    flt_bd: np.ndarray      # (n_q, 8) scratch of the faults' Jacobian
    flt_bdv: np.ndarray
    pad_dmg: np.ndarray     # (n_pads, N_PAD_DAMAGE) the pads' damage state (:mod:`.pad_damage`)
    dmp_dmg: np.ndarray     # (n_dampers, N_DAMPER_DAMAGE) the dampers' (:mod:`.damper_faults`)


@njit
def contact_margin(h_min, threshold, clearance, solid):
    """Return a film's margin to a failure, in clearances: ``≤ 0`` stops the integrator.

    Where contact stops the run, the film's distance to its contact threshold; where contact
    is a state (``solid``), the surfaces may overlap, and only an overlap deeper than a whole
    clearance — no contact does that — is a failure (a numerical blow-up).
    """
    if solid > 0.0:
        return (h_min + clearance) / clearance
    return (h_min - threshold) / clearance


@njit
def rhs(t, y, dy, S, W, ctrl, unb):
    """Evaluate ``dy = f(t, y)`` of eq (23).

    Evaluate ``dy = f(t, y)`` of eq (23); returns the smallest margin over all pads and
    dampers (:func:`contact_margin`): ``≤ 0`` when a film has closed to its contact threshold
    and contact stops the run, or has overlapped by a clearance where contact is a state.

    ``ctrl`` is the speed segment (:func:`.speed.speed_at`); ``unb[k] = (U, φ_k)`` of each
    unbalance.
    Film results stay in ``W.pad_res`` / ``W.dmp_res`` for the caller to record.
    """
    nq = S.n_q
    n_pads = S.pad_dyn.shape[0]
    n_films = S.pad_params.shape[0]
    n_dmp = S.damper_dyn.shape[0]
    nu = nq + 2 * n_pads + 2 * n_dmp
    phi, om, omd = speed_at(t, ctrl)
    # support-node displacements and velocities
    ns2 = S.Tj.shape[0]
    for r in range(ns2):
        a = 0.0
        b = 0.0
        for c in range(nq):
            a += S.Tj[r, c] * y[c]
            b += S.Tj[r, c] * y[nu + c]
        W.js[r] = a
        W.jv[r] = b
        W.fj[r] = 0.0
    h0 = nq + 2 * n_pads
    fault_offsets(t, S, W)
    # journal relative to its housing (and the housing's offset from the bearing line)
    for b in range(S.brg_support.shape[0]):
        s = S.brg_support[b]
        d = S.brg_damper[b]
        hx = W.offs[s, 0]
        hy = W.offs[s, 1]
        hvx = 0.0
        hvy = 0.0
        if d >= 0:
            hx += y[h0 + 2 * d]
            hy += y[h0 + 2 * d + 1]
            hvx = y[nu + h0 + 2 * d]
            hvy = y[nu + h0 + 2 * d + 1]
        W.journal[b, 0] = W.js[2 * s] - hx
        W.journal[b, 1] = W.js[2 * s + 1] - hy
        W.journal[b, 2] = W.jv[2 * s] - hvx
        W.journal[b, 3] = W.jv[2 * s + 1] - hvy
    for k in range(n_pads):
        W.pads[k, 0] = y[nq + 2 * k]
        W.pads[k, 1] = y[nq + 2 * k + 1]
        W.pads[k, 2] = y[nu + nq + 2 * k]
        W.pads[k, 3] = y[nu + nq + 2 * k + 1]
    for d in range(n_dmp):
        W.housing[d, 0] = y[h0 + 2 * d]
        W.housing[d, 1] = y[h0 + 2 * d + 1]
        W.housing[d, 2] = y[nu + h0 + 2 * d]
        W.housing[d, 3] = y[nu + h0 + 2 * d + 1]
    hmin = 1e300
    if n_films > 0:
        pad_films(W.journal, W.pads, om, S.pad_params, S.pad_bearing, S.pad_node_off, S.pad_trig,
                  S.pad_weights, W.pad_dmg, W.pad_res, W.pad_pressure, W.pad_work, W.pad_fixed)
        for k in range(n_films):
            if W.pad_dmg[k, DMG_SHARE] == 0.0:
                continue  # a missing pad: no film to close
            rel = contact_margin(W.pad_res[k, PAD_HMIN], S.pad_params[k, P_CONTACT],
                                 S.pad_params[k, P_CP], S.pad_params[k, P_SOLID])
            if rel < hmin:
                hmin = rel
    if n_dmp > 0:
        damper_films(W.housing, S.dmp_params, S.dmp_node_off, S.dmp_trig, S.dmp_weights,
                     W.dmp_dmg, W.dmp_res, W.dmp_pressure, W.dmp_work, W.dmp_fixed)
        for d in range(n_dmp):
            rel = contact_margin(W.dmp_res[d, DAMPER_HMIN], S.dmp_params[d, D_CONTACT],
                                 S.dmp_params[d, D_CD], S.dmp_params[d, D_SOLID])
            if rel < hmin:
                hmin = rel
    # support forces: pad and lobe films on the journal, linear bearings
    for k in range(n_films):
        s = S.brg_support[S.pad_bearing[k]]
        W.fj[2 * s] += W.pad_res[k, PAD_FX]
        W.fj[2 * s + 1] += W.pad_res[k, PAD_FY]
    for i in range(S.lin_support.shape[0]):
        s = S.lin_support[i]
        x = W.js[2 * s] - W.offs[s, 0]
        yy = W.js[2 * s + 1] - W.offs[s, 1]
        vx = W.jv[2 * s]
        vy = W.jv[2 * s + 1]
        kc = S.lin_kc[i]
        W.fj[2 * s] -= kc[0] * x + kc[1] * yy + kc[4] * vx + kc[5] * vy
        W.fj[2 * s + 1] -= kc[2] * x + kc[3] * yy + kc[6] * vx + kc[7] * vy
    om2 = om * om
    for i in range(unb.shape[0]):
        ang = phi + unb[i, 1]
        ca = math.cos(ang)
        sa = math.sin(ang)
        W.fu[2 * i] = unb[i, 0] * (om2 * ca + omd * sa)
        W.fu[2 * i + 1] = unb[i, 0] * (om2 * sa - omd * ca)
    fault_forces(t, phi, om, y, nq, nu, S, W)
    # structural coordinates
    for r in range(nq):
        dy[r] = y[nu + r]
        acc = S.gravity * S.ag[r] + W.fq[r]
        for c in range(nq):
            acc -= S.AK[r, c] * y[c] + (S.AC[r, c] + om * S.AG[r, c]) * y[nu + c]
        for c in range(ns2):
            acc += S.Bj[r, c] * W.fj[c]
        for c in range(2 * unb.shape[0]):
            acc += S.Bu[r, c] * W.fu[c]
        dy[nu + r] = acc
    # housings first: the pads ride on them
    for d in range(n_dmp):
        dd = S.damper_dyn[d]
        i = h0 + 2 * d
        dy[i] = y[nu + i]
        dy[i + 1] = y[nu + i + 1]
        kd = dd[DD_K] + W.dmp_dmg[d, DF_KLOCK]
        cd = dd[DD_C] + W.dmp_dmg[d, DF_CLOCK]
        fx = W.dmp_res[d, DAMPER_FX] - kd * y[i] - cd * y[nu + i] + W.dmp_dmg[d, DF_FX]
        fy = W.dmp_res[d, DAMPER_FY] - kd * y[i + 1] - cd * y[nu + i + 1] \
            - dd[DD_MASS] * S.gravity + W.dmp_dmg[d, DF_FY]
        for k in range(n_pads):
            if S.brg_damper[S.pad_bearing[k]] != d:
                continue
            pd = S.pad_dyn[k]
            j = nq + 2 * k
            fr = pd[PD_KPIV] * W.pad_dmg[k, DMG_KPIV] * y[j + 1] + pd[PD_CPIV] * y[nu + j + 1]
            ft = W.pad_res[k, PAD_FT] - pd[PD_WEIGHT] * pd[PD_M] * S.gravity * pd[PD_COS]
            fx += fr * pd[PD_COS] - ft * pd[PD_SIN]
            fy += fr * pd[PD_SIN] + ft * pd[PD_COS]
        dy[nu + i] = dd[DD_AXX] * fx + dd[DD_AXY] * fy
        dy[nu + i + 1] = dd[DD_AXY] * fx + dd[DD_AYY] * fy
    # pads
    for k in range(n_pads):
        pd = S.pad_dyn[k]
        i = nq + 2 * k
        bx = 0.0
        by = -pd[PD_WEIGHT] * S.gravity
        d = S.brg_damper[S.pad_bearing[k]]
        if pd[PD_HACC] > 0.0 and d >= 0:
            bx -= dy[nu + h0 + 2 * d]
            by -= dy[nu + h0 + 2 * d + 1]
        m = pd[PD_M]
        dy[i] = y[nu + i]
        dy[i + 1] = y[nu + i + 1]
        dy[nu + i] = (W.pad_res[k, PAD_MP] - pd[PD_CROT] * y[nu + i] - pd[PD_KROT] * y[i]
                      + m * (pd[PD_DX] * by - pd[PD_DY] * bx)) / pd[PD_I]
        dy[nu + i + 1] = (W.pad_res[k, PAD_FP] - pd[PD_CPIV] * y[nu + i + 1]
                          - pd[PD_KPIV] * W.pad_dmg[k, DMG_KPIV] * y[i + 1]
                          + m * (bx * pd[PD_COS] + by * pd[PD_SIN])) / m
    return hmin


def pad_weight_loads(S: SystemArrays, gravity: float
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return the static loads of the pads' weight (``b = −g ŷ`` in :func:`rhs`), per pad.

    ``(Q_δ, Q_γ, F_t)``: the generalised forces on the tilt (N·m) and the radial DOF (N), and
    the tangential force the pivot carries to the housing (N); zero where ``pad_weight`` is off.
    """
    pd = S.pad_dyn
    mg = pd[:, PD_WEIGHT] * pd[:, PD_M] * gravity
    return -mg * pd[:, PD_DX], -mg * pd[:, PD_SIN], -mg * pd[:, PD_COS]


def make_workspace(S: SystemArrays, n_unbalance: int) -> Workspace:
    """Allocate the scratch arrays for system ``S``."""
    n_films = S.pad_params.shape[0]
    n_dmp = S.damper_dyn.shape[0]
    pad_work, pad_fixed = scratch(S.pad_node_off, N_WORK_ROWS)
    dmp_work, dmp_fixed = scratch(S.dmp_node_off, N_WORK_ROWS)
    return Workspace(
        journal=np.zeros((S.brg_support.shape[0], 4)), pads=np.zeros((n_films, 4)),
        housing=np.zeros((n_dmp, 4)), pad_res=np.zeros((n_films, N_PAD_RESULTS)),
        dmp_res=np.zeros((n_dmp, N_DAMPER_RESULTS)),
        pad_pressure=np.zeros(max(int(S.pad_node_off[-1]), 1)),
        dmp_pressure=np.zeros(max(int(S.dmp_node_off[-1]), 1)),
        pad_work=pad_work, pad_fixed=pad_fixed, dmp_work=dmp_work, dmp_fixed=dmp_fixed,
        js=np.zeros(S.Tj.shape[0]), jv=np.zeros(S.Tj.shape[0]), fj=np.zeros(S.Tj.shape[0]),
        fu=np.zeros(2 * n_unbalance), fq=np.zeros(S.n_q), offs=np.zeros((S.Tj.shape[0] // 2, 2)),
        flt_res=np.zeros((S.flt_kind.shape[0], N_FAULT_RESULTS)), flt_u=np.zeros(N_FAULT_DOFS),
        flt_v=np.zeros(N_FAULT_DOFS), flt_f=np.zeros(N_FAULT_DOFS),
        flt_d=np.zeros((N_FAULT_DOFS, N_FAULT_DOFS)),
        flt_dv=np.zeros((N_FAULT_DOFS, N_FAULT_DOFS)), flt_bd=np.zeros((S.n_q, N_FAULT_DOFS)),
        flt_bdv=np.zeros((S.n_q, N_FAULT_DOFS)), pad_dmg=healthy_damage(n_films),
        dmp_dmg=healthy_dampers(n_dmp))
