"""Ng–Pan–Elrod turbulence coefficients, eqs (1a)–(1.3).

``1/kx`` and ``1/kz`` are the inverse flow factors of eq (1): ``1/12`` (laminar) below
``Re_h = 100``, fifth-order polynomials in ``log10 Re_h`` up to ``10⁴`` and linear in
``log10 Re_h`` above, with the local Reynolds number ``Re_h = ρ R ω h / μ`` of eq (1).
The printed fit is continuous at ``Re_h = 100`` to within 2 % but not at ``10⁴``: there the
polynomial gives ``1/kx = 0.01534`` and the top branch ``0.014`` (a 9 % step; ``1/kz`` steps by
2.4 %).  It is used as printed; the paper's bearing stays below ``Re_h ≈ 2·10³``.  The top
branch reaches zero at ``Re_h ≈ 1.7·10⁵``; model files are rejected if the film can get there
(``RE_MAX``).
"""

from __future__ import annotations

import math

from ._jit import njit

A = (-0.4489, 0.6703, -0.2904, 0.0502, -0.00306)
B = (-0.3340, 0.4772, -0.1822, 0.02628, -0.001242)
HIGH_X = (0.014, -0.0114)
HIGH_Z = (0.023, -0.0182)
RE_LAMINAR = 100.0
RE_TURBULENT = 10_000.0
RE_MAX = 1.0e5


@njit
def inverse_kx_kz(re: float) -> tuple[float, float]:
    """Return ``(1/kx, 1/kz)`` of eqs (1a), (1.2) at local Reynolds number ``re``."""
    if re < RE_LAMINAR:
        return 1.0 / 12.0, 1.0 / 12.0
    lg = math.log10(re)
    if re < RE_TURBULENT:
        ix = A[0] + lg * (A[1] + lg * (A[2] + lg * (A[3] + lg * A[4])))
        iz = B[0] + lg * (B[1] + lg * (B[2] + lg * (B[3] + lg * B[4])))
        return ix, iz
    return HIGH_X[0] + HIGH_X[1] * (lg - 4.0), HIGH_Z[0] + HIGH_Z[1] * (lg - 4.0)


@njit
def inverse_kx_kz_slope(re: float) -> tuple[float, float]:
    """``(d(1/kx)/dRe_h, d(1/kz)/dRe_h)`` of :func:`inverse_kx_kz` (zero when laminar)."""
    if re < RE_LAMINAR:
        return 0.0, 0.0
    lg = math.log10(re)
    scale = 1.0 / (re * math.log(10.0))
    if re < RE_TURBULENT:
        dx = A[1] + lg * (2.0 * A[2] + lg * (3.0 * A[3] + lg * 4.0 * A[4]))
        dz = B[1] + lg * (2.0 * B[2] + lg * (3.0 * B[3] + lg * 4.0 * B[4]))
        return dx * scale, dz * scale
    return HIGH_X[1] * scale, HIGH_Z[1] * scale
