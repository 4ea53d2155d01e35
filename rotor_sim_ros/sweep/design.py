"""Design points of a sweep: a full grid, seeded random sampling or a Latin hypercube.

A :class:`Factor` is either discrete (its ``values``) or continuous (a ``range`` ``[lo, hi]``
on a linear or logarithmic scale, optionally restricted to integers).  :func:`design_points`
returns one ``{factor name: value}`` mapping per run:

* ``grid``: every combination of the factors' levels (``values``, or ``levels`` points evenly
  spread over the range, ends included), the first factor varying slowest;
* ``random``: ``samples`` points drawn independently and uniformly (on the factor's scale) from
  ``numpy.random.default_rng(seed)``;
* ``latin_hypercube``: ``samples`` points of a Latin hypercube
  (``scipy.stats.qmc.LatinHypercube`` seeded with ``seed``): every factor's range is cut into
  ``samples`` strata of equal probability and each stratum is used exactly once.

A random or hypercube coordinate ``u`` in ``[0, 1)`` becomes a value by
:meth:`Factor.from_unit`: the ``floor(u · n)``-th of ``n`` discrete values, ``lo + u (hi −
lo)`` on a linear scale, ``lo (hi / lo)^u`` on a log scale, and for integers the
``floor(u · (hi − lo + 1))``-th integer from ``lo``.  The same seed gives the same points.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc

from .dotted import FieldPath

KINDS = ("grid", "random", "latin_hypercube")
SCALES = ("linear", "log")
MAX_RUNS = 1_000_000
"""Largest number of runs a design may have."""

Value = float | int | str | bool


@dataclass(frozen=True)
class Factor:
    """One varied quantity: its index column ``name``, the paths it sets and its levels.

    Exactly one of ``values`` (discrete levels) and ``range`` (``(lo, hi)``) is given;
    ``levels`` is the number of grid points over a range, ``scale`` ``linear`` or ``log``,
    ``integer`` restricts a range to the integers ``lo..hi``.
    """

    name: str
    paths: tuple[FieldPath, ...]
    values: tuple[Value, ...] | None = None
    range: tuple[float, float] | None = None
    scale: str = "linear"
    levels: int | None = None
    integer: bool = False

    def grid_levels(self) -> tuple[Value, ...]:
        """Return the factor's levels in a grid design."""
        if self.values is not None:
            return self.values
        lo, hi = self.range
        n = self.levels
        if self.integer:
            return tuple(int(v) for v in np.unique(np.round(np.linspace(lo, hi, n))))
        if self.scale == "log":
            points = np.geomspace(lo, hi, n)
        else:
            points = np.linspace(lo, hi, n)
        points[0], points[-1] = lo, hi  # exact ends
        return tuple(float(v) for v in points)

    def from_unit(self, u: float) -> Value:
        """Return the value at the unit coordinate ``u`` in ``[0, 1)`` (see the module text)."""
        if self.values is not None:
            return self.values[min(int(math.floor(u * len(self.values))), len(self.values) - 1)]
        lo, hi = self.range
        if self.integer:
            lo_i, hi_i = int(lo), int(hi)
            return min(lo_i + int(math.floor(u * (hi_i - lo_i + 1))), hi_i)
        if self.scale == "log":
            return float(lo * (hi / lo) ** u)
        return float(lo + u * (hi - lo))


def grid_size(factors: tuple[Factor, ...]) -> int:
    """Return the number of points of the full grid of ``factors``."""
    return math.prod(len(f.grid_levels()) for f in factors)


def design_points(kind: str, factors: tuple[Factor, ...], samples: int | None = None,
                  seed: int = 0) -> list[dict[str, Value]]:
    """Return the design's points, one ``{factor name: value}`` per run, in run order.

    ``samples`` and ``seed`` are used by ``random`` and ``latin_hypercube`` only.  Without
    factors a design has one point (the base run) per sample, or one for a grid.
    """
    names = [f.name for f in factors]
    if kind == "grid":
        return [dict(zip(names, combo, strict=True))
                for combo in itertools.product(*(f.grid_levels() for f in factors))]
    if kind == "random":
        unit = np.random.default_rng(seed).random((samples, len(factors)))
    elif kind == "latin_hypercube":
        unit = (qmc.LatinHypercube(d=len(factors), rng=np.random.default_rng(seed))
                .random(samples) if factors else np.zeros((samples, 0)))
    else:
        raise ValueError(f"design kind {kind!r}: allowed {', '.join(KINDS)}")
    return [{f.name: f.from_unit(float(u)) for f, u in zip(factors, row, strict=True)}
            for row in unit]
