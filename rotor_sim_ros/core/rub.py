"""Rotor–stator rub at a shaft node: penalty contact with Coulomb friction.

A stator ring (seal, casing) of radial clearance ``c`` surrounds node ``n``, its centre offset by
``o`` from the bearing line (a partial rub: the orbit touches one side).  With the node's
displacement ``u`` relative to the ring centre, ``r = |u|``, ``e = u/r`` and the penetration
``δ = r − c``, the contact acts while ``δ > 0`` (Muszynska 1989; Childs 1993, the rub chapter):

    F_n = s (k δ + c_c ṙ),  F_n ≥ 0,                      ṙ = u̇·e
    F = −F_n e − μ F_n sgn(v_t) e_t,   e_t = (−e_y, e_x),  v_t = u̇·e_t + Ω R_s

with ``s`` the fault's severity (the fraction of the ring's contact stiffness and damping
engaged), ``k``, ``c_c`` the contact stiffness and damping, ``μ`` the friction coefficient and
``R_s`` the shaft radius at the rub: ``Ω R_s`` is the surface speed, so friction opposes the
sliding of the rotor surface over the ring and drives backward whirl when the rub is full and
``μ`` large.  ``sgn`` is smoothed over :data:`SLIP_VELOCITY`.

The ring is rigid, or a flexible stator (:class:`Stator`): a ring of mass ``m_s`` on an
isotropic mount of stiffness ``k_s`` and damping ``c_s``, with its own displacement ``u_s``
(two structural DOFs the system adds).  The contact then acts on the relative motion,
``u → u − u_s`` and ``u̇ → u̇ − u̇_s`` above, and its reaction ``−F`` on the ring:

    m_s ü_s + c_s u̇_s + k_s u_s = −F

(Muszynska 2005, the rotor/stator model with a flexible stator; Childs 1993).  The ring's
rest position under its own weight is its centre ``o``, so its weight does not enter.
"""

from __future__ import annotations

from dataclasses import dataclass

SLIP_VELOCITY = 1.0e-3
"""Sliding speed (m/s) over which the friction's sign is smoothed (``tanh(v_t/SLIP_VELOCITY)``)."""


@dataclass(frozen=True)
class Stator:
    """A flexible stator ring: mass (kg), mount stiffness (N/m) and damping (N·s/m)."""

    mass: float
    stiffness: float
    damping: float = 0.0

    @property
    def natural_frequency(self) -> float:
        """The ring's undamped natural frequency on its mount, ``√(k_s/m_s)`` (rad/s)."""
        return (self.stiffness / self.mass) ** 0.5


@dataclass(frozen=True)
class Rub:
    """A rub ring at ``node``.

    Clearance (m), contact stiffness (N/m) and damping (N·s/m), friction coefficient, shaft
    radius there (m; 0: half the diameter of the shaft element at the node), ring-centre
    offset ``(x, y)`` (m) and the ring's :class:`Stator` (``None``: rigid).
    """

    node: int
    clearance: float
    stiffness: float
    damping: float
    friction: float
    shaft_radius: float
    offset: tuple[float, float] = (0.0, 0.0)
    stator: Stator | None = None
    kind: str = "rub"

    def location(self) -> dict:
        """Where: the node."""
        return {"node": self.node}

    def parameters(self) -> dict:
        """Full-size parameters, SI."""
        out = {"clearance": self.clearance, "stiffness": self.stiffness,
               "damping": self.damping, "friction": self.friction,
               "shaft_radius": self.shaft_radius, "offset": list(self.offset)}
        if self.stator is not None:
            out["stator"] = {"mass": self.stator.mass, "stiffness": self.stator.stiffness,
                             "damping": self.stator.damping}
        return out
