"""The squeeze-film damper's jump on ``jeffcott_sfd`` (docs/faults.md).

The linear side from the project's own static equilibrium and modal analysis, checked against
hand computations; the nonlinear side from the raw probe signals of simulations (the 1X
amplitude of the left ``x`` probe, a least-squares fit of ``a cos φ + b sin φ + c`` over
whole revolutions with the keyphasor's shaft angle ``φ``), never from the ground truth:

* the static eccentricity of the housings is the weight on each centering spring (half the
  rotor, the housing and its pads) over its stiffness, moderate (0.2–0.5 of the clearance);
* the first forward critical speed of the linearisation (the damper films carry no
  stiffness at rest) agrees with the Jeffcott rotor on flexible supports: the shaft's
  ``48 EI/L³`` in series with the supports (each the bearing's ``bearing_coefficients``
  stiffness in series with the centering spring), the disk, the shaft's ``17/35`` and the
  housings' share of the motion as the mass;
* two orbits at one speed: dwells at 266 rad/s reached from above (a small orbit) and from
  below (a large one) settle on two steady orbits whose 1X differ by more than 1.5 times,
  above the critical speed (the response curve bends to the right: the film stiffens);
* ``fault_sfd_jump``: at the same speed the run-up's 1X is more than 1.5 times the
  coast-down's, outside the band (near the critical and well above the band) the two agree
  within 3 %.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from rotor_sim_ros.core.equilibrium import static_equilibrium
from rotor_sim_ros.core.ground_truth import chunk_truth
from rotor_sim_ros.core.linearize import bearing_coefficients, campbell
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.scenariofile import load_scenario
from rotor_sim_ros.core.simulation import Simulation
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.paths import resolve_model, resolve_scenario

MODEL = "jeffcott_sfd"
BAND = 266.0        # rad/s (2540 rpm): inside the bistable band
RATE = 30.0         # rad/s², the approach to a dwell


@pytest.fixture(scope="module")
def model():
    return load_model(resolve_model(MODEL))


def one_x(x: np.ndarray, phi: np.ndarray) -> float:
    """Peak-to-peak 1X amplitude of ``x`` (m) by least squares against the shaft angle."""
    A = np.column_stack([np.cos(phi), np.sin(phi), np.ones_like(phi)])
    a, b, _ = np.linalg.lstsq(A, x, rcond=None)[0]
    return 2.0 * math.hypot(a, b)


def sweep(x: np.ndarray, phi: np.ndarray, speed: np.ndarray, revs: int = 8):
    """(mean speed, 1X pk-pk) over consecutive windows of ``revs`` revolutions."""
    edges = np.searchsorted(phi, np.arange(phi[0], phi[-1], 2 * math.pi * revs))
    return np.array([(speed[a:b].mean(), one_x(x[a:b], phi[a:b]))
                     for a, b in zip(edges[:-1], edges[1:], strict=True)])


def test_static_eccentricity_is_the_weight_on_the_centering_spring(model):
    system = RotorSystem(model)
    eq = static_equilibrium(system)
    g = model.gravity
    for d, s in enumerate(model.damper_supports):
        pads = s.tilting_pad.pads
        carried = 0.5 * model.rotor.mass + s.damper.housing_mass + sum(p.mass for p in pads)
        sag = carried * g / s.damper.centering_stiffness
        assert eq.housings[d, 0] == pytest.approx(0.0, abs=1e-3 * sag)
        assert -eq.housings[d, 1] == pytest.approx(sag, rel=1e-6)
        assert 0.2 < sag / s.damper.clearance < 0.5


def test_linear_critical_against_the_jeffcott_rotor_on_flexible_supports(model):
    system = RotorSystem(model, basis="craig_bampton", max_frequency=2 * math.pi * 2000)
    crit = campbell(system, np.linspace(150.0, 350.0, 21), n_modes=8).critical_speeds(
        1.0, "forward")
    rotor = model.rotor
    L = rotor.nodes_z[-1] - rotor.nodes_z[0]
    e = rotor.elements[0]                    # a uniform solid shaft
    assert all((el.od, el.id_, el.E) == (e.od, 0.0, e.E) for el in rotor.elements)
    k_shaft = 48.0 * e.E * math.pi * e.od ** 4 / 64.0 / L ** 3
    disk = sum(d.m for d in rotor.disks)
    shaft = rotor.mass - disk
    k_sup = 0.0
    m_housing = 0.0
    for s, bc in zip(model.damper_supports, bearing_coefficients(system, speed=crit[0]),
                     strict=True):
        assert bc.support == s.name
        k_brg = 0.5 * (bc.K[0, 0] + bc.K[1, 1])
        k_sup += 1.0 / (1.0 / k_brg + 1.0 / s.damper.centering_stiffness)
        m_housing += s.damper.housing_mass + sum(p.mass for p in s.tilting_pad.pads)
    k_eff = 1.0 / (1.0 / k_shaft + 1.0 / k_sup)
    share = k_eff / k_sup                    # the supports' share of the disk's motion
    m_eff = disk + 17.0 / 35.0 * shaft + m_housing * share ** 2
    assert crit[0] == pytest.approx(math.sqrt(k_eff / m_eff), rel=0.05)
    # the band lies above the critical: the film stiffens as the orbit grows
    assert BAND > 1.1 * crit[0]


def dwell(model, speed: float, start: float, seconds: float = 1.5):
    """Probe 1X in two halves of a dwell at ``speed`` reached from ``start`` at ``RATE``,
    and the ground truth of its last half."""
    sim = Simulation(replace(model, speed=start), method="rosw")
    sim.advance(int(round(0.5 / sim.dt)))
    sim.set_speed(speed, RATE)
    sim.advance(int(round(abs(speed - start) / RATE / sim.dt)))
    halves = []
    for _ in range(2):
        c = sim.advance(int(round(0.5 * seconds / sim.dt)))
        halves.append(one_x(c.data["probes"][0], c.data["keyphasor"][0]))
    return halves, chunk_truth(c, sim, 0, c.n)


@pytest.mark.slow
def test_two_orbits_at_one_speed_from_a_small_and_a_large_start(model):
    small, truth_small = dwell(model, BAND, 300.0)
    large, truth_large = dwell(model, BAND, 230.0)
    for a, b in (small, large):
        assert b == pytest.approx(a, rel=0.02)        # both steady
    assert large[1] > 1.5 * small[1]
    # a healthy machine on either orbit; the truth's damper film tells them apart
    for truth in (truth_small, truth_large):
        assert truth["healthy"] and truth["faults"] == []
    assert truth_large["films"]["min_damper_film"] < 0.8 * truth_small["films"]["min_damper_film"]


@pytest.mark.slow
def test_runup_and_coastdown_differ_inside_the_band_and_agree_outside(model):
    sc = load_scenario(resolve_scenario("fault_sfd_jump"), resolve_model)
    runup, trip = (e.time for e in sc.events)
    sim = Simulation(load_model(sc.model), sc, method="rosw")
    c = sim.advance(int(round(sc.duration / sim.dt)))
    x, t = c.data["probes"][0], c.times
    phi, speed = c.data["keyphasor"]
    up = (t >= runup) & (t < trip) & (np.gradient(speed) > 0.0)
    down = t >= trip
    curves = []
    for part in (up, down):
        rows = sweep(x[part], phi[part], speed[part])
        rows = rows[np.argsort(rows[:, 0])]
        curves.append(lambda w, rows=rows: float(np.interp(w, rows[:, 0], rows[:, 1])))
    rise, fall = curves
    assert rise(BAND) > 1.5 * fall(BAND)
    for w in (215.0, 335.0):
        assert rise(w) == pytest.approx(fall(w), rel=0.03)
