"""Engineering plots of a recorded bag (``rotor-sim plot``), drawn with matplotlib's Agg canvas.

Figures are built with :class:`matplotlib.figure.Figure` (no ``pyplot`` state), one per file:

=========================  ====================================================================
file                       content
=========================  ====================================================================
``orbit_bearings.png``     journal centre relative to its housing, per tilting-pad bearing,
                           inside the bearing clearance circle ``Cb`` (µm)
``orbit_nodes.png``        orbits of the recorded shaft nodes (µm, fixed frame)
``orbit_housings.png``     housing (bearing outer ring) inside the damper clearance ``Cd`` (µm)
``probes.png``             probe time histories (µm), titled with each probe's µm pk-pk
``bearing_forces.png``     film force on the journal per bearing, x and y (N)
``pads_<support>.png``     per pad: pivot force F_p (N), tilt δ (mrad), pivot γ (µm),
                           minimum film (µm)
``spectrum_<probe>.png``   amplitude spectrum of one probe (µm pk-pk, Hann window) with the
                           running-speed orders marked
``waterfall_<probe>.png``  spectra of successive blocks vs time (µm pk-pk, Hann, 50 % overlap)
=========================  ====================================================================

Clearances and disk names come from the bag's ``rotor_sim_ros`` metadata record
(:func:`~rotor_sim_ros.tools.bag.model_summary`) or, failing that, from the shipped model named
in the streams' descriptions; without either the circles are left out and the title says so.
All data on the wire are SI; the conversion to display units happens here only.

The axes helpers (:func:`new_figure`, :func:`circle`, :func:`orbit_axes`, :func:`mark_orders`,
:func:`spectrum_axes`, :func:`save_figures`) serve the figures of the paper study
(:mod:`rotor_sim_ros.study.figures`) too; the bag reader is imported only by
:func:`build_figures`, so that they do not need ROS.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from ..monitoring.diagnostic_data import (
    cascade,
    frequency_axis,
    keyphasor_indices,
    per_revolution_pk_pk,
)
from ..monitoring.spectrum import make_window, power_spectrum

if TYPE_CHECKING:
    from .bag import Recording, StreamData

UM = 1e6
MRAD = 1e3
ORDERS = (0.5, 1.0, 2.0, 3.0)
SCALING_LABEL = "µm pk-pk"


class PlotError(ValueError):
    """A recording that cannot give a figure (e.g. too few samples for a spectrum)."""


def new_figure(width: float, height: float) -> Figure:
    """Empty figure of ``width`` × ``height`` inches, constrained layout, on an Agg canvas."""
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def circle(ax: Axes, radius_um: float, label: str, style: str = "-",
           color: str = "0.4") -> None:
    """Draw a clearance circle of ``radius_um`` (µm) about the origin."""
    th = np.linspace(0.0, 2.0 * math.pi, 361)
    ax.plot(radius_um * np.cos(th), radius_um * np.sin(th), style, color=color, lw=1.0,
            label=label)


def orbit_axes(ax: Axes, x: np.ndarray, y: np.ndarray, title: str, lw: float = 0.8,
               ends: bool = True, legend: bool = True, **title_style: str) -> None:
    """Draw an orbit ``x, y`` (m) in µm on equal axes.

    ``ends`` marks the first and last sample, ``legend`` adds the legend and ``title_style``
    goes to the title (e.g. ``fontsize="small"``).
    """
    x, y = np.asarray(x), np.asarray(y)
    ax.plot(x * UM, y * UM, lw=lw, label="orbit")
    if ends and x.size:
        ax.plot(x[0] * UM, y[0] * UM, "o", ms=4, color="tab:green", label="start")
        ax.plot(x[-1] * UM, y[-1] * UM, "s", ms=4, color="tab:red", label="end")
    ax.set_xlabel("x (horizontal), µm")
    ax.set_ylabel("y (vertical, up), µm")
    ax.set_title(title, **title_style)
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.3)
    if legend:
        ax.legend(loc="upper right", fontsize="x-small")


def _orbit_grid(n: int) -> tuple[Figure, list]:
    """Make a figure of ``n`` orbit axes, two per row."""
    cols = max(min(n, 2), 1)
    rows = max(math.ceil(n / cols), 1)
    fig = new_figure(5.5 * cols, 5.0 * rows)
    return fig, [fig.add_subplot(rows, cols, i + 1) for i in range(n)]


def _time_span(stream: StreamData) -> str:
    t = stream.times
    return f"t = {t[0]:.3f}–{t[-1]:.3f} s" if t.size else "no samples"


def bearing_orbits(rec: Recording, summary: dict) -> Figure:
    """Journal orbits relative to the housing, one axes per bearing, with the ``Cb`` circle."""
    journal = rec.stream("journal")
    supports = [c[:-2] for c in journal.channels if c.endswith("_x")]
    fig, axes = _orbit_grid(len(supports))
    bearings = summary.get("bearings", {})
    for ax, s in zip(axes, supports, strict=True):
        b = bearings.get(s)
        if b is not None:
            circle(ax, b["bearing_clearance"] * UM,
                    f"bearing clearance Cb = {b['bearing_clearance'] * UM:.1f} µm")
            if abs(b["pad_clearance"] - b["bearing_clearance"]) > 1e-12:
                circle(ax, b["pad_clearance"] * UM,
                        f"pad clearance Cp = {b['pad_clearance'] * UM:.1f} µm", "--")
        where = "" if b is not None else " (clearance unknown)"
        orbit_axes(ax, journal.channel(f"{s}_x"), journal.channel(f"{s}_y"),
                    f"journal in bearing '{s}' (relative to housing){where}")
    fig.suptitle(f"Shaft orbits at the bearings, {_time_span(journal)}")
    return fig


def node_orbits(rec: Recording, summary: dict) -> Figure:
    """Orbits of the recorded shaft nodes (fixed frame, static deflection included)."""
    nodes = rec.stream("nodes")
    names = [c[:-2] for c in nodes.channels if c.endswith("_x")]
    disks = {int(v): k for k, v in summary.get("disks", {}).items()}
    fig, axes = _orbit_grid(len(names))
    for ax, n in zip(axes, names, strict=True):
        node = int(n.removeprefix("node"))
        label = f"node {node}" + (f" ({disks[node]})" if node in disks else "")
        orbit_axes(ax, nodes.channel(f"{n}_x"), nodes.channel(f"{n}_y"), label)
    fig.suptitle(f"Shaft orbits at the recorded nodes (absolute), {_time_span(nodes)}")
    return fig


def housing_orbits(rec: Recording, summary: dict) -> Figure:
    """Housing orbits inside the damper clearance circle ``Cd``, one axes per damper."""
    dampers = rec.stream("dampers")
    supports = [c[:-len("_housing_x")] for c in dampers.channels if c.endswith("_housing_x")]
    fig, axes = _orbit_grid(len(supports))
    info = summary.get("dampers", {})
    for ax, s in zip(axes, supports, strict=True):
        d = info.get(s)
        if d is not None:
            circle(ax, d["clearance"] * UM,
                    f"damper clearance Cd = {d['clearance'] * UM:.1f} µm")
        where = "" if d is not None else " (clearance unknown)"
        orbit_axes(ax, dampers.channel(f"{s}_housing_x"), dampers.channel(f"{s}_housing_y"),
                    f"housing in damper '{s}'{where}")
    fig.suptitle(f"Squeeze-film damper housing orbits, {_time_span(dampers)}")
    return fig


def probe_title(name: str, values: np.ndarray, angle: np.ndarray | None) -> str:
    """Title of a probe's history: its vibration pk-pk without the drift of the DC gap.

    With the keyphasor angle, the largest pk-pk within one revolution
    (:func:`~rotor_sim_ros.monitoring.diagnostic_data.per_revolution_pk_pk`) and, apart, the
    change of the per-revolution mean (the drift); without it, ``max − min`` of the window.
    """
    revs = per_revolution_pk_pk(values, angle) if angle is not None else np.zeros((1, 0))
    if revs.shape[1] == 0:
        ptp = float(np.ptp(values)) * UM if values.size else 0.0
        return f"probe {name}: {ptp:.2f} {SCALING_LABEL} over the window"
    pulses = keyphasor_indices(angle)
    means = [values[a:b].mean() for a, b in zip(pulses[:-1], pulses[1:], strict=True)]
    drift = (max(means) - min(means)) * UM
    return (f"probe {name}: {revs.max() * UM:.2f} {SCALING_LABEL} (largest within one "
            f"revolution); DC gap drift {drift:.2f} µm over the window")


def probe_histories(rec: Recording) -> Figure:
    """Time history of every probe, titled with its vibration pk-pk (:func:`probe_title`)."""
    probes = rec.stream("probes")
    n = len(probes.channels)
    fig = new_figure(10.0, 2.2 * n + 1.0)
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    t = probes.times
    angle = _angle(rec, probes)
    for ax, name, values in zip(axes, probes.channels, probes.data, strict=True):
        ax.plot(t, values * UM, lw=0.7, label=name)
        ax.set_xlabel("time, s")
        ax.set_ylabel("displacement, µm")
        ax.set_title(probe_title(name, values, angle), fontsize="small")
        ax.grid(True, lw=0.3)
        ax.legend(loc="upper right", fontsize="x-small")
    fig.suptitle("Proximity probes (shaft relative to the probe mount)")
    return fig


def bearing_forces(rec: Recording) -> Figure:
    """Film force on the journal per bearing, x and y components."""
    forces = rec.stream("bearing_forces")
    supports = [c[:-3] for c in forces.channels if c.endswith("_fx")]
    fig = new_figure(10.0, 2.6 * len(supports) + 1.0)
    axes = fig.subplots(len(supports), 1, sharex=True, squeeze=False)[:, 0]
    for ax, s in zip(axes, supports, strict=True):
        ax.plot(forces.times, forces.channel(f"{s}_fx"), lw=0.7, label="F_x")
        ax.plot(forces.times, forces.channel(f"{s}_fy"), lw=0.7, label="F_y")
        ax.set_xlabel("time, s")
        ax.set_ylabel("force, N")
        ax.set_title(f"bearing '{s}': film force on the journal", fontsize="small")
        ax.grid(True, lw=0.3)
        ax.legend(loc="upper right", fontsize="x-small")
    fig.suptitle("Bearing forces")
    return fig


def pad_histories(rec: Recording, support: str) -> Figure:
    """Pivot force, tilt, pivot displacement and minimum film of each pad of one bearing."""
    pads = rec.stream("pads")
    prefix = f"{support}_pad"
    pad_ids = sorted({int(c[len(prefix):].split("_")[0]) for c in pads.channels
                      if c.startswith(prefix)})
    rows = (("force", "pivot force F_p (compression +), N", 1.0),
            ("tilt", "tilt δ, mrad", MRAD),
            ("pivot", "pivot displacement γ, µm", UM),
            ("h_min", "minimum film, µm", UM))
    fig = new_figure(10.0, 10.0)
    axes = fig.subplots(len(rows), 1, sharex=True)
    for ax, (key, label, scale) in zip(axes, rows, strict=True):
        for k in pad_ids:
            ax.plot(pads.times, pads.channel(f"{prefix}{k}_{key}") * scale, lw=0.7,
                    label=f"pad {k}")
        ax.set_xlabel("time, s")
        ax.set_ylabel(label)
        ax.grid(True, lw=0.3)
        ax.legend(loc="upper right", fontsize="x-small", ncols=min(len(pad_ids), 4))
    fig.suptitle(f"Pads of bearing '{support}', {_time_span(pads)}")
    return fig


def _angle(rec: Recording, probes: StreamData) -> np.ndarray | None:
    """Return the keyphasor angle at the probes' samples, or ``None``."""
    if not rec.has("keyphasor"):
        return None
    kp = rec.stream("keyphasor")
    if "shaft_angle" not in kp.channels or not np.array_equal(kp.index, probes.index):
        return None
    return kp.channel("shaft_angle")


def _running_speed_hz(rec: Recording) -> float | None:
    if not rec.has("keyphasor"):
        return None
    kp = rec.stream("keyphasor")
    if "shaft_speed" not in kp.channels or kp.data.shape[1] == 0:
        return None
    return float(np.mean(kp.channel("shaft_speed"))) / (2.0 * math.pi)


def mark_orders(ax: Axes, speed_hz: float | None, fmax: float, color: str = "0.3",
                orders: Sequence[float] = ORDERS) -> None:
    """Mark the running-speed ``orders`` below ``fmax`` (Hz) on a spectrum's axes."""
    if speed_hz is None or speed_hz <= 0:
        return
    for order in orders:
        f = order * speed_hz
        if f < fmax:
            ax.axvline(f, color=color, ls=":", lw=0.8, alpha=0.7)
            ax.text(f, 0.99, f" {order:g}X", transform=ax.get_xaxis_transform(),
                    va="top", fontsize="x-small", color=color)


def spectrum_axes(ax: Axes, f: np.ndarray, amp: np.ndarray, label: str, ylabel: str,
                  fmax: float, speed_hz: float | None,
                  orders: Sequence[float] = ORDERS, freq_units: str = "hz",
                  log: bool = False) -> None:
    """Draw an amplitude spectrum up to ``fmax`` (Hz) with the running-speed orders marked.

    ``freq_units`` (``hz``, ``cpm``, ``orders``: :func:`~rotor_sim_ros.monitoring.
    diagnostic_data.frequency_axis`) sets the frequency axis, ``log`` a logarithmic amplitude.
    """
    sel = f <= fmax
    fx, xlabel = frequency_axis(f, speed_hz, freq_units)
    scale = float(fx[1] / f[1]) if f.size > 1 and f[1] > 0 else 1.0
    ax.plot(fx[sel], amp[sel], lw=0.8, label=label)
    mark_orders(ax, None if speed_hz is None else speed_hz * scale, fmax * scale,
                orders=orders)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_xlim(0.0, fmax * scale)
    if log:
        ax.set_yscale("log")
    ax.grid(True, lw=0.3)


def _fmax(speed_hz: float | None, dt: float) -> float:
    nyquist = 0.5 / dt
    if speed_hz is None or speed_hz <= 0:
        return nyquist
    return min(nyquist, max(10.0 * speed_hz, 100.0))


def probe_spectrum(rec: Recording, probe: str, freq_units: str = "hz",
                   log: bool = False) -> Figure:
    """Amplitude spectrum of one probe over the whole record (Hann window, µm pk-pk)."""
    probes = rec.stream("probes")
    x = probes.channel(probe)
    if x.size < 16:
        raise PlotError(f"probe {probe!r}: {x.size} samples, too few for a spectrum")
    spec = power_spectrum(x - x.mean(), make_window("hann", x.size), probes.dt)
    speed = _running_speed_hz(rec)
    fmax = _fmax(speed, probes.dt)
    fig = new_figure(10.0, 4.5)
    ax = fig.add_subplot()
    spectrum_axes(ax, spec.frequencies, spec.amplitude("peak_to_peak") * UM, probe,
                  f"amplitude, {SCALING_LABEL}", fmax, speed, freq_units=freq_units, log=log)
    ax.legend(loc="upper right", fontsize="x-small")
    run = f", running speed {speed * 60:.0f} rpm" if speed else ""
    ax.set_title(f"Spectrum of probe {probe}: {SCALING_LABEL}, Hann window, "
                 f"Δf = {spec.df:.2f} Hz, mean removed, {_time_span(probes)}{run}",
                 fontsize="small")
    return fig


def probe_waterfall(rec: Recording, probe: str, freq_units: str = "hz",
                    log: bool = False) -> Figure:
    """Spectra of successive blocks of one probe vs time (Hann, 50 % overlap, µm pk-pk).

    The block aims at a line spacing of an eighth of the running speed, and is kept to at
    most a quarter of the record so that at least seven blocks are drawn. The order lines
    follow each block's own speed (:func:`~rotor_sim_ros.monitoring.diagnostic_data.cascade`).
    """
    probes = rec.stream("probes")
    x = probes.channel(probe)
    t = probes.times
    speed = _running_speed_hz(rec)
    wanted = math.ceil(8.0 / (speed * probes.dt)) if speed else 4096
    n = max(min(wanted, x.size // 4), 32)
    if x.size < 2 * n:
        raise PlotError(f"probe {probe!r}: {x.size} samples, too few for a waterfall")
    kp = rec.stream("keyphasor") if rec.has("keyphasor") else None
    omega = (kp.channel("shaft_speed") if kp is not None and kp.data.shape[1] == x.size
             else np.full(x.size, (speed or 0.0) * 2.0 * math.pi))
    cas = cascade(x, omega, t, probes.dt, n)
    spec = cas.spectrum
    fmax = _fmax(speed, probes.dt)
    f = spec.frequencies
    sel = f <= fmax
    amp = spec.amplitude("peak_to_peak")[:, sel] * UM
    unit = "cpm" if freq_units == "cpm" else "hz"
    fx, xlabel = frequency_axis(f[sel], None, unit)
    factor = 60.0 if unit == "cpm" else 1.0
    fig = new_figure(10.0, 6.0)
    ax = fig.add_subplot()
    norm = LogNorm(vmin=max(float(amp.max()) * 1e-4, 1e-12), vmax=max(float(amp.max()), 1e-11)
                   ) if log else None
    mesh = ax.pcolormesh(fx, cas.time, np.maximum(amp, 1e-12) if log else amp,
                         shading="nearest", cmap="viridis", norm=norm)
    cbar = fig.colorbar(mesh, ax=ax)
    cbar.set_label(f"amplitude, {SCALING_LABEL}")
    if np.any(cas.speed > 0):
        for order in ORDERS:
            line = order * cas.speed / (2.0 * math.pi) * factor
            if np.min(line) < fx[-1]:
                ax.plot(line, cas.time, ":", color="w", lw=0.9)
                ax.text(line[-1], cas.time[-1], f" {order:g}X", color="w",
                        fontsize="x-small", va="bottom")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("time (block centre), s")
    ax.set_xlim(0.0, fx[-1])
    ax.set_title(f"Waterfall of probe {probe}: {SCALING_LABEL}, Hann window, block {n} samples "
                 f"({n * probes.dt * 1e3:.1f} ms, Δf = {spec.df:.1f} Hz), 50 % overlap",
                 fontsize="small")
    return fig


def build_figures(rec: Recording, probe: str | None = None,
                  summary: dict | None = None, freq_units: str = "hz",
                  log: bool = False) -> dict[str, Figure]:
    """All figures the recording supports, keyed by file name.

    ``probe`` selects the probe of the spectrum, waterfall and cascade (default: the first);
    ``summary`` overrides the model summary found with the recording; ``freq_units`` (``hz``,
    ``cpm``, ``orders``) and ``log`` set the spectra's frequency and amplitude axes. The
    diagnostic set is :func:`~rotor_sim_ros.tools.diagnostic_plots.diagnostic_figures`.
    """
    from .bag import MissingDataError, model_summary_of
    from .diagnostic_plots import diagnostic_figures

    summary = model_summary_of(rec) if summary is None else summary
    figures: dict[str, Figure] = {}
    if rec.has("journal"):
        figures["orbit_bearings.png"] = bearing_orbits(rec, summary)
    if rec.has("nodes"):
        figures["orbit_nodes.png"] = node_orbits(rec, summary)
    if rec.has("dampers"):
        figures["orbit_housings.png"] = housing_orbits(rec, summary)
    if rec.has("probes"):
        probes = rec.stream("probes")
        figures["probes.png"] = probe_histories(rec)
        name = probe if probe is not None else probes.channels[0]
        if name not in probes.channels:
            raise MissingDataError(f"no probe {name!r} (probes: {', '.join(probes.channels)})")
        figures[f"spectrum_{name}.png"] = probe_spectrum(rec, name, freq_units, log)
        figures[f"waterfall_{name}.png"] = probe_waterfall(rec, name, freq_units, log)
        figures.update(diagnostic_figures(rec, summary, name, freq_units, log))
    elif probe is not None:
        raise MissingDataError(f"no probe {probe!r}: the bag has no probes topic")
    if rec.has("bearing_forces"):
        figures["bearing_forces.png"] = bearing_forces(rec)
    if rec.has("pads"):
        pads = rec.stream("pads")
        supports = dict.fromkeys(c.split("_pad")[0] for c in pads.channels if "_pad" in c)
        for s in supports:
            figures[f"pads_{s}.png"] = pad_histories(rec, s)
    return figures


def save_figures(figures: dict[str, Figure], out_dir: str | Path, dpi: int = 110) -> list[Path]:
    """Write each figure as ``out_dir/<name>`` (PNG); returns the paths in order."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, fig in figures.items():
        path = out / name
        fig.savefig(path, dpi=dpi)
        written.append(path)
    return written
