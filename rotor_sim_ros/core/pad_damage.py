"""Tilting-pad damage: a worn or wiped pad, a damaged pivot, a missing pad.

Each acts on one pad ``k`` of a tilting-pad bearing, with the fault's severity ``s``:

**Worn pad** (:class:`PadWear`).  Material of depth ``s w(ξ)`` is gone from the pad face,
``ξ = (θ − θ₁)/arc`` the position along the pad from its leading edge, so the film of eq (7)
is thicker there:

    h = h₀ + s w(ξ),    w(ξ) = d                       (uniform wear)
                        w(ξ) = d max(0, 1 − ξ/e)       (a wiped leading edge over e of the arc)

and ``∂h/∂θ`` of eq (9) gains ``s dw/dθ``.  Uniform wear is the pad with its clearance and its
assembled clearance both larger by ``s d`` (``Cp − Cb`` kept): eq (7) of such a pad is
``h₀ + s d``.  A wiped leading edge (babbitt wiped by a rub or a start without lift) takes away
the converging wedge where the film builds its pressure.  Wear grows over hours to months:
the film sees it as a geometry (its rate does not enter ``∂h/∂t``).

**Damaged pivot** (:class:`PivotDamage`).  A cracked or fretted pivot (a spherical seat worn
flat, a rocker back yielded) loses stiffness: ``k_piv → (1 − s λ) k_piv`` with ``λ`` the loss
at full severity, in the pad's radial equation and in the force the pivot passes to the
housing.  The pad's film becomes more compliant in series with its pivot (the pivot's
flexibility is the largest in series with a stiff film, Nicholas & Wygant 1995).

**Missing pad** (:class:`MissingPad`).  A pad lost from its seat (a broken retaining pin): its
film carries the share ``1 − s`` of its forces (0 at full severity), the bearing runs on the
others.  The pad's own DOFs stay in the state (its pivot spring holds them).

The compiled kernels read the pads' damage state at the current time from
``Workspace.pad_dmg`` (``DMG_*`` columns): the wear depth ``s d / Cp`` at the leading edge, the
taper ``1/e`` (0: uniform), the film's share and the pivot stiffness factor.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._jit import njit

WEAR_PROFILES = ("uniform", "leading_edge")
DMG_WEAR, DMG_TAPER, DMG_SHARE, DMG_KPIV = range(4)
N_PAD_DAMAGE = 4


@dataclass(frozen=True)
class AtPad:
    """A fault located at pad ``pad`` (1-based, by pivot angle) of the bearing at ``support``."""

    support: str
    pad: int

    def location(self) -> dict:
        """Where: the support and the pad."""
        return {"support": self.support, "pad": self.pad}


@dataclass(frozen=True)
class PadWear(AtPad):
    """Wear of pad ``pad`` (1-based) of the bearing at ``support``: ``depth`` m at full size.

    ``profile`` ``uniform`` or ``leading_edge`` (a wiped leading edge tapering to nothing at
    ``extent`` of the arc).
    """

    depth: float
    profile: str = "uniform"
    extent: float = 1.0
    kind: str = "pad_wear"

    @property
    def taper(self) -> float:
        """``1/e`` of the profile (0 for uniform wear)."""
        return 0.0 if self.profile == "uniform" else 1.0 / self.extent

    def parameters(self) -> dict:
        """Full-size parameters, SI."""
        return {"depth": self.depth, "profile": self.profile, "extent": self.extent}


@dataclass(frozen=True)
class PivotDamage(AtPad):
    """A pivot of pad ``pad`` (1-based) at ``support`` losing ``stiffness_loss`` of its k."""

    stiffness_loss: float
    kind: str = "pivot_damage"

    def parameters(self) -> dict:
        """Full-size parameters: the fraction of the pivot stiffness lost."""
        return {"stiffness_loss": self.stiffness_loss}


@dataclass(frozen=True)
class MissingPad(AtPad):
    """Pad ``pad`` (1-based) of the bearing at ``support`` gone from its seat."""

    kind: str = "missing_pad"

    def parameters(self) -> dict:
        """No parameters: at full severity the pad carries nothing."""
        return {}


PAD_FAULTS = (PadWear, PivotDamage, MissingPad)


def healthy_damage(n_pads: int) -> np.ndarray:
    """Return the ``(n_pads, N_PAD_DAMAGE)`` damage state of healthy pads (full share)."""
    d = np.zeros((n_pads, N_PAD_DAMAGE))
    d[:, DMG_SHARE] = 1.0
    d[:, DMG_KPIV] = 1.0
    return d


@njit
def wear_profile(damage, k, i, nn, dth):
    """Wear ``w̄`` (in clearances) at node ``i`` of the ``nn`` nodes of pad ``k``, and ``dw̄/dθ``.

    ``dth`` is the node spacing (rad); at the end of a wiped zone the slope is taken from the
    worn side.
    """
    wear = damage[k, DMG_WEAR]
    taper = damage[k, DMG_TAPER]
    if wear == 0.0:
        return 0.0, 0.0
    if taper == 0.0:
        return wear, 0.0
    xi = i / (nn - 1)
    rest = 1.0 - taper * xi
    if rest <= 0.0:
        return 0.0, 0.0
    return wear * rest, -wear * taper / (dth * (nn - 1))
