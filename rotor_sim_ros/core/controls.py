"""The live controls of a run: the unbalance per node and the target speed, and their checks.

ROS-free; the simulator node's parameters ``unbalance_magnitudes``, ``unbalance_phases_deg``,
``speed`` and ``speed_rate`` are these controls, checked here with the same rules at start-up
and for every live change.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from . import run_config
from .model import Unbalance
from .scenario import check_speed
from .schema import ModelFileError

MAX_SPEED = 1.0e4
"""Highest target speed a control may ask for, rad/s."""


@dataclass(frozen=True)
class Controls:
    """The live controls in parameter units: unbalance per node and the target speed."""

    magnitudes: tuple[float, ...]
    phases_deg: tuple[float, ...]
    speed: float

    def unbalance(self, nodes: Sequence[int]) -> tuple[Unbalance, ...]:
        """Return the unbalance table for :meth:`Simulation.set_unbalance`."""
        return tuple(Unbalance(n, m, math.radians(p))
                     for n, m, p in zip(nodes, self.magnitudes, self.phases_deg, strict=True))


def per_node(unbalance: Sequence[Unbalance], nodes: Sequence[int]) -> tuple[tuple[float, ...],
                                                                          tuple[float, ...]]:
    """Return the magnitudes (kg·m) and phases (deg) of an unbalance table per node of ``nodes``.

    Several entries at one node add as phasors (their forces add); a node without an entry has 0.
    """
    mags, phases = [], []
    for n in nodes:
        here = [u for u in unbalance if u.node == n]
        if len(here) == 1:
            mags.append(float(here[0].magnitude))
            phases.append(math.degrees(here[0].phase))
            continue
        total = sum((u.magnitude * cmath.exp(1j * u.phase) for u in here), 0j)
        mags.append(abs(total))
        phases.append(math.degrees(cmath.phase(total)) if total else 0.0)
    return tuple(mags), tuple(phases)


def format_unbalance(nodes: Sequence[int], controls: Controls) -> str:
    """Human-readable unbalance table, e.g. ``node 13: 0.00205 kg·m at 0°``."""
    if not nodes:
        return "none"
    return "; ".join(f"node {n}: {m:.4g} kg·m at {p:.4g}°"
                     for n, m, p in zip(nodes, controls.magnitudes, controls.phases_deg,
                                        strict=True))


def control_problem(values: Mapping[str, object], speed_rate: float, stage,
                    nodes: Sequence[int], sampling_label: str) -> str | None:
    """Why control values are not acceptable for a run (``None``: they are).

    ``values`` holds any of ``unbalance_magnitudes``, ``unbalance_phases_deg`` (one per node
    of ``nodes``) and ``speed``; ``stage`` is the run's output stage (a speed must keep 2X in
    its passband, :func:`~.run_config.check_band`, named ``sampling_label``) whose simulation
    gives the model (the films' Reynolds range, :func:`~.scenario.check_speed`).
    """
    n = len(nodes)
    for name in ("unbalance_magnitudes", "unbalance_phases_deg"):
        if name not in values:
            continue
        v = list(values[name] or [])
        if len(v) != n:
            return (f"{name} has {len(v)} values: must have one per unbalance node "
                    f"{list(nodes)} ({n} values, see unbalance_nodes)")
        for i, x in enumerate(v):
            if not math.isfinite(x) or (name == "unbalance_magnitudes" and x < 0):
                allowed = ">= 0 kg·m, finite" if name == "unbalance_magnitudes" else \
                    "a finite angle in degrees"
                return f"{name}[{i}] = {x}: must be {allowed}"
    if not speed_rate > 0:
        return (f"speed_rate = {speed_rate}: must be in (0, "
                f"{run_config.SETTINGS['speed_rate'].hi:g}] rad/s²")
    if "speed" not in values:
        return None
    speed = values["speed"]
    if not 0 < speed <= MAX_SPEED:
        return f"speed = {speed}: must be in (0, {MAX_SPEED:g}] rad/s"
    try:
        check_speed(stage.sim.model, speed, "parameter", "speed")
        run_config.check_band(stage.sample_rate, stage.samples_per_rev or 0, [speed],
                              sampling_label)
    except ModelFileError as exc:
        return str(exc)
    except run_config.RunConfigError as exc:
        return f"speed = {speed}: too fast for the output sampling: {exc}"
    return None
