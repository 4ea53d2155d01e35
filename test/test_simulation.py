"""The system and its driver: layout, events, failures, outputs, determinism, layering."""

import math
import os
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import rotor_sim_ros
from rotor_sim_ros.core.failures import SimulationFailure
from rotor_sim_ros.core.ground_truth import chunk_truth
from rotor_sim_ros.core.linearize import bearing_coefficients, system_jacobian
from rotor_sim_ros.core.model import LinearBearing, Support
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.output import OutputStage
from rotor_sim_ros.core.resample import Resampler
from rotor_sim_ros.core.scenario import Event, Scenario
from rotor_sim_ros.core.simulation import Chunk, Simulation, unbalance_scaled
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.core.tilting_pad import FILM_FLOOR
from rotor_sim_ros.paths import resolve_model
from rotor_sim_ros.study.variants import stop_on_contact


@pytest.fixture(scope="module")
def compressor_sfd():
    return load_model(resolve_model("compressor8_tpb_sfd"))


def test_paper_dof_count(compressor_sfd):
    s = RotorSystem(compressor_sfd)
    assert s.n_u == 31 * 4 + 8 * 2 + 2 * 2 == 144
    assert s.n_y == 2 * 144


def scenario(events, unbalance=None):
    return Scenario("test", "", None, 1.0, unbalance, tuple(events))


def test_events_apply_at_the_first_step_boundary():
    model = load_model(resolve_model("jeffcott"))
    big = unbalance_scaled(model.unbalance, 3.0)
    dt = 1e-4
    sim = Simulation(model, scenario([Event(0.00123, "step", big)]), method="rosw", dt=dt)
    c = sim.advance(20)
    assert c.events == [(pytest.approx(13 * dt), "step")]
    assert sim.unbalance == big
    assert not sim.pending_events
    sim.reset()
    assert sim.pending_events and sim.unbalance == tuple(model.unbalance)
    ev = sim.trigger_next_event()
    assert ev.name == "step" and sim.unbalance == big


def test_speed_ramp_and_keyphasor_angle():
    model = load_model(resolve_model("jeffcott"))
    sim = Simulation(model, method="rosw", dt=1e-4)
    sim.advance(10)
    w0 = model.speed
    sim.set_speed(w0 + 50.0, 1000.0)  # 0.05 s ramp
    c = sim.advance(1000)
    phi, om = c.data["keyphasor"]
    t = c.times
    t1 = 10 * 1e-4
    tau = np.clip(t - t1, 0, 0.05)
    expected = w0 * t + 0.5 * 1000.0 * tau**2 + np.where(t - t1 > 0.05, 50.0 * (t - t1 - 0.05), 0)
    assert np.allclose(phi, expected, rtol=0, atol=1e-9)
    assert om[-1] == pytest.approx(w0 + 50.0)
    # time_of_angle inverts the angle history
    assert np.allclose(sim.time_of_angle(phi[5:]), t[5:], atol=1e-10)


def impeller_loss(model, factor=1000.0):
    return scenario([Event(0.01, "impeller_loss", unbalance_scaled(model.unbalance, factor))])


def test_a_film_jumping_shut_within_one_step_is_an_unstable_step_not_a_contact():
    """RK4 at 5 µs does not resolve the Jeffcott's 1000× impeller loss: a pad film falls from
    open (more than half its clearance) to closed within one step.  At 2 µs the same run
    reaches a resolved contact (the next test), so the 5 µs stop was numerical."""
    model = stop_on_contact(load_model(resolve_model("jeffcott")))
    sim = Simulation(model, impeller_loss(model), method="rk4", dt=5e-6)
    with pytest.raises(SimulationFailure) as exc:
        sim.advance(int(round(0.1 / 5e-6)))
    ev = exc.value.event
    assert ev.kind == "unstable_step" and ev.element == "pad" and ev.dt == 5e-6
    pad_clearance = model.supports[0].tilting_pad.pad_clearance
    assert ev.film_before - ev.min_film > 0.5 * pad_clearance
    assert "the step is too large" in ev.describe()


@pytest.mark.parametrize(("method", "dt"), [("rk4", 2e-6), ("rosw", 1e-4)])
def test_contact_is_raised_with_location_and_valid_partial_data(method, dt):
    model = stop_on_contact(load_model(resolve_model("jeffcott")))
    sim = Simulation(model, impeller_loss(model), method=method, dt=dt)
    with pytest.raises(SimulationFailure) as exc:
        sim.advance(int(round(0.1 / dt)))
    ev = exc.value.event
    assert ev.support in {"left", "right"} and ev.element == "pad" and 1 <= ev.pad <= 4
    assert 0.01 < ev.time < 0.1
    assert ev.kind == "contact" and ev.min_film <= 0.0
    part = exc.value.partial
    assert part.n > 0 and all(np.all(np.isfinite(v)) for v in part.data.values())
    assert part.times[-1] < ev.time
    with pytest.raises(SimulationFailure):
        sim.advance(1)
    sim.reset()
    assert sim.advance(5).n == 5


@pytest.mark.parametrize(("method", "dt"), [("rk4", 2e-6), ("rosw", 1.0 / 6400.0)])
def test_contact_as_a_state_carries_the_run_on(method, dt):
    # the same impeller loss with contact as a state (the shipped default): the pad that
    # closed rides on its lining, the run goes on and the films stay finite; the ground
    # truth says which films touched, for how long and from when
    model = load_model(resolve_model("jeffcott"))
    assert model.supports[0].tilting_pad.contact is not None
    sim = Simulation(model, impeller_loss(model), method=method, dt=dt)
    chunk = sim.advance(int(round(0.1 / dt)))
    h = chunk.data["pads"][4::5]
    cp = model.supports[0].tilting_pad.pad_clearance
    touch = FILM_FLOOR * cp                     # the surfaces touch there (threshold 0)
    assert h.min() < touch                      # in contact for a while …
    assert 0 < np.mean(h < touch) < 0.5         # … not for the whole run
    assert np.all(h > -cp)
    assert all(np.all(np.isfinite(v)) for v in chunk.data.values())
    films = chunk_truth(chunk, sim, 0, chunk.n)["films"]
    names = [f"{s}/pad{k}" for s in ("left", "right") for k in (1, 2, 3, 4)]
    touched = [i for i in range(h.shape[0]) if np.any(h[i] <= touch)]
    assert [c["film"] for c in films["contacts"]] == [names[i] for i in touched]
    for c, i in zip(films["contacts"], touched, strict=True):
        assert c["fraction"] == pytest.approx(np.mean(h[i] <= touch))
        assert c["first"] == chunk.times[np.argmax(h[i] <= touch)] > 0.01
        assert c["min_film"] == h[i].min()
    assert films["pad_contact_fraction"] == pytest.approx(np.mean(np.any(h <= touch, axis=0)))


@pytest.mark.slow
def test_jeffcott_rk4_step_is_converged_by_halving():
    # the first 10 ms from the static equilibrium: the unloaded pads settle onto their films
    # (the stiffest motion of the model); RK4 at the model's step against half of it
    model = load_model(resolve_model("jeffcott"))
    runs = [Simulation(model, method="rk4", dt=dt).advance(round(0.01 / dt))
            for dt in (model.dt, model.dt / 2)]
    for group in ("probes", "pads"):
        coarse, fine = runs[0].data[group], runs[1].data[group][:, ::2]
        assert np.max(np.abs(coarse - fine)) <= 1e-6 * np.max(np.abs(fine)), group


def test_probe_noise_is_seeded_and_chunk_invariant():
    model = replace(load_model(resolve_model("jeffcott")), probe_noise=1e-6)
    a = Simulation(model, method="rosw", dt=1e-4, seed=7)
    parts = Chunk.concatenate([a.advance(13), a.advance(40)])
    b = Simulation(model, method="rosw", dt=1e-4, seed=7)
    whole = b.advance(53)
    c = Simulation(model, method="rosw", dt=1e-4, seed=8).advance(53)
    assert np.array_equal(parts.data["probes"], whole.data["probes"])
    assert not np.array_equal(c.data["probes"], whole.data["probes"])
    assert np.array_equal(c.data["journal"], whole.data["journal"])  # noise only on probes


def test_output_stage_is_chunk_invariant(compressor_sfd):
    def run(sizes):
        sim = Simulation(compressor_sfd, method="rosw")
        st = OutputStage(sim, 25600.0)
        return Chunk.concatenate([st.process(sim.advance(n)) for n in sizes])

    a, b = run([32]), run([5, 11, 16])
    assert a.n == b.n > 0
    for g in a.data:
        assert np.array_equal(a.data[g], b.data[g])
    assert a.first_index == 0 and a.dt == 1 / 25600.0


def test_resampler_passband_and_anti_aliasing():
    fs_in, fs_out = 125000.0, 25600.0
    t = np.arange(40000) / fs_in
    r_pass = Resampler(1, 1 / fs_in, fs_out / fs_in)
    r_stop = Resampler(1, 1 / fs_in, fs_out / fs_in)
    f_pass, f_stop = 2000.0, 20000.0  # below 0.4 fs_out; above the output Nyquist
    r_pass.push(0, np.sin(2 * np.pi * f_pass * t)[None, :])
    r_stop.push(0, np.sin(2 * np.pi * f_stop * t)[None, :])
    to = np.arange(2000, 7000) / fs_out
    yp = r_pass.take(to)[0]
    ys = r_stop.take(to)[0]
    assert np.abs(yp - np.sin(2 * np.pi * f_pass * to)).max() < 1e-3
    assert np.abs(ys).max() < 1e-3  # alias rejected by > 60 dB


def harmonic_fit(t, x, omega):
    A = np.column_stack([np.cos(omega * t), np.sin(omega * t), np.ones_like(t)])
    a, b, _ = np.linalg.lstsq(A, x, rcond=None)[0]
    return a - 1j * b  # x = Re(X e^{jΩt})


@pytest.mark.slow
def test_small_unbalance_orbit_matches_linear_response_from_coefficients():
    model = load_model(resolve_model("compressor8_tpb"))
    model = replace(model, unbalance=unbalance_scaled(model.unbalance, 0.25))
    sim = Simulation(model, method="rosw")
    sim.advance(int(round(0.9 / sim.dt)))
    c = sim.advance(int(round(0.1 / sim.dt)))
    om = model.speed
    nl = np.array([harmonic_fit(c.times, x, om) for x in c.data["probes"]])
    # linear model: the same rotor on the 8 synchronously reduced coefficients per bearing
    coef = {b.support: b for b in bearing_coefficients(RotorSystem(model))}
    lin_sup = tuple(Support(s.name, linear=LinearBearing(
        s.node, *coef[s.name].K.ravel(), *coef[s.name].C.ravel())) for s in model.supports)
    lin_model = replace(model, supports=lin_sup)
    lsys = RotorSystem(lin_model, unbalance_nodes=tuple(u.node for u in model.unbalance))
    A = system_jacobian(lsys, np.zeros(lsys.n_y), om)
    S = lsys.arrays
    G = np.zeros(lsys.n_y, complex)
    for i, u in enumerate(model.unbalance):
        f = u.magnitude * om**2 * np.exp(1j * u.phase)
        G[lsys.n_u:lsys.n_u + lsys.n_q] += S.Bu[:, 2 * i] * f + S.Bu[:, 2 * i + 1] * (-1j * f)
    Y = np.linalg.solve(1j * om * np.eye(len(A)) - A, G)
    us = lsys.basis.T @ Y[:lsys.n_q]
    lin = np.array([math.cos(p.angle) * us[4 * p.node] + math.sin(p.angle) * us[4 * p.node + 1]
                    for p in model.probes])
    assert np.max(np.abs(nl - lin)) / np.max(np.abs(lin)) < 0.02


@pytest.mark.slow
def test_core_imports_nothing_from_ros():
    code = (
        "import sys\n"
        "for m in ('rclpy', 'std_msgs', 'sensor_msgs', 'diagnostic_msgs', 'rosgraph_msgs'):\n"
        "    sys.modules[m] = None\n"
        "import rotor_sim_ros.core.simulation, rotor_sim_ros.core.output, "
        "rotor_sim_ros.core.linearize, rotor_sim_ros.core.modelfile, "
        "rotor_sim_ros.core.scenariofile, rotor_sim_ros.core.run, rotor_sim_ros.core.worker\n"
        "from rotor_sim_ros.core.warmup import tiny_model\n"
        "from rotor_sim_ros.core.simulation import Simulation\n"
        "print(Simulation(tiny_model(), method='rosw').advance(3).n)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=300, check=True)
    assert out.stdout.strip() == "3"


RUN_SNIPPET = (
    "import numpy as np, os, sys, rotor_sim_ros\n"
    "assert rotor_sim_ros.__file__.startswith(os.environ.get('EXPECT_PACKAGE', '')), "
    "rotor_sim_ros.__file__\n"
    "from rotor_sim_ros.core.warmup import tiny_model\n"
    "from rotor_sim_ros.core.simulation import Simulation\n"
    "s = Simulation(tiny_model(), method=sys.argv[1])\n"
    "c = s.advance(int(sys.argv[2]))\n"
    "np.save(sys.argv[3], np.vstack([c.data['probes'], c.data['pads'], c.data['dampers']]))\n")


def run_kernel_process(tmp_path, name, env_extra, method="rosw", steps=30):
    env = dict(os.environ, **env_extra)
    out = tmp_path / f"{name}.npy"
    subprocess.run([sys.executable, "-c", RUN_SNIPPET, method, str(steps), str(out)], env=env,
                   timeout=900, check=True, capture_output=True, cwd=tmp_path)
    return np.load(out)


def cache_files(cache):
    return {p.relative_to(cache): p.stat().st_mtime_ns for p in cache.rglob("*") if p.is_file()}


@pytest.mark.slow
def test_cached_kernels_equal_fresh_compilation_and_python(tmp_path):
    """Fresh compilation and cached kernels give the same numbers bit for bit (no ``reassoc``
    in the fast-math flags, core/_jit.py), and so does a copy of the package installed
    elsewhere, which loads the same cache instead of compiling again."""
    cache = tmp_path / "numba_cache"
    fresh = run_kernel_process(tmp_path, "fresh", {"NUMBA_CACHE_DIR": str(cache)})
    assert any(cache.rglob("*.nbi"))
    files = cache_files(cache)
    cached = run_kernel_process(tmp_path, "cached", {"NUMBA_CACHE_DIR": str(cache)})
    assert np.array_equal(fresh, cached)
    copy = tmp_path / "elsewhere"
    shutil.copytree(Path(rotor_sim_ros.__file__).parent, copy / "rotor_sim_ros",
                    ignore=shutil.ignore_patterns("__pycache__"))
    moved = run_kernel_process(tmp_path, "moved", {"NUMBA_CACHE_DIR": str(cache),
                                                   "PYTHONPATH": str(copy),
                                                   "EXPECT_PACKAGE": str(copy)})
    assert np.array_equal(fresh, moved)
    assert cache_files(cache) == files, "the copy compiled its kernels again"
    python = run_kernel_process(tmp_path, "python", {"NUMBA_DISABLE_JIT": "1"}, steps=3)
    assert np.allclose(python, fresh[:, :3], rtol=1e-9, atol=1e-12 * np.abs(fresh).max())


def test_housing_mounted_probe_reads_the_journal_relative_to_the_damper_housing(compressor_sfd):
    from rotor_sim_ros.core.model import Probe

    probes = compressor_sfd.probes + (
        Probe("left_rel_x", 4, math.pi / 4, mount="housing", support="left"),)
    sim = Simulation(replace(compressor_sfd, probes=probes), method="rosw")
    c = sim.advance(64)
    names = [ch.name for ch in sim.channels["probes"]]
    casing = c.data["probes"][names.index("left_x")]
    relative = c.data["probes"][names.index("left_rel_x")]
    dnames = [ch.name for ch in sim.channels["dampers"]]
    hx = c.data["dampers"][dnames.index("left_housing_x")]
    hy = c.data["dampers"][dnames.index("left_housing_y")]
    housing_reading = math.cos(math.pi / 4) * hx + math.sin(math.pi / 4) * hy
    assert np.abs(housing_reading).max() > 1e-6  # the housing moves (it sinks)
    assert np.allclose(relative, casing - housing_reading, rtol=0, atol=1e-12)
