"""Misalignment: a misaligned flexible coupling to the driver, or an offset bearing housing.

**Coupling** (at node ``n``, the coupling hub).  A flexible coupling of lateral stiffness
``k_l`` and angular stiffness ``k_a`` joins the rotor to the driver's shaft end, which sits at
the parallel offset ``s d`` and the angle ``s α`` (``s`` the severity; ``s = 0`` is the aligned
machine, the coupling then only adds its stiffness).  Its static part pulls the hub towards the
driver, a preload that moves the shaft centreline and changes the bearings' load, K and C:

    F = −k_l (u − s d),   M = −k_a (θ − s α)         on (x, y) and (θx, θy) of the node

A misaligned coupling also transmits forces that turn with the shaft: for a flexible coupling
the dominant one is at twice the running speed (Sekhar & Prabhu 1995), with a smaller 1X
part.  Here they are, with ``δ = s (|d| + |α| L_c)`` the combined misalignment (``L_c`` the
coupling's length):

    F_1X = f₁ k_l δ (cos(φ + ψ), sin(φ + ψ)),   F_2X = f₂ k_l δ (cos(2φ + 2ψ), sin(2φ + 2ψ))

``ψ`` the direction of ``d`` and ``f₁``, ``f₂`` the 1X and 2X fractions (parameters: the
coupling's kinematics set them; the defaults 0.1 and 0.5 follow the dominance of 2X).

**Bearing housing offset** (at a support).  The housing of a tilting-pad (or linear) bearing
sits at ``s d`` from the bearing line: the journal's position relative to the housing is
``u − s d``, so the bearing carries the statically indeterminate share of the rotor's weight
that the offset imposes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class CouplingMisalignment:
    """A flexible coupling at ``node`` misaligned by ``offset`` (m) and ``angle`` (rad).

    ``lateral_stiffness`` N/m, ``angular_stiffness`` N·m/rad, ``length`` m (the lever of the
    angle in the combined misalignment), ``fraction_1x`` and ``fraction_2x`` of the rotating
    forces.
    """

    node: int
    lateral_stiffness: float
    angular_stiffness: float
    offset: tuple[float, float]
    angle: tuple[float, float] = (0.0, 0.0)
    length: float = 0.1
    fraction_1x: float = 0.1
    fraction_2x: float = 0.5
    kind: str = "misalignment"

    @property
    def combined(self) -> float:
        """Combined misalignment at full severity, m: ``|d| + |α| L_c``."""
        return math.hypot(*self.offset) + math.hypot(*self.angle) * self.length

    def location(self) -> dict:
        """Where: the coupling node."""
        return {"coupling_node": self.node}

    def parameters(self) -> dict:
        """Full-size parameters, SI."""
        return {"lateral_stiffness": self.lateral_stiffness,
                "angular_stiffness": self.angular_stiffness, "offset": list(self.offset),
                "angle": list(self.angle), "length": self.length,
                "fraction_1x": self.fraction_1x, "fraction_2x": self.fraction_2x}


@dataclass(frozen=True)
class HousingOffset:
    """A bearing housing at ``support`` (its name) offset by ``offset`` (m) from the line."""

    support: str
    offset: tuple[float, float]
    kind: str = "misalignment"

    def location(self) -> dict:
        """Where: the support."""
        return {"support": self.support}

    def parameters(self) -> dict:
        """Full-size parameters, SI."""
        return {"offset": list(self.offset)}
