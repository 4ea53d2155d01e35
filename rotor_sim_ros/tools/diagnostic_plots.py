"""The machinery-diagnostic plot set of ``rotor-sim plot`` (data from ``monitoring``).

=============================  ================================================================
file                           content
=============================  ================================================================
``bode.png``                   1X and 2X amplitude (µm pk-pk) and API phase lag (deg) vs rpm,
                               one column per probe, from keyphasor-referenced vectors
``polar.png``                  the 1X vector of each probe vs speed in polar form
``cascade_<probe>.png``        spectra of successive blocks stacked at their speed (rpm), with
                               order lines at every block's own speed (runs that change speed)
``full_spectrum_<X>_<Y>.png``  forward (+) and reverse (−) spectrum of each X/Y probe pair
``centreline.png``             shaft average centreline from the probes' DC gaps, per bearing,
                               inside the bearing clearance circle
``trend.png``                  overall (direct pk-pk), 1X, 2X and ½X vs time per probe
``orbit_<X>_<Y>.png``          direct and 1X-filtered orbit of the last revolutions of a pair,
                               keyphasor dots and the rotation arrow, the probe axes drawn
``probe_signals.png``          the transducers' voltages (gap voltage, keyphasor pulse) over the
                               last revolutions, when the model configures transducers
``campbell.png``               (``rotor-sim modes --campbell``) damped natural frequencies vs
                               speed, rotor modes forward/backward, pad modes apart, 1X/2X lines
=============================  ================================================================

Every figure's numbers come from :mod:`rotor_sim_ros.monitoring.diagnostic_data` (or
:func:`~rotor_sim_ros.core.linearize.campbell`); here they are only scaled to display units
(µm pk-pk, rpm, degrees, cpm) and drawn. The frame is the project's: ``x`` horizontal, ``y``
up, the shaft turning from ``+x`` towards ``+y`` (counter-clockwise, seen from ``+z``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..monitoring.diagnostic_data import (
    OrderTrack,
    cascade,
    filtered_orbit,
    frequency_axis,
    keyphasor_indices,
    order_track,
    pair_full_spectrum,
)
from ..monitoring.spectrum import pair_matrix, pair_to_fixed
from ..monitoring.vectors import synchronous_vectors
from .plots import SCALING_LABEL, UM, PlotError, circle, new_figure

if TYPE_CHECKING:
    from ..core.linearize import Campbell
    from .bag import Recording

RPM = 60.0 / (2.0 * math.pi)
TRACK_ORDERS = (0.5, 1.0, 2.0)
ORBIT_REVOLUTIONS = 4
"""Revolutions drawn in an orbit plot (the last ones of the record)."""
FIT_REVOLUTIONS = 8
"""Revolutions the 1X vectors of a filtered orbit are fitted over (at most; at least 5)."""
MAX_SPECTRA = 60
"""Most spectra a cascade draws (picked evenly over the record)."""
HEIGHT_SPACINGS = 5.0
"""Height of the largest line of a cascade, in spacings between its spectra."""
SPEED_CHANGE = 0.05
"""Smallest relative speed range of a record that gets a Bode, polar and cascade plot."""


def _pk_pk(values: np.ndarray) -> np.ndarray:
    """0-pk amplitude (m) → µm pk-pk."""
    return 2.0 * UM * np.asarray(values)


def _unwrapped_for_plot(lag_deg: np.ndarray) -> np.ndarray:
    """Phase lags in [0, 360) with NaN where they wrap, so a line does not cross the axes."""
    lag = np.asarray(lag_deg, dtype=np.float64).copy()
    jumps = np.flatnonzero(np.abs(np.diff(lag)) > 180.0)
    return np.insert(lag, jumps + 1, np.nan)


def _with_breaks(x: np.ndarray, lag_deg: np.ndarray) -> np.ndarray:
    """``x`` with NaN inserted where :func:`_unwrapped_for_plot` breaks the lags."""
    jumps = np.flatnonzero(np.abs(np.diff(np.asarray(lag_deg))) > 180.0)
    return np.insert(np.asarray(x, dtype=np.float64), jumps + 1, np.nan)


def _amplitude_axis(ax: Axes, log: bool) -> None:
    if log:
        ax.set_yscale("log")


class Inputs:
    """The probe and keyphasor samples of a recording, with their pairs and track."""

    def __init__(self, rec: Recording, revolutions: int = 8):
        probes, kp = rec.stream("probes"), rec.stream("keyphasor")
        if probes.data.shape[1] != kp.data.shape[1]:
            raise PlotError("probes and keyphasor hold different samples")
        self.probes = probes
        self.names = probes.channels
        self.angle = kp.channel("shaft_angle")
        self.speed = kp.channel("shaft_speed")
        self.times = probes.times
        extra = dict(probes.info.extra) if probes.info is not None else {}
        self.angles_deg = [float(a) for a in extra.get("probe_angles_deg",
                                                        [0.0] * len(self.names))]
        self.nodes = [int(n) for n in extra.get("nodes", [-1] * len(self.names))]
        self.pairs = [(self.names.index(x), self.names.index(y))
                      for x, y in extra.get("pairs", [])]
        self.track = order_track(probes.data, self.angle, self.speed, self.times,
                                 TRACK_ORDERS, revolutions)

    @property
    def changes_speed(self) -> bool:
        """Whether the blocks' speeds span more than :data:`SPEED_CHANGE` of their mean."""
        w = self.track.speed
        return w.size > 2 and float(np.ptp(w)) > SPEED_CHANGE * float(np.mean(np.abs(w)))


def bode(track: OrderTrack, names: tuple[str, ...], log: bool = False) -> Figure:
    """1X and 2X amplitude and phase lag vs speed, one column per probe."""
    fig = new_figure(3.6 * len(names) + 1.0, 6.5)
    axes = fig.subplots(2, len(names), sharex=True, squeeze=False)
    rpm = track.speed_rpm
    for c, name in enumerate(names):
        top, bottom = axes[0, c], axes[1, c]
        for order, style in ((1.0, "-"), (2.0, "--")):
            k = track.order_index(order)
            top.plot(rpm, _pk_pk(track.amplitude[:, c, k]), style, lw=1.0, label=f"{order:g}X")
            lag = np.degrees(track.phase_lag[:, c, k])
            bottom.plot(_with_breaks(rpm, lag), _unwrapped_for_plot(lag), style, lw=1.0,
                        label=f"{order:g}X")
        top.set_title(f"probe {name}", fontsize="small")
        top.set_ylabel(f"amplitude, {SCALING_LABEL}")
        _amplitude_axis(top, log)
        bottom.set_ylabel("phase lag, deg")
        bottom.set_ylim(0.0, 360.0)
        bottom.set_yticks(range(0, 361, 90))
        bottom.set_xlabel("speed, rpm")
        for ax in (top, bottom):
            ax.grid(True, lw=0.3)
            ax.legend(loc="upper right", fontsize="x-small")
    fig.suptitle(f"Bode plot: keyphasor-referenced vectors over {track.revolutions} "
                 "revolutions, API phase lag (keyphasor pulse to positive peak)")
    return fig


def polar(track: OrderTrack, names: tuple[str, ...]) -> Figure:
    """1X vector of each probe vs speed in polar form (radius µm pk-pk, angle = phase lag).

    The lag is laid off against the rotation, as the lag grows through a resonance, from the
    top of the plot (the keyphasor reference).
    """
    fig = new_figure(3.8 * len(names) + 0.5, 4.6)
    k = track.order_index(1.0)
    rpm = track.speed_rpm
    for c, name in enumerate(names):
        ax = fig.add_subplot(1, len(names), c + 1, projection="polar")
        ax.set_theta_zero_location("N")
        ax.set_theta_direction(-1)  # lag against the counter-clockwise rotation
        amp = _pk_pk(track.amplitude[:, c, k])
        lag = track.phase_lag[:, c, k]
        ax.plot(lag, amp, lw=0.8, color="0.5", label="1X vector")
        points = ax.scatter(lag, amp, c=rpm, s=8, cmap="viridis", label="block")
        for i in {0, len(rpm) - 1} if len(rpm) else set():
            ax.annotate(f"{rpm[i]:.0f} rpm", (lag[i], amp[i]), fontsize="x-small")
        ax.set_title(f"probe {name}: 1X, {SCALING_LABEL} at phase lag (deg)", fontsize="small")
        ax.set_xlabel(f"radius: amplitude, {SCALING_LABEL}", fontsize="x-small")
        ax.set_ylabel("angle: phase lag, deg", fontsize="x-small")
        ax.legend(loc="upper left", bbox_to_anchor=(-0.3, 1.12), fontsize="xx-small")
    cbar = fig.colorbar(points, ax=fig.axes)
    cbar.set_label("speed, rpm")
    fig.suptitle("Polar plot of the 1X vectors (phase lag clockwise from the top, against the "
                 "rotation)")
    return fig


def _spectrum_amplitude(power_amp: np.ndarray) -> np.ndarray:
    return power_amp * UM


def cascade_plot(inputs: Inputs, probe: str, freq_units: str = "hz", log: bool = False
                 ) -> Figure:
    """Spectra of successive blocks stacked at their own speed, with the order lines.

    The block is about 8 revolutions at the mean speed; each spectrum is drawn at its block's
    mean rpm and the order lines join ``n·speed`` of every block, so they follow the actual
    speed. The frequency axis is in Hz or cpm (orders would stack every order on one line).
    """
    c = inputs.names.index(probe)
    dt = inputs.probes.dt
    mean_hz = float(np.mean(np.abs(inputs.speed))) / (2.0 * math.pi)
    block = int(min(max(64, round(8.0 / (mean_hz * dt))) if mean_hz > 0 else 4096,
                    inputs.times.size // 4))
    cas = cascade(inputs.probes.data[c], inputs.speed, inputs.times, dt, block)
    unit = "cpm" if freq_units == "cpm" else "hz"
    f, xlabel = frequency_axis(cas.spectrum.frequencies, None, unit)
    keep = np.unique(np.linspace(0, cas.time.size - 1, min(cas.time.size, MAX_SPECTRA)
                                 ).round().astype(int))
    amp = _spectrum_amplitude(cas.spectrum.amplitude("peak_to_peak"))[keep]
    speed = cas.speed[keep]
    rpm = speed * RPM
    fmax_hz = min(0.5 / dt, max(5.0 * float(np.max(np.abs(speed))) / (2 * math.pi), 50.0))
    sel = cas.spectrum.frequencies <= fmax_hz
    fig = new_figure(10.0, 7.0)
    ax = fig.add_subplot()
    spacing = float(np.ptp(rpm)) / max(len(rpm) - 1, 1) or 1.0
    peak = float(np.max(amp[:, sel])) if amp[:, sel].size else 1.0
    scale = HEIGHT_SPACINGS * spacing / peak if peak > 0 else 1.0
    for i in reversed(range(len(rpm))):  # nearer (slower) spectra hide the ones behind
        values = amp[i, sel]
        if log:
            floor = peak * 1e-4
            values = np.log10(np.maximum(values, floor) / floor) * peak / 4.0
        z = len(rpm) - i
        ax.fill_between(f[sel], rpm[i], rpm[i] + values * scale, color="w", zorder=2 * z)
        ax.plot(f[sel], rpm[i] + values * scale, lw=0.6, color="tab:blue", zorder=2 * z + 1)
    factor = 60.0 if unit == "cpm" else 1.0
    top = int(np.argmax(speed))
    for order in (0.5, 1.0, 2.0, 3.0):
        ax.plot(order * speed / (2 * math.pi) * factor, rpm, ":", lw=0.9, color="0.3",
                zorder=4 * len(rpm))
        ax.text(order * speed[top] / (2 * math.pi) * factor, rpm[top], f" {order:g}X",
                fontsize="x-small", color="0.3", va="bottom", zorder=4 * len(rpm))
    ax.set_xlim(0.0, fmax_hz * factor)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("speed of the block, rpm (spectra offset by their speed)")
    height = ("log amplitude over 4 decades below the largest line" if log else
              f"a height of {HEIGHT_SPACINGS * spacing:.0f} rpm is {peak:.2f} "
              f"{SCALING_LABEL}")
    ax.set_title(f"Cascade of probe {probe}: {len(keep)} of {cas.time.size} Hann blocks of "
                 f"{block} samples (Δf = {cas.spectrum.df:.2f} Hz); {height}",
                 fontsize="small")
    ax.plot([], [], ":", color="0.3", label="orders at each block's speed")
    ax.plot([], [], color="tab:blue", label="block spectrum")
    ax.legend(loc="lower right", fontsize="x-small").set_zorder(5 * len(rpm))
    ax.grid(True, lw=0.3)
    return fig


def full_spectrum_plot(inputs: Inputs, pair: tuple[int, int], freq_units: str = "hz",
                       log: bool = False) -> Figure:
    """Forward (+f) and reverse (−f) spectrum of an X/Y pair over the record."""
    i, j = pair
    m = pair_matrix(inputs.angles_deg[i], inputs.angles_deg[j])
    x, y = pair_to_fixed(inputs.probes.data[i], inputs.probes.data[j], m)
    spec = pair_full_spectrum(x + 1j * y, inputs.probes.dt)
    speed_hz = float(np.mean(inputs.speed)) / (2.0 * math.pi)
    f, xlabel = frequency_axis(spec.frequencies, speed_hz, freq_units)
    amp = spec.amplitude("peak_to_peak") * UM
    limit_hz = min(0.5 / inputs.probes.dt, max(5.0 * speed_hz, 50.0))
    sel = np.abs(spec.frequencies) <= limit_hz
    fig = new_figure(10.0, 4.8)
    ax = fig.add_subplot()
    fwd, rev = sel & (spec.frequencies >= 0), sel & (spec.frequencies <= 0)
    ax.plot(f[fwd], amp[fwd], lw=0.8, color="tab:blue", label="forward (with rotation)")
    ax.plot(f[rev], amp[rev], lw=0.8, color="tab:red", label="reverse (against rotation)")
    scale = {"hz": speed_hz, "cpm": speed_hz * 60.0, "orders": 1.0}[freq_units]
    for order in (-2.0, -1.0, 1.0, 2.0):
        ax.axvline(order * scale, color="0.4", ls=":", lw=0.8)
        ax.text(order * scale, 0.99, f" {order:+g}X", transform=ax.get_xaxis_transform(),
                va="top", fontsize="x-small", color="0.4")
    _amplitude_axis(ax, log)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(f"circular component, {SCALING_LABEL}")
    names = f"{inputs.names[i]}/{inputs.names[j]}"
    ax.set_title(f"Full spectrum of the pair {names}: z = x + j·y in the fixed frame, Hann, "
                 f"Δf = {spec.df:.2f} Hz, {inputs.times[0]:.2f}–{inputs.times[-1]:.2f} s, "
                 f"orders at the mean speed {speed_hz * 60:.0f} rpm",
                 fontsize="small")
    ax.grid(True, lw=0.3)
    ax.legend(loc="upper right", fontsize="x-small")
    return fig


def centreline(inputs: Inputs, summary: dict) -> Figure:
    """Shaft average centreline per probe pair (DC gaps in the fixed frame), in ``Cb``."""
    bearings = {int(b["node"]): (name, b) for name, b in summary.get("bearings", {}).items()}
    fig = new_figure(5.5 * max(len(inputs.pairs), 1) + 1.0, 5.2)
    track = inputs.track
    rpm = track.speed_rpm
    points = None
    for p, (i, j) in enumerate(inputs.pairs):
        ax = fig.add_subplot(1, len(inputs.pairs), p + 1)
        m = pair_matrix(inputs.angles_deg[i], inputs.angles_deg[j])
        x, y = pair_to_fixed(track.mean[:, i], track.mean[:, j], m)
        where = bearings.get(inputs.nodes[i])
        if where is not None:
            name, b = where
            circle(ax, b["bearing_clearance"] * UM,
                   f"bearing clearance Cb = {b['bearing_clearance'] * UM:.1f} µm")
            title = f"pair {inputs.names[i]}/{inputs.names[j]} at bearing '{name}'"
        else:
            title = f"pair {inputs.names[i]}/{inputs.names[j]} (clearance unknown)"
        ax.plot(x * UM, y * UM, lw=0.8, color="0.5", label="average centreline")
        points = ax.scatter(x * UM, y * UM, c=rpm, s=10, cmap="viridis", zorder=3,
                            label="block (colour: rpm)")
        ax.plot([0.0], [0.0], "+", color="k", ms=10, label="bearing centre")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x (horizontal), µm")
        ax.set_ylabel("y (vertical, up), µm")
        ax.set_title(title, fontsize="small")
        ax.grid(True, lw=0.3)
        ax.legend(loc="upper right", fontsize="x-small")
    if points is not None:
        fig.colorbar(points, ax=fig.axes).set_label("speed, rpm")
    fig.suptitle(f"Shaft average centreline from the probes' DC gaps (average over "
                 f"{track.revolutions} revolutions)")
    return fig


def trend(track: OrderTrack, names: tuple[str, ...], log: bool = False) -> Figure:
    """Overall (direct pk-pk), 1X, 2X and ½X amplitude vs time, one axes per probe."""
    fig = new_figure(10.0, 2.3 * len(names) + 1.0)
    axes = fig.subplots(len(names), 1, sharex=True, squeeze=False)[:, 0]
    for c, (ax, name) in enumerate(zip(axes, names, strict=True)):
        ax.plot(track.time, track.direct_pk_pk[:, c] * UM, lw=1.0, color="k", label="overall")
        for order, style in ((1.0, "-"), (2.0, "--"), (0.5, ":")):
            k = track.order_index(order)
            ax.plot(track.time, _pk_pk(track.amplitude[:, c, k]), style, lw=1.0,
                    label=f"{order:g}X")
        _amplitude_axis(ax, log)
        ax.set_xlabel("time, s")
        ax.set_ylabel(f"amplitude, {SCALING_LABEL}")
        ax.set_title(f"probe {name}", fontsize="small")
        ax.grid(True, lw=0.3)
        ax.legend(loc="upper right", fontsize="x-small", ncols=4)
    fig.suptitle(f"Trend: overall and order amplitudes over blocks of {track.revolutions} "
                 "revolutions")
    return fig


def _rotation_arrow(ax: Axes, radius: float) -> None:
    """Draw a counter-clockwise arc arrow (the rotation) at ``radius`` about the origin."""
    th = np.linspace(math.radians(20), math.radians(70), 30)
    ax.plot(radius * np.cos(th), radius * np.sin(th), color="tab:gray", lw=1.2)
    ax.annotate("", xy=(radius * math.cos(th[-1]), radius * math.sin(th[-1])),
                xytext=(radius * math.cos(th[-3]), radius * math.sin(th[-3])),
                arrowprops={"arrowstyle": "-|>", "color": "tab:gray", "lw": 1.2})
    ax.text(radius * math.cos(th[10]) * 1.08, radius * math.sin(th[10]) * 1.08, "rotation",
            fontsize="x-small", color="tab:gray")


def orbit_plot(inputs: Inputs, pair: tuple[int, int]) -> Figure:
    """Direct and 1X-filtered orbit of the last revolutions of a pair, in the fixed frame.

    The probes' axes are drawn at their mounting angles; a dot marks the shaft position at
    each keyphasor pulse (the blank of a rack's orbit display); the arc arrow gives the sense
    of rotation. The orbit is centred on its mean (the DC gap is the centreline plot's).
    """
    i, j = pair
    pulses = keyphasor_indices(inputs.angle)
    if len(pulses) < ORBIT_REVOLUTIONS + 2:
        raise PlotError(f"{len(pulses)} keyphasor pulses: too few for an orbit of "
                        f"{ORBIT_REVOLUTIONS} revolutions")
    s, e = pulses[-ORBIT_REVOLUTIONS - 1], pulses[-1] + 1
    m = pair_matrix(inputs.angles_deg[i], inputs.angles_deg[j])
    rx, ry = inputs.probes.data[i, s:e], inputs.probes.data[j, s:e]
    x, y = pair_to_fixed(rx - rx.mean(), ry - ry.mean(), m)
    # the 1X vectors from up to FIT_REVOLUTIONS whole revolutions ending with the drawn ones
    f0 = pulses[max(0, len(pulses) - 1 - FIT_REVOLUTIONS)]
    v = synchronous_vectors(inputs.probes.data[[i, j], f0:e], inputs.angle[f0:e],
                            inputs.speed[f0:e], (1.0,))
    fx, fy = pair_to_fixed(*filtered_orbit(v.phasor[:, 0], inputs.angle[s:e]), m)
    dots = pulses[(pulses >= s) & (pulses < e)] - s
    fig = new_figure(11.0, 5.4)
    extent = 1.15 * max(float(np.max(np.hypot(x, y))), 1e-12) * UM
    names = f"{inputs.names[i]}/{inputs.names[j]}"
    for p, (ox, oy, label) in enumerate(((x, y, "direct"), (fx, fy, "1X-filtered"))):
        ax = fig.add_subplot(1, 2, p + 1)
        ax.plot(ox * UM, oy * UM, lw=0.9, label=f"{label} orbit")
        ax.plot(ox[dots] * UM, oy[dots] * UM, "o", ms=5, color="k", label="keyphasor")
        for c in (i, j):
            a = math.radians(inputs.angles_deg[c])
            ax.annotate("", xy=(extent * math.cos(a), extent * math.sin(a)), xytext=(0, 0),
                        arrowprops={"arrowstyle": "->", "color": "tab:green", "lw": 0.8})
            ax.text(extent * math.cos(a), extent * math.sin(a), f" {inputs.names[c]}",
                    fontsize="x-small", color="tab:green")
        _rotation_arrow(ax, 1.1 * extent)
        ax.set_xlim(-1.3 * extent, 1.3 * extent)
        ax.set_ylim(-1.3 * extent, 1.3 * extent)
        ax.set_aspect("equal")
        ax.set_xlabel("x (horizontal), µm")
        ax.set_ylabel("y (vertical, up), µm")
        ax.set_title(f"{label} orbit; probe axes in green", fontsize="small")
        ax.grid(True, lw=0.3)
        ax.legend(loc="lower right", fontsize="x-small")
    rpm = float(np.mean(inputs.speed[s:e])) * RPM
    fig.suptitle(f"Orbit of the pair {names}: last {ORBIT_REVOLUTIONS} revolutions, "
                 f"{inputs.times[s]:.3f}–{inputs.times[e - 1]:.3f} s, {rpm:.0f} rpm, seen from "
                 "+z (mean removed)")
    return fig


def rack_signals(rec: Recording, revolutions: int = 6) -> Figure:
    """Draw the transducers' voltages (``probe_signals``) over the last revolutions.

    Gap voltages are negative (``−S · gap``); the keyphasor's notch pulse is the once-per-turn
    dip. The span is the last ``revolutions`` turns when the keyphasor angle is known.
    """
    volts = rec.stream("probe_signals")
    t = volts.times
    start = 0
    if rec.has("keyphasor") and volts.data.shape[1]:
        pulses = keyphasor_indices(rec.stream("keyphasor").channel("shaft_angle"))
        if len(pulses) > revolutions:
            start = int(pulses[-revolutions - 1])
    n = len(volts.channels)
    fig = new_figure(10.0, 1.9 * n + 1.0)
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    for ax, name, values in zip(axes, volts.channels, volts.data, strict=True):
        ax.plot(t[start:], values[start:], lw=0.7, label=name)
        ax.set_xlabel("time, s")
        ax.set_ylabel("voltage, V")
        mean = float(np.mean(values[start:])) if values.size else math.nan
        ax.set_title(f"{name}: mean {mean:.3f} V, {np.ptp(values[start:]) * 1e3:.1f} mV pk-pk",
                     fontsize="small")
        ax.grid(True, lw=0.3)
        ax.legend(loc="upper right", fontsize="x-small")
    fig.suptitle("Transducer outputs as the rack digitises them (probe_signals)")
    return fig


def campbell_plot(data: Campbell, model_name: str, critical: Sequence[float] = ()) -> Figure:
    """Damped natural frequencies vs speed: rotor modes (forward, backward), pad modes apart.

    ``critical``: the critical speeds to circle on the 1X line (rad/s).
    """
    fig = new_figure(9.0, 6.5)
    ax = fig.add_subplot()
    rpm = data.speed * RPM
    styles = {("rotor", "forward"): ("o", "tab:blue", "rotor mode, forward whirl"),
              ("rotor", "backward"): ("v", "tab:red", "rotor mode, backward whirl"),
              ("pad", None): ("x", "0.55", "pad mode (pad tilt or pivot)"),
              ("housing", None): ("s", "tab:purple", "damper housing mode")}
    for (kind, whirl), (marker, color, label) in styles.items():
        sel = (data.kind == kind) & ((data.whirl == whirl) if whirl else True)
        if np.any(sel):
            ax.plot(np.broadcast_to(rpm[:, None], data.kind.shape)[sel],
                    data.frequency[sel] * RPM, marker, ms=4, color=color, ls="none",
                    label=label)
    top = float(np.nanmax(data.frequency)) * RPM if data.frequency.size else 1.0
    for order, style in ((1.0, "--"), (2.0, ":")):
        ax.plot(rpm, order * rpm, style, color="k", lw=0.9, label=f"{order:g}X")
    crit = np.asarray(critical, dtype=np.float64) * RPM
    if crit.size:
        ax.plot(crit, crit, "o", ms=9, mfc="none", mec="tab:orange", mew=1.5,
                label="critical speed (forward rotor mode, |λ| = 1X): "
                + ", ".join(f"{c:.0f}" for c in crit) + " rpm")
    ax.set_ylim(0.0, 1.05 * top)
    ax.set_xlim(0.0, float(rpm[-1]) * 1.02)
    ax.set_xlabel("speed, rpm")
    ax.set_ylabel("damped natural frequency, cpm")
    ax.set_title(f"Campbell diagram of {model_name}: damped natural frequencies from "
                 f"modal_analysis at {len(rpm)} speeds (static equilibrium at each)",
                 fontsize="small")
    ax.grid(True, lw=0.3)
    ax.legend(loc="lower right", fontsize="x-small")
    return fig


def diagnostic_figures(rec: Recording, summary: dict, probe: str, freq_units: str = "hz",
                       log: bool = False) -> dict[str, Figure]:
    """Build the diagnostic set the recording supports (probes and keyphasor), by file name.

    Bode, polar and cascade only when the speed changes by more than :data:`SPEED_CHANGE`
    over the record (at constant speed they collapse to a point).
    """
    figures: dict[str, Figure] = {}
    if rec.has("probe_signals"):
        figures["probe_signals.png"] = rack_signals(rec)
    if not (rec.has("probes") and rec.has("keyphasor")):
        return figures
    inputs = Inputs(rec)
    if inputs.track.time.size:
        if inputs.changes_speed:
            figures["bode.png"] = bode(inputs.track, inputs.names, log)
            figures["polar.png"] = polar(inputs.track, inputs.names)
            figures[f"cascade_{probe}.png"] = cascade_plot(inputs, probe, freq_units, log)
        figures["trend.png"] = trend(inputs.track, inputs.names, log)
        if inputs.pairs:
            figures["centreline.png"] = centreline(inputs, summary)
    for pair in inputs.pairs:
        names = f"{inputs.names[pair[0]]}_{inputs.names[pair[1]]}"
        figures[f"full_spectrum_{names}.png"] = full_spectrum_plot(inputs, pair, freq_units,
                                                                   log)
        if len(keyphasor_indices(inputs.angle)) > ORBIT_REVOLUTIONS:
            figures[f"orbit_{names}.png"] = orbit_plot(inputs, pair)
    return figures
