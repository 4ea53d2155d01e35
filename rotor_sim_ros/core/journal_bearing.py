"""Fixed-geometry journal bearings: plain cylindrical and two-lobe, as lobes fixed to the housing.

A fixed-geometry bearing is a set of **lobes**, arcs of the bore between the axial oil-supply
grooves, each machined with the clearance ``Cp`` about its own centre of curvature, offset
towards the lobe's middle angle ``θp`` by ``Cp − Cb`` (preload ``m = 1 − Cb/Cp``, ``Cb`` the
assembled clearance). A lobe is a tilting pad that does not move: the film of eq (7) with
``δ = γ = 0``,

    h̄ = h/Cp = 1 − X̄ cos θ − Ȳ sin θ − m cos(θ − θp),   ∂h̄/∂t = −(Ẋ cos θ + Ẏ sin θ)/Cp

and eq (5) is solved on it by the pad film kernel (:class:`.tilting_pad.PadFilmKernel`), with
the same turbulence factors, cavitation models and solid contact, and ``p̃ = 0`` at the lobe's
edges: the grooves are at ambient pressure (the supply pressure is neglected against the film
pressure, as in the finite-bearing tables of Someya 1989). A bearing without grooves has one
lobe round the whole journal, a periodic film (``p̃(0) = p̃(2π)``), and no preload.

* ``plain``: the cylindrical bore, ``m = 0``, one lobe between each pair of neighbouring
  grooves (or the whole ring);
* ``two_lobe`` (elliptical, "lemon"): two lobes between two grooves, each with the preload
  ``m`` towards its middle; at ``m = 0`` it is the plain bearing with two grooves.

The lobes have no degrees of freedom: the bearing's force on the journal is the sum of its
lobes' film forces, and its linearised coefficients are their derivatives
(:func:`.linearize.bearing_coefficients`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .tilting_pad import BearingForces, Pad, PadFilmKernel, SolidContact, TiltingPadBearing

JOURNAL_TYPES = ("plain", "two_lobe")


@dataclass(frozen=True)
class JournalBearing:
    """A fixed-geometry journal bearing at shaft node ``node`` (SI, angles in rad).

    ``kind``: ``"plain"`` or ``"two_lobe"``; ``clearance``: the lobes' machined radial
    clearance ``Cp`` (the plain bearing's radial clearance ``C``); ``preload``: ``m`` of a
    two-lobe bearing (0 for plain); ``grooves``: the centre angles of the axial supply grooves
    (from +x towards +y, increasing), each ``groove_width`` wide; ``n_elements`` per lobe (the
    whole ring of a grooveless bearing); ``axial_exponent`` is ``n`` of eq (4) (2: the
    parabolic profile of the short-bearing solution).
    """

    node: int
    kind: str
    diameter: float
    length: float
    clearance: float
    viscosity: float
    density: float
    grooves: tuple[float, ...] = ()
    groove_width: float = 0.0
    preload: float = 0.0
    n_elements: int = 60
    axial_exponent: float = 2.0
    turbulence: bool = False
    cavitation: str = "reynolds"
    contact_threshold: float = 0.0
    contact: SolidContact | None = None

    def __post_init__(self) -> None:
        if self.kind not in JOURNAL_TYPES:
            raise ValueError(f"kind {self.kind!r}: allowed {JOURNAL_TYPES}")
        if self.kind == "two_lobe" and len(self.grooves) != 2:
            raise ValueError("a two-lobe bearing has two grooves, one at each end of a lobe")
        if self.kind == "plain" and self.preload != 0.0:
            raise ValueError("a plain bearing has no preload")
        if self.grooves and not 0.0 < self.groove_width:
            raise ValueError("grooves need a width > 0")

    @property
    def radius(self) -> float:
        """Journal radius R, m."""
        return 0.5 * self.diameter

    @property
    def bearing_clearance(self) -> float:
        """Assembled clearance ``Cb = Cp (1 − m)``, m."""
        return self.clearance * (1.0 - self.preload)

    def lobes(self) -> tuple[Pad, ...]:
        """Return the lobes as pads fixed to the housing (no mass, no support: they do not move).

        Between neighbouring grooves ``g_i``, ``g_{i+1}`` a lobe spans
        ``g_i + w/2 … g_{i+1} − w/2`` with its preload towards the middle; a single groove
        leaves one lobe of ``2π − w``, none the whole ring.
        """
        if not self.grooves:
            return (Pad(0.5 * math.pi, 2.0 * math.pi, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),)
        g = list(self.grooves)
        out = []
        for i, a in enumerate(g):
            b = g[i + 1] if i + 1 < len(g) else g[0] + 2.0 * math.pi
            lead = a + 0.5 * self.groove_width
            arc = (b - a) - self.groove_width
            out.append(Pad(lead + 0.5 * arc, arc, 0.5, self.preload, 0.0, 0.0, 0.0, 0.0, 0.0,
                           0.0))
        return tuple(out)

    def film_bearing(self) -> TiltingPadBearing:
        """Return the lobes as the film of a pad bearing (:class:`.tilting_pad.PadFilmKernel`)."""
        return TiltingPadBearing(
            node=self.node, diameter=self.diameter, length=self.length,
            pad_clearance=self.clearance, viscosity=self.viscosity, density=self.density,
            pads=self.lobes(), n_elements=self.n_elements, axial_exponent=self.axial_exponent,
            turbulence=self.turbulence, cavitation=self.cavitation,
            contact_threshold=self.contact_threshold, contact=self.contact)

    def forces(self, journal: np.ndarray, speed: float,
               cavitation: str | None = None) -> BearingForces:
        """Film forces of every lobe for ``journal = (X, Y, Ẋ, Ẏ)`` (m, m/s) at ``speed`` (rad/s).

        ``cavitation`` overrides the bearing's model for this evaluation;
        :attr:`.tilting_pad.BearingForces.total` is the bearing's force on the journal.
        """
        kern = PadFilmKernel((self.film_bearing(),))
        n = len(self.lobes())
        return kern.evaluate(np.asarray(journal, float).reshape(1, 4), np.zeros((n, 4)), speed,
                             cavitation)


def sommerfeld_number(brg: JournalBearing, speed: float, load: float) -> float:
    """Sommerfeld number ``S = μ N L D / W (R/C)²`` (``N`` in rev/s, ``C = Cb``)."""
    n = speed / (2.0 * math.pi)
    return brg.viscosity * n * brg.length * brg.diameter / load * \
        (brg.radius / brg.bearing_clearance) ** 2


__all__ = ["JournalBearing", "JOURNAL_TYPES", "sommerfeld_number"]
