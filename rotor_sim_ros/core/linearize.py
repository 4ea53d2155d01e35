"""Linearisation about the static equilibrium: bearing coefficients and system modes.

Bearing coefficients (per tilting-pad bearing, 8 per bearing).  The film forces are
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
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .dynamics import PD_CPIV, PD_CROT, PD_I, PD_KPIV, PD_KROT, PD_M
from .equilibrium import static_equilibrium
from .jacobian import assemble_jacobian, make_jacobian_work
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
    pads_of = np.flatnonzero(S.pad_bearing == bearing)
    n = len(pads_of)
    cp = S.pad_params[pads_of[0], P_CP]
    radius = S.pad_params[pads_of[0], P_ARM]

    def forces(jr: np.ndarray, pd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        jarr = np.array(journal, dtype=float).reshape(-1, 4).copy()
        jarr[bearing] = jr
        parr = np.array(pads, dtype=float).reshape(-1, 4).copy()
        parr[pads_of] = pd
        res = pk.evaluate(jarr, parr, speed)
        fj = np.array([res.fx[pads_of].sum(), res.fy[pads_of].sum()])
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
    """Frequency-reduced coefficients of every tilting-pad bearing.

    Frequency-reduced coefficients of every tilting-pad bearing at the static equilibrium,
    pad DOFs condensed at the whirl frequency ``whirl_ratio · Ω``.
    """
    model = system.model
    om = model.speed if speed is None else float(speed)
    eq = static_equilibrium(system, speed=om)
    S = system.arrays
    journal = np.zeros((len(S.brg_support), 4))
    for b, s in enumerate(S.brg_support):
        node = system.support_nodes[s]
        d = S.brg_damper[b]
        journal[b, :2] = eq.shaft[4 * node:4 * node + 2] - (eq.housings[d] if d >= 0 else 0.0)
    pads = np.column_stack([eq.pads, np.zeros_like(eq.pads)])
    base = system.pad_kernel.evaluate(journal, pads, om)
    w = whirl_ratio * om
    result = []
    for b, sup in enumerate(model.tilting_pad_supports):
        D = bearing_film_derivatives(system, journal, pads, om, b)
        pads_of = np.flatnonzero(S.pad_bearing == b)
        pdyn = S.pad_dyn[pads_of]
        Mq = np.diag(np.column_stack([pdyn[:, PD_I], pdyn[:, PD_M]]).ravel())
        Kq = np.diag(np.column_stack([pdyn[:, PD_KROT], pdyn[:, PD_KPIV]]).ravel())
        Cq = np.diag(np.column_stack([pdyn[:, PD_CROT], pdyn[:, PD_CPIV]]).ravel())
        A = Kq - D["G_q"] - w * w * Mq + 1j * w * (Cq - D["G_qd"])
        q_per_x = np.linalg.solve(A, D["G_x"] + 1j * w * D["G_v"])
        Z = -(D["Fj_x"] + 1j * w * D["Fj_v"]) - (D["Fj_q"] + 1j * w * D["Fj_qd"]) @ q_per_x
        C = Z.imag / w if w != 0 else -D["Fj_v"]
        load = np.array([base.fx[pads_of].sum(), base.fy[pads_of].sum()])
        result.append(BearingCoefficients(sup.name, om, w, Z.real.copy(), C, load))
    return result


@dataclass(frozen=True)
class Modes:
    """Damped modes of the linearised system at ``speed`` (rad/s), lowest first.

    ``frequency``: damped natural frequency ω_d (rad/s); ``log_decrement``; ``damping_ratio``;
    ``whirl``: ``"forward"``/``"backward"``; ``shapes``: complex physical shaft DOFs (columns).
    """

    speed: float
    eigenvalues: np.ndarray
    frequency: np.ndarray
    log_decrement: np.ndarray
    damping_ratio: np.ndarray
    whirl: tuple[str, ...]
    shapes: np.ndarray

    @property
    def frequency_hz(self) -> np.ndarray:
        """Damped natural frequencies, Hz."""
        return self.frequency / (2 * math.pi)

    def as_dict(self) -> dict:
        """Plain-data form."""
        return {"speed": self.speed, "frequency": self.frequency.tolist(),
                "frequency_hz": self.frequency_hz.tolist(),
                "log_decrement": self.log_decrement.tolist(),
                "damping_ratio": self.damping_ratio.tolist(), "whirl": list(self.whirl)}


def system_jacobian(system: RotorSystem, state: np.ndarray, speed: float) -> np.ndarray:
    """Full Jacobian ``∂f/∂y`` (``n_y × n_y``) of eq (23) at ``state``, no unbalance."""
    S = system.arrays
    W = system.workspace()
    ctrl = SpeedSegment(0.0, 0.0, speed, 0.0, 0.0, speed).array()
    system.evaluate(0.0, state, ctrl, np.zeros((len(system.unbalance_nodes), 2)), W)
    J = make_jacobian_work(S, W)
    assemble_jacobian(0.0, S, W, J, ctrl, 0.0)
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


def _split_degenerate_pairs(lam: np.ndarray, shapes: np.ndarray, rel: float = 1e-6) -> None:
    """Split degenerate eigenvalue pairs into forward and backward whirl.

    Rotate each pair of (numerically) equal eigenvalues — an isotropic mode without
    gyroscopic split — into its forward and backward circular members, in place.
    """
    j = 0
    while j + 1 < len(lam):
        if abs(lam[j + 1] - lam[j]) <= rel * abs(lam[j]):
            V = shapes[:, j:j + 2]
            x, y = V[0::4], V[1::4]
            Pf, Pb = x + 1j * y, x - 1j * y
            F = Pf.conj().T @ Pf
            B = Pb.conj().T @ Pb
            # maximise the forward fraction c*Fc / c*(F + B)c over the pair's span
            w, c = np.linalg.eig(np.linalg.solve(F + B, F))
            order = np.argsort(-w.real)
            shapes[:, j:j + 2] = V @ c[:, order]
            j += 2
        else:
            j += 1


def modal_analysis(system: RotorSystem, speed: float | None = None, n_modes: int = 12,
                   min_frequency: float = 1.0, max_damping_ratio: float = 0.9) -> Modes:
    """Damped natural frequencies, log decrements and whirl directions at ``speed``.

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
    lam, vec = lam[order], vec[:, order]
    shapes = system.basis.T @ vec[:system.n_q]
    _split_degenerate_pairs(lam, shapes)
    whirl = []
    for j in range(shapes.shape[1]):
        fwd, bwd = _whirl_energy(shapes[:, j])
        whirl.append("forward" if fwd >= bwd else "backward")
    wd = lam.imag
    logdec = -2 * np.pi * lam.real / wd
    zeta = -lam.real / np.abs(lam)
    return Modes(om, lam, wd, logdec, zeta, tuple(whirl), shapes)
