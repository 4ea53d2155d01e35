"""Assembly of the linear flexible rotor: shaft elements and disks.

Assembly of the linear flexible rotor: shaft elements and disks (the ``M_s, C_s, G, K_s``
blocks of eq (23)).

The assembler owns the global DOF numbering: node ``i`` has DOFs ``4i … 4i+3`` =
``x, y, θx, θy``.  Shaft damping ``C_s`` is either Rayleigh ``α M + β K`` or a modal damping
ratio ``ζ`` applied to the free–free (non-rigid-body) modes of the undamped non-rotating shaft:
``C = M Φ diag(2 ζ ω_k) Φᵀ M`` with mass-normalised modes ``Φ``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from .shaft import Disk, ShaftElement

DOF_PER_NODE = 4
DOF_NAMES = ("x", "y", "theta_x", "theta_y")


@dataclass(frozen=True)
class ShaftDamping:
    """Shaft (material) damping ``C_s``.

    Shaft (material) damping ``C_s``: ``kind`` is ``none``, ``rayleigh`` (``alpha``,
    ``beta``) or ``modal`` (``zeta`` on every flexible free–free mode).
    """

    kind: str = "none"
    alpha: float = 0.0
    beta: float = 0.0
    zeta: float = 0.0


@dataclass(frozen=True)
class Rotor:
    """A flexible rotor: node axial positions, elements between consecutive nodes and disks.

    ``elements[i]`` joins nodes ``i`` and ``i + 1``.
    """

    nodes_z: tuple[float, ...]
    elements: tuple[ShaftElement, ...]
    disks: tuple[Disk, ...] = ()
    damping: ShaftDamping = field(default_factory=ShaftDamping)

    def __post_init__(self) -> None:
        if len(self.elements) != len(self.nodes_z) - 1:
            raise ValueError(
                f"rotor: {len(self.elements)} elements need {len(self.elements) + 1} nodes, "
                f"got {len(self.nodes_z)}")
        for d in self.disks:
            if not 0 <= d.node < self.n_nodes:
                raise ValueError(f"rotor: disk node {d.node} outside 0..{self.n_nodes - 1}")

    @property
    def n_nodes(self) -> int:
        """Number of shaft nodes."""
        return len(self.nodes_z)

    @property
    def n_dof(self) -> int:
        """Number of shaft DOFs (4 per node)."""
        return DOF_PER_NODE * self.n_nodes

    @property
    def mass(self) -> float:
        """Total rotor mass (shaft and disks), kg."""
        return sum(e.mass for e in self.elements) + sum(d.m for d in self.disks)

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Global ``(M, K, C, G)`` of the shaft and disks, each ``n_dof × n_dof``.

        ``G`` is the gyroscopic matrix per unit speed (rad/s); it enters as ``Ω G u̇``.
        """
        n = self.n_dof
        M = np.zeros((n, n))
        K = np.zeros((n, n))
        G = np.zeros((n, n))
        for i, el in enumerate(self.elements):
            me, ke, ge = el.matrices()
            s = slice(4 * i, 4 * i + 8)
            M[s, s] += me
            K[s, s] += ke
            G[s, s] += ge
        for d in self.disks:
            md, gd = d.matrices()
            s = slice(4 * d.node, 4 * d.node + 4)
            M[s, s] += md
            G[s, s] += gd
        return M, K, self._damping(M, K), G

    def _damping(self, M: np.ndarray, K: np.ndarray) -> np.ndarray:
        d = self.damping
        if d.kind == "none":
            return np.zeros_like(M)
        if d.kind == "rayleigh":
            return d.alpha * M + d.beta * K
        if d.kind == "modal":
            w2, phi = scipy.linalg.eigh(K, M)
            flexible = w2 > 1e-6 * w2.max()
            phi = phi[:, flexible]
            wn = np.sqrt(w2[flexible])
            return M @ phi @ np.diag(2.0 * d.zeta * wn) @ phi.T @ M
        raise ValueError(f"shaft damping kind {d.kind!r}: allowed none, rayleigh, modal")

    def gravity_force(self, g: float, M: np.ndarray | None = None) -> np.ndarray:
        """Consistent gravity load ``F_g = M a_g`` (gravity along ``−y``), N and N·m.

        ``M``: the mass matrix of :meth:`matrices`, if already assembled.
        """
        if M is None:
            M, _, _, _ = self.matrices()
        acc = np.zeros(self.n_dof)
        acc[1::4] = -g
        return M @ acc

    def dof(self, node: int, name: str) -> int:
        """Global index of DOF ``name`` (``x``, ``y``, ``theta_x``, ``theta_y``) of ``node``."""
        return DOF_PER_NODE * node + DOF_NAMES.index(name)
