"""Oil whirl and whip of the Jeffcott rotor on plain bearings (``jeffcott_plain``).

The linear side comes from the project's own modal analysis (log decrement of the least
stable mode with the bearings' exact film derivatives); the nonlinear side from the raw probe
signals of simulations (FFT of the left bearing's ``x`` probe, a Hann window, the peak's
frequency interpolated between bins), never from the ground truth's labels:

* the threshold: the log decrement of the first forward mode crosses zero (bisected to
  0.2 %, 70.55 Hz); that mode's frequency there over the running speed, the whirl frequency
  ratio, is in [0.40, 0.50] (0.453);
* the onset in dwells: at 4 % below the threshold the whirl left by the start transient
  decays (by a third in 1.5 s), at 4 % above it grows (by half);
* the run-up (``fault_oil_whip``): the whirl decays until the speed reaches the threshold and
  grows past it, so the window of its smallest amplitude gives the onset speed, within 5 % of
  the threshold (measured 0.03 %) at a whirl frequency ratio in [0.40, 0.50] (0.452); past
  the onset, above twice the first forward critical speed, the whirl keeps one frequency
  within 1 % (measured 0.4 %) while the speed rises by 12 %: it is locked (whip) on the first
  forward critical, between its value on the films' linearisation (31.5 Hz) and on rigid
  supports (34.0 Hz); after the trip it dies out;
* the ground truth reports the least stable mode at the current speed, as the modal analysis;
* a two-lobe bearing preloaded 0.5 is stable 5 % above the plain bearing's threshold.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from test_modelfile import model_path, raw

from rotor_sim_ros.core.ground_truth import chunk_truth
from rotor_sim_ros.core.linearize import campbell, modal_analysis
from rotor_sim_ros.core.modelfile import load_model, model_from_dict
from rotor_sim_ros.core.rotor import Rotor
from rotor_sim_ros.core.scenariofile import load_scenario
from rotor_sim_ros.core.simulation import Simulation
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.messages.ground_truth import truth_text, unpack_truth
from rotor_sim_ros.paths import resolve_model, resolve_scenario
from rotor_sim_ros.tools.export import truth_table

MODEL = "jeffcott_plain"


def least_stable(system: RotorSystem, speed: float) -> tuple[float, float]:
    """(log decrement, damped frequency rad/s) of the least stable mode at ``speed``."""
    m = modal_analysis(system, speed, n_modes=6)
    i = int(np.argmin(m.log_decrement))
    assert m.whirl[i] == "forward" and m.kind[i] == "rotor"
    return float(m.log_decrement[i]), float(m.frequency[i])


def threshold(system: RotorSystem, lo: float, hi: float, rel: float = 2e-3) -> float:
    """Speed (rad/s) where the least stable log decrement crosses zero, by bisection."""
    assert least_stable(system, lo)[0] > 0.0 > least_stable(system, hi)[0]
    while hi - lo > rel * lo:
        mid = 0.5 * (lo + hi)
        if least_stable(system, mid)[0] > 0.0:
            lo = mid
        else:
            hi = mid
    return hi


@pytest.fixture(scope="module")
def linear():
    """The model, its threshold speed and whirl frequency there, its first forward critical
    on the films and on rigid supports (rad/s)."""
    model = load_model(resolve_model(MODEL))
    system = RotorSystem(model, basis="craig_bampton", max_frequency=2 * math.pi * 2000)
    w_th = threshold(system, 2 * math.pi * 60, 2 * math.pi * 90)
    _, w_whirl = least_stable(system, w_th)
    cb = campbell(system, 2 * math.pi * np.linspace(20.0, 40.0, 11), n_modes=6)
    crit = cb.critical_speeds(1.0, "forward")
    rigid = rigid_support_critical(model.rotor, [s.node for s in model.supports])
    return model, w_th, w_whirl, float(crit[0]), rigid


def rigid_support_critical(rotor: Rotor, nodes: list[int]) -> float:
    """First bending natural frequency (rad/s) of the shaft pinned at ``nodes`` (x plane)."""
    M, K, _, _ = rotor.matrices()
    keep = [i for i in range(0, rotor.n_dof, 4) if i // 4 not in nodes]
    keep += [i for i in range(3, rotor.n_dof, 4)]   # the x plane's rotation θy
    keep = sorted(keep)
    w2 = np.linalg.eigvals(np.linalg.solve(M[np.ix_(keep, keep)], K[np.ix_(keep, keep)]))
    return float(np.sqrt(np.min(w2.real)))


def spectrum(x: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided amplitude spectrum (m) of ``x`` with a Hann window."""
    w = np.hanning(x.size)
    X = 2.0 * np.abs(np.fft.rfft((x - x.mean()) * w)) / w.sum()
    return np.fft.rfftfreq(x.size, dt), X


def subsynchronous_peak(x: np.ndarray, dt: float, running_hz: float) -> tuple[float, float]:
    """(frequency Hz, amplitude m) of the largest component between 0.2X and 0.8X.

    The frequency between bins by the parabola through the peak's log amplitudes (a Hann
    window's peak is near-Gaussian: a small fraction of a bin).
    """
    f, X = spectrum(x, dt)
    band = (f > 0.2 * running_hz) & (f < 0.8 * running_hz)
    k = int(np.argmax(np.where(band, X, 0.0)))
    a, b, c = np.log(X[k - 1:k + 2])
    shift = 0.5 * (a - c) / (a - 2.0 * b + c)
    return float(f[k] + shift * (f[1] - f[0])), float(X[k])


def test_threshold_and_whirl_ratio_of_the_modal_analysis(linear):
    model, w_th, w_whirl, w_crit, w_rigid = linear
    ratio = w_whirl / w_th
    assert 0.40 <= ratio <= 0.50
    # the unstable mode is the first forward critical's, the threshold near twice it
    assert w_crit < w_whirl < w_rigid
    assert 1.8 < w_th / w_crit < 2.5


def dwell(model, speed: float, seconds: float) -> tuple[np.ndarray, float]:
    sim = Simulation(replace(model, speed=speed), method="rosw")
    c = sim.advance(int(round(seconds / sim.dt)))
    return c.data["probes"][0], sim.dt


@pytest.mark.slow
def test_onset_within_four_percent_of_the_linear_threshold(linear):
    model, w_th, _, _, _ = linear
    grow = {}
    for factor in (0.96, 1.04):
        x, dt = dwell(model, factor * w_th, 3.0)
        hz = factor * w_th / (2 * math.pi)
        n = int(round(1.0 / dt))
        early = subsynchronous_peak(x[n // 2:3 * n // 2], dt, hz)[1]
        late = subsynchronous_peak(x[-n:], dt, hz)[1]
        grow[factor] = (early, late)
    below, above = grow[0.96], grow[1.04]
    assert below[1] < 0.9 * below[0]             # the whirl dies out below the threshold
    assert above[1] > 1.1 * above[0]             # and grows above it


@pytest.mark.slow
def test_runup_onset_whirl_ratio_and_whip_lock_from_the_probe_spectra(linear):
    model, w_th, _, w_crit, w_rigid = linear
    sc = load_scenario(resolve_scenario("fault_oil_whip"), resolve_model)
    runup, trip = (e.time for e in sc.events)
    sim = Simulation(load_model(sc.model), sc, method="rosw")
    c = sim.advance(int(round(sc.duration / sim.dt)))
    x, dt, t = c.data["probes"][0], sim.dt, c.times
    speed = c.data["keyphasor"][1]
    n = int(round(1.0 / dt))
    rows = []                       # (window start s, speed rad/s, whirl rad/s, amplitude m)
    for i0 in range(0, x.size - n + 1, n // 4):
        seg = slice(i0, i0 + n)
        w = float(speed[seg].mean())
        f_sub, a_sub = subsynchronous_peak(x[seg], dt, w / (2 * math.pi))
        rows.append((t[i0], w, 2 * math.pi * f_sub, a_sub))
    rows = np.array(rows)
    ramp = rows[(rows[:, 0] >= runup) & (rows[:, 0] + 1.0 <= trip)]
    # onset: the whirl left by the start decays until the threshold and grows past it
    k = int(np.argmin(ramp[:, 3]))
    onset = ramp[k, 1]
    assert abs(onset - w_th) <= 0.05 * w_th
    assert 0.40 <= ramp[k, 2] / onset <= 0.50
    assert ramp[-1, 3] >= 2.0 * ramp[k, 3]
    # whip: past twice the first forward critical the whirl keeps one frequency, the
    # critical's (between the critical on the films and on rigid supports), while the speed
    # rises; tracking the speed at a fixed ratio would move it as much as the speed
    whip = ramp[k:]
    assert np.all(whip[:, 1] > 2.0 * w_crit)
    assert np.ptp(whip[:, 1]) >= 0.06 * whip[:, 1].mean()
    assert np.ptp(whip[:, 2]) <= 0.01 * whip[:, 2].mean()
    assert w_crit < whip[:, 2].mean() < w_rigid
    # after the trip the speed falls below the threshold and the whirl dies out
    assert rows[-1, 1] < w_th and rows[-1, 3] < 0.5 * rows[:, 3].max()


def test_ground_truth_reports_the_stability_at_the_current_speed(linear):
    """The truth says what the simulator knows: the least stable mode at the chunk's speed."""
    model, w_th, _, _, _ = linear
    for factor, unstable in ((0.95, False), (1.05, True)):
        sim = Simulation(replace(model, speed=factor * w_th), method="rosw")
        c = sim.advance(int(round(0.05 / sim.dt)))
        truth = chunk_truth(c, sim, 0, c.n)
        st = truth["stability"]
        assert truth["healthy"] and truth["faults"] == []   # no fault: an unstable machine
        assert st["unstable"] is unstable and (st["log_decrement"] < 0.0) is unstable
        assert st["whirl"] == "forward"
        assert 0.40 <= st["whirl_ratio"] <= 0.50
        delta, w = least_stable(sim.system, factor * w_th)
        assert st["frequency"] == pytest.approx(w / (2 * math.pi), rel=0.01)
        assert st["log_decrement"] == pytest.approx(delta, abs=0.01)
        message = unpack_truth(truth_text(truth, 0, sim.dt))
        assert message["stability"] == st
        table = truth_table([message])
        assert table["stability_log_decrement"][0] == st["log_decrement"]
        assert table["stability_frequency_Hz"][0] == st["frequency"]
    sim = Simulation(load_model(resolve_model("jeffcott_linear")), method="rosw")
    c = sim.advance(10)
    assert chunk_truth(c, sim, 0, c.n)["stability"] is None


def test_a_preloaded_two_lobe_bearing_is_stable_where_the_plain_one_whips(linear):
    """The remedy of the textbook (Childs 1993; Someya 1989's tables): lobes preloaded towards
    the journal stiffen the film at its centre and raise the threshold."""
    model, w_th, _, _, _ = linear
    d = raw(model_path(MODEL))
    bearing = {k: v for k, v in d["supports"][0]["bearing"].items()
               if k not in ("grooves_deg", "groove_width_deg")}
    for s in d["supports"]:
        s["type"], s["bearing"] = "two_lobe", dict(bearing, preload=0.5)   # grooves at 0°, 180°
    lobed = model_from_dict(d, "two_lobe")
    speed = 1.05 * w_th
    plain = RotorSystem(model, basis="craig_bampton", max_frequency=2 * math.pi * 2000)
    two_lobe = RotorSystem(lobed, basis="craig_bampton", max_frequency=2 * math.pi * 2000)
    assert least_stable(plain, speed)[0] < 0.0 < least_stable(two_lobe, speed)[0]
