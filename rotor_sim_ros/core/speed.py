"""Rotor speed control: a speed segment (a ramp, then a constant speed) and its kernel form.

A segment starting at ``t0`` with rotor angle ``φ0`` ramps the speed from ``Ω0`` at ``Ω̇``
until ``t_end`` and then holds ``Ω_end``:

    Ω(t) = Ω0 + Ω̇ (t − t0),   φ(t) = φ0 + Ω0 (t − t0) + ½ Ω̇ (t − t0)²      (t ≤ t_end)
    Ω(t) = Ω_end,            φ(t) = φ(t_end) + Ω_end (t − t_end)            (t > t_end)

:class:`SpeedSegment` is the segment; :meth:`SpeedSegment.array` packs it into the control
array ``ctrl`` (columns ``C_*``) that the compiled kernels read with :func:`speed_at`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._jit import njit

# speed control: ctrl[0:6] = (t0, phi0, omega0, accel, t_end, omega_end)
C_T0, C_PHI0, C_OM0, C_ACC, C_TEND, C_OMEND = range(6)
N_CTRL = 6


@njit
def speed_at(t, ctrl):
    """Rotor angle, speed and acceleration at time ``t``.

    Rotor angle φ, speed Ω and acceleration Ω̇ at time ``t`` of a (possibly ramping) speed
    segment ``ctrl``: from ``t0`` the speed ramps at ``accel`` until ``t_end``, then holds.
    """
    dt = t - ctrl[C_T0]
    tr = ctrl[C_TEND] - ctrl[C_T0]
    if dt <= tr:
        om = ctrl[C_OM0] + ctrl[C_ACC] * dt
        phi = ctrl[C_PHI0] + ctrl[C_OM0] * dt + 0.5 * ctrl[C_ACC] * dt * dt
        return phi, om, ctrl[C_ACC]
    phi = ctrl[C_PHI0] + ctrl[C_OM0] * tr + 0.5 * ctrl[C_ACC] * tr * tr
    return phi + ctrl[C_OMEND] * (dt - tr), ctrl[C_OMEND], 0.0


@dataclass(frozen=True)
class SpeedSegment:
    """A speed segment: a ramp then a constant speed.

    Speed from ``t0``: ramps from ``omega0`` at ``accel`` until ``t_end``, then holds
    ``omega_end``; ``phi0`` is the rotor angle at ``t0``.
    """

    t0: float
    phi0: float
    omega0: float
    accel: float
    t_end: float
    omega_end: float

    def array(self) -> np.ndarray:
        """Return the kernel's control array (:func:`speed_at`)."""
        a = np.zeros(N_CTRL)
        a[C_T0], a[C_PHI0], a[C_OM0], a[C_ACC], a[C_TEND], a[C_OMEND] = (
            self.t0, self.phi0, self.omega0, self.accel, self.t_end, self.omega_end)
        return a

    def state(self, t: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(φ, Ω, Ω̇)`` at times ``t`` (same formulas as the kernel)."""
        dt = np.asarray(t, dtype=float) - self.t0
        tr = self.t_end - self.t0
        ramp = dt <= tr
        dtr = np.minimum(dt, tr)
        phi = self.phi0 + self.omega0 * dtr + 0.5 * self.accel * dtr * dtr
        phi = np.where(ramp, phi, phi + self.omega_end * (dt - tr))
        om = np.where(ramp, self.omega0 + self.accel * dt, self.omega_end)
        return phi, om, np.where(ramp, self.accel, 0.0)


__all__ = ["SpeedSegment", "speed_at"]
