"""Pads as bodies: their weight, the housing's acceleration, and one pivot point for all.

The pad's centre of mass and inertia are checked against a direct quadrature over its
annular-sector shape; the tilt kinematics about a back pivot against the exact rigid rotation
of the pad face; the housing's mass matrix against the symmetry of four pads; the exact
Jacobian with every body-force term against central differences of the right-hand side.
"""

import math
from dataclasses import replace

import numpy as np
import pytest
import scipy.integrate
from test_tilting_pad import CP, OMEGA, R, table1_bearing

from rotor_sim_ros.core.dynamics import DD_AXX, DD_AXY, DD_AYY, PD_DX, PD_DY, PD_KROT
from rotor_sim_ros.core.equilibrium import static_equilibrium
from rotor_sim_ros.core.linearize import system_jacobian
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.speed import SpeedSegment
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.core.tilting_pad import PadFilmKernel, pad_centroid, pad_mass_properties
from rotor_sim_ros.paths import resolve_model

THICKNESS = 0.0254
DENSITY = 7850.0
LENGTH = 0.1524
ARC = math.radians(75.0)


def sector_moments(offset, pivot_location):
    """Mass, centroid (radial, tangential, in the pivot frame) and inertia about the pivot of
    the pad's annular sector, by direct quadrature of ρ L r dr dφ (φ from the pivot ray)."""
    ri = R + CP
    ro = ri + THICKNESS
    pivot = R + (THICKNESS if pivot_location == "back" else 0.0)
    lo, hi = -offset * ARC, (1.0 - offset) * ARC

    def integral(f):
        return DENSITY * LENGTH * scipy.integrate.dblquad(
            lambda r, phi: f(r, phi) * r, lo, hi, ri, ro, epsabs=1e-15, epsrel=1e-10)[0]

    m = integral(lambda r, phi: 1.0)
    xr = integral(lambda r, phi: r * math.cos(phi)) / m - pivot
    xt = integral(lambda r, phi: r * math.sin(phi)) / m
    inertia = integral(lambda r, phi: (r * math.cos(phi) - pivot) ** 2
                       + (r * math.sin(phi)) ** 2)
    return m, (xr, xt), inertia


@pytest.mark.parametrize("pivot_location", ["face", "back"])
@pytest.mark.parametrize("offset", [0.5, 0.6])
def test_pad_centroid_and_inertia_about_its_pivot_equal_quadrature(offset, pivot_location):
    m, (xr, xt), inertia = sector_moments(offset, pivot_location)
    mass, i_piv = pad_mass_properties(R, CP, LENGTH, ARC, offset, THICKNESS, DENSITY,
                                      pivot_location)
    dr, dt = pad_centroid(R, CP, ARC, offset, THICKNESS, pivot_location)
    assert mass == pytest.approx(m, rel=1e-10)
    assert i_piv == pytest.approx(inertia, rel=1e-9)
    assert (dr, dt) == pytest.approx((xr, xt), rel=1e-9, abs=1e-12)
    # the figures for the 25.4 mm steel pad: 4.21e-3 kg·m² about the face point,
    # about 5.2e-3 about the back
    if offset == 0.5:
        assert i_piv == pytest.approx(4.21e-3 if pivot_location == "face" else 5.20e-3,
                                      rel=2e-3)


def test_back_pivot_kinematics_equal_the_rigid_rotation_of_the_pad_face():
    # a rotation δ about the back pivot (radius R + t on the ray θp) moves each face point;
    # its radial displacement is −(R + t) δ sin(θ − θp) to first order in δ (eq (7), a = R + t)
    pad = replace(table1_bearing().pads[1], thickness=THICKNESS)
    brg = replace(table1_bearing(), pads=(pad,), pivot_location="back")
    kern = PadFilmKernel((brg,))
    delta = 1e-7
    theta, h, _, _ = kern.geometry(np.zeros((1, 4)), np.array([[delta, 0.0, 0.0, 0.0]]))[0]
    tp = pad.pivot_angle
    pivot = (R + THICKNESS) * np.array([math.cos(tp), math.sin(tp)])
    face = (R + CP) * np.stack([np.cos(theta), np.sin(theta)])
    rel = face - pivot[:, None]
    c, s = math.cos(delta), math.sin(delta)
    moved = pivot[:, None] + np.stack([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1]])
    radial = np.sum(moved * np.stack([np.cos(theta), np.sin(theta)]), axis=0) - (R + CP)
    # film = Cp − (radial inward displacement of the pad face) for a centred journal
    assert np.allclose(h - CP, radial, atol=1e-3 * abs(radial).max())
    assert np.allclose(h - CP, -(R + THICKNESS) * delta * np.sin(theta - tp), rtol=1e-6)


@pytest.fixture(scope="module")
def compressor_sfd():
    return load_model(resolve_model("compressor8_tpb_sfd"))


def test_the_housing_carries_its_pads_tangentially(compressor_sfd):
    # four pads at 45° steps: Σ e_t e_tᵀ = 2 I, so the housing's mass matrix is
    # (m_h + 2 m_pad) I with the housing's acceleration on and m_h I without
    sys_ = RotorSystem(compressor_sfd, basis="craig_bampton")
    sup = compressor_sfd.supports[0]
    m_h, m_pad = sup.damper.housing_mass, sup.tilting_pad.pads[0].mass
    dd = sys_.arrays.damper_dyn[0]
    assert dd[[DD_AXX, DD_AXY, DD_AYY]] == pytest.approx(
        [1 / (m_h + 2 * m_pad), 0.0, 1 / (m_h + 2 * m_pad)], rel=1e-12, abs=1e-15)
    paper = replace(compressor_sfd, supports=tuple(
        replace(s, tilting_pad=replace(s.tilting_pad, housing_acceleration=False))
        for s in compressor_sfd.supports))
    dd = RotorSystem(paper, basis="craig_bampton").arrays.damper_dyn[0]
    assert dd[[DD_AXX, DD_AXY, DD_AYY]] == pytest.approx([1 / m_h, 0.0, 1 / m_h], abs=1e-15)


def test_an_unloaded_pad_hangs_by_its_weight_moment():
    # at the operating speed the upper pads at 45° carry no film pressure: each settles at
    # k_rot δ = −m g d_x, its weight's moment about the pivot, with d from the centroid
    model = load_model(resolve_model("compressor8_tpb"))
    sys_ = RotorSystem(model, basis="craig_bampton")
    S = sys_.arrays
    eq = static_equilibrium(sys_)
    brg = model.tilting_pad_supports[0].tilting_pad
    for k in range(sys_.n_pads):
        com = brg.center_of_mass(brg.pads[k % 4])
        assert (S.pad_dyn[k, PD_DX], S.pad_dyn[k, PD_DY]) == pytest.approx(tuple(com))
    journal = np.zeros((2, 4))
    for b, node in enumerate(sys_.support_nodes):
        journal[b, :2] = eq.shaft[4 * node:4 * node + 2]
    f = sys_.pad_kernel.evaluate(journal, np.column_stack([eq.pads, 0 * eq.pads]), model.speed)
    unloaded = np.flatnonzero(f.fp == 0.0)
    assert list(unloaded) == [0, 4]
    weight_moment = -S.pad_dyn[unloaded, 1] * model.gravity * S.pad_dyn[unloaded, PD_DX]
    assert eq.pads[unloaded, 0] == pytest.approx(weight_moment / S.pad_dyn[unloaded, PD_KROT],
                                                 rel=1e-6)
    # the weight tilts these pads by a large part of the clearance at their edges
    assert np.all(np.abs(eq.pads[unloaded, 0]) * R / CP > 0.2)


def test_jacobian_with_pad_body_forces_equals_central_differences(compressor_sfd):
    sys_ = RotorSystem(compressor_sfd, basis="craig_bampton", max_frequency=2 * np.pi * 2000)
    rng = np.random.default_rng(3)
    y = sys_.state_from_physical(np.zeros(compressor_sfd.rotor.n_dof),
                                 np.zeros((sys_.n_pads, 2)), np.zeros((sys_.n_dampers, 2)))
    # a state with every film open and moving: journals off-centre, housings moving
    nu = sys_.n_u
    cp = CP
    for node in sys_.support_nodes:
        rows = sys_.node_rows((node,))
        y[:sys_.n_q] += np.linalg.lstsq(rows, np.array([0.1, -0.3]) * cp, rcond=None)[0]
    y[sys_.n_q:sys_.n_q + 2 * sys_.n_pads] = np.tile([1e-4, 1e-8], sys_.n_pads)
    h0 = sys_.housing_index(0)
    y[h0:h0 + 2 * sys_.n_dampers] = np.array([0.1, -0.2, -0.1, -0.2]) * 5.08e-4
    y[nu:] = rng.normal(scale=1e-4, size=nu) * OMEGA * cp
    y[nu + h0:nu + h0 + 4] = np.array([0.1, 0.05, -0.08, 0.06]) * 5.08e-4 * OMEGA
    A = system_jacobian(sys_, y, OMEGA)
    ctrl = SpeedSegment(0.0, 0.0, OMEGA, 0.0, 0.0, OMEGA).array()
    unb = np.zeros((len(sys_.unbalance_nodes), 2))
    W = sys_.workspace()
    held = []

    def f(yy):
        dy, _, w = sys_.evaluate(0.0, yy, ctrl, unb, W)
        held.append(np.concatenate([w.pad_fixed, w.dmp_fixed]))
        return dy

    f(y)
    cols = [sys_.pad_index(0), sys_.pad_index(0) + 1, h0, h0 + 1, nu + h0, nu + h0 + 1,
            nu + sys_.pad_index(3), 0]
    tilts = {sys_.pad_index(k) for k in range(sys_.n_pads)}
    for c in cols:
        pos = c % nu
        step = 1e-6 * (cp / R if pos in tilts else cp) * (OMEGA if c >= nu else 1.0)
        e = np.zeros_like(y)
        e[c] = step
        fd = (f(y + e) - f(y - e)) / (2 * step)
        assert all(np.array_equal(h, held[0]) for h in held), c  # the same cavitated sets
        scale = np.abs(A[:, c]).max()
        assert np.allclose(A[:, c], fd, rtol=0, atol=1e-5 * scale), c
