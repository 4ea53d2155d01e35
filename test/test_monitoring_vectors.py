"""Synchronous vectors, API phase lag, direct pk-pk, sub-synchronous RMS, API 617 alarms."""

import math

import numpy as np
import pytest
import scipy.signal

from rotor_sim_ros.monitoring import ConditionMonitor, MonitorConfig, ProbeSetup
from rotor_sim_ros.monitoring.alarms import (
    API617_MAX_M,
    DANGER_FACTOR,
    AlarmLimits,
    Level,
    api617_limit,
    evaluate,
)
from rotor_sim_ros.monitoring.spectrum import make_window, power_spectrum
from rotor_sim_ros.monitoring.vectors import (
    MIN_CYCLES,
    _hann_weights,
    direct_pkpk,
    subsynchronous_rms,
    synchronous_vectors,
)

RNG = np.random.default_rng(617)
FS = 25600.0
DT = 1.0 / FS
N = 20480


def _angle(omega0, alpha=0.0, n=N, phi0=0.0):
    """Shaft angle φ(t) = φ0 + Ω0 t + α t²/2 and speed Ω(t), for t = k·DT."""
    t = np.arange(n) * DT
    return phi0 + omega0 * t + 0.5 * alpha * t**2, omega0 + alpha * t


def _order(phi, order, amp, lag):
    """An order component with API phase lag ``lag``: A·cos(n·φ − β)."""
    return amp * np.cos(order * phi - lag)


@pytest.mark.parametrize("alpha", [0.0, 150.0])  # constant speed, and a run-up in the block
def test_1x_2x_amplitude_and_phase_from_the_keyphasor_angle(alpha):
    phi, speed = _angle(2 * np.pi * 97.3, alpha, phi0=1.234)
    for _ in range(10):
        a1, a2 = RNG.uniform(1e-6, 5e-5, 2)
        b1, b2 = RNG.uniform(0, 2 * np.pi, 2)
        x = 4e-5 + _order(phi, 1, a1, b1) + _order(phi, 2, a2, b2)
        x = x + RNG.normal(0.0, 0.05 * a1, N)  # broadband noise 5 % of 1X
        v = synchronous_vectors(x[None, :], phi, speed, orders=(0.5, 1.0, 2.0))
        lag = v.phase_lag_deg[0]
        for got, want in ((lag[1], b1), (lag[2], b2)):
            err = (got - math.degrees(want) + 180.0) % 360.0 - 180.0
            assert abs(err) < 0.5
        assert v.amplitude[0, 1] == pytest.approx(a1, rel=5e-3)
        assert v.amplitude[0, 0] < 0.01 * a1  # no 0.5X in the signal
    assert v.speed == pytest.approx(np.mean(speed))
    assert v.revolutions == pytest.approx((phi[-1] - phi[0]) / (2 * np.pi))


def test_phase_lag_is_the_angle_from_the_keyphasor_pulse_to_the_positive_peak():
    omega = 2 * np.pi * 50.0
    phi, speed = _angle(omega, n=N)
    x = 1e-5 * np.cos(phi - math.radians(70.0))
    v = synchronous_vectors(x, phi, speed, orders=(1.0,))
    # Measure it off the waveform: first pulse (φ crosses 2π), then the next positive peak.
    pulse = int(np.argmax(phi >= 2 * np.pi))
    seg = x[pulse:pulse + int(FS / 50.0)]
    peak = pulse + int(np.argmax(seg))
    measured = math.degrees(phi[peak] - 2 * np.pi)
    resolution = math.degrees(omega * DT)  # shaft degrees per sample
    assert abs(v.phase_lag_deg[0, 0] - measured) <= resolution
    assert v.phase_lag_deg[0, 0] == pytest.approx(70.0, abs=1e-6)


def test_half_order_phase_is_referred_to_the_unwrapped_angle():
    phi, speed = _angle(2 * np.pi * 80.0)
    x = _order(phi, 0.5, 2e-5, math.radians(200.0)) + _order(phi, 1, 1e-5, 0.3)
    v = synchronous_vectors(x, phi, speed)
    assert v.phase_lag_deg[0, 0] == pytest.approx(200.0, abs=1e-6)
    assert v.amplitude[0, 0] == pytest.approx(2e-5, rel=1e-9)
    # Half a revolution later in φ origin flips 0.5X by 180°, not 1X.
    v2 = synchronous_vectors(x, phi - 2 * np.pi, speed)
    assert (v2.phase_lag_deg[0, 0] - 200.0) % 360.0 == pytest.approx(180.0, abs=1e-6)
    assert v2.phase_lag_deg[0, 1] == pytest.approx(math.degrees(0.3), abs=1e-6)


def test_orders_with_too_few_cycles_are_undefined():
    revs = 6.0
    phi, speed = _angle(2 * np.pi * revs * FS / N)
    v = synchronous_vectors(np.cos(phi), phi, speed, orders=(0.5, 1.0))
    assert 0.5 * revs < MIN_CYCLES <= revs
    assert np.isnan(v.amplitude[0, 0]) and v.amplitude[0, 1] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="distinct"):
        synchronous_vectors(np.cos(phi), phi, speed, orders=(1.0, 1.0))


def test_direct_pkpk_and_subsynchronous_rms():
    phi, speed = _angle(2 * np.pi * 150.0)
    t = np.arange(N) * DT
    sub_amp, f_sub = 4e-6, 0.43 * 150.0
    x = (5e-5 + _order(phi, 1, 2e-5, 0.2) + _order(phi, 2, 3e-6, 1.0)
         + sub_amp * np.cos(2 * np.pi * f_sub * t + 0.7))
    assert direct_pkpk(x) == pytest.approx(x.max() - x.min())
    spec = power_spectrum(x, make_window("hann", N), DT, 800)
    # A sinusoid's lines summed over the ENBW give its mean square A²/2 (Parseval).
    assert subsynchronous_rms(spec, 150.0) == pytest.approx(sub_amp / math.sqrt(2), rel=0.01)
    clean = power_spectrum(x - sub_amp * np.cos(2 * np.pi * f_sub * t + 0.7),
                           make_window("hann", N), DT, 800)
    assert subsynchronous_rms(clean, 150.0) < 1e-4 * 2e-5  # DC and 1X stay out of the band
    assert np.isnan(subsynchronous_rms(clean, 4 * clean.df))


def test_api617_limit():
    # 25.4·sqrt(12000/N) µm, capped at 25.4 µm (API 617 mechanical running test).
    assert api617_limit(12000.0) == pytest.approx(25.4e-6)
    assert api617_limit(3000.0) == API617_MAX_M == api617_limit(0.0)
    assert api617_limit(48000.0) == pytest.approx(25.4e-6 / 2)  # sqrt(12000/48000) = 1/2
    speeds = np.linspace(12000.0, 30000.0, 50)
    assert np.all(np.diff([api617_limit(s) for s in speeds]) < 0)


def test_alarm_levels_and_defaults():
    rpm = 15000.0
    limit = api617_limit(rpm)
    default = AlarmLimits()
    assert default.resolve(rpm) == (limit, DANGER_FACTOR * limit, "API 617")
    assert evaluate(0.99 * limit, rpm, default).level == Level.OK
    assert evaluate(limit, rpm, default).level == Level.WARN
    assert evaluate(DANGER_FACTOR * limit, rpm, default).level == Level.ERROR
    own = AlarmLimits(alarm=10e-6)
    assert own.resolve(rpm) == (10e-6, DANGER_FACTOR * 10e-6, "parameter")
    both = AlarmLimits(alarm=10e-6, danger=12e-6)
    status = evaluate(11e-6, rpm, both)
    assert status.level == Level.WARN and "11.00 um pk-pk" in status.message
    assert evaluate(12e-6, rpm, both).level == Level.ERROR
    with pytest.raises(ValueError, match="must exceed"):
        AlarmLimits(alarm=10e-6, danger=5e-6)
    with pytest.raises(ValueError, match=">= 0"):
        AlarmLimits(alarm=-1.0)


def test_monitor_orbits_and_alarms_from_a_simulated_pair():
    """An elliptical forward 1X orbit seen by API 670 probes at 45° and 135°."""
    omega = 2 * np.pi * 9000.0 / 60.0
    a, b, tilt = 30e-6, 12e-6, math.radians(20.0)
    setup = ProbeSetup.from_description(
        ["left_x", "left_y"], {"pairs": [["left_x", "left_y"]], "probe_angles_deg": [45.0, 135.0]})
    mon = ConditionMonitor(MonitorConfig(lines=400, fmax=FS / 10.24, orders=(1.0, 2.0)), setup,
                           ["shaft_speed", "shaft_angle"], DT)
    results, size = [], 1000
    for c in range(12):
        idx = np.arange(c * size, (c + 1) * size)
        phi = omega * idx * DT
        e = (a * np.cos(phi - 0.4) + 1j * b * np.sin(phi - 0.4)) * np.exp(1j * tilt)
        readings = np.vstack([e.real * math.cos(math.pi / 4) + e.imag * math.sin(math.pi / 4),
                              e.real * math.cos(3 * math.pi / 4)
                              + e.imag * math.sin(3 * math.pi / 4)])
        results += mon.push_probes(c, c * size, DT, readings)
        results += mon.push_keyphasor(c, c * size, DT, np.vstack([np.full_like(phi, omega), phi]))
    r = results[-1]
    assert r.speed_rpm == r.vectors.speed_rpm == pytest.approx(9000.0)
    assert r.orbits.semi_major[0, 0] == pytest.approx(a, rel=1e-6)
    assert r.orbits.semi_minor[0, 0] == pytest.approx(b, rel=1e-6)
    assert r.orbits.major_angle[0, 0] == pytest.approx(tilt, abs=1e-6)
    assert r.orbits.precession[0, 0] == 1.0
    full = r.full_spectrum.amplitude("peak")[0]
    k = int(round(omega / (2 * np.pi) / r.full_spectrum.df))
    centre = full.size // 2
    # 150 Hz is on line k (df = 6.25 Hz): forward (a+b)/2 at +1X, reverse (a-b)/2 at -1X.
    assert full[centre + k] == pytest.approx((a + b) / 2, rel=1e-9)
    assert full[centre - k] == pytest.approx((a - b) / 2, rel=1e-9)
    limit = api617_limit(9000.0)
    for status, pkpk in zip(r.alarms, r.direct_pkpk, strict=True):
        assert status.value == pkpk and status.alarm == limit
        want = (Level.ERROR if pkpk >= DANGER_FACTOR * limit
                else Level.WARN if pkpk >= limit else Level.OK)
        assert status.level == want
    assert {s.level for s in r.alarms} != {Level.OK}


def test_hann_weights_are_built_once_per_length():
    w = _hann_weights(1000)
    assert _hann_weights(1000) is w and not w.flags.writeable
    assert np.array_equal(w, scipy.signal.windows.hann(1000, sym=False))
    assert np.array_equal(w, make_window("hann", 1000).values)
