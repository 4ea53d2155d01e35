"""Fixed-geometry journal bearings (``core.journal_bearing``) against the classical solutions.

References, computed here from their closed forms (no tabulated values):

* **Short bearing** (Ocvirk 1952; Childs, *Turbomachinery Rotordynamics*, 1993, ch. 2): for
  ``L/D → 0`` the circumferential flow drops out of Reynolds' equation and
  ``p = 3μ/h³ (L²/4 − z²) (−ω ∂h/∂θ − 2 ∂h/∂t)`` where positive (the π film), so that a steadily
  loaded journal at eccentricity ``ε`` has the Sommerfeld number
  ``S = μ N L D/W (R/C)² = (D/L)² (1 − ε²)² / (π ε √(π²(1 − ε²) + 16 ε²))`` and the attitude
  angle ``tan φ = π √(1 − ε²)/(4 ε)``.  The project's reduced equation with the parabolic axial
  profile (``n = 2``) is exactly this pressure in the limit; the circumferential flow it keeps
  changes the Sommerfeld number by ``∝ (L/D)²``: by 0.5–4 % at ``L/D = 0.1`` (``ε`` = 0.2–0.8),
  by 0.2–1.6 % at ``L/D = 0.05``, where it is checked within 2 %.  The stiffness and
  damping coefficients of the closed-form pressure (by central differences of its force, the
  force integrated on 20 000 points) are compared with ``bearing_coefficients`` of a rotor on
  these bearings at its equilibrium (``L/D = 0.1``, ``ε ≈ 0.63``), within 4 % of the largest
  coefficient of each matrix (measured: 2.8 % for the stiffness, 1.2 % for the damping, the
  finite length's circumferential flow).
* **Long bearing** (Sommerfeld 1904; Childs ch. 2): for ``L/D → ∞``,
  ``p = 6 μ ω R²/C² · ε sin ψ (2 + ε cos ψ) / ((2 + ε²)(1 + ε cos ψ)²)`` with ``ψ`` from the
  thickest film; the full film (``cavitation: none``) carries only the force normal to the line
  of centres, the half film (Gümbel) both components.  A film with ``L/D = 20`` and an axial
  exponent ``n = 200`` (a flat axial profile) is within 2 % of both.
* **Mesh convergence**: the elements are linear, so the load converges at second order:
  halving the element size divides the change by about four (at least three here).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from test_film_derivatives import assert_derivatives_match, central_differences
from test_modelfile import add_damper, both, delete, model_path, raw, refusal, setv

from rotor_sim_ros.core.equilibrium import static_equilibrium
from rotor_sim_ros.core.journal_bearing import JournalBearing, sommerfeld_number
from rotor_sim_ros.core.linearize import bearing_coefficients, system_jacobian
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.speed import SpeedSegment
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.core.tilting_pad import (
    N_PAD_INPUTS,
    N_PAD_OUTPUTS,
    PAD_RATE,
    PAD_X,
    PAD_Y,
    PadFilmKernel,
    pad_film_derivatives,
)
from rotor_sim_ros.paths import resolve_model

MU = 0.02        # Pa·s
R = 0.025        # m
C = 5.0e-5       # m
OMEGA = 300.0    # rad/s
RHO = 860.0      # kg/m³ (laminar: only the Reynolds check uses it)


def plain(length: float, n_elements: int = 120, axial_exponent: float = 2.0,
          cavitation: str = "reynolds", **kw) -> JournalBearing:
    return JournalBearing(0, "plain", 2 * R, length, C, MU, RHO, n_elements=n_elements,
                          axial_exponent=axial_exponent, cavitation=cavitation, **kw)


def short_bearing_force(length: float, journal: np.ndarray, omega: float,
                        n: int = 20000) -> np.ndarray:
    """Force on the journal of the short-bearing π film (Ocvirk), by quadrature on ``n`` points.

    ``h = C − X cos θ − Y sin θ``, ``∂h/∂t = −Ẋ cos θ − Ẏ sin θ``; the axial integral of
    ``L²/4 − z²`` is ``L³/6``, so ``F = −R L³/6 ∫ max(p̂, 0) (cos θ, sin θ) dθ`` with
    ``p̂ = 3μ/h³ (−ω ∂h/∂θ − 2 ∂h/∂t)``.
    """
    x, y, xd, yd = journal
    th = np.arange(n) * (2 * math.pi / n)
    c, s = np.cos(th), np.sin(th)
    h = C - x * c - y * s
    dh = x * s - y * c
    ht = -xd * c - yd * s
    p = np.maximum(3.0 * MU / h**3 * (-omega * dh - 2.0 * ht), 0.0)
    w = R * length**3 / 6.0 * (2 * math.pi / n)
    return -w * np.array([np.sum(p * c), np.sum(p * s)])


def ocvirk_sommerfeld(eps: float, l_over_d: float) -> float:
    return (1 - eps**2) ** 2 / (math.pi * eps * math.sqrt(math.pi**2 * (1 - eps**2)
                                                          + 16 * eps**2)) / l_over_d**2


@pytest.mark.parametrize("eps", [0.2, 0.4, 0.6, 0.8])
def test_short_bearing_sommerfeld_number_and_attitude(eps):
    brg = plain(length=0.05 * 2 * R)
    # journal down by ε C: the load on the journal is −f, the line of centres −y
    f = brg.forces([0.0, -eps * C, 0.0, 0.0], OMEGA).total
    load = float(np.hypot(*f))
    s = sommerfeld_number(brg, OMEGA, load)
    assert s == pytest.approx(ocvirk_sommerfeld(eps, 0.05), rel=0.02)
    # attitude: the angle from the load line −f to the line of centres (the journal, turning
    # from +x towards +y, sits ahead of the load in the direction of rotation)
    attitude = math.atan2(f[0], f[1])
    assert attitude == pytest.approx(math.atan(math.pi * math.sqrt(1 - eps**2) / (4 * eps)),
                                     abs=0.02)


def sommerfeld_long(eps: float, n: int = 20000) -> tuple[np.ndarray, np.ndarray]:
    """Full- and half-film forces of the long bearing (Sommerfeld), thickest film at ψ = 0.

    The journal is displaced by ``ε C`` towards ``ψ = π``, i.e. ``(X, Y) = (−ε C, 0)``
    with ``ψ = θ``.  Per unit length ``R`` times the integral: ``F = −R L ∫ p (cos θ, sin θ) dθ``.
    """
    th = np.arange(n) * (2 * math.pi / n)
    p = 6 * MU * OMEGA * R**2 / C**2 * eps * np.sin(th) * (2 + eps * np.cos(th)) / (
        (2 + eps**2) * (1 + eps * np.cos(th)) ** 2)
    w = R * 2 * math.pi / n

    def force(q):
        return -w * np.array([np.sum(q * np.cos(th)), np.sum(q * np.sin(th))])

    return force(p), force(np.maximum(p, 0.0))


@pytest.mark.parametrize("eps", [0.3, 0.6])
def test_long_bearing_limit_full_and_half_film(eps):
    length = 20 * 2 * R
    full, half = sommerfeld_long(eps)
    for cav, ref in (("none", full), ("gumbel", half)):
        brg = plain(length=length, axial_exponent=200.0, cavitation=cav)
        f = brg.forces([-eps * C, 0.0, 0.0, 0.0], OMEGA).total
        ref = ref * length
        assert np.abs(f - ref).max() <= 0.02 * np.abs(ref).max(), (cav, f, ref)
    # the full film's force is normal to the line of centres
    assert abs(full[0]) < 1e-9 * abs(full[1])


def test_short_bearing_load_converges_at_second_order():
    loads = [np.hypot(*plain(0.1 * 2 * R, n_elements=n).forces([0.0, -0.5 * C, 0, 0],
                                                                 OMEGA).total)
             for n in (30, 60, 120, 240)]
    changes = np.abs(np.diff(loads))
    assert np.all(changes[:-1] / changes[1:] >= 3.0), loads
    assert changes[-1] <= 2e-3 * loads[-1]


def short_bearing_rotor(length: float):
    """The shipped ``jeffcott_plain`` rotor on grooveless short plain bearings of ``length``."""
    m = load_model(resolve_model("jeffcott_plain"))
    sup = tuple(replace(s, journal=replace(s.journal, length=length, diameter=2 * R,
                                           clearance=C, viscosity=MU, grooves=(),
                                           groove_width=0.0, n_elements=240))
                for s in m.supports)
    return replace(m, supports=sup)


def test_short_bearing_stiffness_and_damping_coefficients():
    length = 0.1 * 2 * R
    model = short_bearing_rotor(length)
    speed = 3000.0
    system = RotorSystem(model)
    eq = static_equilibrium(system, speed=speed)
    bc = bearing_coefficients(system, speed)[0]
    j = eq.shaft[4 * model.supports[0].node:4 * model.supports[0].node + 2]
    eps = float(np.hypot(*j)) / C
    assert 0.2 < eps < 0.9          # a loaded film, not the centred journal
    f0 = short_bearing_force(length, np.array([j[0], j[1], 0.0, 0.0]), speed)
    assert np.linalg.norm(bc.load - f0) <= 0.03 * np.linalg.norm(f0)
    K = np.zeros((2, 2))
    Cm = np.zeros((2, 2))
    for col in range(4):
        h = 1e-4 * C * (speed if col >= 2 else 1.0)
        d = np.zeros(4)
        d[col] = h
        base = np.array([j[0], j[1], 0.0, 0.0])
        df = (short_bearing_force(length, base + d, speed)
              - short_bearing_force(length, base - d, speed)) / (2 * h)
        if col < 2:
            K[:, col] = -df
        else:
            Cm[:, col - 2] = -df
    assert np.abs(bc.K - K).max() <= 0.04 * np.abs(K).max(), (bc.K, K)
    assert np.abs(bc.C - Cm).max() <= 0.04 * np.abs(Cm).max(), (bc.C, Cm)


def test_grooves_make_lobes_between_them():
    brg = plain(0.02, grooves=(math.radians(90.0), math.radians(270.0)),
                groove_width=math.radians(20.0))
    lobes = brg.lobes()
    assert [round(math.degrees(p.arc), 9) for p in lobes] == [160.0, 160.0]
    assert [round(math.degrees(p.leading_edge), 9) for p in lobes] == [100.0, 280.0]
    # the groove is at ambient pressure: the film's edge nodes carry none
    res = brg.forces([0.0, -0.5 * C, 0.0, 0.0], OMEGA)
    assert all(p[0] == 0.0 and p[-1] == 0.0 for p in res.pressure)
    # without grooves the film is one periodic ring, whose nodes all may carry pressure
    ring = plain(0.02)
    assert len(ring.lobes()) == 1
    assert len(ring.forces([0.0, -0.5 * C, 0.0, 0.0], OMEGA).theta[0]) == ring.n_elements


def test_two_lobe_geometry_and_symmetry():
    m = 0.4
    brg = JournalBearing(0, "two_lobe", 2 * R, 0.02, C, MU, RHO, n_elements=120,
                         grooves=(0.0, math.pi), groove_width=math.radians(20.0), preload=m)
    assert brg.bearing_clearance == pytest.approx(C * (1 - m))
    lobes = brg.lobes()
    assert [round(math.degrees(p.pivot_angle), 9) for p in lobes] == [90.0, 270.0]
    # centred journal: the lobes' pressures balance, a lifted journal is pushed back down
    # by the top lobe's film (the preload's stiffness at the centre)
    f0 = brg.forces([0.0, 0.0, 0.0, 0.0], OMEGA).total
    up = brg.forces([0.0, 0.05 * C, 0.0, 0.0], OMEGA).total
    ring = plain(0.02, grooves=(0.0, math.pi), groove_width=math.radians(20.0))
    up_plain = ring.forces([0.0, 0.05 * C, 0.0, 0.0], OMEGA).total
    assert abs(f0[1]) < 1e-9 * abs(up[1])
    assert up[1] < 0.0 and -up[1] > 5.0 * abs(up_plain[1])
    # at zero preload a two-lobe bearing is the plain bearing with the same grooves
    flat = replace(brg, preload=0.0)
    assert np.allclose(flat.forces([1e-5, -2e-5, 0, 0], OMEGA).total,
                       ring.forces([1e-5, -2e-5, 0, 0], OMEGA).total, rtol=1e-12)


def two_lobe(d):
    b = d["supports"][0]["bearing"]
    d["supports"][0]["type"] = "two_lobe"
    b["preload"] = 0.3
    b["grooves_deg"] = [0.0, 180.0]


JOURNAL_CASES = [
    ("negative_clearance", setv("supports[0].bearing.clearance", -5e-5),
     ["supports[0].bearing.clearance = -5e-05: must be > 0 (radial clearance"]),
    ("preload_on_plain", setv("supports[0].bearing.preload", 0.2),
     ["supports[0].bearing.preload: only allowed on a two_lobe bearing"]),
    ("two_lobe_without_preload", both(two_lobe, delete("supports[0].bearing.preload")),
     ["supports[0].bearing.preload: missing required field", "[0, 1)"]),
    ("two_lobe_preload_range", both(two_lobe, setv("supports[0].bearing.preload", 1.0)),
     ["supports[0].bearing.preload = 1.0: must be in [0, 1)"]),
    ("two_lobe_three_grooves",
     both(two_lobe, setv("supports[0].bearing.grooves_deg", [0.0, 120.0, 240.0])),
     ["supports[0].bearing.grooves_deg = [0.0, 120.0, 240.0]: a two-lobe bearing has exactly "
      "two grooves"]),
    ("grooves_not_increasing", setv("supports[0].bearing.grooves_deg", [90.0, 30.0]),
     ["supports[0].bearing.grooves_deg[1] = 30.0: must be > grooves_deg[0] = 90"]),
    ("groove_angle_range", setv("supports[0].bearing.grooves_deg", [360.0]),
     ["supports[0].bearing.grooves_deg[0] = 360.0: must be in [0, 360) (deg)"]),
    ("groove_too_wide",
     both(setv("supports[0].bearing.grooves_deg", [0.0, 30.0]),
          setv("supports[0].bearing.groove_width_deg", 40.0)),
     ["supports[0].bearing.groove_width_deg = 40.0: must be in (0, 30)"]),
    ("groove_width_without_grooves", setv("supports[0].bearing.grooves_deg", []),
     ["supports[0].bearing.groove_width_deg: only allowed with grooves_deg"]),
    ("too_few_elements", setv("supports[0].bearing.n_elements", 4),
     ["supports[0].bearing.n_elements = 4: must be >= 8 (finite elements per lobe"]),
    ("bad_cavitation", setv("supports[0].bearing.cavitation", "elrod"),
     ["supports[0].bearing.cavitation = 'elrod': must be one of reynolds, gumbel"]),
    ("damper_on_plain", add_damper,
     ["supports[0].damper: a squeeze-film damper is only allowed on a support of type "
      "tilting_pad (this support is plain)"]),
    ("pad_field_on_plain", setv("supports[0].bearing.pad_clearance", 5e-5),
     ["supports[0].bearing: unknown key 'pad_clearance'"]),
]


@pytest.mark.parametrize("case", JOURNAL_CASES, ids=[c[0] for c in JOURNAL_CASES])
def test_bad_journal_bearing_field_is_refused_by_name(tmp_path, case):
    _, mutate, expected = case
    d = raw(model_path("jeffcott_plain"))
    d["supports"][0]["bearing"] = dict(d["supports"][0]["bearing"])  # not the anchor's
    mutate(d)
    _, message = refusal(tmp_path, d)
    for part in expected:
        assert part in message, message


def test_shipped_plain_bearings_read_as_lobes():
    m = load_model(resolve_model("jeffcott_plain"))
    assert [s.journal.kind for s in m.supports] == ["plain", "plain"]
    brg = m.supports[0].journal
    assert brg.grooves == (pytest.approx(math.pi / 2),)
    (lobe,) = brg.lobes()
    assert math.degrees(lobe.arc) == pytest.approx(340.0)


@pytest.mark.parametrize("grooves", [(), (math.pi / 2,)], ids=["ring", "one_groove"])
def test_lobe_film_derivatives_equal_central_differences(grooves):
    """The fast method's exact film derivatives on a periodic ring and on a grooved lobe.

    As ``test_film_derivatives`` (its step and tolerance) for the journal inputs: a lobe has
    no ``δ, γ`` of its own.
    """
    brg = plain(0.02, grooves=grooves, groove_width=math.radians(20.0) if grooves else 0.0)
    kern = PadFilmKernel((brg.film_bearing(),))
    journal = np.array([[0.2 * C, -0.5 * C, 0.01 * OMEGA * C, -0.02 * OMEGA * C]])
    lobes = np.zeros((kern.n_pads, 4))
    kern.evaluate(journal, lobes, OMEGA)
    fixed = kern.fixed.copy()
    assert fixed.any() and not fixed.all()          # a partly cavitated film
    exact = np.zeros((kern.n_pads, N_PAD_OUTPUTS, N_PAD_INPUTS))
    pad_film_derivatives(journal, lobes, OMEGA, *kern.args(), kern.fixed, exact,
                         np.zeros(kern.node_off[-1]), kern.work)
    same_set = []

    def outputs(dx):
        f = kern.evaluate(journal + dx, lobes, OMEGA)
        same_set.append(np.array_equal(kern.fixed, fixed))
        return np.stack([f.fx, f.fy], axis=1)

    scales = np.array([C, C, OMEGA * C, OMEGA * C])
    reference = central_differences(outputs, scales)
    assert all(same_set)
    cols = [PAD_X, PAD_Y, PAD_RATE + PAD_X, PAD_RATE + PAD_Y]
    assert_derivatives_match(exact[:, :2][:, :, cols], reference, scales)


def test_system_jacobian_of_a_rotor_on_plain_bearings_equals_central_differences():
    """The assembled Jacobian (lobe films through the journal map only) against ``rhs``."""
    system = RotorSystem(load_model(resolve_model("jeffcott_plain")))
    speed = 600.0
    y = static_equilibrium(system, speed=speed).state.copy()
    y[system.n_u:system.n_u + system.n_q] += 1e-3      # the journals moving: squeeze terms
    A = system_jacobian(system, y, speed)
    ctrl = SpeedSegment(0.0, 0.0, speed, 0.0, 0.0, speed).array()
    unb = np.zeros((len(system.unbalance_nodes), 2))
    W = system.workspace()
    system.evaluate(0.0, y, ctrl, unb, W)
    fixed = W.pad_fixed.copy()
    scale = np.abs(y).max()
    ref = np.zeros_like(A)
    for c in range(system.n_y):
        h = 1e-7 * max(abs(y[c]), 1e-3 * scale)
        dy = np.zeros(system.n_y)
        dy[c] = h
        fp = system.evaluate(0.0, y + dy, ctrl, unb, W)[0]
        assert np.array_equal(W.pad_fixed, fixed)
        fm = system.evaluate(0.0, y - dy, ctrl, unb, W)[0]
        assert np.array_equal(W.pad_fixed, fixed)
        ref[:, c] = (fp - fm) / (2 * h)
    rows = slice(system.n_u, None)
    assert np.abs(A[rows] - ref[rows]).max() <= 1e-5 * np.abs(ref[rows]).max()


def test_turbulence_on_a_lobe_as_on_a_pad():
    """The Ng–Pan–Elrod factors: laminar below ``Re_h = 100``, a stiffer film above."""
    journal = [0.0, -0.5 * C, 0.0, 0.0]
    slow = OMEGA                 # Re_h = ρ R Ω h/μ ≤ 22 at h = 2 C: laminar
    fast = 100.0 * OMEGA         # Re_h up to 2200
    for speed, same in ((slow, True), (fast, False)):
        lam = plain(0.02, turbulence=False).forces(journal, speed).total
        turb = plain(0.02, turbulence=True).forces(journal, speed).total
        if same:
            assert np.array_equal(lam, turb)
        else:
            assert np.hypot(*turb) > 1.2 * np.hypot(*lam)
