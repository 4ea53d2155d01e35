"""Linearisation about the static equilibrium: bearing coefficients and system modes.

Bearing coefficients (per film bearing, 8 per bearing: tilting-pad bearings and fixed-geometry
journal bearings, whose lobes have no degrees of freedom to condense).  The film forces are
differentiated at the static equilibrium by central differences of the nonlinear film model
(:class:`.tilting_pad.PadFilmKernel`): journal ``(X, Y, Ẋ, Ẏ)`` and each pad's
``(δ, γ, δ̇, γ̇)``.  With ``x_j = (X, Y)`` and ``q = (δ, γ)`` of all pads,

    F_j = −K_jj x_j − C_jj ẋ_j − K_jq q − C_jq q̇
    M_q q̈ + C_q q̇ + K_q q = −K_qj x_j − C_qj ẋ_j − K_qq q − C_qq q̇      (pad equations, eq (24))

and for harmonic whirl at ``ω`` the pad DOFs are condensed,
``q = −[K_q + K_qq − ω² M_q + jω (C_q + C_qq)]⁻¹ (K_qj + jω C_qj) x_j``, giving the
impedance ``Z(ω) = K_jj + jω C_jj + (K_jq + jω C_jq) q/x_j`` and the frequency-reduced
coefficients ``K = Re Z``, ``C = Im Z / ω`` (the usual synchronously reduced coefficients when
``ω = Ω``).

System modes. The whole system Jacobian at the equilibrium (:mod:`.jacobian`: exact structure
and exact film derivatives for the cavitated set) gives ``λ = −ζ ω_n ± j ω_d``; each
oscillatory mode is reported with its damped natural frequency ``ω_d``, log decrement
``δ = −2π Re λ / Im λ`` and whirl direction (forward when the orbit of its largest shaft node
turns with the rotor).

Each mode is also told apart by where its kinetic energy sits (:func:`energy_shares`): a
**rotor** mode (the shaft holds most of it), a **pad** mode (a pad's tilt or pivot motion) or a
**housing** mode (a damper housing). Pad and housing modes with no shaft motion have no whirl
direction (``"none"``). Equal eigenvalues of two distinct pads (e.g. the unloaded pads of two
bearings, each ringing on its own tilt stiffness) are reported once per pad, not split into a
forward and a backward member as a rotor's isotropic pair is. :func:`campbell` repeats the
analysis over a speed sweep.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .dynamics import PD_CPIV, PD_CROT, PD_I, PD_KPIV, PD_KROT, PD_M
from .equilibrium import EquilibriumError, film_states, static_equilibrium
from .jacobian import assemble_jacobian, make_jacobian_work
from .pad_damage import DMG_KPIV
from .speed import SpeedSegment
from .system import RotorSystem
from .tilting_pad import P_ARM, P_CP

RELATIVE_STEP = 1e-5
"""Central-difference step as a fraction of the pad clearance (per second for rates ×Ω)."""


@dataclass(frozen=True)
class BearingCoefficients:
    """Frequency-reduced coefficients of one bearing (force on the journal ``−K x − C ẋ``).

    ``K``, ``C``: 2×2 (N/m, N·s/m), rows/columns ``(x, y)``; ``whirl``: the whirl frequency
    of the condensation (rad/s); ``speed``: the shaft speed (rad/s); ``load``: the static film
    force on the journal (N).
    """

    support: str
    speed: float
    whirl: float
    K: np.ndarray
    C: np.ndarray
    load: np.ndarray

    def as_dict(self) -> dict:
        """Plain-data form (``kxx … cyy`` in SI)."""
        names = ("xx", "xy", "yx", "yy")
        d = {"support": self.support, "speed": self.speed, "whirl": self.whirl,
             "load": self.load.tolist()}
        d.update({f"k{n}": float(v) for n, v in zip(names, self.K.ravel(), strict=True)})
        d.update({f"c{n}": float(v) for n, v in zip(names, self.C.ravel(), strict=True)})
        return d


def bearing_film_derivatives(system: RotorSystem, journal: np.ndarray, pads: np.ndarray,
                             speed: float, bearing: int) -> dict[str, np.ndarray]:
    """Central-difference derivatives of one bearing's film forces at a journal/pad state.

    Returns ``Fj_x, Fj_v`` (2×2: journal force vs journal position/rate), ``Fj_q, Fj_qd``
    (2×2n: vs pad states), ``G_x, G_v`` (2n×2: pad generalised forces ``(M_p, F_p)`` per pad vs
    journal) and ``G_q, G_qd`` (2n×2n).
    """
    pk = system.pad_kernel
    S = system.arrays
    films_of = np.flatnonzero(S.pad_bearing == bearing)
    pads_of = films_of[films_of < system.n_pads]    # a journal bearing's lobes do not move
    n = len(pads_of)
    cp = S.pad_params[films_of[0], P_CP]
    radius = S.pad_params[films_of[0], P_ARM]

    def forces(jr: np.ndarray, pd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        jarr = np.array(journal, dtype=float).reshape(-1, 4).copy()
        jarr[bearing] = jr
        parr = np.array(pads, dtype=float).reshape(-1, 4).copy()
        parr[pads_of] = pd
        res = pk.evaluate(jarr, parr, speed)
        fj = np.array([res.fx[films_of].sum(), res.fy[films_of].sum()])
        g = np.column_stack([res.mp[pads_of], res.fp[pads_of]]).ravel()
        return fj, g

    j0 = np.array(journal, dtype=float).reshape(-1, 4)[bearing]
    p0 = np.array(pads, dtype=float).reshape(-1, 4)[pads_of]
    rate = max(abs(speed), 1.0)
    out = {"Fj_x": np.zeros((2, 2)), "Fj_v": np.zeros((2, 2)), "Fj_q": np.zeros((2, 2 * n)),
           "Fj_qd": np.zeros((2, 2 * n)), "G_x": np.zeros((2 * n, 2)), "G_v": np.zeros((2 * n, 2)),
           "G_q": np.zeros((2 * n, 2 * n)), "G_qd": np.zeros((2 * n, 2 * n))}
    for c in range(4):
        h = RELATIVE_STEP * cp * (rate if c >= 2 else 1.0)
        jp, jm = j0.copy(), j0.copy()
        jp[c] += h
        jm[c] -= h
        (fp, gp), (fm, gm) = forces(jp, p0), forces(jm, p0)
        key_f, key_g, col = ("Fj_x", "G_x", c) if c < 2 else ("Fj_v", "G_v", c - 2)
        out[key_f][:, col] = (fp - fm) / (2 * h)
        out[key_g][:, col] = (gp - gm) / (2 * h)
    for k in range(n):
        for c in range(4):
            h = RELATIVE_STEP * cp * (rate if c >= 2 else 1.0)
            if c in (0, 2):
                h /= radius
            pp, pm = p0.copy(), p0.copy()
            pp[k, c] += h
            pm[k, c] -= h
            (fp, gp), (fm, gm) = forces(j0, pp), forces(j0, pm)
            col = 2 * k + (c % 2)
            key_f, key_g = ("Fj_q", "G_q") if c < 2 else ("Fj_qd", "G_qd")
            out[key_f][:, col] = (fp - fm) / (2 * h)
            out[key_g][:, col] = (gp - gm) / (2 * h)
    return out


def bearing_coefficients(system: RotorSystem, speed: float | None = None,
                         whirl_ratio: float = 1.0) -> list[BearingCoefficients]:
    """Frequency-reduced coefficients of every film bearing.

    Frequency-reduced coefficients of every film bearing (:attr:`.model.Model.film_supports`:
    the tilting-pad bearings, then the journal bearings) at the static equilibrium, pad DOFs
    condensed at the whirl frequency ``whirl_ratio · Ω`` (a journal bearing has none: its
    coefficients do not depend on the whirl).
    """
    model = system.model
    om = model.speed if speed is None else float(speed)
    eq = static_equilibrium(system, speed=om)
    S = system.arrays
    journal = eq.journal
    pads = film_states(S, eq.pads[:, 0], eq.pads[:, 1])
    base = system.pad_kernel.evaluate(journal, pads, om)
    w = whirl_ratio * om
    result = []
    for b, sup in enumerate(model.film_supports):
        D = bearing_film_derivatives(system, journal, pads, om, b)
        films_of = np.flatnonzero(S.pad_bearing == b)
        load = np.array([base.fx[films_of].sum(), base.fy[films_of].sum()])
        if sup.journal is not None:
            result.append(BearingCoefficients(sup.name, om, w, -D["Fj_x"], -D["Fj_v"], load))
            continue
        pads_of = films_of
        pdyn = S.pad_dyn[pads_of]
        Mq = np.diag(np.column_stack([pdyn[:, PD_I], pdyn[:, PD_M]]).ravel())
        kpiv = pdyn[:, PD_KPIV] * system.pad_kernel.damage[pads_of, DMG_KPIV]
        Kq = np.diag(np.column_stack([pdyn[:, PD_KROT], kpiv]).ravel())
        Cq = np.diag(np.column_stack([pdyn[:, PD_CROT], pdyn[:, PD_CPIV]]).ravel())
        A = Kq - D["G_q"] - w * w * Mq + 1j * w * (Cq - D["G_qd"])
        q_per_x = np.linalg.solve(A, D["G_x"] + 1j * w * D["G_v"])
        Z = -(D["Fj_x"] + 1j * w * D["Fj_v"]) - (D["Fj_q"] + 1j * w * D["Fj_qd"]) @ q_per_x
        C = Z.imag / w if w != 0 else -D["Fj_v"]
        result.append(BearingCoefficients(sup.name, om, w, Z.real.copy(), C, load))
    return result


@dataclass(frozen=True)
class Modes:
    """Damped modes of the linearised system at ``speed`` (rad/s), lowest first.

    ``frequency``: damped natural frequency ω_d (rad/s); ``log_decrement``; ``damping_ratio``;
    ``whirl``: ``"forward"``/``"backward"``, ``"none"`` for a pad or housing mode without
    shaft motion; ``shapes``: complex physical shaft DOFs (columns); ``kind``: ``"rotor"``,
    ``"pad"``, ``"housing"`` or ``"stator"`` (:func:`energy_shares`); ``location``: ``""`` for
    a rotor mode, else the pad (``left/pad1``), damper (``left/damper``), rub's stator ring
    (``seal/stator``) or loose pedestal (``<fault>/pedestal``, a ``housing`` mode) holding most
    of its energy.
    """

    speed: float
    eigenvalues: np.ndarray
    frequency: np.ndarray
    log_decrement: np.ndarray
    damping_ratio: np.ndarray
    whirl: tuple[str, ...]
    shapes: np.ndarray
    kind: tuple[str, ...] = ()
    location: tuple[str, ...] = ()

    @property
    def frequency_hz(self) -> np.ndarray:
        """Damped natural frequencies, Hz."""
        return self.frequency / (2 * math.pi)

    def as_dict(self) -> dict:
        """Plain-data form."""
        return {"speed": self.speed, "frequency": self.frequency.tolist(),
                "frequency_hz": self.frequency_hz.tolist(),
                "log_decrement": self.log_decrement.tolist(),
                "damping_ratio": self.damping_ratio.tolist(), "whirl": list(self.whirl),
                "kind": list(self.kind), "location": list(self.location)}


def system_jacobian(system: RotorSystem, state: np.ndarray, speed: float) -> np.ndarray:
    """Full Jacobian ``∂f/∂y`` (``n_y × n_y``) of eq (23) at ``state``, no unbalance."""
    S = system.arrays
    W = system.workspace()
    ctrl = SpeedSegment(0.0, 0.0, speed, 0.0, 0.0, speed).array()
    system.evaluate(0.0, state, ctrl, np.zeros((len(system.unbalance_nodes), 2)), W)
    J = make_jacobian_work(S, W)
    assemble_jacobian(0.0, state, S, W, J, ctrl, 0.0)
    nu = system.n_u
    full = np.zeros((2 * nu, 2 * nu))
    full[:nu, nu:] = np.eye(nu)
    full[nu:, :nu] = J.Jp
    full[nu:, nu:] = J.Jv
    return full


def _whirl_energy(shape: np.ndarray) -> tuple[float, float]:
    """Forward and backward parts of a mode's shaft orbits.

    Forward and backward parts of a mode's shaft orbits: with ``e^{jωt}``, the orbit
    ``z = x + jy`` of a node is ``(x + jy) e^{jωt} + conj(x − jy) e^{−jωt}`` (halved).
    """
    x, y = shape[0::4], shape[1::4]
    return float(np.sum(np.abs(x + 1j * y) ** 2)), float(np.sum(np.abs(x - 1j * y) ** 2))


SHAFT_MOTION = 1e-6
"""Shaft share of the kinetic energy below which a pad or housing mode has no whirl."""


def energy_shares(system: RotorSystem, u: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """Kinetic-energy weights of the parts of mode displacements ``u`` (``n_u`` × modes).

    Returns ``shares[p, j]``, the share of part ``p`` in mode ``j`` (0: the
    shaft, ``T q`` with the shaft mass matrix; then each flexible stator ring of a rub,
    ``m_s (|x|² + |y|²)``, or loose pedestal; then each pad, ``I |δ|² + m |γ|²``; then each
    damper housing, ``m (|x|² + |y|²)``), normalised per mode, and the parts' names (``shaft``,
    ``<fault>/stator``, ``<fault>/pedestal``, ``<support>/pad<k>``, ``<support>/damper``).
    """
    return _shares(_part_weights(system), u)


def _part_weights(system: RotorSystem) -> list[tuple[str, np.ndarray]]:
    """Each part's kinetic-energy matrix on ``u`` (as ``(name, W)``, ``E = u^H W u``)."""
    S, model, nq = system.arrays, system.model, system.n_q
    T = system.basis.T
    ns = system.n_shaft
    shaft = np.zeros((system.n_u, system.n_u))
    shaft[:nq, :nq] = T[:ns].T @ system.M[:ns, :ns] @ T[:ns]
    parts = [("shaft", shaft)]
    for f, ring in zip(system.faults, system.rings, strict=True):
        if ring:
            w = np.zeros((system.n_u, system.n_u))
            Tr = T[list(ring)]
            w[:nq, :nq] = Tr.T @ system.M[np.ix_(ring, ring)] @ Tr
            body = "pedestal" if f.kind == "looseness" else "stator"
            parts.append((f"{f.name}/{body}", w))
    bearings = model.tilting_pad_supports
    first: dict[int, int] = {}
    for k in range(system.n_pads):
        b = int(S.pad_bearing[k])
        first.setdefault(b, k)
        w = np.zeros((system.n_u, system.n_u))
        i = system.pad_index(k)
        w[i, i], w[i + 1, i + 1] = S.pad_dyn[k, PD_I], S.pad_dyn[k, PD_M]
        parts.append((f"{bearings[b].name}/pad{k - first[b] + 1}", w))
    for d, sup in enumerate(model.damper_supports):
        w = np.zeros((system.n_u, system.n_u))
        i = system.housing_index(d)
        w[i, i] = w[i + 1, i + 1] = S.damper_dyn[d, 0]
        parts.append((f"{sup.name}/damper", w))
    return parts


def _shares(parts: list[tuple[str, np.ndarray]], u: np.ndarray) -> tuple[np.ndarray, list[str]]:
    e = np.array([np.real(np.einsum("ij,ik,kj->j", u.conj(), w, u)) for _, w in parts])
    return e / np.maximum(e.sum(axis=0), 1e-300), [name for name, _ in parts]


def _rotate_degenerate_pairs(lam: np.ndarray, u: np.ndarray, shaft_rows: np.ndarray,
                             parts: list[tuple[str, np.ndarray]], rel: float = 1e-6) -> None:
    """Pick a meaningful basis for each pair of (numerically) equal eigenvalues, in place.

    A pair whose energy is mostly in the shaft (an isotropic rotor mode without gyroscopic
    split) is rotated into its forward and backward circular members; any other pair (two
    distinct pads or housings that happen to share a frequency) into the members that each
    put the most energy into one part. ``shaft_rows`` maps ``u`` to the physical shaft DOFs.
    """
    j = 0
    while j + 1 < len(lam):
        if abs(lam[j + 1] - lam[j]) > rel * abs(lam[j]):
            j += 1
            continue
        V = u[:, j:j + 2]
        mats = [V.conj().T @ w @ V for _, w in parts]
        total = sum(mats)
        if np.trace(mats[0]).real >= 0.5 * np.trace(total).real:
            shaft = shaft_rows @ V
            x, y = shaft[0::4], shaft[1::4]
            Pf, Pb = x + 1j * y, x - 1j * y
            F, B = Pf.conj().T @ Pf, Pb.conj().T @ Pb
            # maximise the forward fraction c*Fc / c*(F + B)c over the pair's span
            w, c = np.linalg.eig(np.linalg.solve(F + B, F))
        else:
            p = 1 + int(np.argmax([np.trace(m).real for m in mats[1:]]))
            w, c = np.linalg.eig(np.linalg.solve(total, mats[p]))
        u[:, j:j + 2] = V @ c[:, np.argsort(-w.real)]
        j += 2


def modal_analysis(system: RotorSystem, speed: float | None = None, n_modes: int = 12,
                   min_frequency: float = 1.0, max_damping_ratio: float = 0.9) -> Modes:
    """Damped natural frequencies, log decrements, whirl and kind of the modes at ``speed``.

    Linearises about the static equilibrium (the zero state for a model without supports)
    and keeps the ``n_modes`` lowest oscillatory modes above ``min_frequency`` (rad/s) with a
    damping ratio up to ``max_damping_ratio`` (the near-critically damped pad and film modes
    are left out).
    """
    om = system.model.speed if speed is None else float(speed)
    if system.model.supports:
        state = static_equilibrium(system, speed=om).state
    else:
        state = np.zeros(system.n_y)
    A = system_jacobian(system, state, om)
    lam, vec = np.linalg.eig(A)
    keep = (lam.imag > min_frequency) & (-lam.real / np.abs(lam) <= max_damping_ratio)
    lam, vec = lam[keep], vec[:, keep]
    order = np.argsort(lam.imag)[:n_modes]
    lam, u = lam[order], vec[:system.n_u, order]
    shaft_rows = np.zeros((system.n_shaft, system.n_u))
    shaft_rows[:, :system.n_q] = system.basis.T[:system.n_shaft]
    parts = _part_weights(system)
    _rotate_degenerate_pairs(lam, u, shaft_rows, parts)
    shapes = shaft_rows @ u
    shares, names = _shares(parts, u)
    whirl, kind, location = [], [], []
    part_kind = ["housing" if n.endswith(("/damper", "/pedestal"))
                 else "stator" if n.endswith("/stator")
                 else "pad" for n in names]
    for j in range(shapes.shape[1]):
        fwd, bwd = _whirl_energy(shapes[:, j])
        shaft = shares[0, j]
        if shaft >= 0.5:
            kind.append("rotor")
            location.append("")
        else:
            p = 1 + int(np.argmax(shares[1:, j]))
            kind.append(part_kind[p])
            location.append(names[p])
        if kind[-1] != "rotor" and shaft < SHAFT_MOTION:
            whirl.append("none")
        else:
            whirl.append("forward" if fwd >= bwd else "backward")
    wd = lam.imag
    logdec = -2 * np.pi * lam.real / wd
    zeta = -lam.real / np.abs(lam)
    return Modes(om, lam, wd, logdec, zeta, tuple(whirl), shapes, tuple(kind), tuple(location))


@dataclass(frozen=True)
class Campbell:
    """Modes over a speed sweep: arrays ``(speeds, n_modes)``, NaN / ``""`` where absent.

    ``speed`` (rad/s); ``frequency`` (rad/s, damped); ``natural_frequency`` (rad/s, the
    undamped ``|λ|``); ``log_decrement``; ``kind`` and ``whirl`` as in :class:`Modes`;
    ``failed``: ``(speed, reason)`` where no equilibrium was found (a film too thin at that
    speed), left out of the arrays as NaN.
    """

    speed: np.ndarray
    frequency: np.ndarray
    natural_frequency: np.ndarray
    log_decrement: np.ndarray
    kind: np.ndarray
    whirl: np.ndarray
    failed: tuple[tuple[float, str], ...] = ()

    def critical_speeds(self, order: float = 1.0, whirl: str = "forward",
                        undamped: bool = True) -> np.ndarray:
        """Speeds (rad/s) where a rotor mode's frequency crosses ``order`` × the speed.

        The intersections of the Campbell diagram's ``order`` line with the rotor modes of
        ``whirl`` (``"forward"``, ``"backward"`` or ``"any"``), by linear interpolation between
        the two sweep speeds that bracket a sign change of ``ω(Ω) − order·Ω``, the mode
        followed between them as the one of the same kind and whirl nearest in frequency
        (within 10 %). ``undamped`` uses the undamped natural frequency ``|λ|``, else the
        damped ``ω_d``. The speeds come sorted, each crossing once.
        """
        freq = self.natural_frequency if undamped else self.frequency
        ok = self.kind == "rotor"
        if whirl != "any":
            ok &= self.whirl == whirl
        found = []
        for i in range(self.speed.size - 1):
            w0, w1 = self.speed[i], self.speed[i + 1]
            for j in np.flatnonzero(ok[i]):
                f0 = freq[i, j]
                nxt = np.flatnonzero(ok[i + 1])
                if not nxt.size:
                    continue
                k = nxt[np.argmin(np.abs(freq[i + 1, nxt] - f0))]
                f1 = freq[i + 1, k]
                if abs(f1 - f0) > 0.1 * f0:
                    continue
                g0, g1 = f0 - order * w0, f1 - order * w1
                if g0 * g1 < 0 or g0 == 0:
                    found.append(w0 + (w1 - w0) * g0 / (g0 - g1))
        return np.unique(np.round(found, 9))


def campbell(system: RotorSystem, speeds: np.ndarray, n_modes: int = 12) -> Campbell:
    """Run :func:`modal_analysis` at each of ``speeds`` (rad/s) for a Campbell diagram."""
    speeds = np.asarray(speeds, dtype=np.float64)
    shape = (speeds.size, n_modes)
    freq, natural, logdec = (np.full(shape, np.nan) for _ in range(3))
    kind, whirl = np.full(shape, "", dtype=object), np.full(shape, "", dtype=object)
    failed = []
    for i, w in enumerate(speeds):
        try:
            m = modal_analysis(system, w, n_modes)
        except EquilibriumError as exc:
            failed.append((float(w), str(exc)))
            continue
        n = len(m.frequency)
        freq[i, :n], logdec[i, :n] = m.frequency, m.log_decrement
        natural[i, :n] = np.abs(m.eigenvalues)
        kind[i, :n], whirl[i, :n] = m.kind, m.whirl
    return Campbell(speeds, freq, natural, logdec, kind.astype(str), whirl.astype(str),
                    tuple(failed))


def refine_critical_speed(system: RotorSystem, estimate: float, order: float = 1.0,
                          n_modes: int = 12, rel_tol: float = 1e-3,
                          max_iterations: int = 30) -> float:
    """Solve ``|λ(Ω)| = order·Ω`` for a forward rotor mode near ``estimate`` (rad/s).

    Fixed-point iteration ``Ω ← |λ(Ω)| / order`` from a coarse sweep's crossing
    (:meth:`Campbell.critical_speeds`), following the branch: at each speed the forward rotor
    mode whose ``|λ|`` is nearest the previous one (at the start: nearest ``order·estimate``).
    It converges while the mode's frequency changes more slowly with the speed than the
    ``order`` line. Raises ``ValueError`` if it does not settle to ``rel_tol``.
    """
    w, ref = float(estimate), order * float(estimate)
    for _ in range(max_iterations):
        m = modal_analysis(system, w, n_modes)
        lam = np.abs(m.eigenvalues)
        ok = [j for j in range(len(lam)) if m.kind[j] == "rotor" and m.whirl[j] == "forward"]
        if not ok:
            raise ValueError(f"no forward rotor mode at {w:g} rad/s")
        ref = float(lam[min(ok, key=lambda j: abs(lam[j] - ref))])
        new = ref / order
        if abs(new - w) <= rel_tol * w:
            return new
        w = new
    raise ValueError(f"the {order:g}X crossing near {estimate:g} rad/s did not settle in "
                     f"{max_iterations} iterations")
