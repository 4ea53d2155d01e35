"""Squeeze-film damper faults: a locked damper and a starved film.

The locked damper is checked against the rotor without dampers (``compressor8_tpb``), the
starved film against a damper of the bubbly mixture's viscosity, each from the raw probe data.
"""

import math
from dataclasses import replace

import numpy as np
import pytest
from test_damper import TABLE2
from test_film_derivatives import assert_derivatives_match, central_differences
from test_pad_damage import simulated_1x

from rotor_sim_ros import paths
from rotor_sim_ros.core.damper_faults import DF_FILM, DamperLock, OilStarvation
from rotor_sim_ros.core.equilibrium import static_equilibrium
from rotor_sim_ros.core.fault_schedule import Fault, step
from rotor_sim_ros.core.ground_truth import chunk_truth
from rotor_sim_ros.core.linearize import system_jacobian
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.scenariofile import load_scenario, scenario_from_dict
from rotor_sim_ros.core.schema import ModelFileError
from rotor_sim_ros.core.simulation import Simulation
from rotor_sim_ros.core.speed import SpeedSegment
from rotor_sim_ros.core.squeeze_film import (
    N_DAMPER_INPUTS,
    N_DAMPER_OUTPUTS,
    DamperFilmKernel,
    SqueezeFilmDamper,
    damper_film_derivatives,
)
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.core.tilting_pad import SolidContact

SCENARIO = {"format": "rotor_sim_ros/scenario/1", "name": "f", "duration": 1.0,
            "model": "compressor8_tpb_sfd"}
MATCH = 0.03
"""The locked damper's 1X vectors agree with the rotor without dampers within 3 % (the lock's
compliance in series with the bearing, a hundredth of it, and the housing's mass on it)."""


def test_damper_fault_fields_are_read():
    d = dict(SCENARIO, faults=[
        {"name": "l", "kind": "damper_lock", "support": "left"},
        {"name": "s", "kind": "oil_starvation", "support": "right", "gas_fraction": 0.5,
         "growth": "ramp", "onset": 0.1, "duration": 1.0},
        {"name": "k", "kind": "damper_lock", "support": "right", "stiffness": 1e9,
         "damping": 0.0, "position": [0.0, -4e-4]}])
    sc = scenario_from_dict(d, resolve_model=paths.resolve_model)
    assert [f.model for f in sc.faults] == [DamperLock("left"), OilStarvation("right", 0.5),
                                            DamperLock("right", (0.0, -4e-4), 1e9, 0.0)]
    assert sc.faults[1].describe()["parameters"] == {"gas_fraction": 0.5}


@pytest.mark.parametrize(("model", "fault", "message"), [
    ("compressor8_tpb", {"kind": "damper_lock", "support": "left"},
     r"faults\[0\]\.support = 'left': must be a support with a squeeze-film damper of model "
     r"'compressor8_tpb': \(none\)"),
    ("compressor8_tpb_sfd", {"kind": "damper_lock", "support": "middle"},
     r"faults\[0\]\.support = 'middle': must be a support with a squeeze-film damper of model "
     r"'compressor8_tpb_sfd': left, right"),
    ("compressor8_tpb_sfd", {"kind": "damper_lock", "support": "left", "stiffness": 0},
     r"faults\[0\]\.stiffness = 0: must be > 0"),
    ("compressor8_tpb_sfd", {"kind": "damper_lock", "support": "left", "damping": -1},
     r"faults\[0\]\.damping = -1: must be >= 0"),
    ("compressor8_tpb_sfd", {"kind": "oil_starvation", "support": "left", "gas_fraction": 1},
     r"faults\[0\]\.gas_fraction = 1: must be in \(0, 1\)"),
    ("compressor8_tpb_sfd", {"kind": "damper_lock", "support": "left", "position": [0, 6e-4]},
     r"faults\[0\]\.position = \[0(\.0)?, 0\.0006\]: must lie inside the damper clearance "
     r"0\.000508 m"),
    ("compressor8_tpb_sfd", {"kind": "oil_starvation", "support": "left"},
     r"faults\[0\]\.gas_fraction: missing required field"),
])
def test_bad_damper_fault_fields_are_refused_by_name(model, fault, message):
    d = dict(SCENARIO, model=model, faults=[dict(fault, name="f")])
    with pytest.raises(ModelFileError, match=message):
        scenario_from_dict(d, resolve_model=paths.resolve_model)


def test_a_starved_film_scales_the_fluid_force_not_the_linings():
    damper = SqueezeFilmDamper(**TABLE2, contact=SolidContact())
    cd = damper.clearance
    kern = DamperFilmKernel((damper,))
    for housing, in_contact in (([0.3 * cd, -0.4 * cd, 0.02, -0.05], False),
                                ([0.0, -0.99 * cd, 0.0, -0.01], True)):
        kern.damage[0, DF_FILM] = 1.0
        full = kern.evaluate(np.array([housing]))
        fx, fy = full.fx[0], full.fy[0]
        if in_contact:
            # the lining alone: the film held at the touching thickness carries its own part
            lining = replace(damper, viscosity=1e-12 * damper.viscosity)
            ref = DamperFilmKernel((lining,)).evaluate(np.array([housing]))
            fluid = np.array([fx - ref.fx[0], fy - ref.fy[0]])
        else:
            fluid = np.array([fx, fy])
        kern.damage[0, DF_FILM] = 0.3
        starved = kern.evaluate(np.array([housing]))
        expected = np.array([fx, fy]) - 0.7 * fluid
        assert np.allclose([starved.fx[0], starved.fy[0]], expected, rtol=1e-6), in_contact
        assert abs(fluid[1]) > 100.0


def test_starved_film_derivatives_equal_central_differences():
    damper = SqueezeFilmDamper(**TABLE2)
    kern = DamperFilmKernel((damper,))
    kern.damage[0, DF_FILM] = 0.4
    cd = damper.clearance
    housing = np.array([[0.3 * cd, -0.4 * cd, 0.02, -0.05]])
    kern.evaluate(housing)
    exact = np.zeros((1, N_DAMPER_OUTPUTS, N_DAMPER_INPUTS))
    damper_film_derivatives(housing, *kern.args(), kern.fixed, exact,
                            np.zeros(kern.node_off[-1]), kern.work)

    def outputs(dx):
        f = kern.evaluate(housing + dx)
        return np.stack([f.fx, f.fy], axis=1)

    scales = np.array([cd, cd, 837.76 * cd, 837.76 * cd])
    assert_derivatives_match(exact, central_differences(outputs, scales), scales)


def test_the_lock_in_the_jacobian_equals_central_differences():
    # the lock's part of the Jacobian (locked minus unlocked, at one state) against central
    # differences of the same difference of right-hand sides: the film's own, non-smooth where
    # the housing's velocity changes sign, cancels
    model = load_model(paths.resolve_model("compressor8_tpb_sfd"))

    def system(faults):
        return RotorSystem(model, basis="craig_bampton", max_frequency=2 * np.pi * 2000,
                           faults=faults)

    locked = system((Fault("l", DamperLock("left", (0.0, -1e-4), 1e9, 2e4), step(0.0)),))
    free = system(())
    eq = static_equilibrium(locked)
    om = model.speed
    ctrl = SpeedSegment(0.0, 0.0, om, 0.0, 0.0, om).array()
    unb = np.zeros((len(locked.unbalance_nodes), 2))
    nu = locked.n_u
    ih = locked.housing_index(0)
    y = eq.state.copy()
    y[ih], y[nu + ih] = 2e-5, 1e-3

    def lock_rhs(z):
        return locked.evaluate(0.0, z, ctrl, unb)[0] - free.evaluate(0.0, z, ctrl, unb)[0]

    A = system_jacobian(locked, y, om) - system_jacobian(free, y, om)
    for c, h in ((ih, 1e-9), (ih + 1, 1e-9), (nu + ih, 1e-6)):
        e = np.zeros(locked.n_y)
        e[c] = h
        fd = (lock_rhs(y + e) - lock_rhs(y - e)) / (2 * h)
        assert A[nu + ih:nu + ih + 2, c] == pytest.approx(fd[nu + ih:nu + ih + 2], rel=1e-6,
                                                          abs=1e-9 * abs(fd).max())
    # the lock holds the housing at its position in the static equilibrium
    assert eq.housings[0] == pytest.approx([0.0, -1e-4], abs=1e-5)


@pytest.mark.slow
def test_a_locked_damper_runs_as_the_rotor_without_dampers():
    sc = load_scenario(paths.resolve_scenario("fault_sfd_lockup"), paths.resolve_model)
    sim = Simulation(load_model(sc.model), sc, method="rosw")
    chunk = sim.advance(int(round(sc.duration / sim.dt)))
    before, _ = simulated_1x(chunk, 0.2, 0.4)
    after, dc_after = simulated_1x(chunk, 1.0, sc.duration)
    # the rotor without dampers: both housings held at the same position move the rotor
    # with them, so its probes read the same orbit about a centreline shifted by the position
    rigid = load_model(paths.resolve_model("compressor8_tpb"))
    ref_sim = Simulation(rigid, replace(sc, model="compressor8_tpb", faults=()), method="rosw")
    ref, dc_ref = simulated_1x(ref_sim.advance(int(round(0.6 / ref_sim.dt))), 0.4, 0.6)
    x_l, y_l = sc.faults[0].model.position
    dc_ref = dc_ref + np.array([x_l * math.cos(p.angle) + y_l * math.sin(p.angle)
                                for p in rigid.probes])
    assert np.abs(after - ref).max() < MATCH * np.abs(ref).max()
    # the centreline within 1 µm: the lock's compliance under the bearing's load (6.3 kN on
    # 1e10 N/m, 0.6 µm)
    assert np.abs(dc_after - dc_ref).max() < 1e-6
    # with the dampers working the 1X differed from the rigid rotor's by over 10 %
    assert np.abs(before - ref).max() > 0.1 * np.abs(ref).max()
    # the housing's horizontal motion stops (it sat near the damper's bottom, where the film
    # is stiff: it moved a few µm)
    hx = chunk.data["dampers"][0]
    assert np.ptp(hx[chunk.times > 1.0]) < 0.5 * np.ptp(hx[(chunk.times > 0.3)
                                                           & (chunk.times < 0.4)])
    truth = chunk_truth(chunk, sim, 0, chunk.n)
    assert [f["severity"] for f in truth["faults"]] == [1.0, 1.0]
    assert truth["faults"][0]["housing_pk_pk"] == max(np.ptp(hx),
                                                      np.ptp(chunk.data["dampers"][1]))


@pytest.mark.slow
def test_a_starved_damper_runs_as_a_damper_of_the_bubbly_viscosity():
    sc = load_scenario(paths.resolve_scenario("fault_sfd_starvation"), paths.resolve_model)
    model = load_model(sc.model)
    sim = Simulation(model, sc, method="rosw")
    chunk = sim.advance(int(round(sc.duration / sim.dt)))
    before, _ = simulated_1x(chunk, 0.2, 0.4)
    after, _ = simulated_1x(chunk, 1.45, sc.duration)
    beta = sc.faults[0].model.gas_fraction
    thin = replace(model, supports=tuple(
        replace(s, damper=replace(s.damper, viscosity=(1 - beta) * s.damper.viscosity))
        for s in model.supports))
    ref_sim = Simulation(thin, replace(sc, faults=()), method="rosw")
    ref, _ = simulated_1x(ref_sim.advance(int(round(0.6 / ref_sim.dt))), 0.4, 0.6)
    assert np.abs(after - ref).max() < 0.01 * np.abs(ref).max()
    # the probes' 1X grows by over a third as the films starve
    assert np.abs(after[:2]).max() > 1.33 * np.abs(before[:2]).max()
    # at a constant severity the starved run is the thin film's run, sample for sample
    held = replace(sc, duration=0.3, faults=tuple(replace(f, growth=step(0.0))
                                                  for f in sc.faults))
    a = Simulation(model, held, method="rosw").advance(int(round(0.3 / sim.dt)))
    b = Simulation(thin, replace(held, faults=()), method="rosw").advance(
        int(round(0.3 / sim.dt)))
    assert np.allclose(a.data["probes"], b.data["probes"], rtol=0,
                       atol=1e-9 * np.abs(b.data["probes"]).max())
