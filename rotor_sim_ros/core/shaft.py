"""Timoshenko shaft element and rigid disk (paper Sec. III).

Each shaft node carries four DOFs in the order ``x, y, θx, θy`` (docs/model.md: rotations about
``+x`` and ``+y``).  In the ``x–z`` plane the slope of the deflection is ``dx/dz = θy``; in the
``y–z`` plane it is ``dy/dz = −θx``.  The element uses the interdependent interpolation of
the Timoshenko beam (cubic deflection, quadratic rotation, constant shear strain, exact for the
static beam), so the matrices below are the consistent mass (translation + rotary inertia), the
stiffness with bending and shear, and the gyroscopic matrix, each integrated by Gauss quadrature
from the shape functions rather than typed in as tables:

    M = ∫ ρA (N_xᵀN_x + N_yᵀN_y) + ρI (N_θxᵀN_θx + N_θyᵀN_θy) dz
    K = ∫ EI (N_θx'ᵀN_θx' + N_θy'ᵀN_θy') + κGA (γ_xzᵀγ_xz + γ_yzᵀγ_yz) dz
    G = ∫ ρIp (N_θxᵀN_θy − N_θyᵀN_θx) dz,   γ_xz = N_x' − N_θy,  γ_yz = N_y' + N_θx

with ``Ip = 2I``.  The gyroscopic term enters eq (23) as ``Ω G u̇``; for a disk it reads
``Id θ̈x + Ip Ω θ̇y = Mx`` and ``Id θ̈y − Ip Ω θ̇x = My`` (spin about ``+z``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(6)


def cowper_shear_coefficient(od: float, id_: float, poisson: float) -> float:
    """Cowper's shear coefficient κ of a solid or hollow circular section.

    ``κ = 6(1+ν)(1+r²)² / ((7+6ν)(1+r²)² + (20+12ν) r²)`` with ``r = id/od``.
    """
    r = id_ / od
    a = (1.0 + r * r) ** 2
    return 6.0 * (1.0 + poisson) * a / ((7.0 + 6.0 * poisson) * a + (20.0 + 12.0 * poisson) * r * r)


@dataclass(frozen=True)
class ShaftElement:
    """A uniform annular Timoshenko beam element between two adjacent nodes.

    Parameters
    ----------
    length, od, id_ : float
        Element length and outer / inner diameter, m (``id_ = 0`` for a solid section).
    E, G, rho : float
        Young's modulus (Pa), shear modulus (Pa) and density (kg/m³).
    shear_coefficient : float or None
        κ; ``None`` uses Cowper's value for the section with ``ν = E/(2G) − 1``.

    """

    length: float
    od: float
    id_: float
    E: float
    G: float
    rho: float
    shear_coefficient: float | None = None

    @property
    def area(self) -> float:
        """Cross-section area A, m²."""
        return np.pi / 4.0 * (self.od**2 - self.id_**2)

    @property
    def inertia(self) -> float:
        """Diametral area moment I, m⁴ (polar moment is 2I)."""
        return np.pi / 64.0 * (self.od**4 - self.id_**4)

    @property
    def kappa(self) -> float:
        """Shear coefficient κ actually used."""
        if self.shear_coefficient is not None:
            return self.shear_coefficient
        return cowper_shear_coefficient(self.od, self.id_, self.E / (2.0 * self.G) - 1.0)

    @property
    def mass(self) -> float:
        """Element mass, kg."""
        return self.rho * self.area * self.length

    @property
    def phi(self) -> float:
        """Shear deformation parameter Φ = 12 EI / (κ G A L²)."""
        return 12.0 * self.E * self.inertia / (self.kappa * self.G * self.area * self.length**2)

    def _shape(self, xi: np.ndarray) -> tuple[np.ndarray, ...]:
        """Interpolation rows at local coordinates ``xi`` ∈ [0, 1].

        Returns the 8-column rows of ``x, y, θx, θy`` and of their ``z`` derivatives, each of
        shape ``(len(xi), 8)``; element DOFs are ``(x1, y1, θx1, θy1, x2, y2, θx2, θy2)``.
        """
        L, p = self.length, self.phi
        s = 1.0 / (1.0 + p)
        one = np.ones_like(xi)
        # planar deflection w and rotation ψ = (slope) for dofs (w1, ψ1, w2, ψ2)
        nw = s * np.stack([
            1 - 3 * xi**2 + 2 * xi**3 + p * (1 - xi),
            L * (xi - 2 * xi**2 + xi**3 + 0.5 * p * (xi - xi**2)),
            3 * xi**2 - 2 * xi**3 + p * xi,
            L * (-(xi**2) + xi**3 + 0.5 * p * (-xi + xi**2)),
        ], axis=1)
        dnw = s / L * np.stack([
            -6 * xi + 6 * xi**2 - p * one,
            L * (1 - 4 * xi + 3 * xi**2 + 0.5 * p * (1 - 2 * xi)),
            6 * xi - 6 * xi**2 + p * one,
            L * (-2 * xi + 3 * xi**2 + 0.5 * p * (-1 + 2 * xi)),
        ], axis=1)
        npsi = s * np.stack([
            6.0 / L * (-xi + xi**2),
            1 - 4 * xi + 3 * xi**2 + p * (1 - xi),
            6.0 / L * (xi - xi**2),
            -2 * xi + 3 * xi**2 + p * xi,
        ], axis=1)
        dnpsi = s / L * np.stack([
            6.0 / L * (-one + 2 * xi),
            -4 * one + 6 * xi - p * one,
            6.0 / L * (one - 2 * xi),
            -2 * one + 6 * xi + p * one,
        ], axis=1)
        n = len(xi)
        rows = {k: np.zeros((n, 8)) for k in ("x", "y", "tx", "ty", "dx", "dy", "dtx", "dty")}
        # x-plane: (w, ψ) = (x, θy) at dofs (0, 3, 4, 7)
        xp = [0, 3, 4, 7]
        rows["x"][:, xp] = nw
        rows["dx"][:, xp] = dnw
        rows["ty"][:, xp] = npsi
        rows["dty"][:, xp] = dnpsi
        # y-plane: (w, ψ) = (y, −θx) at dofs (1, 2, 5, 6); θx = −ψ
        yp = [1, 2, 5, 6]
        sign = np.array([1.0, -1.0, 1.0, -1.0])
        rows["y"][:, yp] = nw * sign
        rows["dy"][:, yp] = dnw * sign
        rows["tx"][:, yp] = -npsi * sign
        rows["dtx"][:, yp] = -dnpsi * sign
        return (rows["x"], rows["y"], rows["tx"], rows["ty"],
                rows["dx"], rows["dy"], rows["dtx"], rows["dty"])

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Element mass, stiffness and gyroscopic matrices ``(M, K, G)``, each 8×8, SI."""
        xi = 0.5 * (_GAUSS_X + 1.0)
        w = 0.5 * self.length * _GAUSS_W
        nx, ny, ntx, nty, dnx, dny, dntx, dnty = self._shape(xi)
        rho_a = self.rho * self.area
        rho_i = self.rho * self.inertia
        ei = self.E * self.inertia
        kga = self.kappa * self.G * self.area
        gxz = dnx - nty
        gyz = dny + ntx

        def integ(a: np.ndarray, b: np.ndarray) -> np.ndarray:
            return np.einsum("g,gi,gj->ij", w, a, b)

        M = rho_a * (integ(nx, nx) + integ(ny, ny)) + rho_i * (integ(ntx, ntx) + integ(nty, nty))
        K = ei * (integ(dntx, dntx) + integ(dnty, dnty)) + kga * (integ(gxz, gxz) + integ(gyz, gyz))
        G = 2.0 * rho_i * (integ(ntx, nty) - integ(nty, ntx))
        return M, K, G


@dataclass(frozen=True)
class Disk:
    """A rigid disk lumped at a shaft node.

    Rigid disk lumped at a shaft node: mass ``m`` (kg), diametral ``Id`` and polar ``Ip``
    moments of inertia (kg·m²).
    """

    node: int
    m: float
    Id: float
    Ip: float

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Disk mass and gyroscopic matrices ``(M, G)`` on the node's 4 DOFs."""
        M = np.diag([self.m, self.m, self.Id, self.Id])
        G = np.zeros((4, 4))
        G[2, 3] = self.Ip
        G[3, 2] = -self.Ip
        return M, G
