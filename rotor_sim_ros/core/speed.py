"""Rotor speed control: a speed segment (a ramp or a coast-down, then a constant speed).

A segment starting at ``t0`` with rotor angle ``φ0`` changes the speed from ``Ω0`` until
``t_end`` and then holds ``Ω_end``. Two laws, with ``τ = t − t0``:

* **ramp** (run-up or ramp-down at a constant rate ``Ω̇``):
  ``Ω = Ω0 + Ω̇ τ``, ``φ = φ0 + Ω0 τ + ½ Ω̇ τ²``;
* **windage** (a coast-down after a trip, the drag torque growing with the square of the
  speed): ``Ω̇ = −k Ω²``, so ``Ω = Ω0 / (1 + k Ω0 τ)``, ``φ = φ0 + ln(1 + k Ω0 τ) / k``, and
  ``Ω_end`` is reached at ``τ = (1/Ω_end − 1/Ω0) / k``;

after ``t_end``: ``Ω = Ω_end``, ``φ = φ(t_end) + Ω_end (t − t_end)``.

:class:`SpeedSegment` is the segment; :meth:`SpeedSegment.array` packs it into the control
array ``ctrl`` (columns ``C_*``) that the compiled kernels read with :func:`speed_at`, which
also gives ``Ω̇`` for the unbalance force's ``U Ω̇`` term.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._jit import njit

# speed control: ctrl = (t0, phi0, omega0, accel, t_end, omega_end, windage)
C_T0, C_PHI0, C_OM0, C_ACC, C_TEND, C_OMEND, C_WINDAGE = range(7)
N_CTRL = 7


@njit
def speed_at(t, ctrl):
    """Rotor angle, speed and acceleration at time ``t``.

    Rotor angle φ, speed Ω and acceleration Ω̇ at time ``t`` of a speed segment ``ctrl``:
    from ``t0`` the speed ramps at ``accel`` (``windage`` 0) or coasts down with
    ``Ω̇ = −windage·Ω²`` until ``t_end``, then holds ``omega_end``.
    """
    dt = t - ctrl[C_T0]
    tr = ctrl[C_TEND] - ctrl[C_T0]
    k = ctrl[C_WINDAGE]
    om0 = ctrl[C_OM0]
    if k > 0.0:
        if dt <= tr:
            g = 1.0 + k * om0 * dt
            om = om0 / g
            return ctrl[C_PHI0] + math.log(g) / k, om, -k * om * om
        phi = ctrl[C_PHI0] + math.log(1.0 + k * om0 * tr) / k
        return phi + ctrl[C_OMEND] * (dt - tr), ctrl[C_OMEND], 0.0
    if dt <= tr:
        om = om0 + ctrl[C_ACC] * dt
        phi = ctrl[C_PHI0] + om0 * dt + 0.5 * ctrl[C_ACC] * dt * dt
        return phi, om, ctrl[C_ACC]
    phi = ctrl[C_PHI0] + om0 * tr + 0.5 * ctrl[C_ACC] * tr * tr
    return phi + ctrl[C_OMEND] * (dt - tr), ctrl[C_OMEND], 0.0


@dataclass(frozen=True)
class SpeedSegment:
    """A speed segment: a ramp (or a windage coast-down), then a constant speed.

    Speed from ``t0``: ramps from ``omega0`` at ``accel`` until ``t_end``, then holds
    ``omega_end``; ``phi0`` is the rotor angle at ``t0``. With ``windage`` = k > 0 the speed
    coasts down with ``Ω̇ = −k Ω²`` instead (``accel`` unused; :meth:`coast_down`).
    """

    t0: float
    phi0: float
    omega0: float
    accel: float
    t_end: float
    omega_end: float
    windage: float = 0.0

    @classmethod
    def coast_down(cls, t0: float, phi0: float, omega0: float, windage: float,
                   omega_end: float) -> SpeedSegment:
        """Coast down from ``omega0`` to ``omega_end`` (< ``omega0``) with ``Ω̇ = −k Ω²``."""
        if not (windage > 0 and 0 < omega_end < omega0):
            raise ValueError(f"a coast-down needs windage {windage} > 0 and 0 < target "
                             f"{omega_end} < current speed {omega0} rad/s")
        t_end = t0 + (1.0 / omega_end - 1.0 / omega0) / windage
        return cls(t0, phi0, omega0, 0.0, t_end, omega_end, windage)

    def array(self) -> np.ndarray:
        """Return the kernel's control array (:func:`speed_at`)."""
        a = np.zeros(N_CTRL)
        a[C_T0], a[C_PHI0], a[C_OM0], a[C_ACC], a[C_TEND], a[C_OMEND], a[C_WINDAGE] = (
            self.t0, self.phi0, self.omega0, self.accel, self.t_end, self.omega_end,
            self.windage)
        return a

    def state(self, t: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(φ, Ω, Ω̇)`` at times ``t`` (same formulas as the kernel)."""
        dt = np.asarray(t, dtype=float) - self.t0
        tr = self.t_end - self.t0
        ramp = dt <= tr
        dtr = np.minimum(dt, tr)
        k = self.windage
        if k > 0.0:
            g = 1.0 + k * self.omega0 * np.maximum(dtr, 0.0)
            phi = self.phi0 + np.log(g) / k
            om = np.where(ramp, self.omega0 / g, self.omega_end)
            acc = np.where(ramp, -k * om * om, 0.0)
        else:
            phi = self.phi0 + self.omega0 * dtr + 0.5 * self.accel * dtr * dtr
            om = np.where(ramp, self.omega0 + self.accel * dt, self.omega_end)
            acc = np.where(ramp, self.accel, 0.0)
        return np.where(ramp, phi, phi + self.omega_end * (dt - tr)), om, acc

    def time_of_angle(self, dphi: np.ndarray) -> np.ndarray:
        """Time after ``t0`` (s) at which the rotor has turned ``dphi`` (rad, ≥ 0) from ``φ0``."""
        dphi = np.asarray(dphi, dtype=float)
        tr = self.t_end - self.t0
        k = self.windage
        if k > 0.0:
            phi_r = math.log(1.0 + k * self.omega0 * tr) / k
            tau = np.expm1(k * np.minimum(dphi, phi_r)) / (k * self.omega0)
        else:
            phi_r = self.omega0 * tr + 0.5 * self.accel * tr * tr
            if self.accel != 0.0:
                tau = (-self.omega0 + np.sqrt(np.maximum(
                    self.omega0**2 + 2.0 * self.accel * np.minimum(dphi, phi_r), 0.0))
                       ) / self.accel
            else:
                tau = (np.minimum(dphi, phi_r) / self.omega0 if self.omega0 > 0
                       else 0.0 * dphi)
        return np.where(dphi > phi_r, tr + (dphi - phi_r) / self.omega_end, tau)


__all__ = ["SpeedSegment", "speed_at"]
