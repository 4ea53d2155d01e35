"""The data of the diagnostic plots against closed forms (monitoring/diagnostic_data.py)."""

import math

import numpy as np
import pytest

from rotor_sim_ros.monitoring.diagnostic_data import (
    bode_peak,
    cascade,
    filtered_orbit,
    frequency_axis,
    keyphasor_indices,
    order_track,
    pair_full_spectrum,
    per_revolution_pk_pk,
)

FS = 5000.0
DT = 1.0 / FS


def test_keyphasor_indices_are_the_samples_after_each_turn():
    omega = 2 * math.pi * 7.3
    t = np.arange(2000) * DT
    pulses = keyphasor_indices(omega * t)
    turns = np.arange(0, math.floor(omega * t[-1] / (2 * math.pi)) + 1)
    expected = np.ceil(turns * 2 * math.pi / omega / DT - 1e-9).astype(int)
    np.testing.assert_array_equal(pulses, expected)
    assert pulses[0] == 0  # the record starts on a pulse
    assert keyphasor_indices(omega * t + 0.1)[0] > 0


def test_order_track_recovers_synchronous_components_and_the_dc_gap():
    omega = 2 * math.pi * 25.0
    t = np.arange(int(4 * FS)) * DT
    phi = omega * t + 0.3
    parts = {0.5: (1e-6, 0.4), 1.0: (8e-6, 2.0), 2.0: (2e-6, 5.5)}  # 0-pk m, lag rad
    x = 3e-5 + sum(a * np.cos(o * phi - lag) for o, (a, lag) in parts.items())
    track = order_track(x[None, :], phi, np.full_like(t, omega), t, tuple(parts), 8)
    assert track.time.size > 10
    for o, (a, lag) in parts.items():
        k = track.order_index(o)
        np.testing.assert_allclose(track.amplitude[:, 0, k], a, rtol=1e-7)
        np.testing.assert_allclose(track.phase_lag[:, 0, k], lag, atol=1e-7)
    np.testing.assert_allclose(track.mean[:, 0], 3e-5, rtol=1e-3)  # whole turns: orders cancel
    np.testing.assert_allclose(track.speed, omega)
    assert track.direct_pk_pk[0, 0] == pytest.approx(np.ptp(x[:int(8 / 25 * FS)]), rel=0.05)
    with pytest.raises(ValueError, match="not tracked"):
        track.order_index(3.0)


def _runup(zeta, wn, w0, w1, duration):
    """A single-DOF rotor under unbalance in a slow run-up, quasi-steady response (m)."""
    t = np.arange(int(duration * FS)) * DT
    alpha = (w1 - w0) / duration
    omega = w0 + alpha * t
    phi = w0 * t + 0.5 * alpha * t**2
    r = omega / wn
    e = 1e-5
    amp = e * r**2 / np.hypot(1 - r**2, 2 * zeta * r)
    lag = np.arctan2(2 * zeta * r, 1 - r**2)
    return t, phi, omega, amp * np.cos(phi - lag)


def test_bode_peak_is_the_unbalance_resonance():
    """|X| = e r²/√((1 − r²)² + (2ζr)²) peaks at r = 1/√(1 − 2ζ²); the lag is 90° at ω_n."""
    zeta, wn = 0.05, 2 * math.pi * 50.0
    t, phi, omega, x = _runup(zeta, wn, 200.0, 450.0, 20.0)
    track = order_track(x[None, :], phi, omega, t, (1.0, 2.0), 8)
    peak, amplitude = bode_peak(track, 0, 1.0)
    assert peak == pytest.approx(wn / math.sqrt(1 - 2 * zeta**2), rel=3e-3)
    assert amplitude == pytest.approx(1e-5 / (2 * zeta * math.sqrt(1 - zeta**2)), rel=0.02)
    lag = np.interp(wn, track.speed, track.phase_lag[:, 0, 0])
    assert math.degrees(lag) == pytest.approx(90.0, abs=2.0)


def test_per_revolution_pk_pk_leaves_out_the_dc_drift():
    omega = 2 * math.pi * 20.0
    t = np.arange(int(2 * FS)) * DT
    phi = omega * t
    drift = 2e-5 * t  # the DC gap drifts 40 µm over the record
    x = 5e-6 * np.cos(phi) + drift
    revs = per_revolution_pk_pk(x, phi)
    assert revs.shape == (1, 39)
    assert revs.max() == pytest.approx(1e-5, abs=2e-5 / 20.0 + 1e-9)  # + one turn of drift
    assert np.ptp(x) > 4.5e-5  # what max − min over the record reports


def test_filtered_orbit_is_the_order_component():
    phi = np.linspace(0, 20, 500)
    v = np.array([3.0 * np.exp(-1j * 0.7), 2.0 * np.exp(-1j * 2.0)])
    np.testing.assert_allclose(filtered_orbit(v, phi, 2.0),
                               [3.0 * np.cos(2 * phi - 0.7), 2.0 * np.cos(2 * phi - 2.0)],
                               atol=1e-12)


def test_cascade_blocks_carry_their_own_speed():
    t = np.arange(int(4 * FS)) * DT
    omega = 2 * math.pi * (20.0 + 10.0 * t)  # 20 → 60 Hz
    phi = np.cumsum(omega) * DT
    cas = cascade(np.cos(phi), omega, t, DT, 1000)
    assert cas.spectrum.power.shape[0] == cas.time.size == cas.speed.size
    centre = (np.searchsorted(t, cas.time))
    np.testing.assert_allclose(cas.speed, omega[centre], rtol=2e-3)
    f = cas.spectrum.frequencies
    peaks = f[np.argmax(cas.spectrum.power, axis=1)]
    assert np.all(np.abs(peaks - cas.speed / (2 * math.pi)) <= cas.spectrum.df)


def test_full_spectrum_of_a_pair_tells_forward_from_reverse():
    t = np.arange(4000) * DT
    w = 2 * math.pi * 25.0  # on a line: df = 1.25 Hz
    z = 3e-6 * np.exp(1j * w * t) + 1e-6 * np.exp(-1j * w * t) + 5e-6
    spec = pair_full_spectrum(z, DT)
    f, amp = spec.frequencies, spec.amplitude("peak")
    assert amp[np.argmin(np.abs(f - 25.0))] == pytest.approx(3e-6, rel=1e-9)
    assert amp[np.argmin(np.abs(f + 25.0))] == pytest.approx(1e-6, rel=1e-9)
    assert amp[np.argmin(np.abs(f))] < 1e-18  # mean removed


def test_frequency_axis_units():
    f = np.array([0.0, 25.0, 50.0])
    assert frequency_axis(f, 25.0, "hz")[0].tolist() == [0.0, 25.0, 50.0]
    assert frequency_axis(f, 25.0, "cpm")[0].tolist() == [0.0, 1500.0, 3000.0]
    values, label = frequency_axis(f, 25.0, "orders")
    assert values.tolist() == [0.0, 1.0, 2.0] and "orders" in label
    with pytest.raises(ValueError, match="positive running speed"):
        frequency_axis(f, None, "orders")
    with pytest.raises(ValueError, match="one of hz, cpm, orders"):
        frequency_axis(f, 25.0, "rad/s")
