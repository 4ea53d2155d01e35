"""The study's report: the runs done so far, the printed lines and tables, the figures written.

:class:`Study` computes each distinct run once (:meth:`Study.run`), prints the markdown report
on stdout and writes the figures; :func:`outcome` gives a run's table cells and
:func:`report_settling` the settling of a run after its unbalance step.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..core.model import Model
from ..core.scenario import Scenario
from ..tools.plots import save_figures
from .analysis import per_revolution, settling_time
from .contact import contact_location
from .runs import UM, RunResult, run
from .variants import DISK5


@dataclass
class Study:
    """Output directory, mode, the runs done so far and the report lines."""

    out: Path
    quick: bool
    figures: list[Path] = field(default_factory=list)
    runs: dict = field(default_factory=dict)

    def run(self, model: Model, scenario: Scenario, *args, label: str, **options) -> RunResult:
        """:func:`run`, computed once per distinct run; a repeat is the first result relabelled.

        Runs are deterministic: a run is keyed on every argument of :func:`run` (defaults
        filled in, and the model's ``source``, which model equality ignores) but ``label`` and
        ``progress``.  A repeated run keeps the wall time of the first.
        """
        bound = inspect.signature(run).bind(model, scenario, *args, **options)
        bound.apply_defaults()
        key = (model.source,) + tuple(v for k, v in bound.arguments.items()
                                      if k not in ("label", "progress"))
        if key not in self.runs:
            self.runs[key] = run(model, scenario, *args, label=label, **options)
        return replace(self.runs[key], label=label)

    def emit(self, line: str = "") -> None:
        """Print one report line."""
        print(line, flush=True)

    def table(self, header: list[str], rows: list[list[str]]) -> None:
        """Print a markdown table."""
        self.emit("| " + " | ".join(header) + " |")
        self.emit("|" + "|".join("---" for _ in header) + "|")
        for r in rows:
            self.emit("| " + " | ".join(r) + " |")
        self.emit()

    def save(self, fig: Figure, name: str, dpi: int = 90) -> None:
        """Write ``fig`` as ``name`` in the output directory and list it among the figures."""
        self.figures += save_figures({name: fig}, self.out, dpi=dpi)


def outcome(r: RunResult, t_event: float) -> list[str]:
    """Table cells: outcome, where, max orbit, min film, wall."""
    s = r.stats
    if r.failure is None:
        what = f"runs through ({r.t_last:g} s)"
        where = "—"
        film = f"{s.get('pad_hmin', np.nan) * UM:.1f}"
    else:
        dt_ms = 1e3 * (r.failure.time - t_event)
        what = (f"contact at {r.failure.time:.5f} s ({dt_ms:.2f} ms, "
                f"{dt_ms * 1e-3 * r.speed_hz:.2f} rev after the step)")
        c = contact_location(r)
        where = (f"{r.failure.location}, {c['edge']} edge (θ = {c['theta_deg']:.1f}°)" if c
                 else r.failure.location)
        film = "0 (contact)"
    if r.suspect:
        what += (f" — NOT PHYSICAL: a recorded step moved a journal/housing by "
                 f"{100 * s['jump_max']:.0f} % of its clearance (fast-method step accepted "
                 "beyond its error tolerance)")
    return [what, where, f"{100 * s.get('orbit_max', np.nan):.0f}", film,
            f"{r.wall:.0f}"]


SETTLE_SIGNALS = (("journal", "{s}_x", "{s}_y", "journal orbit in '{s}' (relative to housing)"),
                  ("nodes", f"node{DISK5}_x", f"node{DISK5}_y", "disk #5 orbit (absolute)"),
                  ("dampers", "{s}_housing_x", "{s}_housing_y", "housing orbit in damper '{s}'"))




def report_settling(study: Study, r: RunResult, te: float, support: str,
                    label: str) -> tuple | None:
    """Print the per-revolution settling of the journal, disk #5 and (if any) the housing.

    Returns the journal's ``(starts, radius, settling time)``.
    """
    w = r.span(te, r.t_last)
    first = None
    for group, cx, cy, what in SETTLE_SIGNALS:
        if not w.data[group].size:
            continue
        cx, cy, what = (c.format(s=support) for c in (cx, cy, what))
        starts, rad = per_revolution(w.times, r.channel(w, group, cx), r.channel(w, group, cy), te,
                                     r.speed_hz)
        ts = settling_time(starts, rad, te)
        tail = rad[starts >= starts[-1] - 0.1] if rad.size else rad
        study.emit(f"{label}: {what}, largest radius about its centre per revolution over the "
                   f"last 0.1 s {tail.min() * UM:.1f}–{tail.max() * UM:.1f} µm; within ±5 % of "
                   "its final mean " + (f"from {ts:.3f} s after the step" if ts is not None else
                                        "not reached (no steady state within the run)"))
        if first is None:
            first = (starts, rad, ts)
    return first
