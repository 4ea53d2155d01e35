"""Shaft finite elements against closed forms: symmetries, beam frequencies, gyroscopics."""

import math

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize

from rotor_sim_ros.core.linearize import modal_analysis
from rotor_sim_ros.core.model import LinearBearing, Model, Support
from rotor_sim_ros.core.rotor import Rotor
from rotor_sim_ros.core.shaft import Disk, ShaftElement, cowper_shear_coefficient
from rotor_sim_ros.core.system import RotorSystem

E, G, RHO = 2.11e11, 8.12e10, 7810.0


def uniform_rotor(length, od, n_el, id_=0.0, E=E, G=G, rho=RHO, disks=()):
    z = np.linspace(0.0, length, n_el + 1)
    els = tuple(ShaftElement(length / n_el, od, id_, E, G, rho) for _ in range(n_el))
    return Rotor(tuple(z), els, tuple(disks))


def planar_frequencies(rotor, fixed_dofs=()):
    """Distinct bending frequencies (rad/s) of the non-rotating rotor (each appears twice,
    once per plane); rigid-body zeros removed."""
    M, K, _, _ = rotor.matrices()
    keep = np.setdiff1d(np.arange(M.shape[0]), fixed_dofs)
    w2 = scipy.linalg.eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], eigvals_only=True)
    w = np.sqrt(np.clip(w2, 0.0, None))
    w = w[w > 1e-6 * w.max()]
    return w[::2]


@pytest.mark.parametrize("id_", [0.0, 0.06])
def test_element_matrices_symmetry_and_definiteness(id_):
    el = ShaftElement(0.1, 0.15, id_, E, G, RHO)
    M, K, Gy = el.matrices()
    assert np.allclose(M, M.T, rtol=0, atol=1e-12 * abs(M).max())
    assert np.allclose(K, K.T, rtol=0, atol=1e-12 * abs(K).max())
    assert np.allclose(Gy, -Gy.T, rtol=0, atol=1e-12 * abs(Gy).max())
    assert np.linalg.eigvalsh(M).min() > 0
    k_eig = np.linalg.eigvalsh(K)
    # four rigid-body motions (two translations, two tilts) have zero strain energy
    assert np.sum(np.abs(k_eig) < 1e-9 * k_eig.max()) == 4
    assert k_eig.min() > -1e-9 * k_eig.max()
    # the mass matrix integrates to the element mass for a rigid translation
    t = np.array([1, 0, 0, 0, 1, 0, 0, 0], float)
    assert t @ M @ t == pytest.approx(el.mass, rel=1e-12)


def test_assembled_matrices_symmetries():
    rot = uniform_rotor(1.0, 0.05, 10, disks=(Disk(5, 10.0, 0.05, 0.1),))
    M, K, C, Gy = rot.matrices()
    assert np.allclose(M, M.T) and np.allclose(K, K.T) and np.allclose(Gy, -Gy.T)
    assert np.linalg.eigvalsh(M).min() > 0
    assert np.linalg.eigvalsh(K).min() > -1e-6 * np.abs(K).max()
    # total translational mass
    t = np.zeros(M.shape[0])
    t[0::4] = 1.0
    assert t @ M @ t == pytest.approx(rot.mass, rel=1e-12)


def test_cowper_solid_section():
    # Cowper (1966): solid circle κ = 6(1+ν)/(7+6ν)
    nu = 0.3
    assert cowper_shear_coefficient(0.1, 0.0, nu) == pytest.approx(6 * 1.3 / (7 + 1.8))


def euler_bernoulli_free_free(n_modes):
    """Roots βL of cos βL cosh βL = 1 (free–free uniform beam)."""
    f = lambda b: math.cos(b) * math.cosh(b) - 1.0  # noqa: E731
    return np.array([scipy.optimize.brentq(f, (k + 0.5) * math.pi - 0.5, (k + 0.5) * math.pi + 0.5)
                     for k in range(1, n_modes + 1)])


def test_free_free_slender_beam_matches_euler_bernoulli():
    # L/D = 100: shear and rotary inertia change the first three modes by < 0.15 %
    L, D, n_el = 4.0, 0.04, 20
    rot = uniform_rotor(L, D, n_el)
    A, I = math.pi * D**2 / 4, math.pi * D**4 / 64
    exact = euler_bernoulli_free_free(3) ** 2 * math.sqrt(E * I / (RHO * A * L**4))
    fe = planar_frequencies(rot)[:3]
    # Timoshenko FE of a slender beam: within 0.5 % of the Euler–Bernoulli limit
    assert np.max(np.abs(fe / exact - 1)) < 5e-3


def timoshenko_pinned_pinned(n, L, D, kappa):
    """Exact Timoshenko frequency of mode n of a simply supported uniform beam:
    (ρAω² − κGAk²)(ρIω² − EIk² − κGA) = (κGAk)², k = nπ/L (lower root)."""
    A, I = math.pi * D**2 / 4, math.pi * D**4 / 64
    k = n * math.pi / L
    kga = kappa * G * A
    a = RHO * A * RHO * I
    b = -(RHO * A * (E * I * k**2 + kga) + RHO * I * kga * k**2)
    c = kga * k**2 * (E * I * k**2 + kga) - (kga * k) ** 2
    w2 = (-b - math.sqrt(b * b - 4 * a * c)) / (2 * a)
    return math.sqrt(w2)


def pinned_dofs(rot):
    last = rot.n_nodes - 1
    return [0, 1, 4 * last, 4 * last + 1]


@pytest.mark.parametrize("L_over_D", [50.0, 5.0])
def test_pinned_pinned_timoshenko(L_over_D):
    D = 0.1
    L = L_over_D * D
    rot = uniform_rotor(L, D, 20)
    kappa = rot.elements[0].kappa
    exact = np.array([timoshenko_pinned_pinned(n, L, D, kappa) for n in (1, 2, 3)])
    fe = planar_frequencies(rot, pinned_dofs(rot))[:3]
    assert np.max(np.abs(fe / exact - 1)) < 5e-3
    if L_over_D == 5.0:
        # shear and rotary inertia matter for the thick beam: Euler–Bernoulli is far off
        A, I = math.pi * D**2 / 4, math.pi * D**4 / 64
        eb = (3 * math.pi / L) ** 2 * math.sqrt(E * I / (RHO * A))
        assert fe[2] < 0.9 * eb


@pytest.mark.parametrize(("L_over_D", "meshes", "rate_expected"),
                         [(100.0, (4, 8, 16), 4.0),
                          pytest.param(5.0, (16, 32, 64), 2.0, marks=pytest.mark.slow)])
def test_pinned_pinned_mesh_convergence_rate(L_over_D, meshes, rate_expected):
    """The interdependent interpolation has a constant shear strain per element, so the
    frequency error is asymptotically O(h²); for a slender beam the bending error of the
    cubic deflection, O(h⁴), dominates on practical meshes."""
    D = 0.1
    L = L_over_D * D
    kappa = uniform_rotor(L, D, 2).elements[0].kappa
    exact = timoshenko_pinned_pinned(3, L, D, kappa)
    ns = np.array(meshes)
    err = []
    for n in ns:
        rot = uniform_rotor(L, D, int(n))
        err.append(abs(planar_frequencies(rot, pinned_dofs(rot))[2] / exact - 1))
    rate = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert np.all(np.diff(err) < 0)
    assert abs(rate - rate_expected) < 0.4


def rigid_rotor_on_springs(k, a, m, Id, Ip, speed):
    """A massless very stiff shaft carrying one disk at mid-span, on isotropic linear
    supports at ±a (the rigid-rotor limit)."""
    n_el = 4
    z = np.linspace(-a, a, n_el + 1)
    els = tuple(ShaftElement(2 * a / n_el, 0.05, 0.0, 1e3 * E, 1e3 * G, 1e-6 * RHO)
                for _ in range(n_el))
    rot = Rotor(tuple(z), els, (Disk(n_el // 2, m, Id, Ip),))
    sup = (Support("a", linear=LinearBearing(0, k, 0.0, 0.0, k)),
           Support("b", linear=LinearBearing(n_el, k, 0.0, 0.0, k)))
    return Model("rigid", "", rot, sup, speed, gravity=0.0)


@pytest.mark.parametrize("speed", [0.0, 500.0, 2000.0])
def test_gyroscopic_split_matches_rigid_rotor_theory(speed):
    k, a, m, Id, Ip = 1e7, 0.3, 50.0, 2.0, 3.0
    model = rigid_rotor_on_springs(k, a, m, Id, Ip, max(speed, 1e-9))
    modes = modal_analysis(RotorSystem(model), speed=speed, n_modes=4)
    cyl = math.sqrt(2 * k / m)
    # conical: Id ω² ∓ Ip Ω ω − 2 k a² = 0
    root = math.sqrt((Ip * speed) ** 2 + 8 * Id * k * a * a)
    fwd = (Ip * speed + root) / (2 * Id)
    bwd = (-Ip * speed + root) / (2 * Id)
    f = modes.frequency
    conical = [w for w, wh in zip(f, modes.whirl, strict=True) if abs(w - cyl) > 1e-3 * cyl]
    assert np.min(np.abs(f - cyl)) / cyl < 5e-3
    if speed == 0.0:
        assert min(abs(np.array(conical) - fwd)) / fwd < 5e-3
        return
    got = {wh: w for w, wh in zip(f, modes.whirl, strict=True) if abs(w - cyl) > 1e-3 * cyl}
    assert got["forward"] == pytest.approx(fwd, rel=5e-3)
    assert got["backward"] == pytest.approx(bwd, rel=5e-3)


def free_free_model(damping):
    rot = uniform_rotor(1.0, 0.05, 12)
    rot = Rotor(rot.nodes_z, rot.elements, rot.disks, damping)
    return Model("free", "", rot, (), 1.0, gravity=0.0)


def test_modal_shaft_damping_gives_the_requested_ratio_on_a_free_free_rotor():
    from rotor_sim_ros.core.rotor import ShaftDamping

    zeta = 0.02
    modes = modal_analysis(RotorSystem(free_free_model(ShaftDamping("modal", zeta=zeta))),
                           speed=0.0, n_modes=6, min_frequency=10.0)
    assert np.allclose(modes.damping_ratio, zeta, rtol=1e-6)
    assert np.allclose(modes.log_decrement, 2 * np.pi * zeta / np.sqrt(1 - zeta**2), rtol=1e-6)


def test_rayleigh_shaft_damping_ratio_per_mode():
    from rotor_sim_ros.core.rotor import ShaftDamping

    alpha, beta = 2.0, 1e-5
    modes = modal_analysis(RotorSystem(free_free_model(ShaftDamping("rayleigh", alpha, beta))),
                           speed=0.0, n_modes=6, min_frequency=10.0)
    wn = modes.frequency / np.sqrt(1 - modes.damping_ratio**2)
    assert np.allclose(modes.damping_ratio, alpha / (2 * wn) + beta * wn / 2, rtol=1e-6)
