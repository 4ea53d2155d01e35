"""Simulator and FFT node as separate processes over DDS: the monitoring chain end to end."""

import math

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from rosutil import (  # noqa: E402
    BIN,
    FIRST_CHUNK_TIMEOUT,
    LATCHED,
    Domain,
    Listener,
    NodeProcess,
    simulator,
    wait_until,
)
from std_msgs.msg import Float64MultiArray, String  # noqa: E402

from rotor_sim_ros.messages.spectrum import TableInfo, unpack_result  # noqa: E402
from rotor_sim_ros.messages.waveform import ChannelInfo, unpack_waveform  # noqa: E402

SETTLE = 1.0  # s of sim time before the compared block: the start-up transient has decayed


def harmonic_1x_pkpk(x, phi):
    """Peak-to-peak amplitude of the 1X component, by least squares on the rotor angle."""
    A = np.column_stack([np.cos(phi), np.sin(phi), np.ones_like(phi)])
    a, b, _ = np.linalg.lstsq(A, x, rcond=None)[0]
    return 2.0 * math.hypot(a, b)


@pytest.mark.ros
def test_fft_1x_equals_the_waveform_orbit_and_alarm_gives_warn():
    with Domain() as domain, \
            simulator(domain, "-p", "model:=jeffcott", "-p", "scenario:=''",
                      "-p", "real_time_factor:=0.0") as sim, \
            NodeProcess([str(BIN / "fft"), "--ros-args", "-p", "fmax:=400.0",
                         "-p", "lines:=400"], domain.env) as fft:
        ears = Listener(domain)
        try:
            ears.subscribe("probes", Float64MultiArray)
            ears.subscribe("keyphasor", Float64MultiArray)
            ears.subscribe("probes/info", String, LATCHED)
            ears.subscribe("vectors", Float64MultiArray)
            ears.subscribe("vectors/info", String, LATCHED)
            ears.subscribe("/diagnostics", DiagnosticArray)

            def first_time(topic):
                chunks = ears.get(topic)
                return unpack_waveform(chunks[0]).t0 if chunks else math.inf

            def last_time(topic):
                chunks = ears.get(topic)
                return unpack_waveform(chunks[-1]).times[-1] if chunks else -math.inf

            def comparable():
                """A vectors block after the transient whose whole span the test received
                (the simulator runs as fast as it can: data before the test's subscriptions
                matched is gone)."""
                start = max(SETTLE, first_time("probes"), first_time("keyphasor"))
                end = min(last_time("probes"), last_time("keyphasor"))
                frames = [unpack_result("vectors", v) for v in ears.get("vectors")]
                return [f for f in frames if f.t_start > start and f.t_end <= end]

            wait_until("a vectors block covered by the received waveforms", comparable,
                       timeout=FIRST_CHUNK_TIMEOUT, process=sim)
            wait_until("the latched descriptions", lambda: ears.count("vectors/info") and
                       ears.count("probes/info"), process=fft)
            vinfo = TableInfo.from_msg(ears.get("vectors/info")[-1])
            pinfo = ChannelInfo.from_msg(ears.get("probes/info")[-1])
            frame = comparable()[0]
            # the two streams share their chunks' first_index: join on it
            keys = {c.first_index: c for c in map(unpack_waveform, ears.get("keyphasor"))}
            probes = [c for c in map(unpack_waveform, ears.get("probes")) if c.first_index in keys]
            t = np.concatenate([c.times for c in probes])
            x = np.concatenate([c.data for c in probes], axis=1)
            phi = np.concatenate([keys[c.first_index].data[0] for c in probes])
            assert np.all(np.diff(t) > 0)
            sel = (t >= frame.t_start - 1e-9) & (t <= frame.t_end + 1e-9)
            assert sel.sum() > 0.99 * (frame.t_end - frame.t_start) / probes[0].dt
            col = vinfo.fields.index("1X_amplitude")
            assert vinfo.scaling == "peak_to_peak"
            for i, name in enumerate(pinfo.channels):
                direct = harmonic_1x_pkpk(x[i, sel], phi[sel])
                fft_1x = frame.values[vinfo.channels.index(name), col]
                assert fft_1x == pytest.approx(direct, rel=0.01), name
            # an alarm limit below the probe's overall amplitude gives WARN
            name = pinfo.channels[0]
            overall = np.ptp(x[0, sel])
            since = ears.count("/diagnostics")
            results = ears.set_parameters("fft", {"alarm_limit": 0.8 * overall,
                                                  "danger_limit": 10.0 * overall})
            assert all(r.successful for r in results), results

            def warn():
                return [s for a in ears.get("/diagnostics")[since:] for s in a.status
                        if s.name.endswith(f"probe {name}") and s.level == DiagnosticStatus.WARN]

            wait_until("a WARN status of the first probe", warn, process=fft)
        finally:
            ears.close()
