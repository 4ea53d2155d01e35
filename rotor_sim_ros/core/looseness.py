"""Mechanical looseness of a bearing pedestal: a housing mounted through a clearance.

The housing of the bearing at a support sits in a pedestal of mass ``m_p`` that is no longer
held tight on its foundation (loose hold-down bolts, a worn fit, a cracked base): it has two
structural DOFs of its own, ``p = (p_x, p_y)`` (the system appends them after the shaft's, as
a rub's flexible stator ring), and the bearing acts on the journal relative to it,

    f_j = f_bearing(u_j − p, u̇_j − ṗ),      m_p p̈ = −f_j + F_m(p, ṗ) − m_p g ŷ

(the bearing's reaction on the pedestal: the films' force of a tilting-pad or journal bearing,
or a linear bearing's).  The mount is piecewise linear with impact damping (Goldman &
Muszynska 1994; Muszynska & Goldman 1995, the rotor/bearing/stator system with looseness;
Ehrich 1988): inside the gap ``g = s c`` (``s`` the severity, ``c`` the full radial
clearance) only a soft stiffness ``k_i`` holds the pedestal (``k_i = 0``: nothing); once the
gap closes the mount's full stiffness ``k`` acts, with the impact damping ``c_m`` while in
contact.  Radially (``direction: radial``: a pedestal loose in a worn fit), with ``r = |p|``,
``e = p/r``:

    F_m = −k_i p − F_n e,     F_n = max(0, (k − k_i)(r − g) + c_m ṙ) for r > g, else 0

and vertically only (``direction: vertical``: a loose hold-down bolt; the pedestal is tight
sideways, ``F_x = −k p_x − c_m ṗ_x``) the same law on ``p_y`` alone, ``r = |p_y|``.
``F_n ≥ 0``: the mount pushes, never pulls (an impact ends when the pedestal rebounds).

At ``s = 0`` the gap is shut and the mount is the linear tight pedestal of stiffness ``k``:
with ``k`` far above the bearing's stiffness and ``m_p`` small the machine is the healthy one
on a rigid housing.  The pedestal's rest position under the bearing's static load ``W`` and its
weight is on its mount's bottom: ``p_y = −(W + m_p g)/k_i`` while that is inside the gap, else
``p_y = −g − (W + m_p g − k_i g)/k``.  The pads' pivots carry their force into the pedestal
in the pads' frame, which follows the pedestal: the pedestal takes the films' reaction, which
is the pivots' force plus the pads' own inertia ``m_pad γ̈`` (kilograms against the
pedestal's); the body force of the pedestal's acceleration on the pads is left out (as a
damper's ``housing_acceleration: false``).  A pedestal's bearing has a fixed housing (no
squeeze-film damper: a damper's housing is a mount of its own).  Stable bearings on a loose
pedestal show ½X, ⅓X and harmonics of 1X and a flattened (truncated) orbit once the unbalance
force lifts the pedestal off its seat (Bently & Hatch 2002, the looseness chapter).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ._jit import njit

DIRECTIONS = ("radial", "vertical")


@dataclass(frozen=True)
class PedestalLooseness:
    """A loose pedestal at ``support`` (its name).

    ``clearance`` (m, the radial gap at full severity), ``stiffness`` (N/m, the mount once the
    gap has closed), ``damping`` (N·s/m, impact damping in contact), ``mass`` (kg, the
    pedestal with the bearing's housing), ``inner_stiffness`` (N/m inside the gap, below
    ``stiffness``) and ``direction`` (``radial`` or ``vertical``: the gap in ``y`` only).
    """

    support: str
    clearance: float
    stiffness: float
    damping: float
    mass: float
    inner_stiffness: float = 0.0
    direction: str = "radial"
    kind: str = "looseness"

    def __post_init__(self) -> None:
        if self.direction not in DIRECTIONS:
            raise ValueError(f"direction {self.direction!r}: allowed {', '.join(DIRECTIONS)}")
        if not 0.0 <= self.inner_stiffness < self.stiffness:
            raise ValueError("inner_stiffness must be in [0, stiffness)")

    def location(self) -> dict:
        """Where: the support."""
        return {"support": self.support}

    def parameters(self) -> dict:
        """Full-size parameters, SI."""
        return {"clearance": self.clearance, "stiffness": self.stiffness,
                "damping": self.damping, "mass": self.mass,
                "inner_stiffness": self.inner_stiffness, "direction": self.direction}

    def rest_position(self, load: float, severity: float, gravity: float) -> float:
        """Return the pedestal's static ``p_y`` (m) under a downward bearing load ``load`` (N)."""
        w = load + self.mass * gravity
        g = severity * self.clearance
        if self.inner_stiffness > 0.0 and w <= self.inner_stiffness * g:
            return -w / self.inner_stiffness
        return -g - (w - self.inner_stiffness * g) / self.stiffness


@njit
def _contact(r, rdot, gap, k_in, k, c):
    """Return the normal force ``F_n`` of the mount's stop at distance ``r`` (0 in the gap)."""
    if r <= gap:
        return 0.0
    fn = (k - k_in) * (r - gap) + c * rdot
    return fn if fn > 0.0 else 0.0


@njit
def mount_force(px, py, vx, vy, gap, k_in, k, c, vertical, out):
    """Mount force on the pedestal (module docstring) into ``out[0:2]``.

    ``out[2]`` the gap left (m, negative in contact: ``g − r``), ``out[3]`` ``F_n`` (N).
    """
    if vertical:
        r = abs(py)
        sgn = 1.0 if py >= 0.0 else -1.0
        fn = _contact(r, sgn * vy, gap, k_in, k, c)
        out[0] = -k * px - c * vx
        out[1] = -k_in * py - fn * sgn
    else:
        r = math.hypot(px, py)
        ex = px / r if r > 0.0 else 0.0
        ey = py / r if r > 0.0 else 0.0
        fn = _contact(r, vx * ex + vy * ey, gap, k_in, k, c)
        out[0] = -k_in * px - fn * ex
        out[1] = -k_in * py - fn * ey
    out[2] = gap - r
    out[3] = fn


@njit
def mount_jacobian(px, py, vx, vy, gap, k_in, k, c, vertical, D, Dv):
    """``∂F_m/∂p`` into ``D[0:2, 0:2]`` and ``∂F_m/∂ṗ`` into ``Dv[0:2, 0:2]`` (added)."""
    if vertical:
        D[0, 0] -= k
        Dv[0, 0] -= c
        D[1, 1] -= k_in
        r = abs(py)
        sgn = 1.0 if py >= 0.0 else -1.0
        if _contact(r, sgn * vy, gap, k_in, k, c) > 0.0:
            D[1, 1] -= k - k_in
            Dv[1, 1] -= c
        return
    D[0, 0] -= k_in
    D[1, 1] -= k_in
    r = math.hypot(px, py)
    if r == 0.0:
        return
    e = (px / r, py / r)
    fn = _contact(r, vx * e[0] + vy * e[1], gap, k_in, k, c)
    if fn <= 0.0:
        return
    # F = −F_n e: ∂/∂p = −(k − k_i) e eᵀ − (F_n / r)(I − e eᵀ) (the damping's ṙ ignored in the
    # geometric term); ∂/∂ṗ = −c_m e eᵀ
    for a in range(2):
        for b in range(2):
            eab = e[a] * e[b]
            D[a, b] -= (k - k_in) * eab + fn / r * ((1.0 if a == b else 0.0) - eab)
            Dv[a, b] -= c * eab
