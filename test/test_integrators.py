"""Time integration: convergence orders, chunking, the fast method against the reference."""

import numpy as np
import pytest
import scipy.linalg

from rotor_sim_ros.core import integrators
from rotor_sim_ros.core.linearize import system_jacobian
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.scenariofile import load_scenario
from rotor_sim_ros.core.simulation import Chunk, Simulation, unbalance_scaled
from rotor_sim_ros.paths import resolve_model, resolve_scenario


def exact_linear_response(sim, t_end):
    """Closed-form state of a linear system (linear bearings only) at ``t_end``:
    y(t) = e^{At}(y0 − y_s − Re Y) + y_s + Re(Y e^{jΩt}) for ẏ = A y + g + Re(G e^{jΩt})."""
    sys_ = sim.system
    om = sim.model.speed
    A = system_jacobian(sys_, sim.equilibrium.state, om)
    S = sys_.arrays
    nu = sys_.n_u
    g = np.zeros(sys_.n_y)
    g[nu:nu + sys_.n_q] = S.gravity * S.ag
    G = np.zeros(sys_.n_y, complex)
    for i, (U, ph) in enumerate(sim._unb):
        fx, fy = U * om**2 * np.exp(1j * ph), -1j * U * om**2 * np.exp(1j * ph)
        G[nu:nu + sys_.n_q] += S.Bu[:, 2 * i] * fx + S.Bu[:, 2 * i + 1] * fy
    ys = -np.linalg.solve(A, g)
    Y = np.linalg.solve(1j * om * np.eye(len(A)) - A, G)
    y0 = sim.equilibrium.state
    decay = scipy.linalg.expm(A * t_end) @ (y0 - ys - Y.real)
    return decay + ys + (Y * np.exp(1j * om * t_end)).real


@pytest.mark.parametrize(("method", "order", "dts"),
                         [("rk4", 4, (2e-4, 1e-4, 5e-5)), ("rosw", 3, (4e-4, 2e-4, 1e-4))])
def test_convergence_order_on_the_linear_problem(method, order, dts):
    model = load_model(resolve_model("jeffcott_linear"))
    T = 0.02
    errs = []
    for dt in dts:
        sim = Simulation(model, method=method, dt=dt, basis="craig_bampton",
                         max_frequency=2 * np.pi * 400)
        sim.advance(int(round(T / dt)))
        exact = exact_linear_response(sim, T)
        nq = sim.system.n_q
        errs.append(np.abs(sim.state[:nq] - exact[:nq]).max() / np.abs(exact[:nq]).max())
    rate = np.polyfit(np.log(dts), np.log(errs), 1)[0]
    assert abs(rate - order) < 0.35


def test_rosw_tableau_order_conditions():
    a, g, b, bh = (integrators.ROSW_ALPHA, integrators.ROSW_GAMMA_IJ, integrators.ROSW_B,
                   integrators.ROSW_BHAT)
    gam = integrators.ROSW_GAMMA
    alpha = a.sum(axis=1)
    beta = a + g + gam * np.eye(4)
    beta_p = (a + g).sum(axis=1)
    # Hairer & Wanner, Solving ODEs II, Table 7.1 (Rosenbrock conditions, order 3)
    assert b.sum() == pytest.approx(1.0, abs=1e-14)
    assert b @ beta_p == pytest.approx(0.5 - gam, abs=1e-14)
    assert b @ alpha**2 == pytest.approx(1 / 3, abs=1e-14)
    assert b @ (beta @ beta_p) - gam * (b @ beta_p) == pytest.approx(1 / 6 - gam + gam**2,
                                                                       abs=1e-13)
    # the embedded solution is of order 2
    assert bh.sum() == pytest.approx(1.0, abs=1e-14)
    assert bh @ beta_p == pytest.approx(0.5 - gam, abs=1e-14)
    # stiffly accurate: b is the last row of (α + γ)
    assert np.allclose(b, (a + g)[3] + gam * np.eye(4)[3], atol=1e-14)


@pytest.mark.parametrize("method", ["rk4", "rosw"])
def test_chunked_run_equals_single_run_bit_for_bit(method):
    model = load_model(resolve_model("compressor8_tpb_sfd"))
    n = 48 if method == "rosw" else 600
    a = Simulation(model, method=method)
    parts = [a.advance(k) for k in (7, n // 2 - 7, n - n // 2)]
    b = Simulation(model, method=method)
    whole = b.advance(n)
    joined = Chunk.concatenate(parts)
    assert np.array_equal(a.state, b.state)
    for g in whole.data:
        assert np.array_equal(joined.data[g], whole.data[g]), g


def test_sub_stepped_run_in_chunks_equals_single_run_bit_for_bit():
    """The loose pedestal's impacts and the pads they load and unload split a few per cent of
    the grid steps into sub-steps (some sub-steps re-use the Jacobian of the length before):
    chunks still give bit for bit the run done at once."""
    sc = load_scenario(resolve_scenario("fault_looseness"), resolve_model)
    model = load_model(sc.model)
    a = Simulation(model, sc, method="rosw")
    n0 = int(round(0.31 / a.dt))
    parts = [a.advance(k) for k in (n0, 7, 250)]
    b = Simulation(model, sc, method="rosw")
    whole = b.advance(n0 + 257)
    assert a.integrator.stats[0] > 0 and np.array_equal(a.integrator.stats, b.integrator.stats)
    assert np.array_equal(a.state, b.state)
    joined = Chunk.concatenate(parts)
    for g in whole.data:
        assert np.array_equal(joined.data[g], whole.data[g]), g


def test_the_tolerance_sets_the_error_where_pads_load_and_unload():
    """The loose pedestal's impacts load and unload the pads every revolution, so many steps
    hold a kink of a film force.  From one state 0.05 s after the bolts let go, 0.1 s at
    tolerances 1e-3 and 1e-4 against the run converged (tolerance 1e-7, the Jacobian at every
    step, sub-steps to dt/512): a tenth of the tolerance leaves less than a third of the
    probes' error (measured: 0.16, and 2.3 % of their vibration at 1e-3).  With the error test
    on the positions alone, whose estimate misses a step across such a kink, the ratio was
    0.46 (5.2 % at 1e-3)."""
    import copy

    sc = load_scenario(resolve_scenario("fault_looseness"), resolve_model)
    start = Simulation(load_model(sc.model), sc, method="rosw")
    start.advance(int(round(0.35 / start.dt)))

    def probes(tolerance, **settings):
        sim = copy.deepcopy(start)
        sim.integrator.tolerance = tolerance
        for key, value in settings.items():
            setattr(sim.integrator, key, value)
        return sim.advance(int(round(0.1 / sim.dt))).data["probes"]

    ref = probes(1e-7, jac_interval=1, max_split=512)
    ac_rms = np.sqrt(np.mean((ref - ref.mean(axis=1, keepdims=True)) ** 2))
    err = [np.sqrt(np.mean((probes(tol) - ref) ** 2)) / ac_rms for tol in (1e-3, 1e-4)]
    assert err[0] < 0.05
    assert err[1] < 0.3 * err[0]


@pytest.mark.parametrize("max_split", [0, 3, 1024])
def test_max_split_must_be_a_power_of_two_up_to_the_fallback(max_split):
    it = Simulation(load_model(resolve_model("jeffcott")), method="rosw").integrator
    with pytest.raises(ValueError, match="max_split"):
        integrators.ROSW(it.S, it.W, it.t_origin, it.step_index, it.y, it.dt, it.ctrl,
                         it.unbalance, it.obs, max_split=max_split)


def short_run(model, method, dt, T, basis=None):
    sim = Simulation(model, method=method, dt=dt, basis=basis)
    c = sim.advance(int(round(T / dt)))
    return c.times, np.vstack([c.data["probes"], c.data["pads"][2::5]])


@pytest.mark.slow
def test_fast_method_agrees_with_reference_on_a_short_run():
    """4× the API unbalance from the static equilibrium (films stay open), 0.02 s: the fast
    method (Craig–Bampton + Rosenbrock-W at its default step) against RK4 on the full model at
    2 µs.  This start-up transient rings the pads at their pivot frequency (~2.5 kHz), which the
    fast method's 6.4 kHz grid does not resolve: 1 % here; the 0.5 % acceptance figure over
    0.2 s after an unbalance event is measured by ``bench/bench_realtime.py``."""
    model = load_model(resolve_model("compressor8_tpb"))
    from dataclasses import replace

    model = replace(model, unbalance=unbalance_scaled(model.unbalance, 4.0))
    T = 0.02
    tr, ref = short_run(model, "rk4", 2e-6, T, basis="full")
    tf, fast = short_run(model, "rosw", integrators.ROSW.default_dt, T)
    ref_i = np.array([np.interp(tf, tr, r) for r in ref])
    err_probe = np.abs(fast[:4] - ref_i[:4]).max() / np.abs(ref_i[:4]).max()
    err_pad = np.abs(fast[4:] - ref_i[4:]).max() / np.abs(ref_i[4:]).max()
    assert err_probe < 1e-2
    assert err_pad < 1e-2


@pytest.mark.slow
def test_rk4_reference_step_converges_by_halving():
    model = load_model(resolve_model("compressor8_tpb"))
    T = 0.004
    _, a = short_run(model, "rk4", 8e-6, T, "full")
    _, b = short_run(model, "rk4", 4e-6, T, "full")
    _, c = short_run(model, "rk4", 2e-6, T, "full")
    e1 = np.abs(a - b[:, ::2]).max()
    e2 = np.abs(b - c[:, ::2]).max()
    assert e2 < e1 / 8  # fourth order: halving divides the change by ~16
