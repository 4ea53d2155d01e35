"""Windows, amplitude spectra, full spectra of probe pairs and orbit shapes.

Conventions (``docs/fft.md``)
-----------------------------
* A :class:`Spectrum` carries **mean-square lines** ``P_k`` (unit²): the window is
  amplitude-corrected (divided by its coherent gain ``Σw/N``), so a sinusoid centred on a line
  gives that line the sinusoid's mean square whatever the window. Amplitudes in a chosen
  scaling come from :meth:`Spectrum.amplitude`; the overall RMS follows Parseval by dividing
  the summed lines by the window's equivalent noise bandwidth (:meth:`Spectrum.overall_rms`).
* One-sided spectra of real signals: lines ``k = 0 … lines`` at ``f = k·df``, ``df = 1/(N·dt)``.
  The DC line (and a Nyquist line, if present) is real: it holds its magnitude (``|mean|``
  for DC) in every scaling; other lines hold a sinusoid's 0-pk amplitude ``A``, its pk-pk
  ``2A`` or its RMS ``A/√2``.
* Full (two-sided) spectra of ``z = x + j·y`` in the fixed frame (``x`` horizontal, ``y`` up,
  the shaft turning from ``+x`` towards ``+y``): a component ``r·e^{+jωt}`` whirls **forward**
  (with the rotation) and lands at ``+f``; ``r·e^{-jωt}`` whirls backward and lands at ``-f``.
  0-pk is the radius ``r``, pk-pk ``2r`` (the pk-pk each probe sees of that circle), RMS
  ``r/√2`` (the RMS each probe sees).
* An orbit ``z(θ) = F·e^{jθ} + R·e^{-jθ}`` (forward and reverse phasors of one order) is an
  ellipse with semi-axes ``|F| + |R|`` and ``||F| − |R||``, major axis at
  ``(arg F + arg R)/2`` from ``+x`` towards ``+y``, precessing forward when ``|F| > |R|``.

Everything here is plain numpy/scipy in SI units; nothing imports ROS.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
import scipy.fft
import scipy.signal

WINDOWS = ("hann", "flattop", "rectangular")
SCALINGS = ("peak", "peak_to_peak", "rms")
AVERAGING = ("none", "linear", "exponential", "peak_hold")

#: Flat-top window HFT90D (cosine-sum coefficients), Heinzel, Rüdiger & Schilling, "Spectrum and
#: spectral density estimation by the Discrete Fourier transform (DFT), including a comprehensive
#: list of window functions and some new flat-top windows", MPI für Gravitationsphysik (2002),
#: Sec. D.4: amplitude flatness ±0.0039 dB (±0.045 %), first zero at ±5 bins, ENBW 3.8832 bins.
HFT90D = (1.0, 1.942604, 1.340318, 0.440811, 0.043097)

#: Half-width of each window's main lobe (first zero of its transform), in bins.
MAINLOBE_BINS = {"rectangular": 1, "hann": 2, "flattop": 5}


@dataclass(frozen=True, eq=False)
class Window:
    """A DFT-even (periodic) window of ``len(values)`` samples and its figures of merit.

    The sums are computed once per window (``values`` must not be changed afterwards).
    """

    name: str
    values: np.ndarray

    @property
    def n(self) -> int:
        """Length in samples."""
        return int(self.values.size)

    @cached_property
    def sum(self) -> float:
        """``Σw``, the sum of the weights."""
        return float(self.values.sum())

    @property
    def coherent_gain(self) -> float:
        """``Σw / N``: the gain for a sinusoid centred on a line."""
        return self.sum / self.n

    @property
    def amplitude_correction(self) -> float:
        """Factor that restores a centred sinusoid's amplitude: ``N / Σw``."""
        return 1.0 / self.coherent_gain

    @cached_property
    def enbw_bins(self) -> float:
        """Equivalent noise bandwidth in bins: ``N·Σw² / (Σw)²``."""
        w = self.values
        return float(w.size * np.dot(w, w) / self.sum ** 2)

    @property
    def mainlobe_bins(self) -> int:
        """Half-width of the main lobe in bins (leakage of a line reaches this far)."""
        return MAINLOBE_BINS[self.name]

    def response(self, offset_bins: float) -> float:
        """Amplitude-corrected response to a sinusoid ``offset_bins`` away from a line centre."""
        n = np.arange(self.n)
        w = self.values
        return float(abs(np.dot(w, np.exp(-2j * np.pi * offset_bins * n / self.n))) / self.sum)

    def picket_fence_bound(self, samples: int = 51) -> float:
        """Largest relative amplitude error ``|1 − response|`` of a sinusoid between lines.

        The response is evaluated at ``samples`` offsets from 0 to ½ bin (the response is
        symmetric and repeats every bin for the nearest line). For Hann the worst case is half
        a bin, ``1 − 8/(3π) ≈ 15.1 %`` for long windows; for HFT90D it is below 0.05 %.
        """
        return max(abs(1.0 - self.response(d)) for d in np.linspace(0.0, 0.5, samples))


def make_window(name: str, n: int) -> Window:
    """Build window ``name`` (one of :data:`WINDOWS`) of ``n`` samples.

    ``flattop`` is HFT90D (:data:`HFT90D`), ``hann`` the periodic Hann window, ``rectangular``
    no window.
    """
    if n < 2:
        raise ValueError(f"window length {n} must be at least 2")
    if name == "hann":
        values = scipy.signal.windows.hann(n, sym=False)
    elif name == "flattop":
        values = scipy.signal.windows.general_cosine(n, HFT90D, sym=False)
    elif name == "rectangular":
        values = np.ones(n)
    else:
        raise ValueError(f"window must be one of {', '.join(WINDOWS)}, not {name!r}")
    return Window(name, np.asarray(values, dtype=np.float64))


@dataclass(frozen=True, eq=False)
class Spectrum:
    """Mean-square lines ``power[..., k]`` at ``f0 + k·df`` (see the module conventions)."""

    power: np.ndarray
    f0: float
    df: float
    two_sided: bool
    n_fft: int
    window: str
    enbw_bins: float
    n_averages: int = 1

    @property
    def frequencies(self) -> np.ndarray:
        """Frequency of each line, Hz."""
        return self.f0 + self.df * np.arange(self.power.shape[-1])

    def _real_lines(self) -> np.ndarray:
        """Mask of the lines that hold a real value (DC, and Nyquist of a one-sided spectrum)."""
        k = np.rint(self.frequencies / self.df).astype(np.int64)
        mask = k == 0
        if not self.two_sided:
            mask |= 2 * k == self.n_fft
        return mask

    def amplitude(self, scaling: str = "peak") -> np.ndarray:
        """Line amplitudes in ``scaling`` (one of :data:`SCALINGS`), same unit as the signal."""
        real = self._real_lines()
        if scaling == "peak":
            factor = np.where(real, 1.0, 1.0 if self.two_sided else 2.0)
        elif scaling == "peak_to_peak":
            factor = np.where(real, 1.0, 4.0 if self.two_sided else 8.0)
        elif scaling == "rms":
            factor = np.where(real, 1.0, 0.5 if self.two_sided else 1.0)
        else:
            raise ValueError(f"scaling must be one of {', '.join(SCALINGS)}, not {scaling!r}")
        return np.sqrt(self.power * factor)

    def overall_rms(self) -> np.ndarray:
        """RMS of the signal within the spectrum's band (Parseval, ENBW-corrected)."""
        return np.sqrt(self.power.sum(axis=-1) / self.enbw_bins)


def scale_peak(peak: np.ndarray | float, scaling: str) -> np.ndarray:
    """Convert a sinusoid's 0-pk amplitude (or an orbit's semi-axis) to ``scaling``."""
    factors = {"peak": 1.0, "peak_to_peak": 2.0, "rms": 1.0 / math.sqrt(2.0)}
    if scaling not in factors:
        raise ValueError(f"scaling must be one of {', '.join(SCALINGS)}, not {scaling!r}")
    return np.asarray(peak) * factors[scaling]


def _check_block(x: np.ndarray, window: Window, lines: int | None, limit: int) -> int:
    if x.shape[-1] != window.n:
        raise ValueError(f"block of {x.shape[-1]} samples, window of {window.n}")
    lines = limit if lines is None else int(lines)
    if not 0 < lines <= limit:
        raise ValueError(f"lines {lines} must be in 1..{limit} for a block of {window.n}")
    return lines


def power_spectrum(x: np.ndarray, window: Window, sample_interval: float,
                   lines: int | None = None) -> Spectrum:
    """One-sided spectrum of real blocks ``x[..., n]``: lines ``0 … lines`` (default ``n//2``).

    ``P_0 = |X_0|²/(Σw)²``, ``P_k = 2|X_k|²/(Σw)²`` (``P_{n/2}`` not doubled), so a sinusoid of
    amplitude ``A`` centred on line ``k`` gives ``P_k = A²/2``.
    """
    x = np.asarray(x, dtype=np.float64)
    n = window.n
    lines = _check_block(x, window, lines, n // 2)
    spec = scipy.fft.rfft(x * window.values, axis=-1)[..., : lines + 1]
    power = (spec.real**2 + spec.imag**2) / window.sum ** 2
    k = np.arange(lines + 1)
    power *= np.where((k == 0) | (2 * k == n), 1.0, 2.0)
    return Spectrum(power, 0.0, 1.0 / (n * sample_interval), False, n, window.name,
                    window.enbw_bins)


def full_power_spectrum(z: np.ndarray, window: Window, sample_interval: float,
                        lines: int | None = None) -> Spectrum:
    """Two-sided spectrum of complex blocks ``z[..., n]``: lines ``-lines … +lines``.

    ``P_k = |Z_k|²/(Σw)²`` is the squared radius of the component ``r·e^{j2πf_k t}``; positive
    frequencies are forward whirl (see the module conventions). ``lines`` defaults to
    ``(n − 1)//2``.
    """
    z = np.asarray(z, dtype=np.complex128)
    n = window.n
    lines = _check_block(z, window, lines, (n - 1) // 2)
    spec = scipy.fft.fft(z * window.values, axis=-1)
    spec = np.concatenate([spec[..., n - lines:], spec[..., : lines + 1]], axis=-1)
    power = (spec.real**2 + spec.imag**2) / window.sum ** 2
    df = 1.0 / (n * sample_interval)
    return Spectrum(power, -lines * df, df, True, n, window.name, window.enbw_bins)


class Averager:
    """Averages successive spectra of the same shape, on their mean-square lines.

    Modes (:data:`AVERAGING`):

    * ``none``: every spectrum passes through (``n_averages = 1``);
    * ``linear``: the equal-weight mean of up to ``count`` spectra; after ``count`` the next
      spectrum starts a new average (``n_averages`` counts the spectra in the current one);
    * ``exponential``: ``P ← P + (P_new − P)/min(k, count)`` for the k-th spectrum since the
      reset, i.e. a linear average until ``count`` spectra, then weight ``1/count``;
    * ``peak_hold``: the line-by-line maximum since the reset.

    :meth:`reset` forgets the history (done on input gaps and configuration changes).
    """

    def __init__(self, mode: str = "none", count: int = 1) -> None:
        if mode not in AVERAGING:
            raise ValueError(f"averaging must be one of {', '.join(AVERAGING)}, not {mode!r}")
        if count < 1:
            raise ValueError(f"averages {count} must be >= 1")
        self.mode = mode
        self.count = int(count)
        self._power: np.ndarray | None = None
        self._n = 0

    def reset(self) -> None:
        """Start the next average afresh."""
        self._power = None
        self._n = 0

    def update(self, spectrum: Spectrum) -> Spectrum:
        """Add ``spectrum`` and return the current average (a new :class:`Spectrum`)."""
        new = spectrum.power
        restart = (self.mode == "none" or self._power is None or self._power.shape != new.shape
                   or (self.mode == "linear" and self._n >= self.count))
        if restart:
            self._power = np.array(new, dtype=np.float64)
            self._n = 1
        else:
            self._n += 1
            if self.mode == "linear":
                self._power += (new - self._power) / self._n
            elif self.mode == "exponential":
                self._power += (new - self._power) / min(self._n, self.count)
            else:
                np.maximum(self._power, new, out=self._power)
        return replace(spectrum, power=self._power.copy(), n_averages=self._n)


def pair_matrix(angle_x_deg: float, angle_y_deg: float) -> np.ndarray:
    """2×2 matrix mapping the readings ``(r_x, r_y)`` of two probes to fixed-frame ``(x, y)``.

    A probe at angle ``θ`` (from ``+x`` towards ``+y``) reads ``x·cos θ + y·sin θ``; the matrix
    is the inverse of the two probes' rows. Raises ``ValueError`` for nearly parallel probes.
    """
    a = np.radians([angle_x_deg, angle_y_deg])
    rows = np.column_stack([np.cos(a), np.sin(a)])
    if abs(np.linalg.det(rows)) < 0.1:
        raise ValueError(f"probes at {angle_x_deg}° and {angle_y_deg}° are nearly parallel")
    return np.linalg.inv(rows)


def pair_to_fixed(r_x: np.ndarray, r_y: np.ndarray,
                  matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Fixed-frame ``(x, y)`` from two probes' readings (see :func:`pair_matrix`).

    The readings may be samples or complex phasors (the map is linear).
    """
    r_x, r_y = np.asarray(r_x), np.asarray(r_y)
    return (matrix[0, 0] * r_x + matrix[0, 1] * r_y,
            matrix[1, 0] * r_x + matrix[1, 1] * r_y)


def pair_to_complex(r_x: np.ndarray, r_y: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """``z = x + j·y`` in the fixed frame from two probes' readings (:func:`pair_to_fixed`)."""
    x, y = pair_to_fixed(r_x, r_y, matrix)
    return x + 1j * y


@dataclass(frozen=True, eq=False)
class Orbit:
    """Ellipses ``z(θ) = F·e^{jθ} + R·e^{-jθ}`` (arrays of forward/reverse phasors, 0-pk)."""

    forward: np.ndarray
    reverse: np.ndarray

    @property
    def semi_major(self) -> np.ndarray:
        """Semi-major axis ``|F| + |R|``."""
        return np.abs(self.forward) + np.abs(self.reverse)

    @property
    def semi_minor(self) -> np.ndarray:
        """Semi-minor axis ``||F| − |R||``."""
        return np.abs(np.abs(self.forward) - np.abs(self.reverse))

    @property
    def major_angle(self) -> np.ndarray:
        """Angle of the major axis from ``+x`` towards ``+y``, rad in ``[0, π)``.

        Meaningless for a circle (either phasor zero).
        """
        return np.mod(0.5 * (np.angle(self.forward) + np.angle(self.reverse)), np.pi)

    @property
    def precession(self) -> np.ndarray:
        """+1 forward (with the rotation), −1 reverse, 0 a straight line (``|F| = |R|``)."""
        f, r = np.abs(self.forward), np.abs(self.reverse)
        d = f - r
        tol = 1e-9 * (f + r)
        return np.where(d > tol, 1.0, np.where(d < -tol, -1.0, 0.0))


def orbit_from_phasors(c_x: np.ndarray, c_y: np.ndarray) -> Orbit:
    """Orbit of ``x = Re(c_x e^{jθ})``, ``y = Re(c_y e^{jθ})`` (fixed-frame phasors)."""
    c_x = np.asarray(c_x, dtype=np.complex128)
    c_y = np.asarray(c_y, dtype=np.complex128)
    return Orbit(0.5 * (c_x + 1j * c_y), 0.5 * (np.conj(c_x) + 1j * np.conj(c_y)))
