"""Squeeze-film damper faults: a locked damper and a starved film.

Each acts on the damper of one support, with the fault's severity ``s``:

**Locked damper** (:class:`DamperLock`).  The housing's O-rings harden, a centering pin or
dirt jams it, and the housing no longer floats in its damper: a lock of stiffness ``k_ℓ`` and
damping ``c_ℓ`` holds it at the position ``x_ℓ`` (from the damper centre; where it sat when
it jammed, or the centre of an O-ring seat),

    F_lock = −s (k_ℓ (x_sd − x_ℓ) + c_ℓ ẋ_sd)

on the housing (beside the film and the centering spring).  With ``k_ℓ`` well above the
bearing's stiffness the bearing runs as if rigidly mounted: the damper's damping is gone
(Zeidan, San Andrés & Vance 1996, lock-up).

**Oil starvation** (:class:`OilStarvation`).  A starved supply (a blocked feed hole, a low
supply pressure) lets air into the damper film: the lubricant becomes a bubbly mixture of gas
volume fraction ``s β``, whose viscosity ``μ (1 − s β)`` (Diaz & San Andrés 2001, the
homogeneous mixture at small fractions) carries the film's pressure ``p = p̃ μ R²/Cd²``, so
the film force of eqs (A8)–(A9) is scaled by ``1 − s β`` (cavitation as the film's own model).

The compiled kernels read the dampers' state at the current time from
``Workspace.dmp_dmg`` (``DF_*`` columns): the film factor, the lock's stiffness and damping
``s k_ℓ``, ``s c_ℓ`` and its force at the centre ``s k_ℓ x_ℓ``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

DF_FILM, DF_KLOCK, DF_CLOCK, DF_FX, DF_FY = range(5)
N_DAMPER_DAMAGE = 5
DEFAULT_LOCK_STIFFNESS = 1.0e10
"""N/m: a hundred times the compressor bearing's film stiffness."""
DEFAULT_LOCK_DAMPING = 1.0e6
"""N·s/m: about critical damping of the compressor's housing on the lock (an oscillating
stiff lock would hold the fast method to steps of its period)."""


@dataclass(frozen=True)
class AtDamper:
    """A fault of the squeeze-film damper at ``support``."""

    support: str

    def location(self) -> dict:
        """Where: the support."""
        return {"support": self.support}


@dataclass(frozen=True)
class DamperLock(AtDamper):
    """The damper at ``support`` locked at ``position`` (m, from its centre).

    ``stiffness`` (N/m) and ``damping`` (N·s/m) of the lock at full severity.
    """

    position: tuple[float, float] = (0.0, 0.0)
    stiffness: float = DEFAULT_LOCK_STIFFNESS
    damping: float = DEFAULT_LOCK_DAMPING
    kind: str = "damper_lock"

    def parameters(self) -> dict:
        """Full-size parameters, SI."""
        return {"position": list(self.position), "stiffness": self.stiffness,
                "damping": self.damping}


@dataclass(frozen=True)
class OilStarvation(AtDamper):
    """The damper film at ``support`` starved: gas volume fraction ``gas_fraction`` at full size."""

    gas_fraction: float
    kind: str = "oil_starvation"

    def parameters(self) -> dict:
        """Full-size parameters: the gas volume fraction of the film."""
        return {"gas_fraction": self.gas_fraction}


DAMPER_FAULTS = (DamperLock, OilStarvation)


def healthy_dampers(n_dampers: int) -> np.ndarray:
    """Return the ``(n_dampers, N_DAMPER_DAMAGE)`` state of healthy dampers (full film)."""
    d = np.zeros((n_dampers, N_DAMPER_DAMAGE))
    d[:, DF_FILM] = 1.0
    return d
