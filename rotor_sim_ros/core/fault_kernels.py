"""The faults in the compiled right-hand side: layout, assembly and forces.

:func:`fault_arrays` turns a scenario's :class:`~.fault_schedule.Fault` list into the constant
arrays of :class:`~.dynamics.SystemArrays` (``flt_*``), :func:`fault_forces` evaluates them in
:func:`.dynamics.rhs` (the equations are in :mod:`.rub`, :mod:`.misalignment`, :mod:`.crack`,
:mod:`.thermal_bow`, :mod:`.pad_damage`, :mod:`.damper_faults` and :mod:`.looseness`) and
:func:`fault_jacobian` adds their stiffness and damping to the fast method's Jacobian
(friction and the rotating forces are left out: the Rosenbrock-W method keeps its order with
any Jacobian).

Per fault ``f``: ``flt_kind[f]``; ``flt_par[f]`` (columns ``FP_*`` of its kind); the growth
table ``flt_sev[f]``; ``flt_T[f]`` the rows of up to 8 physical DOFs in the structural
coordinates and ``flt_B[f] = M⁻¹ T_fᵀ`` their force inputs; ``flt_K[f]`` a crack's planar
element stiffness; ``flt_G[f]`` a bow's two force vectors (as accelerations); ``flt_sup[f]`` a
housing offset's support or a damper fault's damper (its index over the dampers), whose state
:func:`fault_offsets` writes to ``Workspace.dmp_dmg``; ``flt_pad[f]`` a pad fault's pad (its
index over all pads), whose damage state :func:`fault_offsets` writes to ``Workspace.pad_dmg``.
Results per fault in ``Workspace.flt_res`` (``FR_*``): severity, gap (m: rub clearance left,
negative when in contact), force (N: the rub's normal force, the coupling's static force, a
crack's stiffness loss f s α) and the ``x, y`` of the fault's node (m; a crack's first node; 0
for a bow or a housing offset).  A loose pedestal (:mod:`.looseness`) has two structural DOFs
appended as a stator ring's (:func:`stator_dofs`); its results are the gap left to its mount's
stop (negative in contact), the stop's normal force and the pedestal's ``x, y``.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import njit
from .crack import Crack, cracked_inertia
from .damper_faults import DF_CLOCK, DF_FILM, DF_FX, DF_FY, DF_KLOCK, DamperLock, OilStarvation
from .fault_schedule import MAX_GROWTH_POINTS, Fault, severity_at
from .looseness import PedestalLooseness, mount_force, mount_jacobian
from .misalignment import CouplingMisalignment, HousingOffset
from .pad_damage import DMG_KPIV, DMG_SHARE, DMG_TAPER, DMG_WEAR, MissingPad, PadWear, PivotDamage
from .rub import SLIP_VELOCITY, Rub
from .thermal_bow import ThermalBow

(FK_RUB, FK_COUPLING, FK_HOUSING, FK_CRACK, FK_BOW, FK_LOOSE, FK_WEAR, FK_PIVOT, FK_MISSING,
 FK_LOCK, FK_STARVE) = range(11)
FK_STATE_ONLY = FK_WEAR
"""Kinds from here on (pad damage, damper lock and starvation) act only through the films' and
housings' damage state :func:`fault_offsets` writes: no force or Jacobian term of their own."""
N_FAULT_PARAMS = 10
# rub: clearance, stiffness, damping, friction, shaft radius, ring offset x, y
FP_C, FP_K, FP_CD, FP_MU, FP_RS, FP_OX, FP_OY = range(7)
# coupling: lateral and angular stiffness, offset x, y, angle x, y, 1X and 2X force amplitudes
FP_KL, FP_KA, FP_DX, FP_DY, FP_AX, FP_AY, FP_F1, FP_F2, FP_PSI = range(9)
# crack: stiffness loss α at full depth, crack angle
FP_ALPHA, FP_THC = range(2)
# bow: angle, time constant, drift, onset
FP_THB, FP_TAU, FP_DRIFT, FP_T0 = range(4)
# pad wear: depth in the pad's clearances, taper 1/e; pivot damage: the stiffness loss λ
FP_WEAR, FP_TAPER = range(2)
FP_LOSS = 0
# damper lock: stiffness, damping, position x, y; oil starvation: the gas fraction β
FP_KLOCK, FP_CLOCK, FP_LX, FP_LY = range(4)
FP_GAS = 0
# looseness: clearance, stiffness, damping as a rub's; the inner stiffness, 1 if vertical only
FP_KIN, FP_VERT = 3, 4
FR_SEV, FR_GAP, FR_FORCE, FR_X, FR_Y = range(5)
N_FAULT_RESULTS = 5
N_FAULT_DOFS = 8


def _rows(T: np.ndarray, dofs: list[int]) -> np.ndarray:
    out = np.zeros((N_FAULT_DOFS, T.shape[1]))
    out[:len(dofs)] = T[dofs]
    return out


def _ring(m) -> tuple[float, float, float] | None:
    """Mass, stiffness and damping of a fault's own structural body (``None``: none).

    A rub's flexible stator ring; a loose pedestal (its mount is the fault's force).
    """
    if isinstance(m, Rub) and m.stator is not None:
        return m.stator.mass, m.stator.stiffness, m.stator.damping
    if isinstance(m, PedestalLooseness):
        return m.mass, 0.0, 0.0
    return None


def stator_dofs(rotor, faults: tuple[Fault, ...]) -> list[tuple[int, int] | None]:
    """Structural DOFs ``(x, y)`` of each fault's flexible stator ring or pedestal.

    ``None``: none.  The rings' DOFs follow the shaft's ``4 n_nodes``, in the order of the
    faults.
    """
    out, n = [], rotor.n_dof
    for f in faults:
        if _ring(f.model) is not None:
            out.append((n, n + 1))
            n += 2
        else:
            out.append(None)
    return out


def stator_matrices(M: np.ndarray, K: np.ndarray, C: np.ndarray, G: np.ndarray,
                    faults: tuple[Fault, ...]) -> tuple[np.ndarray, ...]:
    """Return ``M, K, C, G`` with the flexible stator rings' and pedestals' DOFs appended.

    Each ring adds ``m_s I``, ``k_s I`` and ``c_s I`` on its ``x, y`` (:mod:`.rub`), a loose
    pedestal ``m_p I`` (:mod:`.looseness`); they are not coupled to the shaft except through
    their contact or their bearing.
    """
    rings = [r for r in (_ring(f.model) for f in faults) if r is not None]
    if not rings:
        return M, K, C, G
    n, extra = M.shape[0], 2 * len(rings)
    out = [np.zeros((n + extra, n + extra)) for _ in range(4)]
    for big, small in zip(out, (M, K, C, G), strict=True):
        big[:n, :n] = small
    for j, ring in enumerate(rings):
        for c in (0, 1):
            i = n + 2 * j + c
            out[0][i, i], out[1][i, i], out[2][i, i] = ring
    return tuple(out)


def fault_loads(rotor, K: np.ndarray, faults: tuple[Fault, ...]) -> list[np.ndarray]:
    """Physical force vectors a reduced basis must represent exactly for ``faults``.

    ``K`` is the structural stiffness matrix (the shaft's and any stator rings', a bow's
    forces are ``K W``).
    """
    n = K.shape[0]
    loads = []
    for f, ring in zip(faults, stator_dofs(rotor, faults), strict=True):
        for dof in fault_dofs(rotor, f.model, ring):
            v = np.zeros(n)
            v[dof] = 1.0
            loads.append(v)
        if f.model.kind == "thermal_bow":
            loads += list(bow_forces(rotor, K, f.model))
    return loads


def fault_dofs(rotor, m, ring: tuple[int, int] | None = None) -> list[int]:
    """Structural DOFs a fault acts on.

    Rub: x, y, then its stator ring's x, y if ``ring``; coupling: x, y, θx, θy; crack: 8; a
    loose pedestal: its own x, y.
    """
    if isinstance(m, PedestalLooseness):
        return list(ring)
    if isinstance(m, Rub):
        return [4 * m.node, 4 * m.node + 1] + (list(ring) if ring else [])
    if isinstance(m, CouplingMisalignment):
        return [4 * m.node + c for c in range(4)]
    if isinstance(m, Crack):
        return [4 * m.element + c for c in range(8)]
    return []


def bow_shape(rotor, bow: ThermalBow) -> tuple[np.ndarray, np.ndarray]:
    """Return the bow's unit shapes ``W_x``, ``W_y``: a stress-free bent rotor.

    A half-sine between the span's nodes and, beyond them, straight on along its end slopes
    (a bent shaft's overhangs stay straight), with the slopes on the rotation DOFs.
    """
    z = np.asarray(rotor.nodes_z)
    z1, z2 = z[bow.span[0]], z[bow.span[1]]
    length = z2 - z1
    wx = np.zeros(rotor.n_dof)
    wy = np.zeros(rotor.n_dof)
    for i, zi in enumerate(z):
        if zi < z1:
            w, slope = math.pi / length * (zi - z1), math.pi / length
        elif zi > z2:
            w, slope = -math.pi / length * (zi - z2), -math.pi / length
        else:
            a = math.pi * (zi - z1) / length
            w, slope = math.sin(a), math.pi / length * math.cos(a)
        wx[4 * i] = w
        wx[4 * i + 3] = slope           # x–z plane: dx/dz = θy
        wy[4 * i + 1] = w
        wy[4 * i + 2] = -slope          # y–z plane: dy/dz = −θx
    return wx, wy


def bow_forces(rotor, K: np.ndarray, bow: ThermalBow) -> tuple[np.ndarray, np.ndarray]:
    """Return the elastic forces ``K W_x``, ``K W_y`` of a unit bow (N per m of bow).

    ``K`` may carry stator rings' DOFs after the shaft's; the bow does not move them.
    """
    wx, wy = (np.pad(w, (0, K.shape[0] - w.size)) for w in bow_shape(rotor, bow))
    return K @ wx, K @ wy


def pad_index(supports, support: str, pad: int) -> int:
    """Index over all pads (the pad kernel's order) of pad ``pad`` (1-based) at ``support``."""
    first = 0
    for s in supports:
        if s.tilting_pad is None:
            continue
        if s.name == support:
            return first + pad - 1
        first += len(s.tilting_pad.pads)
    raise ValueError(f"support {support!r} has no tilting-pad bearing")


def fault_arrays(rotor, K: np.ndarray, supports, T: np.ndarray, Minv: np.ndarray,
                 faults: tuple[Fault, ...]) -> dict[str, np.ndarray]:
    """Constant fault arrays of :class:`~.dynamics.SystemArrays` (module docstring).

    ``K`` is the structural stiffness matrix, ``supports`` the model's supports (for a
    housing offset's index, a pad fault's pad and a damper fault's damper), ``T`` the
    structural basis (physical DOFs, then any stator rings' :func:`stator_dofs`, ×
    coordinates) and ``Minv`` the inverse reduced mass matrix.
    """
    n_f = len(faults)
    nq = T.shape[1]
    kind = np.zeros(n_f, dtype=np.int64)
    par = np.zeros((n_f, N_FAULT_PARAMS))
    sev = np.zeros((n_f, MAX_GROWTH_POINTS, 2))
    rows = np.zeros((n_f, N_FAULT_DOFS, nq))
    B = np.zeros((n_f, nq, N_FAULT_DOFS))
    kp = np.zeros((n_f, 4, 4))
    G = np.zeros((n_f, 2, nq))
    sup = np.full(n_f, -1, dtype=np.int64)
    pad = np.full(n_f, -1, dtype=np.int64)
    names = [s.name for s in supports]
    rings = stator_dofs(rotor, faults)
    for i, f in enumerate(faults):
        m = f.model
        sev[i] = f.growth.table()
        rows[i] = _rows(T, fault_dofs(rotor, m, rings[i]))
        B[i] = Minv @ rows[i].T
        if isinstance(m, Rub):
            kind[i] = FK_RUB
            radius = m.shaft_radius or 0.5 * rotor.elements[min(m.node,
                                                                len(rotor.elements) - 1)].od
            par[i, :7] = [m.clearance, m.stiffness, m.damping, m.friction, radius,
                          m.offset[0], m.offset[1]]
        elif isinstance(m, CouplingMisalignment):
            kind[i] = FK_COUPLING
            psi = math.atan2(m.offset[1], m.offset[0]) if any(m.offset) else 0.0
            par[i, :9] = [m.lateral_stiffness, m.angular_stiffness, m.offset[0], m.offset[1],
                          m.angle[0], m.angle[1], m.fraction_1x * m.lateral_stiffness *
                          m.combined, m.fraction_2x * m.lateral_stiffness * m.combined, psi]
        elif isinstance(m, PedestalLooseness):
            kind[i] = FK_LOOSE
            sup[i] = names.index(m.support)
            par[i, :5] = [m.clearance, m.stiffness, m.damping, m.inner_stiffness,
                          float(m.direction == "vertical")]
        elif isinstance(m, HousingOffset):
            kind[i] = FK_HOUSING
            sup[i] = names.index(m.support)
            par[i, FP_DX], par[i, FP_DY] = m.offset
        elif isinstance(m, Crack):
            kind[i] = FK_CRACK
            el = rotor.elements[m.element]
            par[i, FP_ALPHA] = 1.0 - cracked_inertia(el.od, m.depth) / el.inertia
            par[i, FP_THC] = m.angle
            _, Ke, _ = el.matrices()
            xz = [0, 3, 4, 7]   # x1, θy1, x2, θy2: the x–z plane
            kp[i] = Ke[np.ix_(xz, xz)]
        elif isinstance(m, ThermalBow):
            kind[i] = FK_BOW
            fx, fy = bow_forces(rotor, K, m)
            G[i, 0] = m.amplitude * (Minv @ (T.T @ fx))
            G[i, 1] = m.amplitude * (Minv @ (T.T @ fy))
            par[i, :4] = [m.angle, m.time_constant, m.drift, f.growth.onset]
        elif isinstance(m, (PadWear, PivotDamage, MissingPad)):
            pad[i] = pad_index(supports, m.support, m.pad)
            if isinstance(m, PadWear):
                kind[i] = FK_WEAR
                cp = supports[names.index(m.support)].tilting_pad.pad_clearance
                par[i, :2] = [m.depth / cp, m.taper]
            elif isinstance(m, PivotDamage):
                kind[i] = FK_PIVOT
                par[i, FP_LOSS] = m.stiffness_loss
            else:
                kind[i] = FK_MISSING
        elif isinstance(m, (DamperLock, OilStarvation)):
            dampers = [s.name for s in supports if s.damper is not None]
            sup[i] = dampers.index(m.support)
            if isinstance(m, DamperLock):
                kind[i] = FK_LOCK
                par[i, :4] = [m.stiffness, m.damping, m.position[0], m.position[1]]
            else:
                kind[i] = FK_STARVE
                par[i, FP_GAS] = m.gas_fraction
        else:
            raise ValueError(f"fault {f.name!r}: unknown model {type(m).__name__}")
    return {"flt_kind": kind, "flt_par": par, "flt_sev": sev, "flt_T": rows, "flt_B": B,
            "flt_K": kp, "flt_G": G, "flt_sup": sup, "flt_pad": pad}


def static_fault_terms(rotor, faults: tuple[Fault, ...], severity: np.ndarray,
                       n_dof: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Return the couplings' static part, for the static equilibrium.

    ``(K_f, F_f)``: the couplings' stiffness and the force of their offset on the ``n_dof``
    structural DOFs (default: the shaft's), each coupling at its ``severity`` (in ``faults``
    order: the ``FR_SEV`` column of :meth:`.system.RotorSystem.fault_state`).  Housing offsets
    are that state's ``offs``; rubs (assumed clear of their ring), cracks and bows (rotating)
    have no static part.
    """
    n = n_dof or rotor.n_dof
    K = np.zeros((n, n))
    F = np.zeros(n)
    for f, s in zip(faults, severity, strict=True):
        m = f.model
        if isinstance(m, CouplingMisalignment):
            dofs = fault_dofs(rotor, m)
            kk = (m.lateral_stiffness, m.lateral_stiffness, m.angular_stiffness,
                  m.angular_stiffness)
            target = (m.offset[0], m.offset[1], m.angle[0], m.angle[1])
            for dof, k, x0 in zip(dofs, kk, target, strict=True):
                K[dof, dof] += k
                F[dof] += k * s * x0
    return K, F


@njit
def fault_offsets(t, S, W):
    """Set the faults' state at time ``t``.

    Every fault's severity, the housing offsets ``W.offs[support] = s d``, the pads' damage
    ``W.pad_dmg`` (:mod:`.pad_damage`) and the dampers' ``W.dmp_dmg`` (:mod:`.damper_faults`).
    """
    for s in range(W.offs.shape[0]):
        W.offs[s, 0] = 0.0
        W.offs[s, 1] = 0.0
    for k in range(W.pad_dmg.shape[0]):
        W.pad_dmg[k, DMG_WEAR] = 0.0
        W.pad_dmg[k, DMG_TAPER] = 0.0
        W.pad_dmg[k, DMG_SHARE] = 1.0
        W.pad_dmg[k, DMG_KPIV] = 1.0
    for d in range(W.dmp_dmg.shape[0]):
        W.dmp_dmg[d, DF_FILM] = 1.0
        W.dmp_dmg[d, DF_KLOCK] = 0.0
        W.dmp_dmg[d, DF_CLOCK] = 0.0
        W.dmp_dmg[d, DF_FX] = 0.0
        W.dmp_dmg[d, DF_FY] = 0.0
    for f in range(S.flt_kind.shape[0]):
        s_f = severity_at(t, S.flt_sev[f])
        W.flt_res[f, FR_SEV] = s_f
        for c in range(1, N_FAULT_RESULTS):
            W.flt_res[f, c] = 0.0
        kind = S.flt_kind[f]
        k = S.flt_pad[f]
        if kind == FK_HOUSING:
            W.offs[S.flt_sup[f], 0] += s_f * S.flt_par[f, FP_DX]
            W.offs[S.flt_sup[f], 1] += s_f * S.flt_par[f, FP_DY]
        elif kind == FK_WEAR:
            W.pad_dmg[k, DMG_WEAR] = s_f * S.flt_par[f, FP_WEAR]
            W.pad_dmg[k, DMG_TAPER] = S.flt_par[f, FP_TAPER]
        elif kind == FK_PIVOT:
            W.pad_dmg[k, DMG_KPIV] *= 1.0 - s_f * S.flt_par[f, FP_LOSS]
        elif kind == FK_MISSING:
            W.pad_dmg[k, DMG_SHARE] *= 1.0 - s_f
        elif kind == FK_LOCK:
            W.dmp_dmg[S.flt_sup[f], DF_KLOCK] += s_f * S.flt_par[f, FP_KLOCK]
            W.dmp_dmg[S.flt_sup[f], DF_CLOCK] += s_f * S.flt_par[f, FP_CLOCK]
            W.dmp_dmg[S.flt_sup[f], DF_FX] += s_f * S.flt_par[f, FP_KLOCK] * S.flt_par[f, FP_LX]
            W.dmp_dmg[S.flt_sup[f], DF_FY] += s_f * S.flt_par[f, FP_KLOCK] * S.flt_par[f, FP_LY]
        elif kind == FK_STARVE:
            W.dmp_dmg[S.flt_sup[f], DF_FILM] *= 1.0 - s_f * S.flt_par[f, FP_GAS]


@njit
def _fault_dofs(f, y, nq, nu, S, u, v):
    for c in range(N_FAULT_DOFS):
        a = 0.0
        b = 0.0
        for q in range(nq):
            a += S.flt_T[f, c, q] * y[q]
            b += S.flt_T[f, c, q] * y[nu + q]
        u[c] = a
        v[c] = b


@njit
def _rub_frame(p, u):
    """Distance ``r`` of a rub node from its ring centre and the unit vector ``e`` to it.

    ``u[2:4]`` is the ring's own displacement (zero rows for a rigid ring).
    """
    rx = u[0] - u[2] - p[FP_OX]
    ry = u[1] - u[3] - p[FP_OY]
    r = math.hypot(rx, ry)
    if r == 0.0:
        return 0.0, 1.0, 0.0
    return r, rx / r, ry / r


@njit
def _crack_frame(f, phi, u, S):
    """Crack normal angle β, breathing factor f(ψ) and planar DOFs along the normal."""
    beta = phi + S.flt_par[f, FP_THC]
    cb = math.cos(beta)
    sb = math.sin(beta)
    # bending direction: the element's mean lateral displacement
    mx = 0.5 * (u[0] + u[4])
    my = 0.5 * (u[1] + u[5])
    mr = math.hypot(mx, my)
    breathe = 0.5
    if mr > 0.0:
        breathe = 0.5 * (1.0 + (cb * mx + sb * my) / mr)
    return cb, sb, breathe


@njit
def fault_forces(t, phi, om, y, nq, nu, S, W):
    """Add every fault's force, as structural accelerations, to ``W.fq`` (zeroed first).

    Severities are those of :func:`fault_offsets` at the same ``t``.
    """
    for r in range(nq):
        W.fq[r] = 0.0
    u = W.flt_u
    v = W.flt_v
    F = W.flt_f
    for f in range(S.flt_kind.shape[0]):
        kind = S.flt_kind[f]
        s_f = W.flt_res[f, FR_SEV]
        if kind == FK_HOUSING or kind >= FK_STATE_ONLY:
            continue
        for c in range(N_FAULT_DOFS):
            F[c] = 0.0
        p = S.flt_par[f]
        if kind == FK_BOW:
            if s_f == 0.0:
                continue
            tau = t - p[FP_T0]
            grow = 1.0 - math.exp(-tau / p[FP_TAU]) if tau > 0.0 else 0.0
            ang = phi + p[FP_THB] + p[FP_DRIFT] * max(tau, 0.0)
            a = s_f * grow
            ca = a * math.cos(ang)
            sa = a * math.sin(ang)
            for r in range(nq):
                W.fq[r] += ca * S.flt_G[f, 0, r] + sa * S.flt_G[f, 1, r]
            continue
        _fault_dofs(f, y, nq, nu, S, u, v)
        W.flt_res[f, FR_X] = u[0]
        W.flt_res[f, FR_Y] = u[1]
        if kind == FK_RUB:
            r, ex, ey = _rub_frame(p, u)
            W.flt_res[f, FR_GAP] = p[FP_C] - r
            if s_f == 0.0 or r <= p[FP_C]:
                continue
            vx = v[0] - v[2]
            vy = v[1] - v[3]
            rdot = vx * ex + vy * ey
            fn = s_f * (p[FP_K] * (r - p[FP_C]) + p[FP_CD] * rdot)
            if fn <= 0.0:
                continue
            vt = -vx * ey + vy * ex + om * p[FP_RS]
            ff = -p[FP_MU] * fn * math.tanh(vt / SLIP_VELOCITY)
            F[0] = -fn * ex - ff * ey
            F[1] = -fn * ey + ff * ex
            F[2] = -F[0]     # the reaction on the ring (no input for a rigid one)
            F[3] = -F[1]
            W.flt_res[f, FR_FORCE] = fn
        elif kind == FK_COUPLING:
            fx = -p[FP_KL] * (u[0] - s_f * p[FP_DX])
            fy = -p[FP_KL] * (u[1] - s_f * p[FP_DY])
            F[2] = -p[FP_KA] * (u[2] - s_f * p[FP_AX])
            F[3] = -p[FP_KA] * (u[3] - s_f * p[FP_AY])
            a1 = phi + p[FP_PSI]
            a2 = 2.0 * a1
            F[0] = fx + s_f * (p[FP_F1] * math.cos(a1) + p[FP_F2] * math.cos(a2))
            F[1] = fy + s_f * (p[FP_F1] * math.sin(a1) + p[FP_F2] * math.sin(a2))
            W.flt_res[f, FR_FORCE] = math.hypot(fx, fy)
        elif kind == FK_LOOSE:
            mount_force(u[0], u[1], v[0], v[1], s_f * p[FP_C], p[FP_KIN], p[FP_K], p[FP_CD],
                        p[FP_VERT] > 0.0, F)
            W.flt_res[f, FR_GAP] = F[2]
            W.flt_res[f, FR_FORCE] = F[3]
            F[2] = 0.0
            F[3] = 0.0
        elif kind == FK_CRACK:
            if s_f == 0.0:
                continue
            cb, sb, breathe = _crack_frame(f, phi, u, S)
            loss = breathe * _crack_loss(s_f, p[FP_ALPHA])
            # planar DOFs along the normal: w1, slope1, w2, slope2 (slope = θy cos β − θx sin β)
            wp0 = u[0] * cb + u[1] * sb
            wp1 = u[3] * cb - u[2] * sb
            wp2 = u[4] * cb + u[5] * sb
            wp3 = u[7] * cb - u[6] * sb
            for a in range(4):
                fa = -loss * (S.flt_K[f, a, 0] * wp0 + S.flt_K[f, a, 1] * wp1
                              + S.flt_K[f, a, 2] * wp2 + S.flt_K[f, a, 3] * wp3)
                k = 4 * (a // 2)
                if a % 2 == 0:
                    F[k] -= fa * cb       # the element's force is −(K − f α K_n) u: + f α K_n u
                    F[k + 1] -= fa * sb
                else:
                    F[k + 3] -= fa * cb
                    F[k + 2] += fa * sb
            W.flt_res[f, FR_FORCE] = loss
        for r in range(nq):
            acc = 0.0
            for c in range(N_FAULT_DOFS):
                acc += S.flt_B[f, r, c] * F[c]
            W.fq[r] += acc


@njit
def _crack_loss(s_f, alpha_full):
    """Stiffness loss at severity ``s_f``: the fraction ``s_f`` of the full depth's ``α``."""
    return s_f * alpha_full


@njit
def fault_jacobian(t, phi, om, y, nq, nu, S, W, Jp, Jv):
    """Add the faults' stiffness and damping (``∂(B F)/∂(u, u̇)``) to ``Jp``, ``Jv``."""
    u = W.flt_u
    v = W.flt_v
    D = W.flt_d      # (8, 8) derivative of F w.r.t. the fault DOFs
    Dv = W.flt_dv
    for f in range(S.flt_kind.shape[0]):
        kind = S.flt_kind[f]
        if kind == FK_HOUSING or kind == FK_BOW or kind >= FK_STATE_ONLY:
            continue
        s_f = W.flt_res[f, FR_SEV]   # of the rhs call at the Jacobian's state
        p = S.flt_par[f]
        for a in range(N_FAULT_DOFS):
            for b in range(N_FAULT_DOFS):
                D[a, b] = 0.0
                Dv[a, b] = 0.0
        _fault_dofs(f, y, nq, nu, S, u, v)
        if kind == FK_RUB:
            r, ex, ey = _rub_frame(p, u)
            if s_f == 0.0 or r <= p[FP_C]:
                continue
            k = s_f * p[FP_K]
            geo = s_f * p[FP_K] * (r - p[FP_C]) / r
            e = (ex, ey)
            for a in range(2):
                for b in range(2):
                    eab = e[a] * e[b]
                    dab = -k * eab - geo * ((1.0 if a == b else 0.0) - eab)
                    dvab = -s_f * p[FP_CD] * eab
                    # F(u_node − u_ring) on the node, −F on the ring
                    for ra, sa in ((a, 1.0), (a + 2, -1.0)):
                        for cb, sb in ((b, 1.0), (b + 2, -1.0)):
                            D[ra, cb] = sa * sb * dab
                            Dv[ra, cb] = sa * sb * dvab
        elif kind == FK_COUPLING:
            for a in range(2):
                D[a, a] = -p[FP_KL]
                D[a + 2, a + 2] = -p[FP_KA]
        elif kind == FK_LOOSE:
            mount_jacobian(u[0], u[1], v[0], v[1], s_f * p[FP_C], p[FP_KIN], p[FP_K], p[FP_CD],
                           p[FP_VERT] > 0.0, D, Dv)
        else:  # crack
            if s_f == 0.0:
                continue
            cb, sb, breathe = _crack_frame(f, phi, u, S)
            loss = breathe * _crack_loss(s_f, p[FP_ALPHA])
            # map of the planar DOFs: w_a = Σ_c P[a, c] u_c
            for a in range(4):
                for b in range(4):
                    kab = loss * S.flt_K[f, a, b]
                    ka = 4 * (a // 2)
                    kb = 4 * (b // 2)
                    # rows: the 8-DOF force of planar force a; columns: planar DOF b
                    ra = (ka, ka + 1) if a % 2 == 0 else (ka + 3, ka + 2)
                    rsa = (cb, sb) if a % 2 == 0 else (cb, -sb)
                    cbb = (kb, kb + 1) if b % 2 == 0 else (kb + 3, kb + 2)
                    csb = (cb, sb) if b % 2 == 0 else (cb, -sb)
                    for i in range(2):
                        for j in range(2):
                            D[ra[i], cbb[j]] += kab * rsa[i] * csb[j]
        # B D first (nq × 8), then times T: 8 (nq + nq²) products instead of 64 nq², and
        # only for the fault DOFs the force depends on (a pedestal's 2 of 8, a rub's 4); the
        # outer products run along the rows of J and T (no sum to keep in order: vectorised)
        BD = W.flt_bd
        BDv = W.flt_bdv
        for b in range(N_FAULT_DOFS):
            used = False
            for a in range(N_FAULT_DOFS):
                if D[a, b] != 0.0 or Dv[a, b] != 0.0:
                    used = True
            if not used:
                continue
            for r in range(nq):
                aq = 0.0
                av = 0.0
                for a in range(N_FAULT_DOFS):
                    ba = S.flt_B[f, r, a]
                    aq += ba * D[a, b]
                    av += ba * Dv[a, b]
                BD[r, b] = aq
                BDv[r, b] = av
            for r in range(nq):
                gq = BD[r, b]
                gv = BDv[r, b]
                for c in range(nq):
                    tb = S.flt_T[f, b, c]
                    Jp[r, c] += gq * tb
                    Jv[r, c] += gv * tb
