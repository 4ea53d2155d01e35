"""Spectra, windows, full spectra, orbits, averaging, overlap and gap handling of monitoring/."""

import math
import subprocess
import sys

import numpy as np
import pytest

from rotor_sim_ros.monitoring import ConditionMonitor, MonitorConfig, ProbeSetup
from rotor_sim_ros.monitoring.buffer import BlockBuffer, Chunk, Continuity, StreamJoiner
from rotor_sim_ros.monitoring.spectrum import (
    Averager,
    Spectrum,
    full_power_spectrum,
    make_window,
    orbit_from_phasors,
    pair_matrix,
    pair_to_complex,
    pair_to_fixed,
    power_spectrum,
)

RNG = np.random.default_rng(20261213)
FS = 25600.0
DT = 1.0 / FS
N = 8192
DF = FS / N


def test_monitoring_imports_without_ros():
    code = ("import sys\n"
            "for m in ('rclpy', 'std_msgs', 'diagnostic_msgs'): sys.modules[m] = None\n"
            "import rotor_sim_ros.monitoring, rotor_sim_ros.monitoring.spectrum\n"
            "import rotor_sim_ros.monitoring.vectors, rotor_sim_ros.monitoring.alarms\n"
            "import rotor_sim_ros.monitoring.buffer\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_window_figures_match_their_closed_forms():
    hann = make_window("hann", N)
    # Hann: ENBW 3/2 bins, coherent gain 1/2; half-bin response sinc(1/2)/(1 - 1/4) = 8/(3π).
    assert hann.enbw_bins == pytest.approx(1.5, rel=1e-12)
    assert hann.coherent_gain == pytest.approx(0.5, rel=1e-12)
    assert hann.picket_fence_bound() == pytest.approx(1.0 - 8.0 / (3.0 * math.pi), rel=1e-4)
    rect = make_window("rectangular", N)
    # Rectangular: ENBW 1 bin, half-bin response sinc(1/2) = 2/π.
    assert rect.enbw_bins == pytest.approx(1.0)
    assert rect.picket_fence_bound() == pytest.approx(1.0 - 2.0 / math.pi, rel=1e-4)
    flat = make_window("flattop", N)
    # HFT90D (Heinzel et al. 2002, Table D.4): ENBW 3.8832 bins, flatness ±0.0039 dB.
    assert flat.enbw_bins == pytest.approx(3.8832, abs=5e-4)
    assert flat.picket_fence_bound() <= 10 ** (0.0039 / 20) - 1.0 + 1e-6
    with pytest.raises(ValueError, match="window must be one of"):
        make_window("kaiser", N)


def test_window_sums_are_computed_once_and_match_the_direct_formulas():
    for name in ("hann", "flattop", "rectangular"):
        w = make_window(name, 1000)
        v = w.values
        assert w.sum == float(v.sum()) and w.coherent_gain == float(v.mean())
        assert w.enbw_bins == float(v.size * np.dot(v, v) / v.sum() ** 2)
        assert {"sum", "enbw_bins"} <= set(vars(w))  # cached on the instance
        x = RNG.standard_normal(1000)
        spec = np.fft.rfft(x * v)
        power = (spec.real**2 + spec.imag**2) / v.sum() ** 2
        power[1:-1] *= 2.0
        np.testing.assert_allclose(power_spectrum(x, w, DT).power, power, rtol=1e-12)


def _sines(freqs, amps, phases, n=N):
    t = np.arange(n) * DT
    return sum(a * np.cos(2 * np.pi * f * t + p) for f, a, p in zip(freqs, amps, phases,
                                                                     strict=True))


def test_flattop_amplitude_within_a_tenth_of_a_percent():
    w = make_window("flattop", N)
    for _ in range(20):
        k = RNG.uniform(50, 1500)
        amp, phase = RNG.uniform(1e-6, 1e-4), RNG.uniform(0, 2 * np.pi)
        peak = power_spectrum(_sines([k * DF], [amp], [phase]), w, DT).amplitude("peak")
        assert abs(peak.max() - amp) <= 1e-3 * amp
        assert abs(np.argmax(peak) - k) <= 1.5  # the flat top spans ±1 line


def test_hann_amplitude_within_its_picket_fence_bound_and_frequency_to_the_bin():
    w = make_window("hann", N)
    bound = w.picket_fence_bound()
    offsets = np.concatenate([[0.0, 0.5, -0.5 + 1e-9], RNG.uniform(-0.5, 0.5, 20)])
    for d in offsets:
        k = RNG.integers(50, 1500) + d
        amp, phase = RNG.uniform(1e-6, 1e-4), RNG.uniform(0, 2 * np.pi)
        peak = power_spectrum(_sines([k * DF], [amp], [phase]), w, DT).amplitude("peak")
        line = int(np.argmax(peak))
        assert amp * (1 - bound) * (1 - 1e-6) <= peak[line] <= amp * (1 + 1e-6)
        assert abs(line - k) <= 0.5 + 1e-6  # frequency to the bin


def test_bin_centred_sine_is_exact_with_every_window():
    for name in ("rectangular", "hann", "flattop"):
        w = make_window(name, N)
        spec = power_spectrum(_sines([300 * DF], [2e-5], [0.4]), w, DT)
        assert spec.amplitude("peak")[300] == pytest.approx(2e-5, rel=1e-9)
        assert spec.frequencies[300] == pytest.approx(300 * DF)


def test_scalings_are_consistent():
    w = make_window("hann", N)
    x = 3e-5 + _sines([100 * DF, 701 * DF], [2e-5, 5e-6], [0.1, 2.0])
    one = power_spectrum(x, w, DT)
    peak, pp, rms = (one.amplitude(s) for s in ("peak", "peak_to_peak", "rms"))
    np.testing.assert_allclose(pp[1:], 2 * peak[1:], rtol=1e-12)
    np.testing.assert_allclose(rms[1:], peak[1:] / math.sqrt(2), rtol=1e-12)
    assert peak[0] == pp[0] == rms[0] == pytest.approx(3e-5, rel=1e-12)  # DC is |mean|
    assert (peak[100], pp[701], rms[100]) == pytest.approx((2e-5, 1e-5, 2e-5 / math.sqrt(2)))
    z = x + 1j * _sines([100 * DF], [1e-5], [0.3])
    full = full_power_spectrum(z, w, DT, 800)
    fpeak, fpp, frms = (full.amplitude(s) for s in ("peak", "peak_to_peak", "rms"))
    dc = 800
    nz = np.arange(full.power.size) != dc
    np.testing.assert_allclose(fpp[nz], 2 * fpeak[nz], rtol=1e-12)
    np.testing.assert_allclose(frms[nz], fpeak[nz] / math.sqrt(2), rtol=1e-12)
    assert fpeak[dc] == fpp[dc] == frms[dc] == pytest.approx(3e-5, rel=1e-12)
    with pytest.raises(ValueError, match="scaling"):
        one.amplitude("dB")


@pytest.mark.parametrize("window", ["rectangular", "hann", "flattop"])
def test_parseval_for_broadband_noise(window):
    sigma = 7e-6
    x = RNG.normal(0.0, sigma, 64 * N)
    w = make_window(window, N)
    avg = Averager("linear", 1000)
    for start in range(0, x.size - N + 1, N // 2):
        spec = avg.update(power_spectrum(x[start:start + N], w, DT))
    rms_time = math.sqrt(np.mean(x**2))
    assert spec.overall_rms() == pytest.approx(rms_time, rel=0.02)
    full = full_power_spectrum(x[:N] + 1j * x[N:2 * N], w, DT)
    assert full.overall_rms() == pytest.approx(math.sqrt(np.mean(x[:2 * N] ** 2) * 2),
                                               rel=0.05)


def test_parseval_is_exact_for_one_rectangular_block():
    x = RNG.normal(0.0, 1.0, N)
    spec = power_spectrum(x, make_window("rectangular", N), DT)
    assert spec.overall_rms() == pytest.approx(math.sqrt(np.mean(x**2)), rel=1e-12)


def _pair_readings(x, y, angles=(45.0, 135.0)):
    """What probes at ``angles`` read of a fixed-frame motion ``(x, y)``."""
    a = np.radians(angles)
    return x * np.cos(a[0]) + y * np.sin(a[0]), x * np.cos(a[1]) + y * np.sin(a[1])


def test_full_spectrum_puts_forward_whirl_at_positive_frequency():
    w = make_window("hann", N)
    k, r = 200, 1e-5
    phi = 2 * np.pi * k * DF * np.arange(N) * DT  # shaft angle, turning from +x to +y
    m = pair_matrix(45.0, 135.0)
    for sign in (+1, -1):
        # Probe-frame circle: X probe reads r·cos φ, the Y probe (90° ahead) ±r·sin φ.
        z = pair_to_complex(r * np.cos(phi), sign * r * np.sin(phi), m)
        amp = full_power_spectrum(z, w, DT, 1000).amplitude("peak")
        assert amp[1000 + sign * k] == pytest.approx(r, rel=1e-9)
        assert amp[1000 - sign * k] < 1e-9 * r


def test_elliptical_orbit_splits_into_forward_and_reverse():
    w = make_window("hann", N)
    k, a, b, tilt = 150, 3e-5, 1e-5, math.radians(30.0)
    theta = 2 * np.pi * k * DF * np.arange(N) * DT
    e = (a * np.cos(theta) + 1j * b * np.sin(theta)) * np.exp(1j * tilt)  # fixed frame
    rx, ry = _pair_readings(e.real, e.imag)
    z = pair_to_complex(rx, ry, pair_matrix(45.0, 135.0))
    np.testing.assert_allclose(z, e, atol=1e-18)
    x, y = pair_to_fixed(rx, ry, pair_matrix(45.0, 135.0))
    assert np.array_equal(x + 1j * y, z)  # the same map, split into its parts
    amp = full_power_spectrum(z, w, DT, 1000).amplitude("peak")
    assert amp[1000 + k] == pytest.approx((a + b) / 2, rel=1e-9)
    assert amp[1000 - k] == pytest.approx((a - b) / 2, rel=1e-9)
    # The same ellipse from its phasors x = Re(c_x e^{jθ}), y = Re(c_y e^{jθ}).
    c_x = a * math.cos(tilt) - 1j * (-b * math.sin(tilt))
    c_y = a * math.sin(tilt) - 1j * (b * math.cos(tilt))
    orbit = orbit_from_phasors(c_x, c_y)
    assert orbit.semi_major == pytest.approx(a)
    assert orbit.semi_minor == pytest.approx(b)
    assert orbit.major_angle == pytest.approx(tilt)
    assert orbit.precession == 1.0
    backward = orbit_from_phasors(c_x, -c_y)  # mirror image: reverse precession
    assert backward.precession == -1.0
    line = orbit_from_phasors(1e-5, 1e-5)  # in phase: a straight line at 45°
    assert (line.precession, line.semi_minor) == (0.0, pytest.approx(0.0, abs=1e-20))
    assert line.major_angle == pytest.approx(math.pi / 4)
    with pytest.raises(ValueError, match="parallel"):
        pair_matrix(45.0, 45.5)


def _spec(power):
    return Spectrum(np.asarray(power, dtype=float), 0.0, 1.0, False, 16, "hann", 1.5)


def test_averaging_modes():
    seq = [np.array([1.0, 4.0]), np.array([3.0, 0.0]), np.array([2.0, 8.0]),
           np.array([6.0, 2.0])]
    lin = Averager("linear", 3)
    out = [lin.update(_spec(p)) for p in seq]
    np.testing.assert_allclose(out[2].power, np.mean(seq[:3], axis=0))
    assert [o.n_averages for o in out] == [1, 2, 3, 1]  # restarts after 3
    np.testing.assert_allclose(out[3].power, seq[3])
    exp = Averager("exponential", 2)
    p = seq[0]
    for k, s in enumerate(seq, start=1):
        p = s if k == 1 else p + (s - p) / min(k, 2)
        np.testing.assert_allclose(exp.update(_spec(s)).power, p)
    peak = Averager("peak_hold", 1)
    for s in seq:
        res = peak.update(_spec(s))
    np.testing.assert_allclose(res.power, np.max(seq, axis=0))
    assert res.n_averages == 4
    none = Averager("none", 5)
    assert [none.update(_spec(s)).n_averages for s in seq] == [1, 1, 1, 1]
    peak.reset()
    assert peak.update(_spec(seq[1])).n_averages == 1
    with pytest.raises(ValueError, match="averaging"):
        Averager("median", 3)


def test_exponential_average_settles_with_its_time_constant():
    avg = Averager("exponential", 10)
    for _ in range(10):
        avg.update(_spec([1.0]))
    for k in range(1, 31):
        out = avg.update(_spec([0.0]))
        assert out.power[0] == pytest.approx((1 - 1 / 10) ** k)


def test_linear_average_reduces_noise_variance():
    x = RNG.normal(0.0, 1.0, (64, N))
    w = make_window("hann", N)
    single = power_spectrum(x[0], w, DT).power[10:-10]
    avg = Averager("linear", 64)
    for block in x:
        mean = avg.update(power_spectrum(block, w, DT))
    spread_1 = np.std(single) / np.mean(single)  # ≈ 1 for a chi-square with 2 d.o.f.
    spread_64 = np.std(mean.power[10:-10]) / np.mean(mean.power[10:-10])
    assert spread_64 == pytest.approx(spread_1 / math.sqrt(64), rel=0.2)


@pytest.mark.parametrize("overlap", [0.0, 0.5, 0.75, 0.9])
def test_overlap_sets_block_starts_and_count(overlap):
    cfg = MonitorConfig(lines=100, fmax=FS / 10.24, overlap=overlap)
    n = cfg.block_length(DT)
    assert n == 1024
    hop = cfg.hop(n)
    assert hop == n - round(overlap * n)
    signal = RNG.normal(size=(2, 20000))
    buf = BlockBuffer(2, n, hop)
    blocks, start, seq = [], 0, 0
    for size in RNG.integers(1, 3000, 100):
        if start >= signal.shape[1]:
            break
        part = signal[:, start:start + size]
        cont, new = buf.push(seq, 5000 + start, DT, part)
        assert cont == (Continuity.START if seq == 0 else Continuity.CONTIGUOUS)
        blocks += new
        start += part.shape[1]
        seq += 1
    assert len(blocks) == (signal.shape[1] - n) // hop + 1
    for k, b in enumerate(blocks):
        assert b.first_index == 5000 + k * hop
        np.testing.assert_array_equal(b.data, signal[:, k * hop:k * hop + n])
        assert b.t_end - b.t_start == pytest.approx((n - 1) * DT)


def test_gap_rewind_and_rate_change_reset_the_buffer():
    n = 100
    buf = BlockBuffer(1, n, n)
    data = np.arange(1000.0)[None, :]
    assert buf.push(0, 0, DT, data[:, :60])[0] == Continuity.START
    assert buf.push(1, 60, DT, data[:, 60:90])[0] == Continuity.CONTIGUOUS
    # Chunk 2 (samples 90..119) is lost: the buffer restarts at sample 120.
    cont, blocks = buf.push(3, 120, DT, data[:, 120:200])
    assert cont == Continuity.GAP and blocks == []
    cont, blocks = buf.push(4, 200, DT, data[:, 200:230])
    assert cont == Continuity.CONTIGUOUS
    assert [b.first_index for b in blocks] == [120]  # never across the gap
    np.testing.assert_array_equal(blocks[0].data, data[:, 120:220])
    assert buf.push(4, 230, DT, data[:, 230:240])[0] == Continuity.REWIND  # repeated sequence
    assert buf.push(5, 200, DT, data[:, 200:210])[0] == Continuity.REWIND  # index went back
    assert buf.push(6, 210, DT / 2, data[:, 210:220])[0] == Continuity.RATE_CHANGE
    assert buf.push(8, 220, DT / 2, data[:, 220:230])[0] == Continuity.GAP  # sequence jump
    assert buf.expected_index == 230 and buf.pending == 10
    with pytest.raises(ValueError, match="shape"):
        buf.push(9, 230, DT / 2, data[:, :0])
    assert buf.expected_index == 230 and buf.pending == 10  # untouched by the bad chunk


def test_joiner_pairs_streams_by_sample_index():
    j = StreamJoiner(2, max_pending=4)
    probe = [Chunk(s, 10 * s, DT, np.full((2, 10), s)) for s in range(6)]
    key = [Chunk(s, 10 * s, DT, np.full((1, 10), -s)) for s in range(6)]
    assert j.push(0, probe[0]) == [] and j.push(0, probe[1]) == []
    out = j.push(1, key[0])
    assert len(out) == 1 and out[0].data.shape == (3, 10) and out[0].first_index == 0
    assert j.push(1, key[2]) == []  # key[1] lost: probe[1] waits ...
    j.push(0, probe[2])  # ... and is dropped when chunk 2 joins
    assert j.dropped == 1
    j.reset()
    j.push(0, probe[3])
    with pytest.raises(ValueError, match="samples"):
        j.push(1, Chunk(3, 30, DT, np.zeros((1, 7))))


def _monitor(config, n_probes=2):
    names = [f"p{i}" for i in range(n_probes)]
    setup = ProbeSetup.from_description(names, {"pairs": [names[:2]],
                                                "probe_angles_deg": [45.0, 135.0]})
    return ConditionMonitor(config, setup, ["shaft_angle", "shaft_speed"], DT)


def _feed(monitor, first_chunk, n_chunks, size=512, omega=2 * np.pi * 120.0, skip=(),
          skip_keyphasor=()):
    results = []
    for c in range(first_chunk, first_chunk + n_chunks):
        if c in skip:
            continue
        idx = np.arange(c * size, (c + 1) * size)
        phi = omega * idx * DT
        x = np.vstack([1e-5 * np.cos(phi), 1e-5 * np.sin(phi)])
        results += monitor.push_probes(c, c * size, DT, x)
        if c not in skip_keyphasor:
            results += monitor.push_keyphasor(c, c * size, DT,
                                              np.vstack([phi, np.full_like(phi, omega)]))
    return results


def test_monitor_gap_restarts_blocks_and_averages():
    cfg = MonitorConfig(lines=400, fmax=FS / 5.12, overlap=0.5, averaging="linear", averages=100)
    mon = _monitor(cfg)
    assert (mon.block, mon.hop) == (2048, 1024)
    before = _feed(mon, 0, 12)
    assert [r.spectrum.n_averages for r in before] == list(range(1, len(before) + 1))
    after = _feed(mon, 12, 12, skip={12})  # chunk 12 lost
    assert mon.discontinuities[Continuity.GAP] == 1 and mon.unmatched == 0
    assert after[0].spectrum.n_averages == 1
    assert after[0].block_t_start == pytest.approx(13 * 512 * DT)  # restarts after the gap
    assert all(r.t_start >= 13 * 512 * DT - 1e-12 for r in after)
    _feed(mon, 24, 4, skip_keyphasor={25})  # only the keyphasor chunk is lost
    assert mon.discontinuities[Continuity.GAP] == 2 and mon.unmatched == 1


def test_monitor_rejects_bad_chunks_without_touching_state():
    cfg = MonitorConfig(lines=400, fmax=FS / 5.12, overlap=0.0)
    ref, mon = _monitor(cfg), _monitor(cfg)
    ref_results = _feed(ref, 0, 8)
    _feed(mon, 0, 3)
    bad = np.full((2, 512), np.nan)
    with pytest.raises(ValueError, match="non-finite"):
        mon.push_probes(3, 3 * 512, DT, bad)
    with pytest.raises(ValueError, match="shape"):
        mon.push_probes(3, 3 * 512, DT, np.zeros((3, 512)))
    with pytest.raises(ValueError, match="sample interval"):
        mon.push_probes(3, 3 * 512, DT * 2, np.zeros((2, 512)))
    results = _feed(mon, 3, 5)
    assert sum(mon.discontinuities.values()) == 0
    assert len(results) == len(ref_results)
    for a, b in zip(results, ref_results, strict=True):
        np.testing.assert_array_equal(a.spectrum.power, b.spectrum.power)


def test_monitor_takes_rounding_of_the_sample_interval_as_the_configured_one():
    """Chunks within rounding of the interval are accepted and never count as a rate change."""
    cfg = MonitorConfig(lines=400, fmax=FS / 5.12, overlap=0.0)
    ref, mon = _monitor(cfg), _monitor(cfg)
    assert set(mon.discontinuities) == {Continuity.GAP, Continuity.REWIND}
    ref_results = _feed(ref, 0, 8)
    results, omega = [], 2 * np.pi * 120.0
    for c in range(8):
        dt = DT * (1.0 + (-1) ** c * 8e-10)  # accepted (rel_tol 1e-9), but 1.6e-9 apart
        phi = omega * np.arange(c * 512, (c + 1) * 512) * DT
        results += mon.push_probes(c, c * 512, dt, np.vstack([1e-5 * np.cos(phi),
                                                              1e-5 * np.sin(phi)]))
        results += mon.push_keyphasor(c, c * 512, dt, np.vstack([phi, np.full_like(phi, omega)]))
    assert sum(mon.discontinuities.values()) == 0
    assert len(results) == len(ref_results)
    for a, b in zip(results, ref_results, strict=True):
        assert (a.t_start, a.t_end) == (b.t_start, b.t_end)
        np.testing.assert_array_equal(a.spectrum.power, b.spectrum.power)


def test_probe_setup_from_the_description():
    names = ["left_x", "left_y", "thrust"]
    setup = ProbeSetup.from_description(names, {"pairs": [["left_x", "left_y"]]})
    assert setup.pairs == ((0, 1),) and setup.pair_names == ("left_x/left_y",)
    assert setup.angles_deg == (0.0, 90.0, 0.0)  # no angles: the pair's own frame
    with pytest.raises(ValueError, match="pairs"):
        ProbeSetup.from_description(names, {"pairs": [["left_x", "right_y"]]})
    with pytest.raises(ValueError, match="angles"):
        ProbeSetup.from_description(names, {"probe_angles_deg": [45.0]})
    with pytest.raises(ValueError, match="parallel"):
        ProbeSetup.from_description(names, {"pairs": [["left_x", "left_y"]],
                                            "probe_angles_deg": [45.0, 225.0, 0.0]})
    unpaired = ConditionMonitor(MonitorConfig(lines=400, fmax=FS / 5.12),
                                ProbeSetup.from_description(names[2:], {}),
                                ["shaft_angle", "shaft_speed"], DT)
    phi = 2 * np.pi * 120.0 * np.arange(4096) * DT
    unpaired.push_probes(0, 0, DT, np.cos(phi)[None])
    r = unpaired.push_keyphasor(0, 0, DT, np.vstack([phi, np.full_like(phi, 240 * np.pi)]))[0]
    assert r.full_spectrum.power.shape == (0, 801) and r.orbits.semi_major.shape == (0, 3)
    assert r.vectors.amplitude[0, 1] == pytest.approx(1.0)


@pytest.mark.parametrize(("kwargs", "reason"), [
    ({"window": "kaiser"}, "window"),
    ({"overlap": 1.0}, "overlap"),
    ({"averaging": "median"}, "averaging"),
    ({"scaling": "dB"}, "scaling"),
    ({"orders": ()}, "orders"),
    ({"orders": (1.0, 1.0)}, "distinct"),
    ({"orders": (-1.0,)}, "positive"),
    ({"alarm_limit": 2e-5, "danger_limit": 1e-5}, "must exceed"),
])
def test_config_rejects_bad_values_with_a_reason(kwargs, reason):
    with pytest.raises(ValueError, match=reason):
        MonitorConfig(**kwargs)


def test_config_checks_the_input_rate():
    with pytest.raises(ValueError, match="Nyquist"):
        MonitorConfig(fmax=FS / 2).block_length(DT)
    with pytest.raises(ValueError, match="more than"):
        MonitorConfig(lines=6400, fmax=10.0).block_length(DT)
    cfg = MonitorConfig()
    assert cfg.block_length(DT) == round(800 * FS / 1000.0)
