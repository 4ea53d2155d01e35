"""Thermal bow: a rotor bent by uneven heating (a Morton-type or rub-induced hot spot).

The bow is a stress-free bent shape turning with the rotor: the shaft's elastic force acts on
the displacement from it, ``−K (u − u_b)``, with

    u_b = b(t) (cos(φ + θ_b(t)) W_x + sin(φ + θ_b(t)) W_y)

``W`` a half-sine between the span's ends (``w(z) = sin(π (z − z_1)/(z_2 − z_1))``, with its
slopes on the rotation DOFs) and straight beyond them along its end slopes (overhangs stay
straight: the bent shape is stress-free), ``b(t) = s(t) b₀ (1 − e^{−(t − t₀)/τ})`` growing
with the thermal time constant ``τ`` from the fault's onset ``t₀`` (``s`` its severity), and
``θ_b(t) = θ₀ + ω_d (t − t₀)`` turning slowly as the hot spot moves around the journal
(Keogh & Morton 1993; de Jongh & Morton 1996).  The signature is a 1X vector that grows and
turns slowly: a spiral on a polar plot.  At slow roll the rotor runs bent: its runout is the
bow itself.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ThermalBow:
    """A bow of ``amplitude`` (m, at the span's middle) between nodes ``span``.

    ``angle`` θ₀ (rad, in the rotor), ``time_constant`` τ (s), ``drift`` ω_d (rad/s).
    """

    span: tuple[int, int]
    amplitude: float
    angle: float = 0.0
    time_constant: float = 1.0
    drift: float = 0.0
    kind: str = "thermal_bow"

    def location(self) -> dict:
        """Where: the span."""
        return {"span": list(self.span)}

    def parameters(self) -> dict:
        """Full-size parameters, SI."""
        return {"amplitude": self.amplitude, "angle": self.angle,
                "time_constant": self.time_constant, "drift": self.drift}
