"""Linear stability of the running machine, for the ground truth of oil whirl and whip.

A rotor on fixed-geometry journal bearings is a healthy machine that can be unstable: the
films' cross-coupled stiffness feeds a forward whirl at about half the running speed (oil
whirl), and once the speed passes about twice the first forward critical speed the whirl
locks onto that critical (oil whip; Newkirk & Taylor 1925, Muszynska 1986; Childs 1993
ch. 3).  What a labeller needs is what the simulator knows of it: the linearisation about the
static equilibrium at the current speed ``Ω`` (:func:`.linearize.modal_analysis`, with the
bearings' exact film derivatives) has the eigenvalues ``λ = −ζ ω_n ± j ω_d``; the least stable
mode is the one of smallest log decrement ``δ = −2π Re λ / Im λ``.  ``δ < 0``: the equilibrium
is unstable and the orbit grows into a limit cycle at about that mode's frequency; ``ω_d/Ω``
is its whirl frequency ratio.

:class:`StabilityTable` computes it on a grid of speeds in steps of :data:`SPEED_STEP`
(relative) as the run reaches them, and interpolates linearly between the two grid speeds
around ``Ω`` (linearly in ``log Ω``): a speed transient costs one modal analysis per grid
speed it passes.
"""

from __future__ import annotations

import math

import numpy as np

from .equilibrium import EquilibriumError
from .linearize import modal_analysis
from .system import RotorSystem

SPEED_STEP = 0.01
"""Relative spacing of the grid speeds of :class:`StabilityTable`."""
MIN_SPEED = 1.0
"""Speeds (rad/s) below which no stability is reported (a rotor at rest has no film)."""


class StabilityTable:
    """The least stable mode of ``system`` against speed, computed as speeds are asked for."""

    def __init__(self, system: RotorSystem, n_modes: int = 8):
        self.system = system
        self.n_modes = n_modes
        self._grid: dict[int, tuple[float, float, str] | None] = {}

    def _mode(self, k: int) -> tuple[float, float, str] | None:
        """``(δ, ω_d rad/s, whirl)`` of the least stable mode at grid speed ``k``, or ``None``.

        ``None`` where there is no equilibrium or no oscillatory mode at that speed.
        """
        if k not in self._grid:
            speed = (1.0 + SPEED_STEP) ** k
            try:
                m = modal_analysis(self.system, speed, self.n_modes)
            except EquilibriumError:
                self._grid[k] = None
            else:
                if m.log_decrement.size == 0:
                    self._grid[k] = None
                else:
                    i = int(np.argmin(m.log_decrement))
                    self._grid[k] = (float(m.log_decrement[i]), float(m.frequency[i]),
                                     m.whirl[i])
        return self._grid[k]

    def at(self, speed: float) -> dict | None:
        """Return the least stable mode at ``speed`` (rad/s), interpolated between grid speeds.

        ``log_decrement`` (–), ``frequency`` (Hz, damped), ``whirl_ratio`` (its frequency over
        the running speed's), ``whirl`` (of the nearer grid speed) and ``unstable``
        (``log_decrement < 0``); ``None`` below :data:`MIN_SPEED` or where a grid speed has
        no equilibrium.
        """
        speed = abs(float(speed))
        if speed < MIN_SPEED:
            return None
        x = math.log(speed) / math.log(1.0 + SPEED_STEP)
        k = math.floor(x)
        lo, hi = self._mode(k), self._mode(k + 1)
        if lo is None or hi is None:
            return None
        f = x - k
        logdec = (1.0 - f) * lo[0] + f * hi[0]
        freq = ((1.0 - f) * lo[1] + f * hi[1]) / (2.0 * math.pi)
        return {"log_decrement": logdec, "frequency": freq,
                "whirl_ratio": freq * 2.0 * math.pi / speed,
                "whirl": lo[2] if f < 0.5 else hi[2], "unstable": bool(logdec < 0.0)}


__all__ = ["StabilityTable", "SPEED_STEP"]
