"""Probe and keyphasor voltages from the published samples: what a monitoring rack digitises.

A post-processing stage on the output-rate probe displacements and keyphasor angle (the
dynamics never see it), per probe with a ``transducer`` and for the model's ``keyphasor``
(:mod:`rotor_sim_ros.core.transducer`), in this order:

1. **runout**: the target's once-per-revolution profile ``Σ A_n cos(n φ − β_n)`` (mechanical
   and electrical runout, m), given or drawn, and its glitches (narrow electrical spots) are
   added to the reading; it is what the slow-roll vector measures and a monitoring engineer
   subtracts;
2. **gap and transfer**: ``gap = gap0 − (reading + runout)``, clipped to the linear range
   (the output saturates outside it), ``V = −S (1 + ε) gap``;
3. **noise**: white (density ``w`` V/√Hz, one-sided: sample RMS ``w √(fs/2)``) plus 1/f (power
   density ``p² · (1 Hz / f)`` from :data:`PINK_LOW` Hz to ``fs/8``, from a bank of first-order
   filters, one per half decade);
4. **ADC**: clipped to ``[low, high]`` V and rounded to the nearest of ``2^bits`` steps.

The keyphasor reads ``V = −S (gap + depth)`` while the notch (shaft angles ``[2πk, 2πk + w)``)
passes, ``−S · gap`` otherwise, then noise and ADC. :class:`Rack` keeps the noise generator
and filter states across chunks, seeded, so that the same run and seed give the same volts;
a chunk at sample index 0 (a start or a reset) restarts them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import scipy.signal

from ..core.transducer import (
    Adc,
    Glitch,
    Harmonic,
    KeyphasorTransducer,
    Noise,
    ProximityTransducer,
)
from ..monitoring.alarms import api617_limit

PINK_LOW = 0.1
"""Lowest frequency of the 1/f noise, Hz (flat below)."""
PINK_STEP = math.sqrt(10.0)
"""Ratio of the corner frequencies of the 1/f filter bank (a half decade)."""
API670_RUNOUT_FLOOR = 6.0e-6
"""API 670's least combined runout limit, m pk-pk (0.25 mil)."""
DRAWN_ORDERS = 8
"""Harmonics of a drawn runout profile (1X to 8X)."""


def api670_runout_limit(speed_rpm: float) -> float:
    """Return the combined mechanical and electrical runout limit of API 670, m pk-pk.

    25 % of the allowed vibration (the API 617 limit at ``speed_rpm``) or 6 µm (0.25 mil),
    whichever is greater.
    """
    return max(0.25 * api617_limit(speed_rpm), API670_RUNOUT_FLOOR)


def profile(harmonics: Sequence[Harmonic], angle: np.ndarray,
            glitches: Sequence[Glitch] = ()) -> np.ndarray:
    """Evaluate the runout ``Σ A cos(n φ − β)`` plus the glitches at shaft angles ``angle`` (m)."""
    out = np.zeros_like(angle, dtype=np.float64)
    for h in harmonics:
        out += h.amplitude * np.cos(h.order * angle - h.phase)
    for g in glitches:
        d = np.mod(angle - g.angle + math.pi, 2.0 * math.pi) - math.pi
        out += g.depth * np.exp(-0.5 * (d / g.width) ** 2)
    return out


def draw_runout(limit_pkpk: float, fraction: float, rng: np.random.Generator
                ) -> tuple[Harmonic, ...]:
    """Draw a runout profile of ``fraction × limit_pkpk`` pk-pk over one revolution.

    Harmonics 1X–8X with random phases and amplitudes falling as ``1/n`` (a worn, scratched
    target: mostly mechanical eccentricity, finer electrical spots), scaled to the pk-pk.
    """
    orders = np.arange(1, DRAWN_ORDERS + 1)
    amps = rng.uniform(0.5, 1.0, orders.size) / orders
    phases = rng.uniform(0.0, 2.0 * math.pi, orders.size)
    grid = np.linspace(0.0, 2.0 * math.pi, 4096, endpoint=False)
    raw = tuple(Harmonic(int(n), float(a), float(b)) for n, a, b in zip(orders, amps, phases,
                                                                       strict=True))
    scale = fraction * limit_pkpk / float(np.ptp(profile(raw, grid)))
    return tuple(Harmonic(h.order, h.amplitude * scale, h.phase) for h in raw)


class NoiseSource:
    """White plus 1/f voltage noise of stated densities, continuous across chunks."""

    def __init__(self, noise: Noise, sample_interval: float, rng: np.random.Generator):
        self.noise, self.dt, self.rng = noise, sample_interval, rng
        fs = 1.0 / sample_interval
        corners = []
        f = PINK_LOW
        while f <= fs / 8.0:
            corners.append(f)
            f *= PINK_STEP
        f_k = np.array(corners)
        self.a = np.exp(-2.0 * math.pi * f_k * sample_interval)
        # each filter's PSD is c_k / (f_k² + f²) with c_k = p² f_k · 2 ln(r)/π (their sum over
        # half-decade corners is p²/f); y ← a y + b w has the PSD b² / (2π² dt (f_k² + f²))
        c = noise.pink**2 * f_k * 2.0 * math.log(PINK_STEP) / math.pi
        self.b = math.pi * np.sqrt(2.0 * sample_interval * c)
        self.state = np.zeros(len(corners))  # the filters' delay (lfilter's zi)

    def __call__(self, n: int) -> np.ndarray:
        """Return the next ``n`` noise samples, V."""
        out = np.zeros(n)
        if self.noise.white > 0:
            out += self.noise.white * math.sqrt(0.5 / self.dt) * self.rng.standard_normal(n)
        if self.noise.pink > 0:
            for k, (a, b) in enumerate(zip(self.a, self.b, strict=True)):
                y, zf = scipy.signal.lfilter([b], [1.0, -a], self.rng.standard_normal(n),
                                             zi=[self.state[k]])
                self.state[k] = zf[0]
                out += y
        return out


def quantise(v: np.ndarray, adc: Adc | None) -> np.ndarray:
    """Clip to the ADC range and round to its steps (unchanged without an ADC)."""
    if adc is None:
        return v
    steps = np.round((np.clip(v, adc.low, adc.high) - adc.low) / adc.step)
    return adc.low + np.minimum(steps, 2**adc.bits - 1) * adc.step


def gap_voltage(t: ProximityTransducer, reading: np.ndarray, runout: np.ndarray) -> np.ndarray:
    """Noise-free output ``−S (1 + ε) · clip(gap0 − reading − runout)`` of a probe, V."""
    gap = np.clip(t.gap - reading - runout, t.linear_low, t.linear_high)
    return -t.sensitivity * (1.0 + t.sensitivity_error) * gap


def keyphasor_voltage(k: KeyphasorTransducer, angle: np.ndarray) -> np.ndarray:
    """Noise-free keyphasor output: ``−S (gap + depth)`` over the notch, ``−S gap`` elsewhere."""
    in_notch = np.mod(angle, 2.0 * math.pi) < k.notch_width
    return -k.sensitivity * (k.gap + np.where(in_notch, k.notch_depth, 0.0))


class Rack:
    """The voltages of a model's transducers from output-rate chunks (state across chunks).

    ``channels``: ``<probe>_gap_voltage`` for every probe with a transducer, then
    ``keyphasor_voltage`` if the model has a keyphasor transducer; all in V.
    """

    def __init__(self, model, sample_interval: float, seed: int = 0):
        self.model, self.dt, self.seed = model, float(sample_interval), int(seed)
        self.probes = [(i, p) for i, p in enumerate(model.probes) if p.transducer is not None]
        self.channels = tuple(f"{p.name}_gap_voltage" for _, p in self.probes) + (
            ("keyphasor_voltage",) if model.keyphasor is not None else ())
        self.reset()

    def reset(self) -> None:
        """Restart the noise (the drawn runout is the machine's: drawn again the same)."""
        rng = np.random.Generator(np.random.PCG64([self.seed, 670]))
        limit = api670_runout_limit(self.model.speed * 60.0 / (2.0 * math.pi))
        self.runouts = []
        for _, p in self.probes:
            r = p.transducer.runout
            drawn = draw_runout(limit, r.draw, rng) if r.draw > 0 else ()
            self.runouts.append((tuple(r.mechanical) + tuple(r.electrical) + drawn, r.glitches))
        self.noises = [NoiseSource(p.transducer.noise, self.dt, rng) for _, p in self.probes]
        if self.model.keyphasor is not None:
            self.noises.append(NoiseSource(self.model.keyphasor.noise, self.dt, rng))

    def process(self, first_index: int, probes: np.ndarray, angle: np.ndarray) -> np.ndarray:
        """Voltages ``(channels, n)`` of a chunk of probe readings ``(probes, n)`` (m)."""
        if first_index == 0:
            self.reset()
        n = angle.size
        out = np.empty((len(self.channels), n))
        for c, ((i, p), (harmonics, glitches)) in enumerate(zip(self.probes, self.runouts,
                                                                 strict=True)):
            v = gap_voltage(p.transducer, probes[i], profile(harmonics, angle, glitches))
            out[c] = quantise(v + self.noises[c](n), p.transducer.adc)
        if self.model.keyphasor is not None:
            k = self.model.keyphasor
            out[-1] = quantise(keyphasor_voltage(k, angle) + self.noises[-1](n), k.adc)
        return out
