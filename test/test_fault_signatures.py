"""Each shipped fault's signature, computed from the raw probe data (not from the labels).

The compressor at 8000 rpm runs each shipped fault scenario with the fast method, and the same
run without its faults is the healthy reference; amplitudes are Hann-windowed spectral peaks of
a probe at the orders of the running speed.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from rotor_sim_ros import paths
from rotor_sim_ros.core.ground_truth import chunk_truth, whirl_direction
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.rub import Stator
from rotor_sim_ros.core.scenariofile import load_scenario
from rotor_sim_ros.core.simulation import Simulation
from rotor_sim_ros.monitoring import ConditionMonitor, MonitorConfig, ProbeSetup

pytestmark = pytest.mark.slow


def run(name, t_end=None, healthy=False, model_change=None, scenario_change=None):
    sc = load_scenario(paths.resolve_scenario(name), paths.resolve_model)
    if healthy:
        sc = replace(sc, faults=())
    if scenario_change:
        sc = scenario_change(sc)
    model = load_model(sc.model)
    if model_change:
        model = model_change(model)
    sim = Simulation(model, sc, method="rosw")
    chunk = sim.advance(int(round((t_end or sc.duration) / sim.dt)))
    return sim, chunk


def order_amplitude(chunk, channel, t0, t1, order, speed):
    """Peak of the Hann spectrum of ``channel`` (probes) near ``order`` × the speed, m."""
    sel = (chunk.times >= t0) & (chunk.times < t1)
    x = chunk.data["probes"][channel][sel]
    x = x - x.mean()
    w = np.hanning(x.size)
    spec = np.abs(np.fft.rfft(x * w)) * 2 / w.sum()
    f = np.fft.rfftfreq(x.size, chunk.dt)
    k = int(np.argmin(np.abs(f - order * speed / (2 * math.pi))))
    return float(spec[max(k - 2, 0):k + 3].max())


def test_partial_rub_adds_a_half_order_component():
    # running at 2.6 times the first critical (above twice it, below three times): ½X
    sim, chunk = run("fault_rub_partial")
    _, healthy = run("fault_rub_partial", healthy=True)
    om = sim.model.speed
    rub = order_amplitude(chunk, 0, 0.4, 1.0, 0.5, om)
    assert rub > 0.2 * order_amplitude(chunk, 0, 0.4, 1.0, 1.0, om)  # a fifth of 1X
    assert rub > 20 * order_amplitude(healthy, 0, 0.4, 1.0, 0.5, om)
    # and it is the largest component below 1X
    sel = chunk.times >= 0.4
    x = chunk.data["probes"][0][sel] - chunk.data["probes"][0][sel].mean()
    w = np.hanning(x.size)
    spec = np.abs(np.fft.rfft(x * w))
    f = np.fft.rfftfreq(x.size, chunk.dt) / (om / (2 * math.pi))
    band = (f > 0.1) & (f < 0.95)
    assert f[band][np.argmax(spec[band])] == pytest.approx(0.5, abs=0.01)
    truth = chunk_truth(chunk, sim, chunk.first_index, chunk.n)
    (fault,) = truth["faults"]
    assert fault["kind"] == "rub" and fault["severity"] == 1.0
    assert 0.05 < fault["contact_fraction"] < 0.5      # one touch per revolution


def _with_stator(stator):
    def change(sc):
        (rub,) = sc.faults
        return replace(sc, faults=(replace(rub, model=replace(rub.model, stator=stator)),))
    return change


def test_a_stiff_stator_ring_converges_to_the_rigid_ring():
    """A flexible stator mounted 100 times stiffer than the contact gives the rigid ring's
    partial rub (the series stiffness is 1 % lower); a soft mount takes the ½X down."""
    om = load_model(paths.resolve_model("compressor8_tpb")).speed
    amps = {}
    for label, ring in (("rigid", None), ("stiff", Stator(5.0, 3e10, 1e3)),
                        ("soft", Stator(5.0, 3e7, 1e3))):
        _, chunk = run("fault_rub_partial", t_end=0.7, scenario_change=_with_stator(ring))
        amps[label] = [order_amplitude(chunk, 0, 0.4, 0.7, order, om) for order in (0.5, 1.0)]
    assert amps["stiff"][0] == pytest.approx(amps["rigid"][0], rel=0.05)
    assert amps["stiff"][1] == pytest.approx(amps["rigid"][1], rel=0.01)
    assert amps["soft"][0] < 0.5 * amps["rigid"][0]


def test_the_fft_nodes_half_order_vector_sees_the_partial_rub():
    # the monitoring code of the FFT node (and of rotor-sim monitor) on the same runs
    def half_x(chunk, model):
        probes = ProbeSetup(tuple(p.name for p in model.probes),
                            tuple(math.degrees(p.angle) for p in model.probes),
                            ((0, 1), (2, 3)))
        monitor = ConditionMonitor(MonitorConfig(), probes, ("shaft_angle", "shaft_speed"),
                                   chunk.dt)
        results = monitor.push_probes(0, chunk.first_index, chunk.dt, chunk.data["probes"])
        results += monitor.push_keyphasor(0, chunk.first_index, chunk.dt,
                                          chunk.data["keyphasor"])
        last = results[-1]
        return last.vectors.amplitude[0, last.vectors.orders.index(0.5)], last
    more = lambda sc: replace(sc, duration=1.8)  # noqa: E731
    sim, chunk = run("fault_rub_partial", t_end=1.8, scenario_change=more)
    _, healthy = run("fault_rub_partial", t_end=1.8, healthy=True, scenario_change=more)
    rub, last = half_x(chunk, sim.model)
    ref, _ = half_x(healthy, sim.model)
    assert last.block_t_start > 0.3                 # a block after the rub engaged
    assert rub > 20 * ref and rub > 0.1 * last.vectors.amplitude[0, 1]


def test_full_rub_with_high_friction_whirls_backward():
    # from the raw probe pair of the left bearing (X at 45°, Y at 135°): the orbit's sense
    sim, chunk = run("fault_rub_full", t_end=0.4)
    sel = chunk.times > 0.25
    x, y = chunk.data["probes"][0][sel], chunk.data["probes"][1][sel]
    assert whirl_direction(x, y, chunk.dt, sim.model.speed) == "backward"
    # forward before the rub
    early = chunk.times < 0.1
    x, y = chunk.data["probes"][0][early], chunk.data["probes"][1][early]
    assert whirl_direction(x, y, chunk.dt, sim.model.speed) == "forward"


def test_misalignment_2x_grows_with_the_offset():
    sim, chunk = run("fault_misalignment")
    _, healthy = run("fault_misalignment", healthy=True)
    om = sim.model.speed
    half = order_amplitude(chunk, 0, 0.6, 0.8, 2.0, om)      # severity 0.4–0.6
    full = order_amplitude(chunk, 0, 1.3, 1.5, 2.0, om)      # severity 1
    assert full > 50 * order_amplitude(healthy, 0, 1.3, 1.5, 2.0, om)
    # the rotating force grows linearly with the offset, so does the 2X response
    assert full / half == pytest.approx(1.0 / 0.5, rel=0.2)
    # and the coupling's static pull moves the probes' DC reading
    sel = chunk.times > 1.3
    assert abs(chunk.data["probes"][0][sel].mean() - healthy.data["probes"][0][sel].mean()) \
        > 1e-6


def test_growing_crack_raises_2x_and_3x():
    sim, chunk = run("fault_crack_growth")
    _, healthy = run("fault_crack_growth", healthy=True)
    om = sim.model.speed
    for order in (2.0, 3.0):
        early = order_amplitude(chunk, 0, 0.6, 0.9, order, om)
        late = order_amplitude(chunk, 0, 2.2, 2.5, order, om)
        assert late > 1.5 * early
        assert late > 5 * order_amplitude(healthy, 0, 2.2, 2.5, order, om)


def test_slow_roll_runout_of_a_bow_is_the_bow():
    # at 300 rpm, far below the first critical, the bowed rotor runs bent: its 1X at mid-span
    # is the bow there, a half-sine between the bearings, turned to the rotor
    def slow(sc):
        return replace(sc, start_speed=300 * math.pi / 30,
                       faults=(replace(sc.faults[0], model=replace(sc.faults[0].model,
                                                                     drift=0.0)),))

    mid = 15
    sim, chunk = run("fault_thermal_bow", t_end=1.5, scenario_change=slow,
                     model_change=lambda m: replace(m, gravity=0.0, unbalance=(),
                                                    record_nodes=(mid,)))
    bow = sim.faults[0].model
    z = np.asarray(sim.model.rotor.nodes_z)
    expected = bow.amplitude * math.sin(math.pi * (z[mid] - z[bow.span[0]])
                                        / (z[bow.span[1]] - z[bow.span[0]]))
    sel = chunk.times > 1.0           # 1.8 time constants: 84 % grown at 1.0 s, 93 % at 1.5
    x = chunk.data["nodes"][0][sel]
    grow = 1 - np.exp(-(chunk.times[sel] - 0.1) / bow.time_constant)
    phi = chunk.data["keyphasor"][0][sel]
    fit = np.linalg.lstsq(np.column_stack([grow * np.cos(phi + bow.angle),
                                           np.ones_like(phi)]), x, rcond=None)[0]
    assert fit[0] == pytest.approx(expected, rel=0.03)
