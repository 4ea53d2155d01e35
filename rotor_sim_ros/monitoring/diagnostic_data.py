"""The data behind the machinery-diagnostic plots, from probe and keyphasor samples.

Everything a diagnostic plot shows is computed here, in SI and without drawing, so that it can
be tested; :mod:`rotor_sim_ros.tools.diagnostic_plots` only converts to display units and draws.

* :func:`order_track`: order vectors (amplitude, API phase lag), direct pk-pk and average
  position of every probe over blocks of whole revolutions between keyphasor pulses: the
  Bode, polar, trend and shaft-centreline plots; :func:`bode_peak` finds a resonance in it;
* :func:`cascade`: spectra of successive blocks with each block's own mean speed, so that
  order lines follow the actual speed;
* :func:`pair_full_spectrum`: forward/reverse spectrum of an X/Y probe pair;
* :func:`filtered_orbit`, :func:`keyphasor_indices`: orbits filtered to an order, and the
  keyphasor dots;
* :func:`per_revolution_pk_pk`: the vibration pk-pk without the slow drift of the DC gap;
* :func:`frequency_axis`: frequencies in Hz, cpm or orders of running speed.

The phase convention is :mod:`.vectors`' (API phase lag, keyphasor pulse where the unwrapped
shaft angle crosses ``2πk``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .spectrum import Spectrum, full_power_spectrum, make_window, power_spectrum
from .vectors import direct_pkpk, synchronous_vectors

TWO_PI = 2.0 * math.pi
FREQUENCY_UNITS = ("hz", "cpm", "orders")
"""Units of a spectrum's frequency axis (:func:`frequency_axis`)."""


def keyphasor_indices(angle: np.ndarray) -> np.ndarray:
    """Return the first sample index at or after each keyphasor pulse (``φ`` crossing ``2πk``).

    The first sample is not a pulse unless the angle sits exactly on one there.
    """
    turns = np.floor(np.asarray(angle, dtype=np.float64) / TWO_PI)
    pulses = np.flatnonzero(np.diff(turns) > 0) + 1
    if turns.size and np.isclose(np.mod(angle[0], TWO_PI), 0.0, atol=1e-12):
        pulses = np.concatenate([[0], pulses])
    return pulses


@dataclass(frozen=True, eq=False)
class OrderTrack:
    """Order vectors of ``C`` probes over ``B`` blocks of whole revolutions.

    ``time``, ``speed``: block centre (s) and mean speed (rad/s), ``(B,)``; ``phasor``:
    ``(B, C, O)`` complex 0-pk phasors ``A·e^{-jβ}`` (NaN where an order has fewer than 4
    cycles); ``direct_pk_pk``: ``(B, C)``, m; ``mean``: ``(B, C)``, the average reading over
    the block's whole revolutions (the DC gap: shaft average position along the probe).
    """

    orders: tuple[float, ...]
    revolutions: int
    time: np.ndarray
    speed: np.ndarray
    phasor: np.ndarray
    direct_pk_pk: np.ndarray
    mean: np.ndarray

    @property
    def amplitude(self) -> np.ndarray:
        """0-pk amplitude, ``(B, C, O)``."""
        return np.abs(self.phasor)

    @property
    def phase_lag(self) -> np.ndarray:
        """API phase lag in ``[0, 2π)`` rad, ``(B, C, O)``."""
        return np.mod(-np.angle(self.phasor), TWO_PI)

    @property
    def speed_rpm(self) -> np.ndarray:
        """Mean block speed, rpm."""
        return self.speed * 60.0 / TWO_PI

    def order_index(self, order: float) -> int:
        """Column of ``order`` in :attr:`orders` (``ValueError`` if it was not tracked)."""
        for k, o in enumerate(self.orders):
            if math.isclose(o, order):
                return k
        raise ValueError(f"order {order:g}X not tracked (orders: {list(self.orders)})")


def order_track(x: np.ndarray, angle: np.ndarray, speed: np.ndarray, times: np.ndarray,
                orders: Sequence[float] = (0.5, 1.0, 2.0), revolutions: int = 8,
                step: int | None = None) -> OrderTrack:
    """Track the order vectors of probes ``x[C, N]`` in blocks of whole revolutions.

    Block ``i`` runs from keyphasor pulse ``i·step`` to pulse ``i·step + revolutions`` (the
    samples either side included), ``step`` defaulting to half the block; the vectors are
    :func:`~.vectors.synchronous_vectors` (Hann-weighted least squares against the measured
    angle, so they follow the speed inside a block). A run with fewer pulses than
    ``revolutions + 1`` gives no block.
    """
    x = np.atleast_2d(np.asarray(x, dtype=np.float64))
    if revolutions < 1:
        raise ValueError(f"revolutions {revolutions} must be >= 1")
    step = max(1, revolutions // 2) if step is None else int(step)
    if step < 1:
        raise ValueError(f"step {step} must be >= 1")
    pulses = keyphasor_indices(angle)
    starts = range(0, len(pulses) - revolutions, step)
    orders = tuple(float(o) for o in orders)
    n, c = len(starts), x.shape[0]
    phasor = np.full((n, c, len(orders)), np.nan + 0j)
    time, mean_speed = np.zeros(n), np.zeros(n)
    pkpk, mean = np.zeros((n, c)), np.zeros((n, c))
    for b, i in enumerate(starts):
        # from the sample before pulse i to the one after pulse i + revolutions: the block
        # spans at least ``revolutions`` turns, so 0.5X gets its 4 cycles from 8 of them
        s, e = max(pulses[i] - 1, 0), pulses[i + revolutions] + 1
        v = synchronous_vectors(x[:, s:e], angle[s:e], speed[s:e], orders)
        phasor[b] = v.phasor
        mean_speed[b] = v.speed
        time[b] = 0.5 * (times[s] + times[e - 1])
        pkpk[b] = direct_pkpk(x[:, s:e])
        mean[b] = x[:, pulses[i]:pulses[i + revolutions]].mean(axis=1)  # whole revolutions
    return OrderTrack(orders, revolutions, time, mean_speed, phasor, pkpk, mean)


def bode_peak(track: OrderTrack, channel: int, order: float = 1.0) -> tuple[float, float]:
    """Speed (rad/s) and 0-pk amplitude of the largest ``order`` response of a probe.

    The speed is refined by a parabola through the largest amplitude and its two neighbours
    (amplitude against block speed), which a run-up's finite blocks need to place a resonance
    between two of them.
    """
    a = track.amplitude[:, channel, track.order_index(order)]
    if not np.any(np.isfinite(a)):
        raise ValueError(f"no {order:g}X vector in the track")
    i = int(np.nanargmax(a))
    w = track.speed
    if 0 < i < a.size - 1 and np.all(np.isfinite(a[i - 1:i + 2])):
        c2, c1, c0 = np.polyfit(w[i - 1:i + 2], a[i - 1:i + 2], 2)
        if c2 < 0:
            peak = -c1 / (2.0 * c2)
            return float(peak), float(np.polyval([c2, c1, c0], peak))
    return float(w[i]), float(a[i])


def per_revolution_pk_pk(x: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Peak-to-peak of each probe within each whole revolution, ``(C, R)``.

    A slow drift of the DC gap (a shaft settling, thermal growth) adds little within one
    revolution, so the largest of these is the vibration pk-pk a probe title should show,
    where ``max − min`` over a long record would count the drift too.
    """
    x = np.atleast_2d(np.asarray(x, dtype=np.float64))
    pulses = keyphasor_indices(angle)
    if len(pulses) < 2:
        return np.zeros((x.shape[0], 0))
    return np.stack([direct_pkpk(x[:, s:e + 1]) for s, e in zip(pulses[:-1], pulses[1:],
                                                                 strict=True)], axis=1)


def filtered_orbit(phasor: np.ndarray, angle: np.ndarray, order: float = 1.0) -> np.ndarray:
    """Return the order component ``Re(V·e^{jnφ})`` of each phasor ``V`` (``(C,)``)."""
    phasor = np.atleast_1d(np.asarray(phasor))
    return np.real(phasor[:, None] * np.exp(1j * order * np.asarray(angle))[None, :])


@dataclass(frozen=True, eq=False)
class Cascade:
    """Spectra of successive blocks: ``spectrum.power[B, K]`` with each block's own speed."""

    time: np.ndarray
    speed: np.ndarray
    spectrum: Spectrum


def cascade(x: np.ndarray, speed: np.ndarray, times: np.ndarray, sample_interval: float,
            block: int, overlap: float = 0.5) -> Cascade:
    """Hann spectra of blocks of ``block`` samples of one signal, mean removed per block.

    Each block carries its mean speed (rad/s) and centre time, so a cascade or waterfall can
    draw the order lines at the speed of every block instead of the record's mean speed.
    """
    x = np.asarray(x, dtype=np.float64)
    if block < 16 or x.size < block:
        raise ValueError(f"{x.size} samples: too few for blocks of {block} (at least 16)")
    hop = max(1, block - round(overlap * block))
    starts = np.arange(0, x.size - block + 1, hop)
    blocks = np.stack([x[s:s + block] - x[s:s + block].mean() for s in starts])
    spec = power_spectrum(blocks, make_window("hann", block), sample_interval)
    speeds = np.array([np.mean(speed[s:s + block]) for s in starts])
    return Cascade(times[starts + block // 2], speeds, spec)


def pair_full_spectrum(z: np.ndarray, sample_interval: float) -> Spectrum:
    """Full (two-sided) Hann spectrum of ``z = x + j·y`` of a probe pair, mean removed.

    Positive frequencies are forward whirl (with the rotation), negative backward.
    """
    z = np.asarray(z, dtype=np.complex128)
    if z.size < 16:
        raise ValueError(f"{z.size} samples: too few for a full spectrum")
    return full_power_spectrum(z - z.mean(), make_window("hann", z.size), sample_interval)


def frequency_axis(f: np.ndarray, speed_hz: float | None, unit: str) -> tuple[np.ndarray, str]:
    """Frequencies ``f`` (Hz) in ``unit`` (:data:`FREQUENCY_UNITS`) and the axis label.

    ``orders`` divides by the running speed ``speed_hz`` (Hz), which must then be positive.
    """
    f = np.asarray(f, dtype=np.float64)
    if unit == "hz":
        return f, "frequency, Hz"
    if unit == "cpm":
        return f * 60.0, "frequency, cpm"
    if unit == "orders":
        if speed_hz is None or not speed_hz > 0:
            raise ValueError("an order axis needs a positive running speed")
        return f / speed_hz, "frequency, orders of running speed (X)"
    raise ValueError(f"frequency unit must be one of {', '.join(FREQUENCY_UNITS)}, not {unit!r}")
