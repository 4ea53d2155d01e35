"""Proximity-probe and keyphasor transducers as a monitoring rack sees them: their settings.

Plain data read from the model file (``probes[i].transducer`` and the top-level ``keyphasor``,
``docs/model_files.md``) by :func:`read_transducer` and :func:`read_keyphasor`; the signals are
computed from the published probe samples by :mod:`rotor_sim_ros.sensors` (a post-processing
stage: nothing here enters the dynamics). SI units: m, V, V/m, V/√Hz, rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .schema import NON_NEGATIVE, POSITIVE, Range, Section, bad

SENSITIVITY = 7.87e3
"""API 670 proximity-probe sensitivity, V/m (7.87 V/mm = 200 mV/mil); the output is negative."""
LINEAR_RANGE = (0.25e-3, 2.29e-3)
"""Linear gap range of a 5/8 mm (8 mm) probe system, m (10 to 90 mils)."""
GAP = 1.27e-3
"""DC gap at the shaft's zero position, m (50 mils, mid-range: −10 V)."""

_TRANSDUCER_KEYS = ("gap", "sensitivity", "sensitivity_error", "linear_range", "runout",
                    "noise", "adc")
_KEYPHASOR_KEYS = ("gap", "sensitivity", "notch_depth", "notch_width_deg", "noise", "adc")
_RUNOUT_KEYS = ("mechanical", "electrical", "glitches", "draw")
_GLITCH_KEYS = ("angle_deg", "angle", "width_deg", "depth")
_HARMONIC_KEYS = ("order", "amplitude", "phase_deg", "phase")
_NOISE_KEYS = ("white", "pink")
_ADC_KEYS = ("bits", "range")


@dataclass(frozen=True)
class Harmonic:
    """A once-per-revolution profile component ``amplitude·cos(order·φ − phase)`` (m, 0-pk)."""

    order: int
    amplitude: float
    phase: float = 0.0


@dataclass(frozen=True)
class Glitch:
    """An electrical runout spot: ``depth·exp(−½ (Δφ/width)²)`` (m) at shaft angle ``angle``.

    ``Δφ`` is the shaft angle from ``angle`` wrapped to ``[−π, π)``; ``width`` is the standard
    deviation (rad). A local change of the target's conductivity or permeability (a
    magnetised spot, a plating flaw) that the probe reads as displacement.
    """

    angle: float
    width: float
    depth: float


@dataclass(frozen=True)
class Runout:
    """Target runout: mechanical and electrical profiles, or a drawn one, and glitches.

    ``draw`` > 0: the harmonic profile is drawn (seeded) with a total pk-pk of ``draw`` × the
    API 670 limit at the model's speed (:func:`rotor_sim_ros.sensors.api670_runout_limit`).
    """

    mechanical: tuple[Harmonic, ...] = ()
    electrical: tuple[Harmonic, ...] = ()
    draw: float = 0.0
    glitches: tuple[Glitch, ...] = ()


@dataclass(frozen=True)
class Noise:
    """Additive voltage noise: one-sided densities, V/√Hz.

    ``white`` is flat; ``pink`` is the 1/f part's density at 1 Hz (its power falls as 1/f).
    """

    white: float = 0.0
    pink: float = 0.0


@dataclass(frozen=True)
class Adc:
    """Quantisation of the rack's digitiser: ``bits`` over ``[low, high]`` V, clipped there."""

    bits: int
    low: float
    high: float

    @property
    def step(self) -> float:
        """One least significant bit, V."""
        return (self.high - self.low) / 2**self.bits


@dataclass(frozen=True)
class ProximityTransducer:
    """A proximity probe's gap-voltage output ``V = −S (1 + ε) · gap`` within its linear range.

    ``gap = gap0 − (reading + runout)`` (m): the probe reading grows as the shaft moves towards
    the probe; outside ``[linear_low, linear_high]`` the output saturates at the range end.
    """

    gap: float = GAP
    sensitivity: float = SENSITIVITY
    sensitivity_error: float = 0.0
    linear_low: float = LINEAR_RANGE[0]
    linear_high: float = LINEAR_RANGE[1]
    runout: Runout = Runout()
    noise: Noise = Noise()
    adc: Adc | None = None


@dataclass(frozen=True)
class KeyphasorTransducer:
    """A keyphasor probe over a notch: ``V = −S (gap + depth)`` while the notch passes.

    The notch spans the shaft angles ``[2πk, 2πk + width)``: the pulse's leading edge is the
    once-per-turn mark the vectors' phase is referred to.
    """

    gap: float = GAP
    sensitivity: float = SENSITIVITY
    notch_depth: float = 1.0e-3
    notch_width: float = math.radians(10.0)
    noise: Noise = Noise()
    adc: Adc | None = None


def _harmonics(sec: Section, key: str) -> tuple[Harmonic, ...]:
    out = []
    for path, raw in sec.items(key, [], what="harmonics {order, amplitude, phase_deg}"):
        h = Section(sec.src, path, raw, _HARMONIC_KEYS)
        out.append(Harmonic(h.integer("order", 1, "times per revolution"),
                            h.number("amplitude", "m 0-pk", NON_NEGATIVE),
                            h.angle("phase", "lag of the peak after the mark, deg or rad", 0.0)))
    return tuple(out)


def _glitches(sec: Section) -> tuple[Glitch, ...]:
    out = []
    for path, raw in sec.items("glitches", [], what="glitches {angle_deg, width_deg, depth}"):
        g = Section(sec.src, path, raw, _GLITCH_KEYS)
        width = g.number("width_deg", "deg of shaft angle (standard deviation)",
                         Range(0.0, 90.0, lo_open=True))
        out.append(Glitch(g.angle("angle", "shaft angle of the spot from the keyphasor mark, "
                                           "deg or rad"),
                          math.radians(width), g.number("depth", "m of apparent gap change")))
    return tuple(out)


def _noise(sec: Section) -> Noise:
    if not sec.has("noise"):
        return Noise()
    n = sec.section("noise", _NOISE_KEYS)
    return Noise(n.number("white", "V/√Hz", NON_NEGATIVE, 0.0),
                 n.number("pink", "V/√Hz at 1 Hz", NON_NEGATIVE, 0.0))


def _pair(sec: Section, key: str, unit: str, default: tuple[float, float] | None
          ) -> tuple[float, float] | None:
    v = sec.raw(key, default, f"[low, high], {unit}")
    if v is default:
        return default
    path = sec.sub(key)
    if not (isinstance(v, list) and len(v) == 2 and all(
            isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)
            for x in v) and v[0] < v[1]):
        raise bad(sec.src, path, v, f"must be [low, high] with low < high ({unit})")
    return float(v[0]), float(v[1])


def _adc(sec: Section) -> Adc | None:
    if not sec.has("adc"):
        return None
    a = sec.section("adc", _ADC_KEYS)
    bits = a.integer("bits", 1, "bits of the digitiser")
    if bits > 32:
        raise bad(a.src, a.sub("bits"), bits, "must be in 1..32")
    low, high = _pair(a, "range", "V", None)
    return Adc(bits, low, high)


def read_transducer(p: Section) -> ProximityTransducer | None:
    """Read ``transducer`` of a probe section (``None`` when absent)."""
    if not p.has("transducer"):
        return None
    t = p.section("transducer", _TRANSDUCER_KEYS)
    low, high = _pair(t, "linear_range", "m of gap", LINEAR_RANGE)
    if low <= 0:
        raise bad(t.src, t.sub("linear_range"), [low, high], "must have low > 0 (m of gap)")
    gap = t.number("gap", f"m, DC gap in the linear range [{low:g}, {high:g}]",
                   Range(low, high), GAP)
    runout = Runout()
    if t.has("runout"):
        r = t.section("runout", _RUNOUT_KEYS)
        runout = Runout(_harmonics(r, "mechanical"), _harmonics(r, "electrical"),
                        r.number("draw", "fraction of the API 670 runout limit",
                                 Range(0.0, 1.0), 0.0), _glitches(r))
        if runout.draw and (runout.mechanical or runout.electrical):
            raise bad(t.src, r.sub("draw"), runout.draw,
                      "give mechanical/electrical harmonics or draw, not both")
    return ProximityTransducer(
        gap, t.number("sensitivity", "V/m (7.87e3 = 200 mV/mil)", POSITIVE, SENSITIVITY),
        t.number("sensitivity_error", "fraction of the sensitivity", Range(-0.5, 0.5), 0.0),
        low, high, runout, _noise(t), _adc(t))


def read_keyphasor(top: Section) -> KeyphasorTransducer | None:
    """Read the model file's top-level ``keyphasor`` transducer (``None`` when absent)."""
    if not top.has("keyphasor"):
        return None
    k = top.section("keyphasor", _KEYPHASOR_KEYS)
    width = k.number("notch_width_deg", "deg of shaft angle", Range(0.0, 180.0, lo_open=True,
                                                                   hi_open=True), 10.0)
    return KeyphasorTransducer(
        k.number("gap", "m", POSITIVE, GAP),
        k.number("sensitivity", "V/m", POSITIVE, SENSITIVITY),
        k.number("notch_depth", "m", POSITIVE, 1.0e-3), math.radians(width), _noise(k), _adc(k))
