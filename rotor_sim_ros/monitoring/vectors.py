"""Synchronous (order) vectors from the keyphasor angle, direct pk-pk and sub-synchronous RMS.

Phase convention
----------------
API phase lag: for order ``n`` a probe signal is ``x(t) = c + Σ_n A_n·cos(n·φ(t) − β_n) + …``
where ``φ(t)`` is the unwrapped shaft angle published on ``keyphasor`` (the once-per-revolution
keyphasor pulse fires when ``φ`` crosses ``2πk``). ``A_n`` is the 0-pk amplitude and ``β_n``
the **phase lag**, in ``[0, 2π)`` rad, i.e. ``[0°, 360°)``: the angle, in cycles of the order
(shaft degrees × ``n``), from the keyphasor pulse to the next positive peak of the order
component. A lag that grows means the peak comes later. The complex phasor is
``A_n·e^{-jβ_n}``, so that ``x = Re(phasor·e^{jnφ})``. For fractional orders (0.5X) the lag is
referred to the unwrapped angle itself (pulses where ``n·φ`` crosses ``2πm``, i.e. every second
keyphasor pulse for 0.5X), which removes the 180° ambiguity a hardware analyser has.

Estimation
----------
The vectors of all requested orders, and the mean, are fitted together by weighted least
squares over the block, ``min Σ w_i (x_i − c − Σ_n Re(V_n e^{jnφ_i}))²`` with Hann weights
``w``. The fit follows the measured angle, so it tracks speed changes inside the block, is exact
for a signal made of the requested orders, and the Hann weights keep other frequencies'
leakage at Hann side-lobe levels. An order with fewer than :data:`MIN_CYCLES` cycles in the
block is undefined (NaN).

Plain numpy/scipy in SI units; nothing imports ROS.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.signal

from .spectrum import MAINLOBE_BINS, Spectrum

DEFAULT_ORDERS = (0.5, 1.0, 2.0)

#: Fewest cycles of an order in a block for its vector to be defined: twice the Hann main-lobe
#: half-width (2 bins), so each order is resolved from the mean and from its own image.
MIN_CYCLES = 4.0


@dataclass(frozen=True, eq=False)
class SyncVectors:
    """Synchronous vectors of ``C`` channels for ``O`` orders over one block."""

    orders: tuple[float, ...]
    #: ``(C, O)`` complex phasors ``A·e^{-jβ}`` (0-pk, signal unit); NaN where undefined.
    phasor: np.ndarray
    #: Mean shaft speed over the block, rad/s.
    speed: float
    #: Shaft revolutions in the block.
    revolutions: float

    @property
    def amplitude(self) -> np.ndarray:
        """0-pk amplitude ``A``, ``(C, O)``."""
        return np.abs(self.phasor)

    @property
    def phase_lag(self) -> np.ndarray:
        """API phase lag ``β`` in ``[0, 2π)`` rad, ``(C, O)``."""
        return np.mod(-np.angle(self.phasor), 2.0 * np.pi)

    @property
    def phase_lag_deg(self) -> np.ndarray:
        """API phase lag in degrees ``[0, 360)``, ``(C, O)``."""
        return np.degrees(self.phase_lag)

    @property
    def speed_rpm(self) -> float:
        """Mean shaft speed over the block, rpm."""
        return self.speed * 60.0 / (2.0 * math.pi)


@lru_cache(maxsize=4)
def _hann_weights(n: int) -> np.ndarray:
    """Periodic Hann window of ``n`` samples, built once per length (read-only)."""
    w = scipy.signal.windows.hann(n, sym=False)
    w.flags.writeable = False
    return w


def synchronous_vectors(x: np.ndarray, angle: np.ndarray, speed: np.ndarray | float,
                        orders: Sequence[float] = DEFAULT_ORDERS) -> SyncVectors:
    """Fit the order vectors of blocks ``x[C, N]`` to the shaft angle ``angle[N]`` (rad).

    ``speed`` (rad/s, array over the block or a number) is only averaged for the result.
    """
    x = np.atleast_2d(np.asarray(x, dtype=np.float64))
    angle = np.asarray(angle, dtype=np.float64)
    orders = tuple(float(o) for o in orders)
    if angle.shape != x.shape[-1:]:
        raise ValueError(f"angle of shape {angle.shape} for blocks of {x.shape[-1]} samples")
    if len(set(orders)) != len(orders) or any(o <= 0 for o in orders):
        raise ValueError(f"orders {orders} must be positive and distinct")
    revolutions = (angle[-1] - angle[0]) / (2.0 * math.pi)
    valid = [i for i, o in enumerate(orders) if o * abs(revolutions) >= MIN_CYCLES]
    phasor = np.full((x.shape[0], len(orders)), np.nan + 1j * np.nan)
    if valid:
        w = _hann_weights(angle.size)
        arg = np.outer([orders[i] for i in valid], angle)
        basis = np.vstack([np.ones((1, angle.size)), np.cos(arg), np.sin(arg)])
        weighted = basis * w
        coef = np.linalg.lstsq(weighted @ basis.T, weighted @ x.T, rcond=None)[0]
        m = len(valid)
        phasor[:, valid] = (coef[1:1 + m] - 1j * coef[1 + m:]).T
    return SyncVectors(orders, phasor, float(np.mean(speed)), float(revolutions))


def direct_pkpk(x: np.ndarray) -> np.ndarray:
    """Direct (unfiltered) peak-to-peak value ``max − min`` of each block ``x[..., N]``."""
    x = np.asarray(x)
    return x.max(axis=-1) - x.min(axis=-1)


def subsynchronous_rms(spectrum: Spectrum, f1x: float) -> np.ndarray:
    """RMS of the band below 1X (``f1x``, Hz), excluding DC, from a one-sided spectrum.

    The band holds the lines strictly outside the main lobes
    (:data:`~.spectrum.MAINLOBE_BINS`) of DC and of 1X, so neither the static position nor the
    1X component leaks in; it stops at the spectrum's last line if 1X lies beyond it. The RMS
    is Parseval-consistent (summed mean-square lines over the ENBW). NaN when the band is
    empty (shaft too slow for the resolution).
    """
    if spectrum.two_sided:
        raise ValueError("sub-synchronous RMS needs a one-sided spectrum")
    guard = MAINLOBE_BINS[spectrum.window] * spectrum.df
    f = spectrum.frequencies
    sel = (f > guard) & (f < f1x - guard)
    if not sel.any():
        return np.full(spectrum.power.shape[:-1], np.nan)
    return np.sqrt(spectrum.power[..., sel].sum(axis=-1) / spectrum.enbw_bins)
