"""Figures of the study: orbits, spectra, time histories, step convergence and settling.

Built on the axes helpers of :mod:`rotor_sim_ros.tools.plots`; every figure is a
:class:`matplotlib.figure.Figure` on an Agg canvas, in µm, mrad, kN and Hz.  The panel
figures (:func:`fig_orbits`, :func:`fig_spectra`, :func:`fig_histories`) take one dict per
axes.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..tools.plots import circle, new_figure, orbit_axes, spectrum_axes
from .analysis import amplitude_spectrum
from .runs import UM, RunResult

ORDERS = (0.5, 1.0, 2.0, 3.0, 4.0, 5.0)
"""Running-speed orders marked on the spectra."""


def study_orbit(ax: Axes, x: np.ndarray, y: np.ndarray, title: str) -> None:
    """Draw an orbit (m) in µm as the study's panels do: thin, no end markers or legend."""
    orbit_axes(ax, x, y, title, lw=0.6, ends=False, legend=False, fontsize="small")


def clearance_circle(ax: Axes, radius: float, label: str) -> None:
    """Draw a clearance circle of ``radius`` (m) in red."""
    circle(ax, radius * UM, label, color="tab:red")


def _listed(value: object) -> list:
    """``value`` if it is a list, else a list of it (one signal or several per axes)."""
    return value if isinstance(value, list) else [value]


def _stacked(rows: list[dict], title: str, row_height: float,
             draw: Callable[[Axes, dict], None]) -> Figure:
    """Stack one axes per row, drawn by ``draw(ax, row)``, with legend and the row's title."""
    fig = new_figure(10.0, row_height * len(rows) + 0.8)
    axes = fig.subplots(len(rows), 1, squeeze=False)[:, 0]
    for ax, r in zip(axes, rows, strict=True):
        draw(ax, r)
        ax.legend(fontsize="x-small", loc="upper right")
        if r.get("title"):
            ax.set_title(r["title"], fontsize="small")
    fig.suptitle(title, fontsize="medium")
    return fig


def fig_step_convergence(runs: list[RunResult], t_event: float, title: str) -> Figure:
    """Plot the smallest pad film vs time after the step, for several methods and steps.

    The two bearings of the (mirror-symmetric) compressor behave alike; the smallest film
    over all pads of both is drawn.

    Parameters
    ----------
    runs : list of RunResult
        Runs of one case with different methods/steps (raw tails covering the step).
    t_event : float
        Time of the unbalance step, s.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The smallest pad film (µm) vs ms after the step.

    """
    fig = new_figure(8.0, 4.2)
    ax = fig.add_subplot()
    for r in runs:
        tail = r.tail
        h = tail.data["pads"][4::5].min(axis=0)
        lab = f"{r.method} {r.dt * 1e6:.3g} µs"
        if r.failure is not None:
            lab += (f": contact {1e3 * (r.failure.time - t_event):.2f} ms, "
                    f"{r.failure.location}")
        ax.plot((tail.times - t_event) * 1e3, h * UM, lw=0.9, label=lab)
    ax.set_xlabel("time after the step, ms")
    ax.set_ylabel("smallest pad film (both bearings), µm")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize="x-small")
    ax.set_title(title, fontsize="small")
    return fig


def fig_rotor_orbits(panels: list[tuple[RunResult, float, float, str]], title: str) -> Figure:
    """Draw the orbits of every shaft node along the rotor (3-D, the paper's Figs. 11, 17).

    Parameters
    ----------
    panels : list of tuple
        ``(result, t0, t1, subtitle)`` per axes: a run whose window holds every node
        (:func:`record_all_nodes`) and the time span drawn (s).
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The orbits, absolute (static sag included), µm, against the axial position.

    """
    fig = new_figure(7.0 * len(panels), 5.5)
    for i, (result, t0, t1, sub) in enumerate(panels):
        w = result.window
        sel = (w.times >= t0) & (w.times <= t1)
        z = np.asarray(result.model.rotor.nodes_z)
        ax = fig.add_subplot(1, len(panels), i + 1, projection="3d")
        for n in range(z.size):
            x = result.channel(w, "nodes", f"node{n}_x")[sel] * UM
            y = result.channel(w, "nodes", f"node{n}_y")[sel] * UM
            ax.plot(np.full(x.size, z[n]), x, y, lw=0.6)
        for s in result.model.supports:
            ax.text(z[s.node], 0, 0, f"{s.name}\n(node {s.node + 1})", fontsize="x-small")
        for d in result.model.rotor.disks:
            ax.plot([z[d.node]], [0.0], [0.0], "k.", ms=3)
        ax.set_xlabel("z, m")
        ax.set_ylabel("x, µm")
        ax.set_zlabel("y (up), µm")
        ax.set_title(sub, fontsize="small")
    fig.suptitle(title, fontsize="medium")
    return fig


def fig_orbits(panels: list[dict], title: str, width: float = 11.0,
               cols: int | None = None) -> Figure:
    """Draw orbits in a grid; each panel: ``x, y, title``, optional ``circle, circle_label``.

    Parameters
    ----------
    panels : list of dict
        One dict per axes.
    title : str
        Figure title.
    width : float
        Figure width, inches.
    cols : int, optional
        Columns (default: all panels in one row).

    Returns
    -------
    matplotlib.figure.Figure
        The orbits (µm).

    """
    cols = cols or len(panels)
    rows = math.ceil(len(panels) / cols)
    fig = new_figure(width, rows * (width / cols) + 0.8)
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax, p in zip(axes, panels, strict=False):
        if p.get("circle"):
            clearance_circle(ax, p["circle"], p.get("circle_label", ""))
        study_orbit(ax, p["x"], p["y"], p["title"])
        if p.get("circle"):
            ax.legend(fontsize="x-small", loc="upper right")
    fig.suptitle(title, fontsize="medium")
    return fig


def fig_spectra(rows: list[dict], title: str, speed_hz: float) -> Figure:
    """Stacked amplitude spectra; each row: ``x, dt, scale, ylabel, label`` (+ ``log``).

    Parameters
    ----------
    rows : list of dict
        One dict per axes (several signals per axes: ``x`` a list, ``label`` a list).
    title : str
        Figure title.
    speed_hz : float
        Running speed, Hz: the orders are marked up to 5.5 × it.

    Returns
    -------
    matplotlib.figure.Figure
        The spectra (Hann window, mean removed, scaling in the labels).

    """
    fmax = 5.5 * speed_hz

    def draw(ax: Axes, r: dict) -> None:
        for x, lab in zip(_listed(r["x"]), _listed(r["label"]), strict=True):
            f, a = amplitude_spectrum(x, r["dt"])
            spectrum_axes(ax, f, a * r["scale"], lab, r["ylabel"], fmax, speed_hz,
                          orders=ORDERS)
            if r.get("log", False):
                ax.set_yscale("log")

    return _stacked(rows, title, 2.4, draw)


def fig_histories(rows: list[dict], title: str) -> Figure:
    """Stacked time histories; each row: ``t, y`` (lists allowed), ``ylabel``, ``label``.

    Parameters
    ----------
    rows : list of dict
        One dict per axes.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The histories.

    """
    def draw(ax: Axes, r: dict) -> None:
        for y, lab in zip(_listed(r["y"]), _listed(r["label"]), strict=True):
            ax.plot(r["t"], y, lw=0.7, label=lab)
        ax.set_xlabel(r.get("xlabel", "time, s"))
        ax.set_ylabel(r["ylabel"])
        ax.grid(True, lw=0.3)

    return _stacked(rows, title, 2.2, draw)


def fig_settling(settle: dict, t_event: float) -> Figure:
    """Plot the journal orbit per revolution after the 32× step of each run that runs through.

    Parameters
    ----------
    settle : dict
        ``(variant, configuration)`` → ``(starts, radius, settling time)`` as
        :func:`~rotor_sim_ros.study.report.report_settling` returns them.
    t_event : float
        Time of the unbalance step, s.

    Returns
    -------
    matplotlib.figure.Figure
        The largest orbit radius per revolution (µm) vs ms after the step.

    """
    fig = new_figure(10.0, 4.0)
    ax = fig.add_subplot()
    for (label, lab), (starts, rad, ts) in settle.items():
        ax.plot((starts - t_event) * 1e3, rad * UM, lw=0.9,
                label=f"{label}, {lab}" + (f": ±5 % from {ts * 1e3:.0f} ms" if ts else
                                           ": not within ±5 % at the end"))
    ax.set_xlabel("time after the 32× step, ms")
    ax.set_ylabel("largest orbit radius per revolution, µm")
    ax.set_title("CASE 2 variants that run through: journal orbit per revolution in the right "
                 "bearing (relative to the housing)", fontsize="small")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize="x-small")
    return fig
