"""Squeeze-film damper (Appendix A): mesh convergence and the short-damper closed forms."""

import math

import numpy as np
import pytest
import scipy.integrate

from rotor_sim_ros.core.squeeze_film import SqueezeFilmDamper

# Table 2 damper
TABLE2 = dict(node=0, diameter=0.254, length=0.1524, clearance=5.08e-4, viscosity=0.04,
              housing_mass=27.22)


def cco_state(eps, whirl, clearance, phase=0.3):
    """Housing on a circular centred orbit of radius ε·C at whirl speed ``whirl``."""
    e = eps * clearance
    return np.array([e * math.cos(phase), e * math.sin(phase),
                     -e * whirl * math.sin(phase), e * whirl * math.cos(phase)]), phase


def radial_tangential(fx, fy, phase):
    """Force components along the eccentricity (radial) and the whirl direction."""
    return (fx * math.cos(phase) + fy * math.sin(phase),
            -fx * math.sin(phase) + fy * math.cos(phase))


@pytest.mark.parametrize("cavitation", ["none", "reynolds"])
def test_force_converges_with_elements(cavitation):
    # L/D = 0.6 (Table 2), circular centred orbit at ε = 0.5, against 1920 elements
    state, _ = cco_state(0.5, 837.76, TABLE2["clearance"])

    def force(n):
        r = SqueezeFilmDamper(**TABLE2, n_elements=n, cavitation=cavitation).forces(state)
        return math.hypot(r.fx[0], r.fy[0])

    ref = force(1920)
    err = {n: abs(force(n) / ref - 1) for n in (30, 60, 120)}
    # the default mesh is within 0.1 % of the converged force
    default = SqueezeFilmDamper(**TABLE2).n_elements
    assert abs(force(default) / ref - 1) < 1e-3
    # the observed order: 2 for the smooth full film (linear elements, exact element
    # integrals); the Reynolds film's free rupture boundary costs it some of that
    rate = math.log2(err[30] / err[60]), math.log2(err[60] / err[120])
    if cavitation == "none":
        assert rate == pytest.approx((2.0, 2.0), abs=0.05)
    else:
        assert min(rate) > 1.5


def short_damper_cco(eps, whirl, mu, R, L, C, pi_film):
    """Short-bearing (L/D → 0) forces of a circular centred orbit, from the pressure
    p = (6μ/h³)(z² − L²/4) ∂h/∂t integrated numerically: ∫p dz = μL³ e ω sin ψ / h³ with
    h = C(1 − ε cos ψ); returns (radial, tangential) force on the housing."""
    e = eps * C

    def integrand(psi, comp):
        p_axial = mu * L**3 * e * whirl * math.sin(psi) / (C * (1 - eps * math.cos(psi))) ** 3
        if pi_film and p_axial < 0:
            return 0.0
        return -p_axial * R * (math.cos(psi) if comp == 0 else math.sin(psi))

    fr = scipy.integrate.quad(integrand, 0, 2 * math.pi, args=(0,), points=[math.pi],
                              limit=200)[0]
    ft = scipy.integrate.quad(integrand, 0, 2 * math.pi, args=(1,), points=[math.pi],
                              limit=200)[0]
    return fr, ft


@pytest.mark.parametrize("cavitation", ["none", "reynolds"])
@pytest.mark.parametrize("eps", [0.2, 0.5, 0.7])
def test_short_damper_limit_circular_centred_orbit(cavitation, eps):
    whirl = 837.76
    d = dict(TABLE2, length=0.254 / 50.0)  # L/D = 0.02
    damper = SqueezeFilmDamper(**d, n_elements=120, cavitation=cavitation)
    state, phase = cco_state(eps, whirl, d["clearance"])
    r = damper.forces(state)
    fr, ft = radial_tangential(r.fx[0], r.fy[0], phase)
    er, et = short_damper_cco(eps, whirl, d["viscosity"], d["diameter"] / 2, d["length"],
                              d["clearance"], pi_film=cavitation == "reynolds")
    scale = math.hypot(er, et)
    assert abs(ft - et) / scale < 0.02
    assert abs(fr - er) / scale < 0.02
    # the textbook forms (e.g. Vance, Rotordynamics of Turbomachinery, 1988)
    k = d["viscosity"] * d["diameter"] / 2 * d["length"] ** 3 * whirl * eps / d["clearance"] ** 2
    if cavitation == "none":
        assert et == pytest.approx(-k * math.pi / (1 - eps**2) ** 1.5, rel=1e-6)
        assert abs(er) < 1e-9 * abs(et)
    else:
        assert et == pytest.approx(-k * math.pi / (2 * (1 - eps**2) ** 1.5), rel=1e-6)
        assert er == pytest.approx(-k * 2 * eps / (1 - eps**2) ** 2, rel=1e-6)


def test_housing_at_rest_carries_no_load():
    # eq (A4) with ∂h/∂t = 0: no squeeze, no pressure, whatever the position
    r = SqueezeFilmDamper(**TABLE2).forces([2e-4, -3e-4, 0.0, 0.0])
    assert r.fx[0] == 0.0 and r.fy[0] == 0.0


def test_damper_force_opposes_velocity_and_reports_film():
    r = SqueezeFilmDamper(**TABLE2).forces([0.0, -2e-4, 0.0, -0.05])
    assert r.fy[0] > 0  # moving down, pushed up
    assert r.h_min[0] == pytest.approx(TABLE2["clearance"] - 2e-4, rel=1e-6)
    p = r.pressure[0]
    assert np.all(p >= 0) and p.max() > 0
