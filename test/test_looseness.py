"""Mechanical looseness of a bearing pedestal (``kind: looseness``).

The mount's law against its definition, the pedestal in the Jacobian against central
differences, its static settling against the rigid-body statics of the two-bearing rotor, a
tight pedestal against the healthy machine, and the shipped scenario's signature (½X, its
harmonics, the flattened orbit) from the raw probe data against the same run before the
pedestal works loose.
"""

from dataclasses import replace

import numpy as np
import pytest

from rotor_sim_ros import paths
from rotor_sim_ros.core.equilibrium import static_equilibrium
from rotor_sim_ros.core.fault_schedule import Fault, step
from rotor_sim_ros.core.ground_truth import chunk_truth
from rotor_sim_ros.core.linearize import modal_analysis, system_jacobian
from rotor_sim_ros.core.looseness import PedestalLooseness, mount_force
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.scenariofile import load_scenario, scenario_from_dict
from rotor_sim_ros.core.schema import ModelFileError
from rotor_sim_ros.core.simulation import Simulation
from rotor_sim_ros.core.speed import SpeedSegment
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.messages.ground_truth import truth_text, unpack_truth

SCENARIO = {"format": "rotor_sim_ros/scenario/1", "name": "f", "duration": 1.0,
            "model": "compressor8_tpb"}
PEDESTAL = PedestalLooseness("left", 2e-4, 1e9, 2e4, 100.0, 3.6e7)


def test_looseness_fields_are_read():
    d = dict(SCENARIO, faults=[
        {"name": "p", "kind": "looseness", "support": "left", "clearance": 2e-4,
         "stiffness": 1e9, "damping": 2e4, "mass": 100.0, "inner_stiffness": 3.6e7},
        {"name": "q", "kind": "looseness", "support": "right", "clearance": 1e-4,
         "stiffness": 5e8, "mass": 50.0, "direction": "vertical", "growth": "ramp",
         "onset": 0.1, "duration": 0.5}])
    sc = scenario_from_dict(d, resolve_model=paths.resolve_model)
    assert [f.model for f in sc.faults] == [
        PEDESTAL, PedestalLooseness("right", 1e-4, 5e8, 0.0, 50.0, 0.0, "vertical")]
    assert sc.faults[0].describe()["location"] == {"support": "left"}
    assert sc.faults[1].describe()["parameters"]["direction"] == "vertical"


@pytest.mark.parametrize(("model", "fault", "message"), [
    ("compressor8_tpb", {"support": "middle"},
     r"faults\[0\]\.support = 'middle': must be a support of model 'compressor8_tpb' with a "
     r"bearing in a fixed housing \(no squeeze-film damper\): left, right"),
    ("compressor8_tpb_sfd", {},
     r"faults\[0\]\.support = 'left': must be a support of model 'compressor8_tpb_sfd' with "
     r"a bearing in a fixed housing \(no squeeze-film damper\): \(none\)"),
    ("compressor8_tpb", {"clearance": 0}, r"faults\[0\]\.clearance = 0: must be > 0"),
    ("compressor8_tpb", {"mass": -1}, r"faults\[0\]\.mass = -1: must be > 0"),
    ("compressor8_tpb", {"damping": -1}, r"faults\[0\]\.damping = -1: must be >= 0"),
    ("compressor8_tpb", {"inner_stiffness": 1e9},
     r"faults\[0\]\.inner_stiffness = 1000000000(\.0)?: must be in \[0, 1e\+09\)"),
    ("compressor8_tpb", {"direction": "axial"}, r"faults\[0\]\.direction = 'axial'"),
    ("compressor8_tpb", {"gap": 1e-4}, r"unknown key 'gap'"),
])
def test_bad_looseness_fields_are_refused_by_name(model, fault, message):
    base = {"name": "p", "kind": "looseness", "support": "left", "clearance": 2e-4,
            "stiffness": 1e9, "mass": 100.0}
    d = dict(SCENARIO, model=model, faults=[dict(base, **fault)])
    with pytest.raises(ModelFileError, match=message):
        scenario_from_dict(d, resolve_model=paths.resolve_model)


def test_one_loose_pedestal_per_support():
    f = {"name": "p", "kind": "looseness", "support": "left", "clearance": 2e-4,
         "stiffness": 1e9, "mass": 100.0}
    d = dict(SCENARIO, faults=[f, dict(f, name="q")])
    with pytest.raises(ModelFileError, match=r"faults\[1\]: support 'left' already has a loose "
                                             r"pedestal \(faults\[0\]\)"):
        scenario_from_dict(d, resolve_model=paths.resolve_model)


def test_the_mount_law():
    out = np.zeros(4)
    g, ki, k, c = 1e-4, 1e6, 1e9, 1e3
    # inside the gap: the soft stiffness alone, whatever the velocity
    mount_force(3e-5, -4e-5, 1.0, 1.0, g, ki, k, c, False, out)
    assert out == pytest.approx([-30.0, 40.0, 5e-5, 0.0])
    # beyond it, along e: k_i r + (k − k_i)(r − g) + c ṙ (r = 2e-4, e = (0.6, −0.8))
    mount_force(1.2e-4, -1.6e-4, 0.0, 0.0, g, ki, k, c, False, out)
    fn = (k - ki) * 1e-4
    assert out == pytest.approx([-ki * 1.2e-4 - 0.6 * fn, ki * 1.6e-4 + 0.8 * fn, -1e-4, fn])
    # rebounding faster than the stop relaxes: the stop does not pull
    mount_force(1.2e-4, -1.6e-4, -0.6 * 1e3, 0.8 * 1e3, g, ki, k, c, False, out)
    assert out[3] == 0.0
    assert out[:2] == pytest.approx([-ki * 1.2e-4, ki * 1.6e-4])
    # vertical only: tight sideways, the gap in y
    mount_force(1e-5, 5e-5, 0.1, 0.0, g, ki, k, c, True, out)
    assert out == pytest.approx([-k * 1e-5 - c * 0.1, -ki * 5e-5, 5e-5, 0.0])
    mount_force(1e-5, -3e-4, 0.0, -0.01, g, ki, k, c, True, out)
    assert out[1] == pytest.approx(ki * 3e-4 + (k - ki) * 2e-4 + c * 0.01)


def _system(model, faults, basis="craig_bampton"):
    return RotorSystem(model, basis=basis, max_frequency=2 * np.pi * 2000, faults=faults)


def _support_load(model) -> float:
    """Downward load (N) on the left bearing: the two-bearing rotor's rigid-body statics."""
    F = model.rotor.gravity_force(model.gravity)
    z = np.asarray(model.rotor.nodes_z)
    zl, zr = z[model.supports[0].node], z[model.supports[1].node]
    # virtual work of a rigid rotation y = a (z − z_r) (θx = −a) about the right bearing
    work = np.sum(F[1::4] * (z - zr)) - np.sum(F[2::4])
    return -work / (zl - zr)


@pytest.mark.parametrize("severity", [0.0, 0.5, 1.0])
def test_the_pedestal_settles_on_its_mount_as_the_statics_say(severity):
    model = load_model(paths.resolve_model("compressor8_tpb"))
    system = _system(model, (Fault("p", PEDESTAL, step(0.0, severity)),))
    eq = static_equilibrium(system)
    (_, dofs, _), = system.pedestals()
    w = _support_load(model) + PEDESTAL.mass * model.gravity
    g = severity * PEDESTAL.clearance
    ki, k = PEDESTAL.inner_stiffness, PEDESTAL.stiffness
    # by hand: the soft stiffness across the gap, the rest on the stiff stop (w > k_i g here)
    expected = -w / k if g == 0 else -g - (w - ki * g) / k
    assert w > ki * g
    assert eq.shaft[dofs[1]] == pytest.approx(expected, rel=1e-6)
    assert eq.shaft[dofs[0]] == pytest.approx(0.0, abs=1e-9)
    # the journal rides on it: its position in the bearing is that of the healthy machine
    node = model.supports[0].node
    healthy = static_equilibrium(_system(model, ()))
    assert eq.shaft[4 * node + 1] - eq.shaft[dofs[1]] == pytest.approx(
        healthy.shaft[4 * node + 1], rel=1e-4)


def test_the_pedestal_in_the_jacobian_equals_central_differences():
    model = load_model(paths.resolve_model("compressor8_tpb"))
    system = _system(model, (Fault("p", PEDESTAL, step(0.0)),), basis="full")
    eq = static_equilibrium(system)
    (_, (dx, dy), _), = system.pedestals()
    node = model.supports[0].node
    om = model.speed
    ctrl = SpeedSegment(0.0, 0.0, om, 0.0, 0.0, om).array()
    unb = np.zeros((len(system.unbalance_nodes), 2))
    nu = system.n_u
    y = eq.state.copy()
    # on the stop, off its axis and moving into it: radial, geometric and damping terms
    y[dx] += 1e-6
    y[nu + dy] = -1e-3
    A = system_jacobian(system, y, om)
    rows = [nu + dx, nu + dy, nu + 4 * node, nu + 4 * node + 1]
    for c, h in ((dx, 1e-9), (dy, 1e-9), (4 * node, 1e-9), (nu + dx, 1e-6), (nu + dy, 1e-6)):
        e = np.zeros(system.n_y)
        e[c] = h
        fd = (system.evaluate(0.0, y + e, ctrl, unb)[0]
              - system.evaluate(0.0, y - e, ctrl, unb)[0]) / (2 * h)
        assert A[rows, c] == pytest.approx(fd[rows], rel=1e-4, abs=1e-6 * abs(fd[rows]).max())


def test_the_pedestal_has_its_own_mode():
    model = load_model(paths.resolve_model("compressor8_tpb"))
    tight = PedestalLooseness("left", 2e-4, 1e8, 0.0, 100.0)
    modes = modal_analysis(_system(model, (Fault("p", tight, step(0.0, 0.0)),)), n_modes=30)
    found = [j for j, loc in enumerate(modes.location) if loc == "p/pedestal"]
    assert found and all(modes.kind[j] == "housing" for j in found)
    # on its mount in series with nothing softer than the bearing: above √(k/m)
    assert modes.frequency[found[0]] > (tight.stiffness / tight.mass) ** 0.5


def _probe_1x(chunk, t0, t1):
    sel = (chunk.times >= t0) & (chunk.times < t1)
    phi = chunk.data["keyphasor"][0][sel]
    turns = int((phi[-1] - phi[0]) // (2 * np.pi))
    n = int(np.searchsorted(phi, phi[0] + 2 * np.pi * turns))
    return 2 * np.mean(chunk.data["probes"][:, sel][:, :n] * np.exp(-1j * phi[:n]), axis=1)


def test_a_tight_pedestal_runs_as_the_healthy_machine():
    # s = 0 on a mount a thousand times stiffer than the bearing, the pedestal light: the rigid
    # housing of the healthy machine
    sc = scenario_from_dict(dict(SCENARIO, duration=0.4, unbalance=[
        {"node": 13, "magnitude": 4.1e-3}, {"node": 17, "magnitude": 4.1e-3}]),
        resolve_model=paths.resolve_model)
    model = load_model(sc.model)
    tight = PedestalLooseness("left", 2e-4, 1e11, 0.0, 1.0)
    runs = []
    for faults in ((), (Fault("p", tight, step(0.0, 0.0)),)):
        sim = Simulation(model, replace(sc, faults=faults), method="rosw")
        runs.append(_probe_1x(sim.advance(int(round(0.4 / sim.dt))), 0.2, 0.4))
    assert np.abs(runs[1] - runs[0]).max() < 0.01 * np.abs(runs[0]).max()


def _order(x, phi, order):
    """Amplitude of the component at ``order`` × running speed over whole turns."""
    turns = int((phi[-1] - phi[0]) // (4 * np.pi))
    n = int(np.searchsorted(phi, phi[0] + 4 * np.pi * turns))
    x = x[..., :n] - x[..., :n].mean(axis=-1, keepdims=True)
    return np.abs(2 * np.mean(x * np.exp(-1j * order * phi[:n]), axis=-1))


@pytest.mark.slow
def test_the_loose_pedestal_whirls_at_half_speed_with_a_flattened_orbit():
    sc = load_scenario(paths.resolve_scenario("fault_looseness"), paths.resolve_model)
    model = load_model(sc.model)
    runs = []
    for scenario in (sc, replace(sc, faults=())):
        sim = Simulation(model, scenario, method="rosw")
        runs.append((sim, sim.advance(int(round(sc.duration / sim.dt)))))
    (sim, chunk), (_, healthy) = runs

    def orders(run):
        sel = run.times >= 1.0
        phi = run.data["keyphasor"][0][sel]
        return {o: _order(run.data["probes"][:, sel], phi, o) for o in (0.5, 1.0, 1.5, 3.0)}

    loose, tight = orders(chunk), orders(healthy)
    # ½X: none on the healthy machine, a fifth of 1X and more once the pedestal is loose, with
    # the harmonics of ½X (1.5X) and of 1X (3X)
    assert np.all(tight[0.5] < 0.01 * tight[1.0])
    assert np.all(loose[0.5] > 0.2 * loose[1.0])
    assert np.all(loose[0.5] > 100 * tight[0.5])
    assert np.all(loose[1.5] > 100 * tight[1.5])
    assert np.all(loose[3.0] > 1.5 * tight[3.0])
    # the pedestal rests on its stop: it sinks below it only by the stop's compliance and lifts
    # off it freely into the gap (the flattened orbit)
    rows = chunk.faults[0]
    late = chunk.times >= 1.0
    py = rows[4][late]
    gap = sc.faults[0].model.clearance
    assert py.min() > -gap - 3e-5
    assert py.max() - py.min() > 0.25 * gap
    assert 0.05 < np.mean(rows[1][late] < 0.0) < 0.95
    truth = chunk_truth(chunk, sim, 0, chunk.n)
    entry = truth["faults"][0]
    assert entry["severity"] == 1.0 and entry["active"]
    assert entry["pedestal_pk_pk"] == max(np.ptp(rows[3]), np.ptp(rows[4]))
    assert entry["contact_fraction"] == pytest.approx(np.mean(rows[1] < 0.0))
    assert unpack_truth(truth_text(truth, 0, sim.dt))["faults"][0]["pedestal_pk_pk"] > 0.0
