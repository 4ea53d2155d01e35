"""Tilting-pad damage: a worn pad, a damaged pivot, a missing pad, and the pads' tilt truth.

Each damage is checked against a bearing built without the fault machinery (a pad with larger
clearances, a softer pivot, a bearing without the pad), and the shipped scenarios' orbit
change against the linear forced response of the rotor on the damaged bearing's
``bearing_coefficients``.
"""

import math
from dataclasses import replace

import numpy as np
import pytest
from test_film_derivatives import assert_derivatives_match, central_differences
from test_tilting_pad import CP, OMEGA, R, table1_bearing

from rotor_sim_ros import paths
from rotor_sim_ros.core.equilibrium import static_equilibrium
from rotor_sim_ros.core.fault_schedule import Fault, step
from rotor_sim_ros.core.ground_truth import chunk_truth
from rotor_sim_ros.core.linearize import bearing_coefficients, system_jacobian
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.pad_damage import (
    DMG_TAPER,
    DMG_WEAR,
    MissingPad,
    PadWear,
    PivotDamage,
)
from rotor_sim_ros.core.scenariofile import load_scenario, scenario_from_dict
from rotor_sim_ros.core.schema import ModelFileError
from rotor_sim_ros.core.simulation import Simulation
from rotor_sim_ros.core.speed import SpeedSegment
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.core.tilting_pad import (
    N_PAD_INPUTS,
    N_PAD_OUTPUTS,
    PadFilmKernel,
    TiltingPadBearing,
    pad_film_derivatives,
)

SCENARIO = {"format": "rotor_sim_ros/scenario/1", "name": "f", "duration": 1.0,
            "model": "compressor8_tpb"}
MATCH = 0.03
"""The simulated 1X vectors and static shifts agree with the linear predictions within 3 % of
their size (measured: within 0.8 %; the API unbalance's orbit is a few % of the clearance, so
the films are linear to that order)."""


@pytest.fixture(scope="module")
def compressor():
    return load_model(paths.resolve_model("compressor8_tpb"))


def test_pad_fault_fields_are_read():
    d = dict(SCENARIO, faults=[
        {"name": "w", "kind": "pad_wear", "support": "left", "pad": 3, "depth": 5e-5},
        {"name": "e", "kind": "pad_wear", "support": "right", "pad": 3, "depth": 5e-5,
         "profile": "leading_edge", "extent": 0.25, "growth": "ramp", "onset": 1,
         "duration": 2},
        {"name": "p", "kind": "pivot_damage", "support": "left", "pad": 4,
         "stiffness_loss": 0.5},
        {"name": "m", "kind": "missing_pad", "support": "right", "pad": 1}])
    sc = scenario_from_dict(d, resolve_model=paths.resolve_model)
    assert [f.model for f in sc.faults] == [
        PadWear("left", 3, 5e-5), PadWear("right", 3, 5e-5, "leading_edge", 0.25),
        PivotDamage("left", 4, 0.5), MissingPad("right", 1)]
    assert sc.faults[1].describe()["location"] == {"support": "right", "pad": 3}


@pytest.mark.parametrize(("fault", "message"), [
    ({"kind": "pad_wear", "support": "middle", "pad": 1, "depth": 1e-5},
     r"faults\[0\]\.support = 'middle': must be a tilting-pad support of model "
     r"'compressor8_tpb': left, right"),
    ({"kind": "pad_wear", "support": "left", "pad": 5, "depth": 1e-5},
     r"faults\[0\]\.pad = 5: must be a pad number in 1\.\.4 of support 'left'"),
    ({"kind": "pad_wear", "support": "left", "pad": 0, "depth": 1e-5},
     r"faults\[0\]\.pad = 0: must be >= 1"),
    ({"kind": "pad_wear", "support": "left", "pad": 1, "depth": 2e-4},
     r"faults\[0\]\.depth = 0\.0002: must be <= the pad clearance 0\.0001524 m"),
    ({"kind": "pad_wear", "support": "left", "pad": 1, "depth": -1e-5},
     r"faults\[0\]\.depth = -1e-05: must be > 0"),
    ({"kind": "pad_wear", "support": "left", "pad": 1, "depth": 1e-5, "extent": 0.2},
     r"faults\[0\]\.extent: only used with profile: leading_edge"),
    ({"kind": "pad_wear", "support": "left", "pad": 1, "depth": 1e-5,
      "profile": "leading_edge", "extent": 1.5},
     r"faults\[0\]\.extent = 1\.5: must be in \(0, 1\]"),
    ({"kind": "pad_wear", "support": "left", "pad": 1, "depth": 1e-5, "profile": "flat"},
     r"faults\[0\]\.profile = 'flat': must be one of"),
    ({"kind": "pivot_damage", "support": "left", "pad": 1, "stiffness_loss": 0.0},
     r"faults\[0\]\.stiffness_loss = 0\.0: must be in \(0, 1\]"),
    ({"kind": "pivot_damage", "support": "left", "pad": 1},
     r"faults\[0\]\.stiffness_loss: missing required field"),
    ({"kind": "missing_pad", "support": "left", "pad": 1, "depth": 1e-5},
     r"faults\[0\]: unknown key 'depth' \(allowed: .*support, pad\)"),
])
def test_bad_pad_fault_fields_are_refused_by_name(fault, message):
    d = dict(SCENARIO, faults=[dict(fault, name="f")])
    with pytest.raises(ModelFileError, match=message):
        scenario_from_dict(d, resolve_model=paths.resolve_model)


def test_a_second_wear_fault_on_one_pad_is_refused():
    wear = {"kind": "pad_wear", "support": "left", "pad": 2, "depth": 1e-5}
    d = dict(SCENARIO, faults=[dict(wear, name="a"), dict(wear, name="b")])
    with pytest.raises(ModelFileError, match=r"faults\[1\]: pad 2 of support 'left' already "
                                             r"has a wear fault \(faults\[0\]\)"):
        scenario_from_dict(d, resolve_model=paths.resolve_model)


def one_pad(brg: TiltingPadBearing, cp: float, cb: float) -> TiltingPadBearing:
    """Pad 3 of ``brg`` alone, with clearances ``cp`` and ``cb``."""
    return replace(brg, pad_clearance=cp, pads=(replace(brg.pads[2], preload=1 - cb / cp),))


def test_uniform_wear_is_a_pad_with_both_clearances_larger():
    # eq (7) of a pad worn by w is that of the pad with Cp + w and Cb + w: the same film
    brg = table1_bearing(preload=0.3)
    cb = CP * 0.7
    wear = 0.4 * CP
    worn = PadFilmKernel((one_pad(brg, CP, cb),))
    worn.damage[0, DMG_WEAR] = wear / CP
    larger = PadFilmKernel((one_pad(brg, CP + wear, cb + wear),))
    journal = np.array([[0.2 * CP, -0.5 * CP, 0.01, -0.02]])
    pads = np.array([[3e-5, 2e-6, 0.01, 1e-3]])
    a, b = worn.evaluate(journal, pads, OMEGA), larger.evaluate(journal, pads, OMEGA)
    for name in ("fx", "fy", "fp", "mp", "ft", "h_min"):
        assert getattr(a, name) == pytest.approx(getattr(b, name), rel=1e-9), name
    assert abs(a.fy[0]) > 100.0


def test_a_wiped_leading_edge_thickens_the_film_by_its_taper():
    brg = table1_bearing()
    kern = PadFilmKernel((brg,))
    journal = np.array([[0.1 * CP, -0.3 * CP, 0.0, 0.0]])
    pads = np.zeros((4, 4))
    healthy = kern.geometry(journal, pads)[2]
    kern.damage[2, DMG_WEAR] = 0.5
    kern.damage[2, DMG_TAPER] = 1.0 / 0.3
    theta, h, dh, _ = kern.geometry(journal, pads)[2]
    xi = np.linspace(0.0, 1.0, theta.size)
    wear = 0.5 * CP * np.maximum(0.0, 1.0 - xi / 0.3)
    assert h == pytest.approx(healthy[1] + wear, rel=1e-12, abs=1e-18)
    # ∂h̄/∂θ of eq (9) gains the taper's slope where the edge is wiped
    slope = -0.5 / (0.3 * (theta[-1] - theta[0]))
    inside = xi < 0.3 - 1e-9
    assert dh[inside] - healthy[2][inside] == pytest.approx(np.full(inside.sum(), slope))
    assert dh[~inside] == pytest.approx(healthy[2][~inside], abs=1e-15)


def test_worn_and_partly_missing_pads_derivatives_equal_central_differences():
    brg = table1_bearing(preload=0.5)
    kern = PadFilmKernel((brg,))
    kern.damage[0, DMG_WEAR] = 0.2                    # uniform wear
    kern.damage[3, DMG_WEAR] = 0.4                    # a wiped leading edge
    kern.damage[3, DMG_TAPER] = 1.0 / 0.4
    kern.damage[2, 2] = 0.5                           # half of pad 3's film share
    journal = np.array([[0.1 * CP, -0.3 * CP, 0.01, -0.02]])
    pads = np.array([[2e-5, 1e-6, 0.02, 1e-3]] * 4)
    kern.evaluate(journal, pads, OMEGA)
    exact = np.zeros((kern.n_pads, N_PAD_OUTPUTS, N_PAD_INPUTS))
    pad_film_derivatives(journal, pads, OMEGA, *kern.args(), kern.fixed, exact,
                         np.zeros(kern.node_off[-1]), kern.work)

    def outputs(dx):
        f = kern.evaluate(journal + dx[[0, 1, 4, 5]], pads + dx[[2, 3, 6, 7]], OMEGA)
        return np.stack([f.fx, f.fy, f.fp, f.mp, f.ft], axis=1)

    scales = np.array([CP, CP, CP / R, CP, OMEGA * CP, OMEGA * CP, OMEGA * CP / R, OMEGA * CP])
    assert_derivatives_match(exact, central_differences(outputs, scales), scales)


def _with_pad(model, support, k, pad):
    """``model`` with pad ``k`` (0-based) of ``support`` replaced (``None``: removed)."""
    sups = []
    for s in model.supports:
        if s.name == support:
            pads = list(s.tilting_pad.pads)
            if pad is None:
                del pads[k]
            else:
                pads[k] = pad
            s = replace(s, tilting_pad=replace(s.tilting_pad, pads=tuple(pads)))
        sups.append(s)
    return replace(model, supports=tuple(sups))


def _coefficients(model, faults=()):
    return bearing_coefficients(RotorSystem(model, faults=faults))[0]


def _assert_same_coefficients(a, b):
    scale_k, scale_c = np.abs(b.K).max(), np.abs(b.C).max()
    assert np.allclose(a.K, b.K, rtol=0, atol=1e-4 * scale_k)
    assert np.allclose(a.C, b.C, rtol=0, atol=1e-4 * scale_c)


def test_pivot_damage_gives_the_coefficients_of_a_softer_pivot(compressor):
    fault = (Fault("p", PivotDamage("left", 3, 0.9), step(0.0)),)
    damaged = _coefficients(compressor, fault)
    pad = compressor.supports[0].tilting_pad.pads[2]
    soft = _with_pad(compressor, "left", 2,
                     replace(pad, pivot_stiffness=0.1 * pad.pivot_stiffness))
    _assert_same_coefficients(damaged, _coefficients(soft))
    healthy = _coefficients(compressor)
    # the damping of the loaded pad's film in series with a soft pivot: down by over 40 %
    assert damaged.C[0, 0] < 0.6 * healthy.C[0, 0]


def test_a_missing_pad_gives_the_coefficients_of_the_bearing_without_it(compressor):
    # an upper pad (pad 2, 135°): the bearing still carries the weight on pads 3 and 4
    fault = (Fault("m", MissingPad("left", 2), step(0.0)),)
    _assert_same_coefficients(_coefficients(compressor, fault),
                              _coefficients(_with_pad(compressor, "left", 1, None)))


def test_the_damaged_pivot_in_the_jacobian_equals_central_differences(compressor):
    def system(faults):
        return RotorSystem(compressor, basis="craig_bampton", max_frequency=2 * np.pi * 2000,
                           faults=faults)

    sys_ = system((Fault("p", PivotDamage("left", 3, 0.9), step(0.0)),))
    eq = static_equilibrium(sys_)
    om = compressor.speed
    ctrl = SpeedSegment(0.0, 0.0, om, 0.0, 0.0, om).array()
    unb = np.zeros((len(sys_.unbalance_nodes), 2))
    A = system_jacobian(sys_, eq.state, om)
    c = sys_.pad_index(2) + 1       # pad 3's pivot displacement γ
    h = 1e-9
    e = np.zeros(sys_.n_y)
    e[c] = h
    fd = (sys_.evaluate(0.0, eq.state + e, ctrl, unb)[0]
          - sys_.evaluate(0.0, eq.state - e, ctrl, unb)[0]) / (2 * h)
    nu = sys_.n_u
    assert A[nu + c, c] == pytest.approx(fd[nu + c], rel=1e-5)
    # at the same state the healthy pivot is stiffer by 0.9 k_piv / m_pad
    pad = compressor.supports[0].tilting_pad.pads[2]
    healthy = system_jacobian(system(()), eq.state, om)
    assert healthy[nu + c, c] - A[nu + c, c] == pytest.approx(
        -0.9 * pad.pivot_stiffness / pad.mass, rel=1e-9)


# -- the orbit: simulation against the linear forced response on bearing_coefficients ------


def linear_1x(model, coefficients):
    """Complex 1X of each probe (``x cos θ + y sin θ``, phase to the keyphasor angle φ).

    The rotor's ``(K − Ω² M + jΩ (C + Ω G)) X = F`` with each bearing's ``K``, ``C`` at its
    node and the unbalance forces ``U Ω² (1, −j) e^{jφ_k}``.
    """
    M, K, C, G = model.rotor.matrices()
    K, C = K.copy(), C.copy()
    for sup, bc in zip(model.tilting_pad_supports, coefficients, strict=True):
        i = [4 * sup.node, 4 * sup.node + 1]
        K[np.ix_(i, i)] += bc.K
        C[np.ix_(i, i)] += bc.C
    om = model.speed
    F = np.zeros(len(M), complex)
    for u in model.unbalance:
        F[4 * u.node] += u.magnitude * om ** 2 * np.exp(1j * u.phase)
        F[4 * u.node + 1] += -1j * u.magnitude * om ** 2 * np.exp(1j * u.phase)
    X = np.linalg.solve(K - om ** 2 * M + 1j * om * (C + om * G), F)
    return np.array([X[4 * p.node] * math.cos(p.angle) + X[4 * p.node + 1] * math.sin(p.angle)
                     for p in model.probes])


def simulated_1x(chunk, t0, t1):
    """Complex 1X and mean of each probe over whole revolutions in ``[t0, t1)``."""
    sel = (chunk.times >= t0) & (chunk.times < t1)
    phi = chunk.data["keyphasor"][0][sel]
    turns = int((phi[-1] - phi[0]) // (2 * np.pi))
    n = int(np.searchsorted(phi, phi[0] + 2 * np.pi * turns))
    x = chunk.data["probes"][:, sel][:, :n]
    return 2 * np.mean(x * np.exp(-1j * phi[:n]), axis=1), x.mean(axis=1)


def static_probes(system, faults_model):
    eq = static_equilibrium(system)
    return np.array([eq.shaft[4 * p.node] * math.cos(p.angle)
                     + eq.shaft[4 * p.node + 1] * math.sin(p.angle) for p in faults_model.probes])


@pytest.mark.slow
@pytest.mark.parametrize("name", ["fault_pad_wear", "fault_pivot_damage"])
def test_the_orbit_changes_as_the_damaged_bearings_coefficients_predict(name):
    sc = load_scenario(paths.resolve_scenario(name), paths.resolve_model)
    model = load_model(sc.model)
    sim = Simulation(model, sc, method="rosw")
    chunk = sim.advance(int(round(sc.duration / sim.dt)))
    onset = sc.faults[0].growth.onset
    end = sc.faults[0].growth.points[-1][0]
    before, dc_before = simulated_1x(chunk, onset - 0.1, onset)
    after, dc_after = simulated_1x(chunk, end + 0.1, sc.duration)
    full = tuple(replace(f, growth=step(0.0)) for f in sc.faults)
    healthy_sys, damaged_sys = RotorSystem(model), RotorSystem(model, faults=full)
    lin_before = linear_1x(model, bearing_coefficients(healthy_sys))
    lin_after = linear_1x(model, bearing_coefficients(damaged_sys))
    size = np.abs(lin_after).max()
    # the left probes' 1X changes by more than half (the damaged bearing), and the vectors
    # of both runs are the linear responses on the coefficients within MATCH
    assert np.abs(lin_after[:2] - lin_before[:2]).max() > 0.5 * np.abs(lin_before[:2]).max()
    assert np.abs(before - lin_before).max() < MATCH * np.abs(lin_before).max()
    assert np.abs(after - lin_after).max() < MATCH * size
    change = after - before
    assert np.abs(change - (lin_after - lin_before)).max() < MATCH * size
    # the journal sinks towards the damaged pad: the probes' DC shift is the static one
    shift = static_probes(damaged_sys, model) - static_probes(healthy_sys, model)
    assert np.abs(shift).max() > 1e-6
    assert np.abs((dc_after - dc_before) - shift).max() < MATCH * np.abs(shift).max()
    truth = chunk_truth(chunk, sim, 0, chunk.n)
    entry = truth["faults"][0]
    assert entry["severity"] == 1.0 and entry["tilt_pk_pk"] > 0.0
    assert entry["min_film"] == pytest.approx(chunk.data["pads"][5 * 2 + 4].min())


@pytest.mark.slow
def test_a_missing_pad_runs_as_the_bearing_without_it(compressor):
    sc = load_scenario(paths.resolve_scenario("fault_pad_wear"), paths.resolve_model)
    missing = replace(sc, duration=0.4, faults=(Fault("m", MissingPad("left", 2), step(0.0)),))
    without = _with_pad(compressor, "left", 1, None)
    a = Simulation(compressor, missing, method="rosw")
    b = Simulation(without, replace(missing, faults=()), method="rosw")
    ca, cb = (s.advance(int(round(0.4 / s.dt))) for s in (a, b))
    xa, _ = simulated_1x(ca, 0.2, 0.4)
    xb, _ = simulated_1x(cb, 0.2, 0.4)
    assert np.abs(xa - xb).max() < 1e-3 * np.abs(xb).max()
    # the pads' tilt truth: the missing pad moves only on its pivot spring; every pad is named
    truth = chunk_truth(ca, a, 0, ca.n)
    tilt = truth["films"]["pad_tilt_pk_pk"]
    assert list(tilt)[:4] == [f"left_pad{k}" for k in range(1, 5)]
    assert truth["films"]["max_pad_tilt_pk_pk"] == max(tilt.values())
    assert tilt["left_pad3"] == pytest.approx(np.ptp(ca.data["pads"][10]))
    # the missing pad has no film: its geometric gap is neither a contact nor the thinnest film
    films = truth["films"]
    assert "left/pad2" not in [c["film"] for c in films["contacts"]]
    assert films["min_pad_film"] == np.delete(ca.data["pads"][4::5], 1, axis=0).min()
