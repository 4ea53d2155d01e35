"""Analysis of recorded signals: 0-pk spectra, running-speed orders, settling per revolution.

Spectra use a Hann window with the mean removed; :func:`whole_revolutions` trims a record to
whole revolutions so that every running-speed order falls on a line.
"""

from __future__ import annotations

import math

import numpy as np

from ..core.simulation import Chunk
from ..monitoring.spectrum import make_window, power_spectrum
from .runs import RunResult


def amplitude_spectrum(x: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided 0-pk amplitude spectrum (Hann window, mean removed).

    Parameters
    ----------
    x : ndarray
        Samples.
    dt : float
        Sample interval, s.

    Returns
    -------
    tuple of ndarray
        Frequencies (Hz) and 0-pk amplitudes (unit of ``x``).

    """
    x = np.asarray(x, float)
    spec = power_spectrum(x - x.mean(), make_window("hann", x.size), dt)
    return spec.frequencies, spec.amplitude("peak")


def spectral_peaks(f: np.ndarray, a: np.ndarray, n: int = 8, fmin: float = 2.0,
                   rel: float = 0.02) -> list[tuple[float, float]]:
    """Largest local maxima of an amplitude spectrum.

    Parameters
    ----------
    f, a : ndarray
        Frequencies (Hz) and amplitudes.
    n : int
        Number of peaks returned at most.
    fmin : float
        Lines below ``fmin`` (Hz) are ignored (DC, drift).
    rel : float
        Peaks below ``rel`` × the largest are ignored.

    Returns
    -------
    list of (float, float)
        ``(frequency Hz, amplitude)``, largest first.

    """
    sel = np.flatnonzero((f >= fmin)[1:-1]) + 1
    peaks = [k for k in sel if a[k] >= a[k - 1] and a[k] >= a[k + 1]]
    if not peaks:
        return []
    top = max(a[k] for k in peaks)
    peaks = sorted((k for k in peaks if a[k] >= rel * top), key=lambda k: -a[k])[:n]
    return [(float(f[k]), float(a[k])) for k in peaks]


def order_amplitude(f: np.ndarray, a: np.ndarray, order: float, speed_hz: float) -> float:
    """Largest amplitude within ±2 lines of ``order`` × the running speed."""
    k = int(round(order * speed_hz / (f[1] - f[0])))
    return float(a[max(k - 2, 0):k + 3].max())


def nonsync_ratio(f: np.ndarray, a: np.ndarray, speed_hz: float) -> tuple[float, float]:
    """Largest non-synchronous peak relative to 1X, and its frequency.

    Lines within ±3 % of any integer order (1X, 2X, ...) and below 2 Hz are excluded.

    Parameters
    ----------
    f, a : ndarray
        Frequencies (Hz) and amplitudes.
    speed_hz : float
        Running speed, Hz.

    Returns
    -------
    tuple of float
        ``(ratio to the 1X amplitude, frequency Hz)``.

    """
    order = f / speed_hz
    near = np.abs(order - np.round(order)) < 0.03
    mask = (f > 2.0) & ~(near & (np.round(order) >= 1))
    if not np.any(mask):
        return 0.0, math.nan
    k = int(np.argmax(np.where(mask, a, -1.0)))
    return float(a[k] / order_amplitude(f, a, 1.0, speed_hz)), float(f[k])


def per_revolution(t: np.ndarray, x: np.ndarray, y: np.ndarray, t_from: float,
                   speed_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Largest orbit radius about the orbit's own centre in each revolution after ``t_from``.

    Parameters
    ----------
    t, x, y : ndarray
        Times (s) and orbit coordinates.
    t_from : float
        Start of the first revolution, s.
    speed_hz : float
        Running speed, Hz.

    Returns
    -------
    tuple of ndarray
        Start time of each complete revolution and its largest radius about the mean of
        that revolution.

    """
    period = 1.0 / speed_hz
    n = int(math.floor((t[-1] - t_from) / period + 1e-9))
    starts, radius = [], []
    for i in range(n):
        sel = (t >= t_from + i * period) & (t < t_from + (i + 1) * period)
        if np.count_nonzero(sel) < 4:
            continue
        xs, ys = x[sel], y[sel]
        starts.append(t_from + i * period)
        radius.append(float(np.hypot(xs - xs.mean(), ys - ys.mean()).max()))
    return np.array(starts), np.array(radius)


def settling_time(starts: np.ndarray, metric: np.ndarray, t_event: float, tol: float = 0.05,
                  final: float = 0.1) -> float | None:
    """Time after ``t_event`` from which a per-revolution metric stays within ``tol``.

    The reference is the mean over the last ``final`` seconds; the settling time is the start
    of the first revolution after which every revolution is within ``tol`` (relative) of it.

    Parameters
    ----------
    starts, metric : ndarray
        Revolution start times (s) and the metric per revolution.
    t_event : float
        The unbalance step, s.
    tol : float
        Relative band.
    final : float
        Length of the reference at the end, s.

    Returns
    -------
    float or None
        Seconds after the step, or ``None`` if the last ``final`` seconds themselves leave
        the band (no steady state within the run).

    """
    if metric.size < 4:
        return None
    ref_sel = starts >= starts[-1] - final
    ref = float(metric[ref_sel].mean())
    bad = np.abs(metric - ref) > tol * ref
    if np.any(bad[ref_sel]):
        return None
    if not np.any(bad):
        return float(starts[0] - t_event)
    last_bad = int(np.flatnonzero(bad)[-1])
    return float(starts[last_bad + 1] - t_event)


def whole_revolutions(chunk: Chunk, speed_hz: float) -> Chunk:
    """Keep the last whole number of revolutions of a uniformly sampled chunk.

    Spectra over whole revolutions put every running-speed order on a line (no scalloping).

    Parameters
    ----------
    chunk : Chunk
        Uniformly sampled record.
    speed_hz : float
        Running speed, Hz.

    Returns
    -------
    Chunk
        The chunk shortened at its start.

    """
    per_rev = 1.0 / (speed_hz * chunk.dt)
    n_rev = int(math.floor(chunk.n / per_rev + 1e-9))
    n = int(round(n_rev * per_rev))
    skip = chunk.n - n
    return Chunk(chunk.first_index + skip, chunk.dt, {g: v[:, skip:] for g, v in
                                                      chunk.data.items()}, chunk.events)


def spectrum_summary(x: np.ndarray, dt: float, scale: float, unit: str,
                     speed_hz: float) -> str:
    """One line on a signal's spectrum: 1X–3X, the largest non-synchronous line, the peaks."""
    f, a = amplitude_spectrum(x, dt)
    ratio, fn = nonsync_ratio(f, a, speed_hz)
    peaks = ", ".join(f"{fp:.1f} Hz ({fp / speed_hz:.3f}X) {ap * scale:.3g}"
                      for fp, ap in spectral_peaks(f, a, n=6))
    amp = [order_amplitude(f, a, k, speed_hz) * scale for k in (1.0, 2.0, 3.0)]
    return (f"1X {amp[0]:.3g} {unit}, 2X {amp[1]:.3g}, 3X {amp[2]:.3g};"
            f" largest non-synchronous line {100 * ratio:.1f} % of 1X at {fn:.1f} Hz "
            f"({fn / speed_hz:.3f}X); peaks: {peaks}")


def node_scan(r: RunResult, w: Chunk) -> str:
    """Summarise the spectra of every recorded shaft node: the worst non-synchronous and 2X.

    Parameters
    ----------
    r : RunResult
        A run recording every node.
    w : Chunk
        The analysis window (whole revolutions).

    Returns
    -------
    str
        The largest non-synchronous line and the largest 2X line relative to 1X over all
        nodes and both directions, with where they are.

    """
    worst, worst2 = (0.0, "", math.nan), (0.0, "")
    for c in r.channels["nodes"]:
        f, a = amplitude_spectrum(r.channel(w, "nodes", c.name), w.dt)
        ratio, fn = nonsync_ratio(f, a, r.speed_hz)
        if ratio > worst[0]:
            worst = (ratio, c.name, fn)
        r2 = order_amplitude(f, a, 2.0, r.speed_hz) / order_amplitude(f, a, 1.0, r.speed_hz)
        if r2 > worst2[0]:
            worst2 = (r2, c.name)
    return (f"over all {len(r.channels['nodes']) // 2} shaft nodes: largest non-synchronous line "
            f"{100 * worst[0]:.1f} % of 1X ({worst[1]}, {worst[2]:.1f} Hz = "
            f"{worst[2] / r.speed_hz:.3f}X), largest 2X {100 * worst2[0]:.1f} % of 1X "
            f"({worst2[1]})")
