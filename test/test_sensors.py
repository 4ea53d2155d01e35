"""Probe and keyphasor signals as a rack sees them (sensors/rack.py, core/transducer.py)."""

import copy
import math

import numpy as np
import pytest
import scipy.signal

from rotor_sim_ros.core.modelfile import model_from_dict
from rotor_sim_ros.core.schema import ModelFileError, read_yaml
from rotor_sim_ros.core.transducer import (
    Adc,
    Glitch,
    Harmonic,
    KeyphasorTransducer,
    Noise,
    ProximityTransducer,
    Runout,
)
from rotor_sim_ros.paths import resolve_model
from rotor_sim_ros.sensors.rack import (
    NoiseSource,
    api670_runout_limit,
    draw_runout,
    gap_voltage,
    keyphasor_voltage,
    profile,
    quantise,
)

FS = 2000.0


def test_gap_voltage_is_linear_with_the_api_670_sensitivity_and_saturates():
    t = ProximityTransducer(sensitivity_error=0.02)
    x = np.linspace(-1.5e-3, 1.5e-3, 3001)
    v = gap_voltage(t, x, np.zeros_like(x))
    inside = (t.gap - x > t.linear_low) & (t.gap - x < t.linear_high)
    slope = np.polyfit(x[inside], v[inside], 1)[0]
    assert slope == pytest.approx(7.87e3 * 1.02, rel=1e-12)  # 200 mV/mil + 2 %: V/m
    assert v[x == 0.0][0] == pytest.approx(-7.87e3 * 1.02 * 1.27e-3)  # −10.19 V at the DC gap
    np.testing.assert_allclose(v[~inside & (x > 0)], -7.87e3 * 1.02 * 0.25e-3)  # saturated
    np.testing.assert_allclose(v[~inside & (x < 0)], -7.87e3 * 1.02 * 2.29e-3)


def test_runout_profiles_and_the_api_670_limit():
    assert api670_runout_limit(8000.0) == pytest.approx(0.25 * 25.4e-6)  # 6.35 µm
    assert api670_runout_limit(15000.0) == pytest.approx(6.0e-6)  # the 0.25 mil floor
    phi = np.linspace(0, 4 * math.pi, 1000)
    h = (Harmonic(1, 2e-6, 0.5), Harmonic(3, 1e-6, 1.0))
    np.testing.assert_allclose(profile(h, phi), 2e-6 * np.cos(phi - 0.5)
                               + 1e-6 * np.cos(3 * phi - 1.0))
    drawn = draw_runout(6.35e-6, 0.8, np.random.Generator(np.random.PCG64(3)))
    grid = np.linspace(0, 2 * math.pi, 20000)
    assert np.ptp(profile(drawn, grid)) == pytest.approx(0.8 * 6.35e-6, rel=1e-3)
    again = draw_runout(6.35e-6, 0.8, np.random.Generator(np.random.PCG64(3)))
    assert drawn == again  # seeded


def test_glitches_are_narrow_spots_once_per_turn():
    g = Glitch(math.radians(350.0), math.radians(2.0), -3e-6)
    phi = np.array([math.radians(350.0), math.radians(352.0), math.radians(350.0) + 2 * math.pi,
                    math.radians(10.0), math.radians(170.0)])
    values = profile((), phi, (g,))
    np.testing.assert_allclose(values[:3], [-3e-6, -3e-6 * math.exp(-0.5), -3e-6])
    assert abs(values[3]) < 1e-18 and abs(values[4]) < 1e-18  # 20° away: 10 widths


def test_keyphasor_is_a_once_per_turn_notch_pulse():
    k = KeyphasorTransducer(notch_width=math.radians(10.0))
    phi = 2 * math.pi * 30.0 * np.arange(int(FS)) / FS + 0.3  # 30 rev/s for 1 s
    v = keyphasor_voltage(k, phi)
    low = -7.87e3 * (1.27e-3 + 1.0e-3)
    assert set(np.round(v, 9)) == {round(low, 9), round(-7.87e3 * 1.27e-3, 9)}
    edges = np.flatnonzero(np.diff((v < -15.0).astype(int)) == 1) + 1
    turns = np.flatnonzero(np.diff(np.floor(phi / (2 * math.pi))) > 0) + 1
    np.testing.assert_array_equal(edges, turns)  # leading edge = the angle crossing 2πk
    duty = np.mean(v < -15.0)
    assert duty == pytest.approx(10.0 / 360.0, abs=0.01)


def test_noise_has_the_stated_spectrum():
    dt, n = 1.0 / FS, 2**18
    rng = np.random.Generator(np.random.PCG64(1))
    white = NoiseSource(Noise(white=2e-3), dt, rng)(n)
    f, p = scipy.signal.welch(white, FS, nperseg=4096)
    assert np.median(p[1:]) == pytest.approx((2e-3) ** 2, rel=0.05)  # one-sided V²/Hz
    source = NoiseSource(Noise(pink=1e-2), dt, rng)
    pink = np.concatenate([source(1000) for _ in range(n // 1000)])  # chunks: one process
    f, p = scipy.signal.welch(pink, FS, nperseg=2**15)
    for fc in (1.0, 10.0, 100.0):
        band = (f > fc / 1.3) & (f < fc * 1.3)
        assert np.mean(p[band] * f[band]) == pytest.approx(1e-4, rel=0.3), fc  # p²·(1 Hz/f)


def test_adc_quantises_and_clips():
    adc = Adc(12, -24.0, 0.0)
    v = np.linspace(-30.0, 5.0, 10001)
    q = quantise(v, adc)
    assert adc.step == pytest.approx(24.0 / 4096)
    inside = (v > -24.0) & (v < -adc.step)  # 2^bits codes: the top one is full scale − 1 LSB
    assert np.max(np.abs(q[inside] - v[inside])) <= adc.step / 2 + 1e-12
    assert q.min() == -24.0 and q.max() == pytest.approx(-adc.step)
    assert np.allclose(np.round((q + 24.0) / adc.step), (q + 24.0) / adc.step)


def _model_dict():
    d = copy.deepcopy(read_yaml(resolve_model("jeffcott"))[0])
    d["probes"] = [
        {"name": "left_x", "node": 0, "angle_deg": 45.0,
         "transducer": {"sensitivity_error": -0.01,
                        "runout": {"mechanical": [{"order": 1, "amplitude": 2.0e-6,
                                                   "phase_deg": 30.0}],
                                   "glitches": [{"angle_deg": 200.0, "width_deg": 1.5,
                                                 "depth": 1.0e-6}]}}},
        {"name": "left_y", "node": 0, "angle_deg": 135.0,
         "transducer": {"runout": {"draw": 0.5}, "noise": {"white": 1.0e-4},
                        "adc": {"bits": 16, "range": [-24.0, 0.0]}}},
        {"name": "right_x", "node": 8, "angle_deg": 45.0}]
    d["keyphasor"] = {"notch_depth": 1.5e-3, "notch_width_deg": 15.0}
    return d


def test_model_file_fields_and_their_errors():
    m = model_from_dict(_model_dict(), "t.yaml")
    t = m.probes[0].transducer
    assert t.sensitivity == 7.87e3 and t.sensitivity_error == -0.01 and t.gap == 1.27e-3
    assert t.runout == Runout((Harmonic(1, 2.0e-6, math.radians(30.0)),), (), 0.0,
                              (Glitch(math.radians(200.0), math.radians(1.5), 1.0e-6),))
    assert m.probes[1].transducer.adc == Adc(16, -24.0, 0.0)
    assert m.probes[2].transducer is None
    assert m.keyphasor.notch_width == pytest.approx(math.radians(15.0))
    cases = [
        (("probes", 0, "transducer", "gap"), 3e-3, r"probes\[0\].transducer.gap = 0.003: must "
                                                   r"be in \[0.00025, 0.00229\]"),
        (("probes", 1, "transducer", "adc", "bits"), 40, "must be in 1..32"),
        (("probes", 0, "transducer", "runout", "draw"), 0.5, "not both"),
        (("probes", 0, "transducer", "linear_range"), [2e-3, 1e-3], "low < high"),
        (("probes", 0, "transducer", "sensitivity_error"), 0.8, r"must be in \[-0.5, 0.5\]"),
        (("keyphasor", "notch_width_deg"), 200.0, r"must be in \(0, 180\)"),
        (("probes", 0, "transducer", "runout", "glitches", 0, "width_deg"), 0.0,
         r"glitches\[0\].width_deg = 0.0: must be in \(0, 90\]"),
        (("probes", 0, "transducer", "nosie"), {}, "unknown key 'nosie', did you mean 'noise'"),
    ]
    for path, value, message in cases:
        d = _model_dict()
        node = d
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
        with pytest.raises(ModelFileError, match=message):
            model_from_dict(d, "t.yaml")


def test_rack_on_a_simulated_run_is_the_transfer_of_the_probe_samples():
    from rotor_sim_ros.core.output import OutputStage
    from rotor_sim_ros.core.simulation import Simulation
    from rotor_sim_ros.messages.streams import OutputStreams

    d = _model_dict()
    del d["probes"][1]["transducer"]["noise"]
    model = model_from_dict(d, "t.yaml")
    sim = Simulation(model, method="rosw", seed=4)
    stage = OutputStage(sim, sample_rate=12800.0)
    streams = OutputStreams(stage)
    rack = next(s for s in streams.streams if s.topic == "probe_signals")
    assert rack.info.channels == ("left_x_gap_voltage", "left_y_gap_voltage",
                                  "keyphasor_voltage")
    assert rack.info.units == ("V", "V", "V")
    chunk = stage.process(sim.advance(round(0.1 / sim.dt)))
    from rotor_sim_ros.messages.waveform import unpack_waveform

    msgs = dict(streams.pack(chunk))
    volts = unpack_waveform(msgs["probe_signals"], rack.info).data
    x, phi = chunk.data["probes"], chunk.data["keyphasor"][0]
    t = model.probes[0].transducer
    runout = 2e-6 * np.cos(phi - math.radians(30)) + profile((), phi, t.runout.glitches)
    expected = -t.sensitivity * 0.99 * (t.gap - x[0] - runout)
    np.testing.assert_allclose(volts[0], expected, rtol=1e-12)
    step = 24.0 / 2**16
    np.testing.assert_allclose(np.round((volts[1] + 24.0) / step) * step - 24.0, volts[1],
                               atol=1e-9)
    pulses = np.sum(np.diff((volts[2] < -15.0).astype(int)) == 1)
    revolutions = np.sum(np.diff(np.floor(phi / (2 * math.pi))) > 0)
    assert pulses == revolutions
    # deterministic: the same seed gives the same volts
    sim2 = Simulation(model, method="rosw", seed=4)
    stage2 = OutputStage(sim2, sample_rate=12800.0)
    streams2 = OutputStreams(stage2)
    again = dict(streams2.pack(stage2.process(sim2.advance(round(0.1 / sim2.dt)))))
    np.testing.assert_array_equal(np.asarray(again["probe_signals"].data),
                                  np.asarray(msgs["probe_signals"].data))


def test_bag_plot_and_export_of_the_voltages(tmp_path):
    import yaml

    from rotor_sim_ros.tools import cli
    from rotor_sim_ros.tools.bag import read_streams
    from rotor_sim_ros.tools.plots import build_figures

    model = tmp_path / "jrack.yaml"
    model.write_text(yaml.safe_dump(_model_dict()))
    bag = tmp_path / "r.mcap"
    assert cli.main(["simulate", str(model), "--duration", "0.2", "--out", str(bag),
                     "--no-progress"]) == 0
    rec = read_streams(bag)
    volts = rec.stream("probe_signals")
    assert volts.units == ("V", "V", "V")
    fig = build_figures(rec)["probe_signals.png"]
    assert all(ax.get_ylabel() == "voltage, V" for ax in fig.axes)
    assert cli.main(["export", str(bag), "--format", "npz", "--out", str(tmp_path / "t")]) == 0
    with np.load(tmp_path / "t" / "probe_signals.npz") as d:
        np.testing.assert_array_equal(d["keyphasor_voltage_V"], volts.channel("keyphasor_voltage"))
