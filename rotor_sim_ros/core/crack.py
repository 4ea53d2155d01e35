"""Breathing transverse crack in a shaft element (Mayes & Davies 1984, cosine breathing).

A straight-fronted crack of depth ``a`` in an element of diameter ``D`` lies in the rotor at
the angle ``θc`` (its normal, from the rotor's reference mark).  Open, it takes away the
bending stiffness across the crack: for bending about the axis parallel to the crack front, the
section keeps only its uncracked segment, whose second moment ``I_c`` about its own centroid
(:func:`cracked_inertia`) is below the full ``I``.  The element's stiffness in the plane of the
crack normal ``n = (cos β, sin β)``, ``β = φ + θc``, loses ``α = 1 − I_c/I`` of its planar
stiffness ``K_p`` (on the displacement along ``n`` and the slope in that plane); the other plane
keeps it (a simplification: the crack's local flexibility spread over the element, so the
element length sets how local the crack is).

It breathes: gravity bends the rotor, and the crack opens when it turns into the tension side.
With ``ψ`` the angle between ``n`` and the element's bending direction (the direction of its
mean lateral displacement), Mayes' law ``f = (1 + cos ψ)/2`` scales the stiffness loss, so the
cracked element's force is ``−(K − f s α K_n) u``, with ``α`` that of the full depth ``a`` and
the severity ``s`` the fraction of that stiffness loss reached (a growing crack).  The 2X and 3X
harmonics grow with the loss, and the 1X vector changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def cracked_inertia(diameter: float, depth: float) -> float:
    """Second moment (m⁴) of a circular section cut by a straight crack of ``depth`` (m).

    The uncracked segment (the disk minus the segment of height ``depth``), about its own
    centroidal axis parallel to the crack front, by integration across the section.
    """
    r = 0.5 * diameter
    if depth <= 0.0:
        return math.pi * r**4 / 4.0
    y_front = r - depth          # the crack front; the segment y > y_front is cut
    y = np.linspace(-r, y_front, 4001)
    width = 2.0 * np.sqrt(np.maximum(r * r - y * y, 0.0))
    area = np.trapezoid(width, y)
    yc = np.trapezoid(width * y, y) / area
    return float(np.trapezoid(width * (y - yc) ** 2, y))


@dataclass(frozen=True)
class Crack:
    """A crack in shaft element ``element`` (nodes ``element`` and ``element + 1``).

    ``depth`` is the full depth (m), ``angle`` the crack normal's angle in the rotor (rad).
    """

    element: int
    depth: float
    angle: float = 0.0
    kind: str = "crack"

    def location(self) -> dict:
        """Where: the element."""
        return {"element": self.element}

    def parameters(self) -> dict:
        """Full-size parameters, SI."""
        return {"depth": self.depth, "angle": self.angle}
