"""Structural bases for the linear rotor: full physical DOFs or a Craig–Bampton reduction.

A basis is a matrix ``T`` (``n_dof × n_q``) with ``u_s = T q``.  The Craig–Bampton basis keeps
the boundary DOFs (the ``x, y`` of every support node) physical and spans the interior by

* the constraint modes ``Ψ = −K_oo⁻¹ K_ob`` (exact statics for boundary displacements),
* the fixed-interface normal modes of ``(K_oo, M_oo)`` up to a cut-off frequency, and
* load-dependent static vectors ``K_oo⁻¹ F_o`` of the given loads (gravity, unbalance at each
  unbalance node), ``M_oo``-orthogonalised against the modes — so the static response to those
  loads is exact and only their dynamic amplification above the cut-off is truncated.

The reduced interior is then re-diagonalised so that each interior coordinate is a mode of the
reduced problem; modes above ``max_frequency`` that the load vectors bring in are kept (they
carry the static correction), and :attr:`Basis.max_frequency` reports the highest one, which
bounds explicit time steps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg


@dataclass(frozen=True)
class Basis:
    """A structural basis: ``T`` maps reduced to physical DOFs; ``names`` label the columns."""

    T: np.ndarray
    names: tuple[str, ...]
    max_frequency: float = float("inf")

    @property
    def n_q(self) -> int:
        """Number of structural coordinates."""
        return self.T.shape[1]

    def to_reduced(self, M: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Mass-weighted least-squares coordinates ``q`` of a physical vector ``u``."""
        TM = self.T.T @ M
        return np.linalg.solve(TM @ self.T, TM @ u)


def full_basis(n_dof: int) -> Basis:
    """Build the identity basis (``q`` are the physical shaft DOFs)."""
    return Basis(np.eye(n_dof), tuple(f"dof{i}" for i in range(n_dof)))


def craig_bampton(M: np.ndarray, K: np.ndarray, boundary: list[int], max_frequency: float,
                  loads: list[np.ndarray] = ()) -> Basis:
    """Build a Craig–Bampton basis.

    Craig–Bampton basis with fixed-interface modes up to ``max_frequency`` (rad/s) and the
    static vectors of ``loads`` (physical force vectors).
    """
    n = M.shape[0]
    b = np.asarray(boundary, dtype=int)
    o = np.setdiff1d(np.arange(n), b)
    Koo = K[np.ix_(o, o)]
    Moo = M[np.ix_(o, o)]
    psi = -np.linalg.solve(Koo, K[np.ix_(o, b)])
    w2, phi = scipy.linalg.eigh(Koo, Moo)
    keep = w2 <= max_frequency**2
    vecs = [phi[:, keep]]
    for f in loads:
        x = np.linalg.solve(Koo, f[o])
        if np.linalg.norm(x) > 0:
            vecs.append(x[:, None])
    V = np.hstack(vecs)
    # M_oo-orthonormalise, then re-diagonalise the reduced interior problem
    Vm = V.T @ Moo @ V
    s, u = np.linalg.eigh(Vm)
    good = s > 1e-12 * s.max()
    V = V @ u[:, good] / np.sqrt(s[good])
    w2r, ur = np.linalg.eigh(V.T @ Koo @ V)
    V = V @ ur
    T = np.zeros((n, len(b) + V.shape[1]))
    T[b, np.arange(len(b))] = 1.0
    T[np.ix_(o, np.arange(len(b)))] = psi
    T[np.ix_(o, len(b) + np.arange(V.shape[1]))] = V
    names = tuple(f"boundary{i}" for i in b) + tuple(f"mode{i}" for i in range(V.shape[1]))
    return Basis(T, names, float(np.sqrt(max(w2r.max(), 0.0))))
