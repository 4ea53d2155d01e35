"""Residual unbalance of a balanced rotor: API 617's allowance on every disk, seeded phases.

A rotor balanced to API 617 keeps, in each correction plane, at most

    U_max = 6350 W / N   (g·mm, W in kg, N the maximum continuous speed in rpm)

where ``W`` is the rotor weight the plane carries.  Here every disk is a plane and carries the
rotor's mass in proportion to the disk's own mass, ``W_k = m_rotor m_k / Σ m_disk``.  A draw
puts ``U_k = fraction · u_k · U_max,k`` with ``u_k`` uniform in [0.5, 1] at a phase uniform in
[0, 2π) on each disk, from a PCG64 generator seeded with ``seed``: the same seed and model give
the same unbalance, and every disk's magnitude stays within the allowance for ``fraction ≤ 1``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .model import Model, Unbalance

API617_CONSTANT = 6350.0
"""``U_max = 6350 W/N`` g·mm with ``W`` in kg and ``N`` in rpm (API 617, residual unbalance)."""
LOWEST_SHARE = 0.5
"""Lower end of the uniform draw of each disk's share of its allowance."""


def api617_allowance(weight_kg: float, speed: float) -> float:
    """Return the API 617 allowance (kg·m) of a plane carrying ``weight_kg`` at ``speed``.

    ``speed`` in rad/s (the maximum continuous speed); ``6350 W/N`` g·mm converted to kg·m.
    """
    rpm = speed * 60.0 / (2.0 * math.pi)
    return API617_CONSTANT * weight_kg / rpm * 1e-6


@dataclass(frozen=True)
class ResidualUnbalance:
    """A seeded residual unbalance on every disk, ``fraction`` of the API 617 allowance at most.

    ``seed`` selects the draw; ``fraction`` in (0, 1] scales every disk's allowance.
    """

    seed: int
    fraction: float = 1.0

    def draw(self, model: Model) -> tuple[Unbalance, ...]:
        """Return the unbalance of every disk of ``model``, in disk order (module docstring).

        Raises ``ValueError`` for a rotor without disks.
        """
        disks = model.rotor.disks
        if not disks:
            raise ValueError(f"model {model.name!r} has no disks to carry a residual unbalance")
        total = sum(d.m for d in disks)
        rng = np.random.Generator(np.random.PCG64(self.seed))
        share = rng.uniform(LOWEST_SHARE, 1.0, len(disks))
        phase = rng.uniform(0.0, 2.0 * math.pi, len(disks))
        out = []
        for d, u, ph in zip(disks, share, phase, strict=True):
            allowance = api617_allowance(model.rotor.mass * d.m / total, model.speed)
            out.append(Unbalance(d.node, float(self.fraction * u * allowance), float(ph)))
        return tuple(out)


__all__ = ["ResidualUnbalance", "api617_allowance"]
