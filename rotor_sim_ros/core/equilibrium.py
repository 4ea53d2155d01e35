"""Static equilibrium of the rotor on its supports under gravity (the initial condition).

The shaft is condensed onto the ``x, y`` DOFs of its support nodes (``s``):

    K_c u_s = F_c + f_s(u_s, pads),   K_c = K_ss − K_so K_oo⁻¹ K_os,   F_c = F_s − K_so K_oo⁻¹ F_o

(``f_s``: the film forces of the pads and of the journal bearings' fixed lobes, the linear
bearings) and solved together with each pad's balance ``M_p + Q_δ = k_rot δ``,
``F_p + Q_γ = k_piv γ`` (``Q``: the pad's weight, :func:`.dynamics.pad_weight_loads`) and,
for a damper with a centering spring, the housing balance ``k_c x_sd = Σ pivot forces − m_h g ŷ``;
a loose pedestal (:mod:`.looseness`) carries its bearing at ``p``, the journal's film taken
at ``u_s − p``, with the balance ``F_m(p) = f_s + m_p g ŷ`` on its mount.
A damper without a centering spring has no static load capacity (the squeeze film carries load
only while the housing moves, eq (A4) with ``∂h/∂t = 0`` gives ``p = 0``): its housing is held
at the damper centre for the equilibrium and released at ``t = 0``.  The film model is only
piecewise smooth (cavitation as complementarity; pads load and unload): if Newton's method on
all unknowns fails from the centred start, it starts again from the Gümbel equilibrium, from a
solution in which each pad's balance is solved robustly (bisection on its tilt) inside a Newton
iteration on the support DOFs, and last from the state the dynamics settle to without unbalance.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.optimize

from .damper_faults import DF_FX, DF_FY, DF_KLOCK
from .dynamics import DD_K, DD_MASS, PD_COS, PD_KPIV, PD_KROT, PD_SIN, pad_weight_loads
from .fault_kernels import FR_SEV, static_fault_terms
from .integrators import ROSW
from .looseness import mount_force
from .pad_damage import DMG_KPIV, DMG_SHARE
from .speed import SpeedSegment
from .squeeze_film import D_CD
from .system import RotorSystem
from .tilting_pad import P_ARM, P_CP


@dataclass(frozen=True)
class Equilibrium:
    """A static equilibrium of the rotor on its supports.

    A static equilibrium: physical shaft DOFs, pad ``(δ, γ)`` per pad, housing ``(x, y)`` per
    damper, the full state vector, the final residual (N) and every film bearing's journal
    relative to its housing, ``(X, Y, Ẋ, Ẏ)`` with the rates zero (the films' input:
    :meth:`.tilting_pad.PadFilmKernel.evaluate`; the housing moved by its damper, a fault's
    offset and a loose pedestal).
    """

    shaft: np.ndarray
    pads: np.ndarray
    housings: np.ndarray
    state: np.ndarray
    residual: float
    journal: np.ndarray


class EquilibriumError(RuntimeError):
    """The static equilibrium could not be found."""


def _pads_in_equilibrium(pk, S, journal: np.ndarray, om: float, q_delta: np.ndarray,
                         q_gamma: np.ndarray, iterations: int = 60
                         ) -> tuple[np.ndarray, np.ndarray]:
    """Tilt and pivot displacement of every pad in equilibrium for given journal positions.

    The pads are independent once the journals are fixed.  ``γ`` follows from the fixed point
    ``γ = (F_p + Q_γ) / k_piv`` (the pivot is much stiffer than the film); ``δ`` from
    ``G(δ) = M_p − k_rot δ + Q_δ = 0``, decreasing in ``δ`` (``Q``: the pad's weight), by
    bracketing and bisection, all pads at once (a pad without moment at ``δ = 0`` stays there;
    a closed film counts as too far).
    """
    n = S.pad_dyn.shape[0]
    kpiv = S.pad_dyn[:, PD_KPIV] * pk.damage[:n, DMG_KPIV]
    krot = S.pad_dyn[:, PD_KROT]
    step = 0.05 * S.pad_params[:n, P_CP] / S.pad_params[:n, P_ARM]
    gm = np.zeros(n)

    def tilt_moment(dl):
        nonlocal gm
        res = pk.evaluate(journal, film_states(S, dl, gm), om)
        res = replace(res, fp=res.fp[:n], mp=res.mp[:n], h_min=res.h_min[:n])
        closed = (res.h_min <= 0.0) & (pk.damage[:n, DMG_SHARE] > 0.0)
        gm = np.where(closed, gm, (res.fp + q_gamma) / kpiv)
        return res.mp - krot * dl + q_delta, closed

    for _ in range(8):
        g0, _ = tilt_moment(np.zeros(n))
    sign = np.sign(g0)
    lo = np.zeros(n)
    hi = sign * step
    for _ in range(30):
        g, closed = tilt_moment(hi)
        found = closed | (np.sign(g) != sign) | (sign == 0)
        if np.all(found):
            break
        lo = np.where(found, lo, hi)
        hi = np.where(found, hi, 2.0 * hi)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        g, closed = tilt_moment(mid)
        beyond = closed | (np.sign(g) != sign)
        lo = np.where(beyond, lo, mid)
        hi = np.where(beyond, mid, hi)
    return np.where(sign == 0, 0.0, 0.5 * (lo + hi)), gm


def film_states(S, dl: np.ndarray, gm: np.ndarray) -> np.ndarray:
    """Return the states ``(δ, γ, δ̇, γ̇)`` of every film of the pad kernel at rest.

    The pads' tilt and pivot displacement, then the fixed lobes of the journal bearings at zero.
    """
    out = np.zeros((S.pad_params.shape[0], 4))
    out[:len(dl), 0] = dl
    out[:len(gm), 1] = gm
    return out


DISCONTINUOUS_RESIDUAL = 1e-3
"""Largest residual (fraction of the rotor weight) accepted with films without re-formation:
a pad's force jumps where its inlet ruptures (:func:`.film.hold_after_rupture`), so an exact
equilibrium may not exist; the best state found, tried also from the Reynolds film's
equilibrium, is the initial state and the run's first transient absorbs the rest."""

SETTLE_TIME = 0.2
"""Simulated time (s) of the dynamic settling used as the last starting point."""


def _settle(model, om: float, g: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Let the model settle dynamically without unbalance.

    Integrates from the centred state for :data:`SETTLE_TIME` with the housings held (as in
    the static problem); returns the support-node ``x, y``, pad tilts and pivot displacements
    it reaches.
    """
    held = replace(model, supports=tuple(replace(s, damper=None) for s in model.supports),
                   unbalance=(), gravity=g)
    sys_ = RotorSystem(held, basis="craig_bampton", max_frequency=2.0 * np.pi * 2000)
    y0 = sys_.state_from_physical(np.zeros(held.rotor.n_dof), np.zeros((sys_.n_pads, 2)),
                                  np.zeros((0, 2)))
    empty = (np.zeros(1, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0))
    ctrl = SpeedSegment(0.0, 0.0, om, 0.0, 0.0, om).array()
    integ = ROSW(sys_.arrays, sys_.workspace(), 0.0, 0, y0, ROSW.default_dt, ctrl,
                 np.zeros((0, 2)), empty)
    integ.advance(int(round(SETTLE_TIME / integ.dt)))
    us = sys_.shaft_displacement(integ.y)
    sdofs = [4 * nd + c for nd in sys_.support_nodes for c in (0, 1)]
    pads = integ.y[sys_.n_q:sys_.n_q + 2 * sys_.n_pads].reshape(-1, 2)
    return us[sdofs], pads[:, 0], pads[:, 1]


def static_equilibrium(system: RotorSystem, speed: float | None = None,
                       gravity: float | None = None, tol: float = 1e-9) -> Equilibrium:
    """Solve the static equilibrium of ``system`` at ``speed`` (default: the model's)."""
    model = system.model
    om = model.speed if speed is None else speed
    g = model.gravity if gravity is None else gravity
    # the faults at t = 0: the couplings' pull, the housings' offsets, a damper's lock
    # (:mod:`.damper_faults`), a pedestal's gap
    state = system.fault_state(0.0)
    fault_severity = state.flt_res[:, FR_SEV]
    K_f, F_f = static_fault_terms(model.rotor, system.faults, fault_severity,
                                  n_dof=system.K.shape[0])
    offsets = state.offs
    K = system.K + K_f
    n = K.shape[0]
    sdofs = np.array([4 * nd + c for nd in system.support_nodes for c in (0, 1)])
    peds = system.pedestals()
    pdofs = np.array([d for _, dofs, _ in peds for d in dofs], dtype=np.int64)
    odofs = np.setdiff1d(np.arange(n), np.concatenate([sdofs, pdofs]))
    F = g * system.Fg + F_f
    Koo = K[np.ix_(odofs, odofs)]
    try:
        KooiKos = np.linalg.solve(Koo, K[np.ix_(odofs, sdofs)])
        KooiFo = np.linalg.solve(Koo, F[odofs])
    except np.linalg.LinAlgError as exc:
        raise EquilibriumError("the shaft is not held by its supports (need two or more support "
                               "nodes to fix its rigid-body motion)") from exc
    Kc = K[np.ix_(sdofs, sdofs)] - K[np.ix_(sdofs, odofs)] @ KooiKos
    Fc = F[sdofs] - K[np.ix_(sdofs, odofs)] @ KooiFo
    S = system.arrays
    n_s = len(system.support_nodes)
    n_p = system.n_pads
    n_d = system.n_dampers
    locks = state.dmp_dmg
    k_d = S.damper_dyn[:, DD_K] + locks[:, DF_KLOCK]
    spring = [d for d in range(n_d) if k_d[d] > 0.0]
    weight = max(abs(g) * model.rotor.mass, 1.0)
    n_f = S.pad_params.shape[0]
    cp = S.pad_params[:n_p, P_CP]
    radius = S.pad_params[:n_p, P_ARM]
    c_ref = float(S.pad_params[:, P_CP].min()) if n_f else 1e-4
    dmp_cd = S.dmp_params[:, D_CD] if n_d else np.zeros(0)
    pk = system.pad_kernel
    q_delta, q_gamma, f_weight = pad_weight_loads(S, g)
    kpiv = S.pad_dyn[:, PD_KPIV] * pk.damage[:n_p, DMG_KPIV]
    present = pk.damage[:, DMG_SHARE] > 0.0   # a missing pad's film cannot close

    p0 = 2 * n_s + 2 * n_p + 2 * len(spring)      # the pedestals' unknowns follow
    # each pedestal's mount: its gap at t = 0, stiffnesses, damping, vertical-only
    severity = [float(fault_severity[system.faults.index(f)]) for _, _, f in peds]
    mounts = [(s_f * f.model.clearance, f.model.inner_stiffness, f.model.stiffness,
               f.model.damping, f.model.direction == "vertical")
              for s_f, (_, _, f) in zip(severity, peds, strict=True)]

    def unpack(z):
        us = z[:2 * n_s] * c_ref
        dl = z[2 * n_s:2 * n_s + n_p] * cp / radius
        gm = z[2 * n_s + n_p:2 * n_s + 2 * n_p] * cp
        hs = np.zeros((n_d, 2))
        for i, d in enumerate(spring):
            hs[d] = z[2 * n_s + 2 * n_p + 2 * i:2 * n_s + 2 * n_p + 2 * i + 2] * dmp_cd[d]
        ps = np.zeros((n_s, 2))
        for i, (s, _, _) in enumerate(peds):
            ps[s] = z[p0 + 2 * i:p0 + 2 * i + 2] * c_ref
        return us, dl, gm, hs, ps

    def journals(us, hs, ps):
        journal = np.zeros((len(S.brg_support), 4))
        for b, s in enumerate(S.brg_support):
            d = S.brg_damper[b]
            journal[b, :2] = us[2 * s:2 * s + 2] - (hs[d] if d >= 0 else 0.0) - offsets[s] \
                - ps[s]
        return journal

    def residual(z, cavitation=None):
        us, dl, gm, hs, ps = unpack(z)
        f = np.zeros(2 * n_s)
        r_pad = np.zeros(2 * n_p)
        r_h = []
        if n_f:
            res = pk.evaluate(journals(us, hs, ps), film_states(S, dl, gm), om, cavitation)
            if np.any((res.h_min <= 0) & present):
                return np.full_like(z, 1e3)
            for k in range(n_f):
                s = S.brg_support[S.pad_bearing[k]]
                f[2 * s] += res.fx[k]
                f[2 * s + 1] += res.fy[k]
            r_pad[:n_p] = (res.mp[:n_p] - S.pad_dyn[:, PD_KROT] * dl + q_delta) / \
                (weight * radius)
            r_pad[n_p:] = (res.fp[:n_p] - kpiv * gm + q_gamma) / weight
            for d in spring:
                fx, fy = 0.0, -S.damper_dyn[d, DD_MASS] * g
                for k in range(n_p):
                    if S.brg_damper[S.pad_bearing[k]] == d:
                        fr = kpiv[k] * gm[k]
                        ft = res.ft[k] + f_weight[k]
                        fx += fr * S.pad_dyn[k, PD_COS] - ft * S.pad_dyn[k, PD_SIN]
                        fy += fr * S.pad_dyn[k, PD_SIN] + ft * S.pad_dyn[k, PD_COS]
                r_h += [(fx + locks[d, DF_FX] - k_d[d] * hs[d, 0]) / weight,
                        (fy + locks[d, DF_FY] - k_d[d] * hs[d, 1]) / weight]
        for i, s in enumerate(S.lin_support):
            kc = S.lin_kc[i]
            x = us[2 * s] - offsets[s, 0] - ps[s, 0]
            y = us[2 * s + 1] - offsets[s, 1] - ps[s, 1]
            f[2 * s] -= kc[0] * x + kc[1] * y
            f[2 * s + 1] -= kc[2] * x + kc[3] * y
        r_s = (Kc @ us - Fc - f) / weight
        r_p = []
        fm = np.zeros(4)
        for (s, (dx, dy), _), mount in zip(peds, mounts, strict=True):
            mount_force(ps[s, 0], ps[s, 1], 0.0, 0.0, *mount, fm)
            r_p += [(fm[0] - f[2 * s] + g * system.Fg[dx]) / weight,
                    (fm[1] - f[2 * s + 1] + g * system.Fg[dy]) / weight]
        return np.concatenate([r_s, r_pad, r_h, r_p])

    def nested(zs):
        """Residual of the support DOFs with every pad in its own equilibrium."""
        z = np.concatenate([zs[:2 * n_s], np.zeros(2 * n_p), zs[2 * n_s:]])
        us, _, _, hs, ps = unpack(z)
        if n_p:
            dl, gm = _pads_in_equilibrium(pk, S, journals(us, hs, ps), om, q_delta, q_gamma)
            z[2 * n_s:2 * n_s + n_p] = dl * radius / cp
            z[2 * n_s + n_p:2 * n_s + 2 * n_p] = gm / cp
        r = residual(z)
        return np.concatenate([r[:2 * n_s], r[2 * n_s + 2 * n_p:]]), z

    def starts():
        """Yield the starting points, tried in turn.

        The centred journals; the Gümbel equilibrium (a smoother film close to it); each pad
        balanced by bisection inside a Newton iteration on the supports (robust where a pad is
        at the kink of loading or unloading).
        """
        yield z0
        yield scipy.optimize.root(lambda z: residual(z, "gumbel"), z0, method="hybr",
                                  tol=tol).x
        if discontinuous:
            yield scipy.optimize.root(lambda z: residual(z, "reynolds"), z0, method="hybr",
                                      tol=tol).x
        zs0 = np.concatenate([z0[:2 * n_s], z0[2 * n_s + 2 * n_p:]])
        outer = scipy.optimize.root(lambda zs: nested(zs)[0], zs0, method="hybr", tol=tol)
        yield nested(outer.x)[1]
        if not spring:
            yield settled()

    def settled():
        """Return the state the dynamics settle to without unbalance.

        A stable equilibrium attracts it, so it starts a final Newton polish where a pad sits
        at a fold of its balance and the static iterations above all fail.
        """
        us, dl, gm = _settle(model, om, g)
        z = z0.copy()     # the pedestals where they settle, the journals with them
        z[:2 * n_s] += us / c_ref
        z[2 * n_s:2 * n_s + n_p] = dl * radius / cp
        z[2 * n_s + n_p:2 * n_s + 2 * n_p] = gm / cp
        return z

    z0 = np.zeros(p0 + 2 * len(peds))
    for i, (s, _, f) in enumerate(peds):
        # the pedestal settled under its share of the weight on rigid supports (−F_c), the
        # journal centred in its bearing on it
        py = f.model.rest_position(-Fc[2 * s + 1], severity[i], g)
        z0[p0 + 2 * i + 1] = py / c_ref
        z0[2 * s + 1] += py / c_ref
    discontinuous = any(s.film_bearing.cavitation == "reynolds_no_reformation"
                        for s in model.film_supports)
    accept = DISCONTINUOUS_RESIDUAL if discontinuous else 1e-6
    best = None
    for start in starts():
        sol = scipy.optimize.root(residual, start, method="hybr", tol=tol)
        for x in (sol.x, start):
            rx = residual(x)
            if best is None or np.max(np.abs(rx)) < np.max(np.abs(best[1])):
                best = (x, rx)
        if np.max(np.abs(best[1])) <= 1e-8:
            break
    sol.x, r = best
    if np.max(np.abs(r)) > accept:
        raise EquilibriumError(f"static equilibrium did not converge: {sol.message} "
                               f"(max residual {np.max(np.abs(r)) * weight:.3g} N)")
    us, dl, gm, hs, ps = unpack(sol.x)
    shaft = np.zeros(n)
    shaft[sdofs] = us
    for s, dofs, _ in peds:
        shaft[list(dofs)] = ps[s]
    shaft[odofs] = KooiFo - KooiKos @ us
    pads = np.column_stack([dl, gm])
    state = system.state_from_physical(shaft, pads, hs)
    return Equilibrium(shaft, pads, hs, state, float(np.max(np.abs(r)) * weight),
                       journals(us, hs, ps))
