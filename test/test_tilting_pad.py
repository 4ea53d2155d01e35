"""Tilting-pad bearing (Sec. II): signs, limits, equilibrium, coefficients, turbulence."""

import math

import numpy as np
import pytest

from rotor_sim_ros.core import turbulence
from rotor_sim_ros.core.dynamics import PD_KPIV, PD_KROT, pad_weight_loads
from rotor_sim_ros.core.equilibrium import static_equilibrium
from rotor_sim_ros.core.linearize import bearing_coefficients
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.core.tilting_pad import Pad, TiltingPadBearing, pad_films, pad_mass_properties
from rotor_sim_ros.paths import resolve_model

# Table 1
R, L, CP = 0.0762, 0.1524, 1.524e-4
OMEGA = 837.76


def table1_bearing(n_elements=30, preload=0.0, turbulence_on=True, cavitation="reynolds",
                   pivot_force="printed"):
    mass, inertia = pad_mass_properties(R, CP, L, 5 * math.pi / 12, 0.5, 0.0254)
    pads = tuple(Pad((2 * k - 1) * math.pi / 4, 5 * math.pi / 12, 0.5, preload, mass, inertia,
                     8.756e8, 350.0, 226.0, 0.226) for k in range(1, 5))
    return TiltingPadBearing(0, 2 * R, L, CP, 0.0115, 861.0, pads, n_elements=n_elements,
                             turbulence=turbulence_on, cavitation=cavitation,
                             pivot_force=pivot_force)


def test_centred_journal_zero_preload_carries_no_load():
    f = table1_bearing().forces([0, 0, 0, 0], np.zeros((4, 4)), OMEGA)
    assert np.all(f.fx == 0) and np.all(f.fy == 0) and np.all(f.fp == 0)


def test_force_signs_follow_conventions():
    brg = table1_bearing()
    # journal pushed down towards the lower pads: the film pushes it back up and compresses
    # the pivot (Fp > 0) of pad 3 (225°), whose untilted film converges in the direction of
    # rotation (+x towards +y); the film of untilted pad 4 (315°) diverges and carries nothing
    f = brg.forces([0, -0.3 * CP, 0, 0], np.zeros((4, 4)), OMEGA)
    assert f.total[1] > 0
    assert f.fp[2] > 0 and f.fp[3] == 0
    assert np.all(f.fp >= 0)
    # tilting pad 4 into a wedge (δ > 0 thins its trailing side) loads it
    pads = np.zeros((4, 4))
    pads[3, 0] = 0.2 * CP / R
    assert brg.forces([0, -0.3 * CP, 0, 0], pads, OMEGA).fp[3] > 0
    # squeeze: moving down at rest position gives an upward (damping) force
    f = brg.forces([0, 0, 0, -0.05], np.zeros((4, 4)), 0.0)
    assert f.total[1] > 0
    # the minimum film thickness follows eq (7)
    f = brg.forces([0, -0.3 * CP, 0, 0], np.zeros((4, 4)), OMEGA)
    theta = brg.node_angles(brg.pads[3])
    h = CP * (1 + 0.3 * np.sin(theta))
    assert f.h_min[3] == pytest.approx(h.min(), rel=1e-12)


def test_pad_moment_sign_is_the_generalised_force_of_tilt():
    # virtual work: a tilt δ changes h by −δ R sin(θ − θp); M_p = ∫ p ∂h/∂δ dA
    brg = table1_bearing()
    f = brg.forces([0.1 * CP, -0.3 * CP, 0, 0], np.zeros((4, 4)), OMEGA)
    k = 3
    pad = brg.pads[k]
    th = f.theta[k]
    th = np.unwrap(th)
    p = f.pressure[k]
    arm = -R * np.sin(th - pad.pivot_angle)
    ax = L * 2.25 / 3.25
    mp = np.trapezoid(p * arm * R, th) * ax
    assert f.mp[k] == pytest.approx(mp, rel=2e-3)


def test_printed_and_projected_pivot_force():
    st = ([0.0, -0.3 * CP, 0, 0], np.zeros((4, 4)), OMEGA)
    printed = table1_bearing(pivot_force="printed").forces(*st)
    proj = table1_bearing(pivot_force="projected").forces(*st)
    # same film, same journal force; the projected pivot force is ∫p cos(θ−θp) ≤ ∫p
    assert np.allclose(printed.fy, proj.fy)
    assert np.all(proj.fp <= printed.fp + 1e-12)
    assert proj.fp[2] > math.cos(5 * math.pi / 24) * printed.fp[2] > 0
    # the projected radial force and the tangential force rebuild the film force on the pad
    tp = np.array([p.pivot_angle for p in table1_bearing().pads])
    fx_pad = proj.fp * np.cos(tp) - proj.ft * np.sin(tp)
    fy_pad = proj.fp * np.sin(tp) + proj.ft * np.cos(tp)
    assert np.allclose(fx_pad, -proj.fx, atol=1e-9 * abs(proj.fy).max())
    assert np.allclose(fy_pad, -proj.fy, atol=1e-9 * abs(proj.fy).max())


def test_static_equilibrium_under_rotor_weight():
    model = load_model(resolve_model("compressor8_tpb"))
    system = RotorSystem(model)
    eq = static_equilibrium(system)
    S = system.arrays
    weight = model.rotor.mass * model.gravity
    journal = np.zeros((2, 4))
    for b, node in enumerate((4, 26)):
        journal[b, :2] = eq.shaft[4 * node:4 * node + 2]
    pads = np.column_stack([eq.pads, np.zeros_like(eq.pads)])
    f = system.pad_kernel.evaluate(journal, pads, model.speed)
    # the films carry the weight
    assert f.fy.sum() == pytest.approx(weight, rel=1e-9)
    assert abs(f.fx.sum()) < 1e-6 * weight
    # pad moments and pivot forces, with the pads' weight, in balance with the pad supports
    q_delta, q_gamma, _ = pad_weight_loads(S, model.gravity)
    assert np.all(q_delta != 0.0)
    assert np.allclose(f.mp + q_delta, S.pad_dyn[:, PD_KROT] * eq.pads[:, 0], atol=1e-6)
    assert np.allclose(f.fp + q_gamma, S.pad_dyn[:, PD_KPIV] * eq.pads[:, 1],
                       atol=1e-6 * weight)
    # load between pads 3 and 4: symmetric sharing, journal below the centre
    left = f.fp[:4]
    assert left[2] == pytest.approx(left[3], rel=0.05)
    assert left[2] + left[3] > 0.99 * left.sum()
    assert eq.shaft[17] < 0 and abs(eq.shaft[16]) < 0.05 * abs(eq.shaft[17])


def coefficients_at(n_elements, load_scale=1.0):
    model = load_model(resolve_model("compressor8_tpb"))
    from dataclasses import replace

    sups = tuple(replace(s, tilting_pad=replace(s.tilting_pad, n_elements=n_elements))
                 for s in model.supports)
    model = replace(model, supports=sups, gravity=model.gravity * load_scale)
    return bearing_coefficients(RotorSystem(model))[0]


def test_symmetric_bearing_at_low_load_is_isotropic():
    # the rotor weight on the Table 1 bearing: 6.3 kN, a unit load of 0.27 MPa (light)
    c = coefficients_at(30)
    K, C = c.K, c.C
    assert c.load[1] / (2 * R * L) < 0.3e6
    assert K[0, 0] == pytest.approx(K[1, 1], rel=0.03)
    assert C[0, 0] == pytest.approx(C[1, 1], rel=0.03)
    # cross-coupling of a tilting-pad bearing: a few per cent (pad inertia in the condensation)
    assert abs(K[0, 1]) < 0.05 * K[0, 0] and abs(K[1, 0]) < 0.05 * K[0, 0]
    assert abs(C[0, 1]) < 0.05 * C[0, 0] and abs(C[1, 0]) < 0.05 * C[0, 0]
    assert K[0, 0] > 0 and C[0, 0] > 0


@pytest.mark.slow
def test_coefficients_converge_with_pad_mesh():
    ks = {n: coefficients_at(n) for n in (10, 20, 40, 80, 160)}
    ref = ks[80]
    err = [abs(ks[n].K[1, 1] / ref.K[1, 1] - 1) for n in (10, 20, 40)]
    assert err[0] > err[1] > err[2]
    assert err[2] < 2e-3
    errc = [abs(ks[n].C[1, 1] / ref.C[1, 1] - 1) for n in (10, 20, 40)]
    assert errc[0] > errc[1] > errc[2]
    # observed order: linear elements with the film coefficients averaged per element and exact
    # force weights are second order in Δθ.  Fit the slope of log error against log Δθ over four
    # meshes, against the Richardson extrapolation of the two finest.  The cavitation boundary
    # moves by whole nodes, so the ratios of successive differences scatter (1.8 to 11) around
    # 4; the fitted orders are 1.9 (K_yy) and 2.1 (C_yy)
    meshes = np.array([10, 20, 40, 80])
    for value in (lambda c: c.K[1, 1], lambda c: c.C[1, 1]):
        v = {n: value(c) for n, c in ks.items()}
        richardson = v[160] + (v[160] - v[80]) / 3.0
        e = [abs(v[n] - richardson) for n in meshes]
        order = np.polyfit(np.log(1.0 / meshes), np.log(e), 1)[0]
        assert abs(order - 2.0) < 0.35


def test_turbulence_coefficients():
    # laminar below Re 100
    for re in (0.0, 1.0, 99.9):
        assert turbulence.inverse_kx_kz(re) == (1 / 12, 1 / 12)
    # continuity at Re = 100 of the printed fit: within 2 % of 1/12
    ix, iz = turbulence.inverse_kx_kz(100.0)
    assert abs(ix * 12 - 1) < 0.02 and abs(iz * 12 - 1) < 0.02
    # at Re = 10⁴ the printed polynomials and high-Re lines meet within 2.5 % (1/kz) and
    # 9.6 % (1/kx): computed from the printed coefficients, as documented in turbulence.py
    lo = turbulence.inverse_kx_kz(np.nextafter(1e4, 0))
    hi = turbulence.inverse_kx_kz(1e4)
    assert abs(lo[1] / hi[1] - 1) < 0.025
    assert abs(lo[0] / hi[0] - 1) < 0.096
    # positive over the admitted range, and well below laminar once turbulent
    for re in np.logspace(2, math.log10(turbulence.RE_MAX), 30):
        ix, iz = turbulence.inverse_kx_kz(re)
        assert ix > 0 and iz > 0
    ix, iz = turbulence.inverse_kx_kz(5000.0)
    assert ix < 0.5 / 12 and iz < 0.5 / 12


def test_turbulence_on_paper_bearing_raises_the_load_capacity():
    st = ([0.0, -0.3 * CP, 0, 0], np.zeros((4, 4)), OMEGA)
    lam = table1_bearing(turbulence_on=False).forces(*st).total[1]
    turb = table1_bearing(turbulence_on=True).forces(*st).total[1]
    re = 861.0 * R * OMEGA * CP / 0.0115
    assert 100 < re < 10_000  # Re_h of the paper's bearing at the nominal clearance ≈ 700
    assert turb > lam


def test_compiled_pad_kernel_equals_python_reference():
    brg = table1_bearing()
    from rotor_sim_ros.core.tilting_pad import PadFilmKernel

    k = PadFilmKernel((brg,))
    journal = np.array([[0.1 * CP, -0.3 * CP, 0.01, -0.02]])
    pads = np.array([[1e-4, 1e-6, 0.0, 0.0]] * 4)
    outs = []
    for fn in (pad_films, pad_films.py_func):
        res = np.zeros((4, 7))
        pres = np.zeros(k.node_off[-1])
        fn(journal, pads, OMEGA, *k.args(), res, pres, k.work.copy(), k.fixed.copy())
        outs.append(res)
    assert np.allclose(outs[0], outs[1], rtol=1e-12, atol=1e-12)


def test_film_geometry_follows_eqs_7_to_9():
    from rotor_sim_ros.core.tilting_pad import PadFilmKernel

    # centred journal, untilted pads without preload: h = Cp, no wedge, no squeeze
    kern = PadFilmKernel((table1_bearing(),))
    for th, h, dh, ht in kern.geometry(np.zeros((1, 4)), np.zeros((4, 4))):
        assert th.size == 31 and np.allclose(h, CP, rtol=1e-14)
        assert np.all(dh == 0.0) and np.all(ht == 0.0)
    # any state against eqs (7)–(9) written out dimensionally
    brg = table1_bearing(preload=0.2)
    kern = PadFilmKernel((brg,))
    x, y, xd, yd = 0.1 * CP, -0.3 * CP, 0.01, -0.02
    pads = np.array([[(-1) ** k * 1e-4, 1e-6 * k, 0.05 * k, 1e-3] for k in range(4)])
    geo = kern.geometry(np.array([[x, y, xd, yd]]), pads)
    for pad, (dl, gm, dld, gmd), (th, h, dh, ht) in zip(brg.pads, pads, geo, strict=True):
        assert np.allclose(np.unwrap(th), brg.node_angles(pad), rtol=0, atol=1e-12)
        c, s = np.cos(th), np.sin(th)
        cp, sp = np.cos(th - pad.pivot_angle), np.sin(th - pad.pivot_angle)
        m = pad.preload
        assert np.allclose(h, CP - x * c - y * s - (m * CP - gm) * cp - dl * R * sp,
                           rtol=1e-12, atol=1e-18)
        assert np.allclose(dh, (x * s - y * c + (m * CP - gm) * sp - dl * R * cp) / CP,
                           rtol=1e-12, atol=1e-15)
        assert np.allclose(ht, (-xd * c - yd * s + gmd * cp - dld * R * sp) / CP,
                           rtol=1e-12, atol=1e-9)
