"""Faults of a scenario: what is wrong, where, and how badly over time.

A :class:`Fault` has a ``name``, a kind-specific model (:mod:`.rub`, :mod:`.misalignment`,
:mod:`.crack`, :mod:`.thermal_bow`) that says where it sits and what it does at full size, and
a :class:`Growth`: its severity ``s(t)`` in [0, 1], the fraction of that full size, as a
piecewise-linear table of ``(time, severity)`` points (before the first point ``s = 0``, after
the last the last value).  A step, a ramp and a table are all such tables
(:func:`step`, :func:`ramp`), so a degradation trend over minutes of simulated time is one
table.  The compiled kernels read the table (:func:`severity_at`); the ground truth reports it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ._jit import njit

MAX_GROWTH_POINTS = 64
"""Points of a growth table (the kernels' fixed table size)."""


@dataclass(frozen=True)
class Growth:
    """A severity history: ``(time s, severity)`` points, times non-decreasing, severity 0–1."""

    points: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        if not 1 <= len(self.points) <= MAX_GROWTH_POINTS:
            raise ValueError(f"a growth table has 1 to {MAX_GROWTH_POINTS} points, "
                             f"not {len(self.points)}")
        times = [t for t, _ in self.points]
        if any(b < a for a, b in zip(times, times[1:], strict=False)):
            raise ValueError("growth times must be non-decreasing")
        if any(not 0.0 <= s <= 1.0 for _, s in self.points):
            raise ValueError("severities must be in [0, 1]")

    @property
    def onset(self) -> float:
        """Time of the first point, s: the fault is absent before it."""
        return self.points[0][0]

    def table(self) -> np.ndarray:
        """Return the kernel's ``(MAX_GROWTH_POINTS, 2)`` table, padded with the last point."""
        tab = np.empty((MAX_GROWTH_POINTS, 2))
        pts = list(self.points) + [self.points[-1]] * (MAX_GROWTH_POINTS - len(self.points))
        tab[:] = np.array(pts, dtype=float)
        return tab

    def severity(self, t: np.ndarray | float) -> np.ndarray:
        """Severity at times ``t`` (the kernel's :func:`severity_at`, vectorised)."""
        tab = self.table()
        return np.array([severity_at(float(x), tab) for x in np.atleast_1d(t)])


def step(onset: float, severity: float = 1.0) -> Growth:
    """Return the growth of a fault that appears at ``onset`` with ``severity``."""
    return Growth(((onset, 0.0), (onset, severity)))


def ramp(onset: float, duration: float, severity: float = 1.0) -> Growth:
    """Return a growth from 0 at ``onset`` to ``severity`` after ``duration``, linear."""
    return Growth(((onset, 0.0), (onset + duration, severity)))


@njit
def severity_at(t, tab):
    """Severity of the growth table ``tab`` (:meth:`Growth.table`) at time ``t``.

    Piecewise linear between points; 0 before the first, the last value after the last; where
    two points share a time (a step) the later one holds from that time on.
    """
    n = tab.shape[0]
    if t < tab[0, 0]:
        return 0.0
    for i in range(n - 1):
        t1 = tab[i + 1, 0]
        if t < t1:
            t0 = tab[i, 0]
            if t1 <= t0:
                return tab[i + 1, 1]
            w = (t - t0) / (t1 - t0)
            return tab[i, 1] + w * (tab[i + 1, 1] - tab[i, 1])
    return tab[n - 1, 1]


@dataclass(frozen=True)
class Fault:
    """A named fault: its model (kind, location, full-size parameters) and its growth."""

    name: str
    model: Any
    growth: Growth

    @property
    def kind(self) -> str:
        """The fault kind (``rub``, ``misalignment``, ``crack``, ``thermal_bow``)."""
        return self.model.kind

    def describe(self) -> dict:
        """JSON-able description: name, kind, location, parameters, growth points."""
        return {"name": self.name, "kind": self.kind, "location": self.model.location(),
                "parameters": self.model.parameters(),
                "growth": [[float(t), float(s)] for t, s in self.growth.points]}


__all__ = ["Fault", "Growth", "step", "ramp", "severity_at", "MAX_GROWTH_POINTS"]
