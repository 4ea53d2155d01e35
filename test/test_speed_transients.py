"""Speed transients: slow roll, run-up, windage coast-down; modes told apart; the critical speed."""

import math

import numpy as np
import pytest

from rotor_sim_ros.core.equilibrium import static_equilibrium
from rotor_sim_ros.core.linearize import (
    Campbell,
    campbell,
    energy_shares,
    modal_analysis,
    refine_critical_speed,
)
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.output import OutputStage
from rotor_sim_ros.core.scenario import check_scenario
from rotor_sim_ros.core.scenariofile import load_scenario, scenario_from_dict
from rotor_sim_ros.core.schema import ModelFileError
from rotor_sim_ros.core.simulation import Simulation
from rotor_sim_ros.core.speed import SpeedSegment, speed_at
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.monitoring.diagnostic_data import bode_peak, order_track
from rotor_sim_ros.paths import resolve_model, resolve_scenario

RPM = 2 * math.pi / 60


def test_windage_coast_down_follows_its_law():
    """Ω̇ = −kΩ²: Ω = Ω0/(1 + kΩ0τ), φ = ln(1 + kΩ0τ)/k; the kernel agrees with the class."""
    k, w0, w1 = 1e-3, 800.0, 100.0
    seg = SpeedSegment.coast_down(2.0, 5.0, w0, k, w1)
    assert seg.t_end == pytest.approx(2.0 + (1 / w1 - 1 / w0) / k)
    t = np.linspace(2.0, seg.t_end + 1.0, 4001)
    phi, om, acc = seg.state(t)
    inside = t <= seg.t_end
    np.testing.assert_allclose(acc[inside], -k * om[inside] ** 2)
    np.testing.assert_allclose(np.gradient(om[inside], t[inside])[5:-5], acc[inside][5:-5],
                               rtol=1e-3)
    # φ is the integral of Ω (trapezoid rule against the closed form)
    integral = 5.0 + np.concatenate([[0], np.cumsum(0.5 * (om[1:] + om[:-1]) * np.diff(t))])
    np.testing.assert_allclose(phi, integral, rtol=1e-6)
    assert om[-1] == w1 and acc[-1] == 0.0
    ctrl = seg.array()
    for ti in (2.0, 3.3, seg.t_end - 1e-9, seg.t_end + 0.5):
        np.testing.assert_allclose(speed_at(ti, ctrl), [float(v) for v in seg.state(ti)],
                                   rtol=1e-12)
    np.testing.assert_allclose(seg.time_of_angle(phi - 5.0), t - 2.0, atol=1e-9)
    ramp = SpeedSegment(0.0, 0.0, 30.0, 100.0, 8.0, 830.0)
    tr = np.linspace(0.0, 10.0, 101)
    np.testing.assert_allclose(ramp.time_of_angle(ramp.state(tr)[0]), tr, atol=1e-9)
    with pytest.raises(ValueError, match="coast-down"):
        SpeedSegment.coast_down(0.0, 0.0, 100.0, k, 200.0)


def _scenario(**changes):
    d = {"format": "rotor_sim_ros/scenario/1", "name": "t", "model": "jeffcott",
         "duration": 0.3, "start": {"speed_rpm": 3000.0},
         "events": [{"time": 0.05, "name": "trip",
                     "coast_down": {"speed_rpm": 1500.0, "windage": 2e-2}}]}
    d.update(changes)
    return scenario_from_dict(d, "t.yaml", resolve_model=resolve_model)


def test_scenario_start_and_coast_down_fields_are_read_and_checked():
    s = _scenario()
    assert s.start_speed == pytest.approx(3000 * RPM)
    assert s.events[0].coast_down == pytest.approx((1500 * RPM, 2e-2))
    with pytest.raises(ModelFileError, match=r"events\[0\].coast_down.speed .*must be below"):
        _scenario(start={"speed_rpm": 1000.0})
    with pytest.raises(ModelFileError, match="set_speed or coast_down, not both"):
        _scenario(events=[{"time": 0.1, "name": "x", "set_speed": {"speed": 50.0, "rate": 1.0},
                           "coast_down": {"speed": 10.0, "windage": 1e-3}}])
    with pytest.raises(ModelFileError, match=r"coast_down.windage = -1.*must be > 0"):
        _scenario(events=[{"time": 0.1, "name": "x",
                           "coast_down": {"speed": 10.0, "windage": -1.0}}])
    with pytest.raises(ModelFileError, match="start: unknown key 'rpm'"):
        _scenario(start={"rpm": 300.0})
    shipped = load_scenario(resolve_scenario("runup_coastdown"), resolve_model)
    assert shipped.start_speed == pytest.approx(300 * RPM)
    check_scenario(shipped, load_model(resolve_model("compressor8_tpb")))


def test_simulation_starts_at_the_scenario_speed_and_coasts_down():
    model = load_model(resolve_model("jeffcott"))
    scenario = _scenario()
    sim = Simulation(model, scenario, method="rosw")
    assert sim.speed == pytest.approx(3000 * RPM)
    eq = static_equilibrium(sim.system, speed=3000 * RPM)
    np.testing.assert_allclose(sim.equilibrium.state, eq.state)
    stage = OutputStage(sim, sample_rate=5000.0)
    chunks = [stage.process(sim.advance(round(0.05 / sim.dt))) for _ in range(6)]
    times = np.concatenate([c.times for c in chunks])
    phi, omega = np.concatenate([c.data["keyphasor"] for c in chunks], axis=1)[:2]
    w0, k = 3000 * RPM, 2e-2
    np.testing.assert_allclose(omega[times <= 0.05], w0)
    # after the trip at 0.05 s: Ω0/(1 + kΩ0(t − 0.05)) down to the 1500 rpm target
    after = times > 0.05
    expected = np.maximum(w0 / (1 + k * w0 * (times[after] - 0.05)), 1500 * RPM)
    np.testing.assert_allclose(omega[after], expected, rtol=1e-9)
    assert omega[-1] == pytest.approx(1500 * RPM)  # reached after (1/Ω1 − 1/Ω0)/k = 0.159 s
    np.testing.assert_allclose(np.gradient(phi, times)[1:-1], omega[1:-1], rtol=2e-3)


def test_slow_roll_films_are_thin():
    """The minimum film at the static equilibrium thins as the speed falls (load capacity
    ∝ μΩ); at the shipped slow roll (300 rpm) the compressor keeps 0.19 of its clearance."""
    model = load_model(resolve_model("compressor8_tpb"))
    sim_films = []
    system = RotorSystem(model)
    cp = model.tilting_pad_supports[0].tilting_pad.pad_clearance
    for rpm in (100.0, 300.0, 1000.0, 8000.0):
        w = rpm * RPM
        eq = static_equilibrium(system, speed=w)
        journal = np.zeros((2, 4))
        for b, s in enumerate(system.arrays.brg_support):
            n = system.support_nodes[s]
            journal[b, :2] = eq.shaft[4 * n:4 * n + 2]
        pads = np.column_stack([eq.pads, np.zeros_like(eq.pads)])
        sim_films.append(system.pad_kernel.evaluate(journal, pads, w).h_min.min() / cp)
    assert all(a < b for a, b in zip(sim_films, sim_films[1:], strict=False))
    assert sim_films[0] < 0.1 < sim_films[1]  # below 100 rpm the film is under 10 % of Cp
    assert sim_films[1] == pytest.approx(0.194, abs=0.01)


def test_pad_modes_are_told_apart_and_listed_once_per_pad():
    """The unloaded pad 1 of each bearing rings on its tilt spring alone: ω_d = √(k/I)·√(1−ζ²)
    with ζ = c/(2√(kI)); two distinct pads at the same frequency, not a forward/backward pair."""
    model = load_model(resolve_model("compressor8_tpb"))
    system = RotorSystem(model)
    modes = modal_analysis(system, n_modes=10)
    pad = model.tilting_pad_supports[0].tilting_pad.pads[0]
    k, c, inertia = pad.rot_stiffness, pad.rot_damping, pad.inertia
    zeta = c / (2 * math.sqrt(k * inertia))
    wd = math.sqrt(k / inertia) * math.sqrt(1 - zeta**2)
    pads = [j for j, kind in enumerate(modes.kind) if kind == "pad"]
    tilt = [j for j in pads if abs(modes.frequency[j] - wd) < 1e-6 * wd]
    assert sorted(modes.location[j] for j in tilt) == ["left/pad1", "right/pad1"]
    assert all(modes.whirl[j] == "none" for j in tilt)
    assert all(modes.damping_ratio[j] == pytest.approx(zeta, rel=1e-6) for j in tilt)
    rotor = [j for j, kind in enumerate(modes.kind) if kind == "rotor"]
    assert rotor and all(modes.whirl[j] in ("forward", "backward") for j in rotor)
    pairs = {(round(modes.frequency[j], 6), modes.location[j], modes.whirl[j])
             for j in range(len(modes.frequency))}
    assert len(pairs) == len(modes.frequency)  # no mode listed twice
    u = np.zeros((system.n_u, 1))
    u[system.pad_index(0), 0] = 1.0
    shares, names = energy_shares(system, u)
    assert names[1] == "left/pad1" and shares[1, 0] == pytest.approx(1.0)


def test_critical_speeds_interpolate_the_1x_crossing():
    speeds = np.linspace(100.0, 600.0, 11)
    f = 200.0 + 0.2 * speeds  # crosses Ω at 250 rad/s
    shape = (speeds.size, 1)
    data = Campbell(speeds, f[:, None], f[:, None], np.ones(shape), np.full(shape, "rotor"),
                    np.full(shape, "forward"))
    np.testing.assert_allclose(data.critical_speeds(), [250.0])
    np.testing.assert_allclose(data.critical_speeds(order=2.0), [200.0 / 1.8])
    assert data.critical_speeds(whirl="backward").size == 0


@pytest.mark.slow
def test_runup_bode_peak_is_at_the_critical_speed_of_modal_analysis():
    """Run-up of the compressor through its first critical: the 1X Bode peak of every probe
    lies within 2 % of the speed where the forward rotor mode's |λ| crosses 1X."""
    model = load_model(resolve_model("compressor8_tpb"))
    scenario = scenario_from_dict(
        {"format": "rotor_sim_ros/scenario/1", "name": "runup", "duration": 4.0,
         "start": {"speed_rpm": 2400.0},
         "events": [{"time": 0.2, "name": "runup",
                     "set_speed": {"speed_rpm": 4000.0, "rate": 50.0}}]},
        "runup.yaml", resolve_model=resolve_model)
    sim = Simulation(model, scenario, method="rosw")
    stage = OutputStage(sim, sample_rate=6400.0)
    parts = [stage.process(sim.advance(round(0.25 / sim.dt))) for _ in range(16)]
    x = np.concatenate([p.data["probes"] for p in parts], axis=1)
    kp = np.concatenate([p.data["keyphasor"] for p in parts], axis=1)
    t = np.arange(x.shape[1]) / 6400.0
    track = order_track(x, kp[0], kp[1], t, (1.0,), 8)
    sweep = campbell(sim.system, np.arange(2400.0, 4001.0, 400.0) * RPM, 10)
    estimate = sweep.critical_speeds()
    assert estimate.size == 1, estimate / RPM
    crit = refine_critical_speed(sim.system, estimate[0], n_modes=10)
    assert crit / RPM == pytest.approx(3130.0, rel=5e-3)
    for c in range(x.shape[0]):
        peak, _ = bode_peak(track, c, 1.0)
        assert peak == pytest.approx(crit, rel=0.02), (peak / RPM, crit / RPM)
