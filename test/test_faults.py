"""Faults: growth tables, scenario sections, and each fault's force against its closed form."""

import math
from dataclasses import replace

import numpy as np
import pytest

from rotor_sim_ros import paths
from rotor_sim_ros.core.crack import Crack, cracked_inertia
from rotor_sim_ros.core.equilibrium import static_equilibrium
from rotor_sim_ros.core.fault_kernels import FR_FORCE, FR_GAP, bow_shape
from rotor_sim_ros.core.fault_schedule import Fault, Growth, ramp, step
from rotor_sim_ros.core.linearize import system_jacobian
from rotor_sim_ros.core.misalignment import CouplingMisalignment, HousingOffset
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.rub import Rub, Stator
from rotor_sim_ros.core.scenariofile import scenario_from_dict
from rotor_sim_ros.core.schema import ModelFileError
from rotor_sim_ros.core.speed import SpeedSegment
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.core.thermal_bow import ThermalBow

SCENARIO = {"format": "rotor_sim_ros/scenario/1", "name": "f", "duration": 1.0,
            "model": "jeffcott"}


@pytest.fixture(scope="module")
def jeffcott():
    return load_model(paths.resolve_model("jeffcott"))


def test_growth_tables():
    assert step(0.2, 0.7).severity([0.0, 0.19, 0.2, 5.0]).tolist() == [0.0, 0.0, 0.7, 0.7]
    r = ramp(1.0, 2.0, 0.8)
    assert r.severity([0.5, 1.0, 2.0, 3.0, 9.0]) == pytest.approx([0, 0, 0.4, 0.8, 0.8])
    g = Growth(((0.0, 0.1), (10.0, 0.5), (20.0, 0.5), (30.0, 1.0)))
    assert g.severity([5.0, 15.0, 25.0]) == pytest.approx([0.3, 0.5, 0.75])
    for bad in (((1.0, 0.5), (0.5, 0.6)), ((0.0, 1.5),), ()):
        with pytest.raises(ValueError):
            Growth(bad)


def test_faults_section_reads_each_kind():
    d = dict(SCENARIO, faults=[
        {"name": "seal", "kind": "rub", "node": 4, "clearance": 1e-4, "stiffness": 1e7,
         "onset": 0.3, "stator": {"mass": 2.0, "stiffness": 1e6}},
        {"name": "coupling", "kind": "misalignment", "coupling_node": 0,
         "lateral_stiffness": 1e6, "offset": [1e-4, 0], "growth": "ramp", "onset": 0.1,
         "duration": 1.0, "severity": 0.5},
        {"name": "housing", "kind": "misalignment", "support": "right", "offset": [0, 2e-5]},
        {"name": "crack", "kind": "crack", "element": 3, "depth": 0.01, "angle_deg": 90,
         "growth": "table", "table": [[0, 0], [1, 0.5], [2, 1]]},
        {"name": "bow", "kind": "thermal_bow", "span": [0, 8], "amplitude": 2e-5,
         "time_constant": 30, "drift": 0.01}])
    sc = scenario_from_dict(d, resolve_model=paths.resolve_model)
    kinds = [type(f.model) for f in sc.faults]
    assert kinds == [Rub, CouplingMisalignment, HousingOffset, Crack, ThermalBow]
    assert sc.faults[0].growth == step(0.3)
    assert sc.faults[1].growth == ramp(0.1, 1.0, 0.5)
    assert sc.faults[3].model.angle == pytest.approx(math.pi / 2)
    assert sc.faults[3].growth.points == ((0, 0), (1, 0.5), (2, 1))
    assert sc.faults[0].describe()["location"] == {"node": 4}
    assert sc.faults[0].model.stator == Stator(mass=2.0, stiffness=1e6, damping=0.0)


@pytest.mark.parametrize(("fault", "message"), [
    ({"kind": "rub", "node": 4, "clearance": -1e-4, "stiffness": 1e7},
     r"faults\[0\]\.clearance = -0\.0001: must be > 0"),
    ({"kind": "rub", "node": 40, "clearance": 1e-4, "stiffness": 1e7},
     r"faults\[0\]\.node = 40: must be a node index in 0\.\.8"),
    ({"kind": "crack", "element": 3, "depth": 0.05},
     r"faults\[0\]\.depth = 0\.05: must be below the element's diameter 0\.04"),
    ({"kind": "misalignment", "support": "middle", "offset": [0, 1e-5]},
     r"faults\[0\]\.support = 'middle': must be a support of model 'jeffcott'"),
    ({"kind": "misalignment", "support": "left", "offset": [0, 1e-5], "lateral_stiffness": 1},
     r"faults\[0\]\.lateral_stiffness: only used with coupling_node"),
    ({"kind": "rub", "node": 4, "clearance": 1e-4, "stiffness": 1e7, "growth": "ramp"},
     r"faults\[0\]\.duration: missing required field"),
    ({"kind": "rub", "node": 4, "clearance": 1e-4, "stiffness": 1e7, "growth": "table",
      "table": [[1, 0.5], [0.5, 1]]}, r"faults\[0\]\.table\[1\]\[0\] = 0\.5: must be >="),
    ({"kind": "rub", "node": 4, "clearance": 1e-4, "stiffness": 1e7, "severity": 2},
     r"faults\[0\]\.severity = 2: must be in \[0, 1\]"),
    ({"kind": "wear", "node": 4}, r"faults\[0\]\.kind = 'wear': must be one of"),
    ({"kind": "rub", "node": 4, "clearance": 1e-4, "stiffness": 1e7,
      "stator": {"mass": 2.0, "stiffness": 0.0}},
     r"faults\[0\]\.stator\.stiffness = 0(\.0)?: must be > 0"),
    ({"kind": "rub", "node": 4, "clearance": 1e-4, "stiffness": 1e7,
      "stator": {"stiffness": 1e6}}, r"faults\[0\]\.stator\.mass: missing required field"),
    ({"kind": "thermal_bow", "span": [5, 2], "amplitude": 1e-5},
     r"faults\[0\]\.span = \[5, 2\]: the last node must be after the first"),
])
def test_bad_fault_fields_are_refused_by_name(fault, message):
    d = dict(SCENARIO, faults=[dict(fault, name="f")])
    with pytest.raises(ModelFileError, match=message):
        scenario_from_dict(d, resolve_model=paths.resolve_model)


def fault_acceleration(model, fault, state=None, speed=None):
    """Structural accelerations of a fault at ``state``: rhs with the fault minus without."""
    om = model.speed if speed is None else speed
    ctrl = SpeedSegment(0.0, 0.0, om, 0.0, 0.0, om).array()
    out = []
    for faults in ((fault,), ()):
        sys_ = RotorSystem(model, faults=faults)
        y = np.zeros(sys_.n_y) if state is None else state(sys_)
        unb = np.zeros((len(sys_.unbalance_nodes), 2))
        dy, _, w = sys_.evaluate(0.0, y, ctrl, unb)
        out.append((dy, w))
    (dy_f, w_f), (dy_0, _) = out
    return sys_, dy_f - dy_0, w_f


def test_rub_force_is_the_penalty_law_with_coulomb_friction(jeffcott):
    c, k, cd, mu = 5e-5, 1e7, 200.0, 0.3
    rub = Rub(node=4, clearance=c, stiffness=k, damping=cd, friction=mu, shaft_radius=0.02)
    pen, vr = 2e-6, 1e-3
    ang = 0.7
    e = np.array([math.cos(ang), math.sin(ang)])

    def state(sys_):
        y = np.zeros(sys_.n_y)
        y[16], y[17] = (c + pen) * e          # node 4: DOFs 16, 17 (full basis)
        y[sys_.n_u + 16], y[sys_.n_u + 17] = vr * e
        return y

    sys_, dacc, w = fault_acceleration(jeffcott, Fault("rub", rub, step(0.0)), state)
    fn = k * pen + cd * vr
    assert w.flt_res[0, FR_FORCE] == pytest.approx(fn, rel=1e-12)
    assert w.flt_res[0, FR_GAP] == pytest.approx(-pen, rel=1e-9)
    # the rotor surface slides at Ω R over the ring: friction opposes it along −e_t
    e_t = np.array([-e[1], e[0]])
    force = -fn * e - mu * fn * math.tanh(jeffcott.speed * 0.02 / 1e-3) * e_t
    M = sys_.M
    expected = np.linalg.solve(M, np.r_[np.zeros(16), force, np.zeros(M.shape[0] - 18)])
    nq = sys_.n_q
    assert dacc[sys_.n_u:sys_.n_u + nq] == pytest.approx(expected, rel=1e-9,
                                                         abs=1e-12 * abs(expected).max())
    # clear of the ring: no force
    sys_, dacc, w = fault_acceleration(jeffcott, Fault("rub", rub, step(0.0)))
    assert not dacc.any() and w.flt_res[0, FR_GAP] == pytest.approx(c)


def test_crack_inertia_has_the_semicircle_closed_form():
    # a crack to the centre leaves a half disk: I about its centroid = (π/8 − 8/(9π)) r⁴
    r = 0.02
    assert cracked_inertia(2 * r, r) == pytest.approx((math.pi / 8 - 8 / (9 * math.pi)) * r**4,
                                                      rel=1e-6)
    assert cracked_inertia(2 * r, 0.0) == pytest.approx(math.pi * r**4 / 4)
    assert cracked_inertia(2 * r, 0.5 * r) < cracked_inertia(2 * r, 0.25 * r)


def test_open_crack_removes_its_share_of_the_element_stiffness(jeffcott):
    # a static bend along the crack normal with the crack in the tension side (f = 1): the
    # element's force drops by α of its planar stiffness times the bend; across it, nothing
    el = jeffcott.rotor.elements[3]
    crack = Crack(element=3, depth=0.4 * el.od, angle=0.0)
    alpha = 1.0 - cracked_inertia(el.od, crack.depth) / el.inertia
    _, Ke, _ = el.matrices()
    bend = np.array([1e-5, 0, 0, 2e-4, 3e-5, 0, 0, -1e-4])   # x, θy of nodes 3 and 4

    def state(sys_):
        y = np.zeros(sys_.n_y)
        y[12:20] = bend
        return y

    sys_, dacc, _ = fault_acceleration(jeffcott, Fault("crack", crack, step(0.0)), state,
                                       speed=1e-9)
    force = np.zeros(sys_.M.shape[0])
    force[12:20] = alpha * (Ke @ bend) * np.array([1, 0, 0, 1, 1, 0, 0, 1])
    expected = np.linalg.solve(sys_.M, force)
    nq = sys_.n_q
    assert dacc[sys_.n_u:sys_.n_u + nq] == pytest.approx(expected, rel=1e-8,
                                                         abs=1e-10 * abs(expected).max())
    # bent the other way the crack closes (f = 0): no change
    sys_, dacc, _ = fault_acceleration(jeffcott, Fault("crack", crack, step(0.0)),
                                       lambda s: -state(s), speed=1e-9)
    assert np.abs(dacc).max() < 1e-9 * np.abs(expected).max()


def _film_loads(system, eq_, offsets):
    journal = np.zeros((2, 4))
    for b, node in enumerate(system.support_nodes):
        journal[b, :2] = eq_.shaft[4 * node:4 * node + 2] - offsets[b]
    f = system.pad_kernel.evaluate(journal, np.column_stack([eq_.pads, 0 * eq_.pads]),
                                   system.model.speed)
    pb = system.arrays.pad_bearing
    return np.array([f.fy[pb == b].sum() for b in range(2)])


def test_housing_offset_moves_the_centreline_of_a_determinate_rotor(jeffcott):
    # two bearings hold the rotor statically determinately: a raised housing carries the
    # journal up with it (the shaft centreline moves by the offset) and the load share stays
    base = RotorSystem(jeffcott)
    eq0 = static_equilibrium(base)
    lift = HousingOffset(support="right", offset=(0.0, 1e-5))
    sys_ = RotorSystem(jeffcott, faults=(Fault("lift", lift, step(0.0)),))
    eq = static_equilibrium(sys_)
    f0 = _film_loads(base, eq0, np.zeros((2, 2)))
    f1 = _film_loads(sys_, eq, np.array([[0, 0], [0, 1e-5]]))
    assert f1 == pytest.approx(f0, rel=1e-6)
    dy_right = eq.shaft[4 * 8 + 1] - eq0.shaft[4 * 8 + 1]
    assert dy_right == pytest.approx(1e-5, rel=1e-4)
    assert eq.shaft[4 * 4 + 1] - eq0.shaft[4 * 4 + 1] == pytest.approx(0.5e-5, rel=1e-3)


def test_misaligned_coupling_preloads_the_bearings(jeffcott):
    # a coupling at the left journal pulled up by an offset driver: its force joins the
    # bearing loads, so the films carry the weight minus the coupling's upward force
    k = 2e6
    cpl = CouplingMisalignment(node=0, lateral_stiffness=k, angular_stiffness=0.0,
                               offset=(0.0, 2e-5))
    sys_ = RotorSystem(jeffcott, faults=(Fault("c", cpl, step(0.0)),))
    eq = static_equilibrium(sys_)
    weight = jeffcott.rotor.mass * jeffcott.gravity
    f = _film_loads(sys_, eq, np.zeros((2, 2)))
    coupling_fy = -k * (eq.shaft[1] - 2e-5)
    assert coupling_fy > 0.0
    assert f.sum() + coupling_fy == pytest.approx(weight, rel=1e-6)
    eq0 = static_equilibrium(RotorSystem(jeffcott))
    f0 = _film_loads(RotorSystem(jeffcott), eq0, np.zeros((2, 2)))
    assert f[0] < f0[0] - 0.5 * coupling_fy


def test_bow_force_is_the_elastic_force_of_the_turning_bent_shape(jeffcott):
    # a stress-free bow turning with the rotor: the shaft's elastic force is −K (u − u_b), so
    # at u = 0 the bow adds K u_b with u_b the half-sine turned to the rotor angle
    bow = ThermalBow(span=(0, 8), amplitude=2e-5, angle=0.3, time_constant=1e-6, drift=0.5)
    wx, wy = bow_shape(jeffcott.rotor, bow)
    assert wx[16] == pytest.approx(1.0) and wy[17] == pytest.approx(1.0)
    assert wx[0] == pytest.approx(0.0, abs=1e-15) and wx[32] == pytest.approx(0.0, abs=1e-12)
    # a stress-free shape: no elastic force on the bearings' DOFs beyond the bow's own
    om = 2.0
    sys_ = RotorSystem(replace(jeffcott, gravity=0.0), faults=(Fault("b", bow, step(0.0)),))
    ctrl = SpeedSegment(0.0, 0.0, om, 0.0, 0.0, om).array()
    unb = np.zeros((len(sys_.unbalance_nodes), 2))
    t = 1.0
    dy, _, _ = sys_.evaluate(t, np.zeros(sys_.n_y), ctrl, unb)
    ang = om * t + bow.angle + bow.drift * t
    ub = bow.amplitude * (math.cos(ang) * wx + math.sin(ang) * wy)
    force = sys_.M @ dy[sys_.n_u:sys_.n_u + sys_.n_q]
    Kub = sys_.K @ ub
    assert force == pytest.approx(Kub, rel=1e-9, abs=1e-9 * abs(Kub).max())


def test_fault_stiffness_in_the_jacobian_equals_central_differences(jeffcott):
    # a rub in contact (no friction: the Jacobian leaves friction out), a coupling and an open
    # crack bent along its normal (where the breathing law is stationary)
    faults = (Fault("rub", Rub(node=4, clearance=5e-6, stiffness=1e7, damping=50.0,
                               friction=0.0, shaft_radius=0.02), step(0.0)),
              Fault("cpl", CouplingMisalignment(node=0, lateral_stiffness=1e6,
                                                angular_stiffness=1e3, offset=(0, 1e-5)),
                    step(0.0)),
              Fault("crack", Crack(element=5, depth=0.015, angle=0.0), step(0.0)))
    sys_ = RotorSystem(jeffcott, faults=faults)
    om = 1e-9
    ctrl = SpeedSegment(0.0, 0.0, om, 0.0, 0.0, om).array()
    unb = np.zeros((len(sys_.unbalance_nodes), 2))
    y = np.zeros(sys_.n_y)
    y[16], y[17] = 8e-6, 3e-6                           # the rub node pressed into its ring
    y[20:28] = [1e-5, 0, 0, 1e-4, 1.5e-5, 0, 0, -5e-5]  # element 5 bent in x (crack normal)
    y[sys_.n_u + 16] = 1e-3
    A = system_jacobian(sys_, y, om)
    nu = sys_.n_u
    for c in (16, 17, 20, 23, 24, 0, 1, 2, nu + 16, nu + 17):
        h = 1e-9 if c < nu else 1e-6
        e = np.zeros_like(y)
        e[c] = h
        fp = sys_.evaluate(0.0, y + e, ctrl, unb)[0]
        fm = sys_.evaluate(0.0, y - e, ctrl, unb)[0]
        fd = (fp - fm) / (2 * h)
        rows = slice(nu, nu + sys_.n_q)
        scale = np.abs(A[rows, c]).max()
        assert np.allclose(A[rows, c], fd[rows], rtol=0, atol=2e-5 * scale), c


def _newton_static(sys_, y, om, iterations=30):
    """Static state of ``sys_`` from ``y``: Newton on ``f(y) = 0`` with the system Jacobian."""
    ctrl = SpeedSegment(0.0, 0.0, om, 0.0, 0.0, om).array()
    unb = np.zeros((len(sys_.unbalance_nodes), 2))
    for _ in range(iterations):
        f = sys_.evaluate(0.0, y, ctrl, unb)[0]
        y = y - np.linalg.solve(system_jacobian(sys_, y, om), f)
    return y, sys_.evaluate(0.0, y, ctrl, unb)


@pytest.mark.parametrize("stator", [None, Stator(mass=2.0, stiffness=5e6, damping=30.0)])
def test_a_shaft_resting_on_its_seal_ring_carries_the_series_stiffness(stator):
    """The jeffcott on linear bearings sags onto a seal ring set high at its disk: the static
    contact force is the closed form of the disk's flexibility in series with the contact
    stiffness and, for a flexible stator, the ring's mount (``k k_s / (k + k_s)``)."""
    model = load_model(paths.resolve_model("jeffcott_linear"))
    k, c, lift = 1e7, 5e-5, 2e-5
    rub = Rub(node=4, clearance=c, stiffness=k, damping=100.0, friction=0.0,
              shaft_radius=0.02, offset=(0.0, c + lift), stator=stator)
    sys_ = RotorSystem(model, faults=(Fault("seal", rub, step(0.0)),))
    y, (dy, _, w) = _newton_static(sys_, np.zeros(sys_.n_y), model.speed)
    assert np.abs(dy).max() < 1e-9 * np.abs(sys_.Fg).max() * model.gravity
    # independent closed form: shaft FE + bearing springs, gravity, a spring at the disk
    M, K, _, _ = model.rotor.matrices()
    for s in model.supports:
        dofs = [4 * s.node, 4 * s.node + 1]
        K[np.ix_(dofs, dofs)] += s.linear.K
    flex = np.linalg.inv(K)
    sag = flex @ model.rotor.gravity_force(model.gravity, M)
    f44, y_g = flex[17, 17], sag[17]               # node 4, y
    k_eff = k if stator is None else k * stator.stiffness / (k + stator.stiffness)
    y_4 = (y_g + f44 * k_eff * lift) / (1.0 + f44 * k_eff)
    assert y_g < lift                                     # the ring bottom above the free sag
    assert y[17] == pytest.approx(y_4, rel=1e-9)
    assert w.flt_res[0, FR_FORCE] == pytest.approx(k_eff * (lift - y_4), rel=1e-9)
    if stator is not None:                                # the ring pushed down on its mount
        ring = sys_.n_shaft + 1
        assert y[ring] == pytest.approx(-k_eff * (lift - y_4) / stator.stiffness, rel=1e-9)


def test_a_free_stator_ring_is_a_stator_mode_at_its_own_frequency():
    model = load_model(paths.resolve_model("jeffcott_linear"))
    ring = Stator(mass=3.0, stiffness=2e7, damping=0.0)
    rub = Rub(node=4, clearance=1e-3, stiffness=1e7, damping=0.0, friction=0.1,
              shaft_radius=0.02, stator=ring)
    from rotor_sim_ros.core.linearize import modal_analysis
    modes = modal_analysis(RotorSystem(model, faults=(Fault("seal", rub, step(0.0)),)),
                           n_modes=20)
    found = [f for f, kind, where in zip(modes.frequency, modes.kind, modes.location,
                                         strict=True) if kind == "stator"]
    assert len(found) == 2 and {modes.location[i] for i in range(len(modes.kind))
                                if modes.kind[i] == "stator"} == {"seal/stator"}
    assert found == pytest.approx([ring.natural_frequency] * 2, rel=1e-9)
    rigid = modal_analysis(RotorSystem(model, faults=(Fault("seal", replace(rub, stator=None),
                                                            step(0.0)),)), n_modes=20)
    assert "stator" not in rigid.kind


def test_stator_ring_stiffness_in_the_jacobian_equals_central_differences(jeffcott):
    rub = Rub(node=4, clearance=5e-6, stiffness=1e7, damping=50.0, friction=0.0,
              shaft_radius=0.02, stator=Stator(mass=1.5, stiffness=4e6, damping=20.0))
    sys_ = RotorSystem(jeffcott, faults=(Fault("seal", rub, step(0.0)),))
    om = 1e-9
    ctrl = SpeedSegment(0.0, 0.0, om, 0.0, 0.0, om).array()
    unb = np.zeros((len(sys_.unbalance_nodes), 2))
    nu, ring = sys_.n_u, sys_.n_shaft
    y = np.zeros(sys_.n_y)
    y[16], y[17] = 8e-6, 3e-6              # the rub node pressed into its ring,
    y[ring], y[ring + 1] = -1e-6, 2e-6     # the ring displaced on its mount, all at rest
    # (the Jacobian leaves out the turning of the damping force's direction with position)
    A = system_jacobian(sys_, y, om)
    for col in (16, 17, ring, ring + 1, nu + 16, nu + ring, nu + ring + 1):
        h = 1e-9 if col < nu else 1e-6
        e = np.zeros_like(y)
        e[col] = h
        fd = (sys_.evaluate(0.0, y + e, ctrl, unb)[0]
              - sys_.evaluate(0.0, y - e, ctrl, unb)[0]) / (2 * h)
        rows = slice(nu, nu + sys_.n_q)
        scale = np.abs(A[rows, col]).max()
        assert np.allclose(A[rows, col], fd[rows], rtol=0, atol=2e-5 * scale), col
