"""The FFT node: result message packing, and the node over DDS against a synthetic source."""

import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue  # noqa: E402
from rcl_interfaces.srv import SetParameters  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rosutil import BIN, LATCHED, TIMEOUT, Domain, NodeProcess  # noqa: E402
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, String  # noqa: E402

from rotor_sim_ros.messages.spectrum import (  # noqa: E402
    SpectrumInfo,
    TableInfo,
    orbit_fields,
    orbit_table,
    pack_result,
    unpack_result,
    vector_fields,
    vector_table,
)
from rotor_sim_ros.messages.waveform import ChannelInfo, LayoutError, pack_waveform  # noqa: E402

# -- message layout ------------------------------------------------------------------------------


def _spectrum_info(**kw):
    args = dict(kind="spectrum", channels=("a", "b"), units=("m", "m"), f0=0.0, df=2.0, lines=4,
                scaling="peak_to_peak", window="hann", averaging="none", averages=1,
                overlap=0.5, block_samples=1280, sample_interval=1 / 2560, enbw_bins=1.5,
                amplitude_correction=2.0)
    args.update(kw)
    return SpectrumInfo(**args)


def test_spectrum_message_round_trip():
    info = _spectrum_info(extra=(("source_info_id", 7),))
    assert SpectrumInfo.from_msg(info.to_msg()) == info
    assert info.n_bins == 5
    np.testing.assert_allclose(info.frequencies, [0, 2, 4, 6, 8])
    values = np.arange(10.0).reshape(2, 5)
    msg = pack_result("spectrum", 3, 1.5, 2.0, values, info.info_id, 4)
    frame = unpack_result("spectrum", msg, info)
    assert (frame.sequence, frame.t_start, frame.t_end, frame.info_id, frame.aux) == (
        3, 1.5, 2.0, info.info_id, 4.0)
    np.testing.assert_array_equal(frame.values, values)
    full = _spectrum_info(kind="full_spectrum", channels=("a/b",), units=("m",), f0=-8.0)
    assert full.n_bins == 9 and full.frequencies[4] == 0.0
    with pytest.raises(LayoutError, match="description"):
        unpack_result("spectrum", pack_result("spectrum", 0, 0, 0, np.zeros((2, 4)), 0), info)
    with pytest.raises(LayoutError, match="dims"):
        unpack_result("vectors", msg)
    with pytest.raises(LayoutError, match="info_id"):
        unpack_result("spectrum", pack_result("spectrum", 3, 1.5, 2.0, values, 1, 4), info)
    with pytest.raises(LayoutError, match="bad"):
        SpectrumInfo.from_json('{"kind": "spectrum"}')


def test_vector_and_orbit_tables():
    orders = (0.5, 1.0)
    fields, units = vector_fields(orders)
    assert fields == ("0.5X_amplitude", "0.5X_phase_lag", "1X_amplitude", "1X_phase_lag",
                      "direct_pk_pk", "subsync_rms")
    assert units == ("m", "rad", "m", "rad", "m", "m")
    amp, lag = np.array([[1.0, 2.0], [3.0, 4.0]]), np.array([[0.1, 0.2], [0.3, 0.4]])
    table = vector_table(amp, lag, np.array([5.0, 6.0]), np.array([7.0, 8.0]))
    np.testing.assert_array_equal(table[1], [3.0, 0.3, 4.0, 0.4, 6.0, 8.0])
    info = TableInfo("vectors", ("a", "b"), fields, units, "peak", orders)
    assert TableInfo.from_msg(info.to_msg()) == info
    frame = unpack_result("vectors", pack_result("vectors", 0, 0, 1, table, info.info_id, 9.0),
                          info)
    assert frame.aux == 9.0
    ofields, ounits = orbit_fields(orders)
    assert len(ofields) == len(ounits) == 12 and ofields[4] == "0.5X_major_angle"
    cols = [np.full((1, 2), float(i)) for i in range(6)]
    np.testing.assert_array_equal(orbit_table(*cols)[0], np.tile(np.arange(6.0), 2))


# -- the node over DDS ---------------------------------------------------------------------------

FS = 2560.0
DT = 1.0 / FS
CHUNK = 128
OMEGA = 2 * math.pi * 20.0  # 1200 rpm, on a line of the 2 Hz grid below
AMP_1X, LAG_1X = 8e-6, 0.5  # m 0-pk, rad
AMP_2X = 1e-6
NODE_ARGS = ["--ros-args", "-p", "lines:=100", "-p", "fmax:=200.0", "-p",
             "diagnostic_period:=0.5"]
PROBES = ChannelInfo("probes", ("left_x", "left_y"), ("m", "m"), DT, (
    ("pairs", [["left_x", "left_y"]]), ("probe_angles_deg", [45.0, 135.0])))
KEYPHASOR = ChannelInfo("keyphasor", ("shaft_angle", "shaft_speed"), ("rad", "rad/s"), DT)


def _probe_chunk(k):
    phi = OMEGA * np.arange(k * CHUNK, (k + 1) * CHUNK) * DT
    # A forward circular 1X orbit in the probes' frame, plus 2X on the X probe only.
    x = np.vstack([AMP_1X * np.cos(phi - LAG_1X) + AMP_2X * np.cos(2 * phi),
                   AMP_1X * np.sin(phi - LAG_1X)])
    return pack_waveform(k, k * CHUNK, DT, x, PROBES.info_id), phi


class Source:
    """Test-side node: publishes probes + keyphasor chunks, records what the FFT node sends."""

    def __init__(self, context):
        self.node = rclpy.create_node("fft_test_source", context=context)
        n = self.node
        self.probes = n.create_publisher(Float64MultiArray, "probes", 50)
        self.keyphasor = n.create_publisher(Float64MultiArray, "keyphasor", 50)
        self.bad = n.create_publisher(Float64MultiArray, "probes", 50)
        for topic, info in (("probes/info", PROBES), ("keyphasor/info", KEYPHASOR)):
            n.create_publisher(String, topic, LATCHED).publish(info.to_msg())
        self.got: dict[str, list] = {}
        for kind in ("spectrum", "full_spectrum", "vectors", "orbits"):
            n.create_subscription(Float64MultiArray, kind, self._keep(kind), 50)
            n.create_subscription(String, f"{kind}/info", self._keep(f"{kind}/info"), LATCHED)
        n.create_subscription(DiagnosticArray, "/diagnostics", self._keep("diagnostics"), 50)
        self.params = n.create_client(SetParameters, "/fft/set_parameters")
        self.k = 0
        self.skip = False  # set to drop the next chunk pair: a gap in the stream
        n.create_timer(0.01, self._publish)  # 5× real time
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(n)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def _keep(self, key):
        return lambda msg: self.got.setdefault(key, []).append(msg)

    def _publish(self):
        if self.skip:
            self.skip, self.k = False, self.k + 1
            return
        msg, phi = _probe_chunk(self.k)
        self.probes.publish(msg)
        self.keyphasor.publish(pack_waveform(self.k, self.k * CHUNK, DT,
                                             np.vstack([phi, np.full_like(phi, OMEGA)]),
                                             KEYPHASOR.info_id))
        self.k += 1

    def count(self, key):
        return len(self.got.get(key, []))

    def wait_for(self, what, predicate, timeout=TIMEOUT):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            found = predicate()
            if found:
                return found
            time.sleep(0.05)
        raise AssertionError(f"timed out after {timeout} s waiting for {what}")

    def status(self, name, since=0):
        """Statuses ``fft: <name>`` from diagnostics arrays received after index ``since``."""
        arrays = self.got.get("diagnostics", [])[since:]
        return [s for a in arrays for s in a.status if s.name == f"fft: {name}"]

    def set_parameter(self, name, value):
        if isinstance(value, str):
            pv = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value)
        else:
            pv = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(value))
        assert self.params.wait_for_service(timeout_sec=TIMEOUT), "no /fft/set_parameters"
        future = self.params.call_async(SetParameters.Request(
            parameters=[Parameter(name=name, value=pv)]))
        self.wait_for(f"set {name}", future.done)
        return future.result().results[0]

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()


@pytest.fixture(scope="module")
def fft():
    """The ``fft`` executable in its own random ROS domain, and a :class:`Source` beside it."""
    reserved = Domain()
    domain = reserved.id
    log = open(Path(os.environ.get("TMPDIR", "/tmp")) / f"fft_node_{domain}.log", "w+")
    proc = subprocess.Popen([str(BIN / "fft"), *NODE_ARGS], env=reserved.env,
                            stdout=log, stderr=subprocess.STDOUT)
    mp = pytest.MonkeyPatch()
    mp.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    context = rclpy.context.Context()
    rclpy.init(context=context, domain_id=domain)
    source = None
    try:
        source = Source(context)
        source.proc = proc
        source.wait_for("vectors from the node",
                        lambda: proc.poll() is not None or source.count("vectors") >= 3)
        assert proc.poll() is None, "fft exited early"
        yield source
    finally:
        if source is not None:
            source.close()
        context.try_shutdown()
        mp.undo()
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        log.seek(0)
        sys.stdout.write(log.read())
        log.close()
        reserved.release()


def _latest(fft, kind, info_type):
    info = info_type.from_msg(fft.got[f"{kind}/info"][-1])
    return info, unpack_result(kind, fft.got[kind][-1], info)


@pytest.mark.ros
def test_node_publishes_spectra_and_1x_vectors(fft):
    vinfo, vec = _latest(fft, "vectors", TableInfo)
    assert vinfo.scaling == "peak_to_peak" and vinfo.orders == (0.5, 1.0, 2.0)
    row = dict(zip(vinfo.fields, vec.values[0], strict=True))
    assert row["1X_amplitude"] == pytest.approx(2 * AMP_1X, rel=1e-6)  # pk-pk
    assert abs(row["1X_phase_lag"] - LAG_1X) < math.radians(0.5)
    assert row["2X_amplitude"] == pytest.approx(2 * AMP_2X, rel=1e-6)
    assert vec.aux == pytest.approx(OMEGA)
    sinfo, spec = _latest(fft, "spectrum", SpectrumInfo)
    assert (sinfo.df, sinfo.block_samples, sinfo.window) == (2.0, 1280, "hann")
    line = int(round(OMEGA / (2 * math.pi) / sinfo.df))
    assert spec.values[1, line] == pytest.approx(2 * AMP_1X, rel=1e-6)  # on-line: exact
    assert spec.t_end - spec.t_start == pytest.approx((sinfo.block_samples - 1) * DT)
    finfo, full = _latest(fft, "full_spectrum", SpectrumInfo)
    centre = finfo.lines
    assert full.values[0, centre + line] == pytest.approx(2 * AMP_1X, rel=1e-6)  # forward
    assert full.values[0, centre - line] < 1e-6 * AMP_1X
    oinfo, orb = _latest(fft, "orbits", TableInfo)
    orbit = dict(zip(oinfo.fields, orb.values[0], strict=True))
    assert orbit["1X_precession"] == 1.0
    assert orbit["1X_major"] == pytest.approx(2 * AMP_1X, rel=1e-6)


@pytest.mark.ros
def test_alarm_limit_below_the_amplitude_gives_warn(fft):
    def probe_level(since):
        return fft.status("probe left_x", since)

    fft.wait_for("an OK probe status", lambda: any(
        s.level == DiagnosticStatus.OK for s in probe_level(0)))
    # left_x reads 2·(AMP_1X + AMP_2X) pk-pk at most: an alarm at 0.75 of 2·AMP_1X lies below
    # it, and the default danger limit (1.5 × alarm) above it.
    alarm = 0.75 * 2 * AMP_1X
    since = fft.count("diagnostics")
    assert fft.set_parameter("alarm_limit", alarm).successful
    warn = fft.wait_for("a WARN probe status", lambda: [
        s for s in probe_level(since) if s.level == DiagnosticStatus.WARN])[-1]
    values = {kv.key: kv.value for kv in warn.values}
    assert float(values["alarm_limit_m"]) == pytest.approx(alarm)
    assert float(values["danger_limit_m"]) == pytest.approx(1.5 * alarm)
    assert values["limit_source"] == "parameter"
    assert alarm < float(values["direct_pk_pk_m"]) < 1.5 * alarm
    since = fft.count("diagnostics")
    assert fft.set_parameter("danger_limit", 1.1 * alarm).successful
    fft.wait_for("an ERROR probe status", lambda: any(
        s.level == DiagnosticStatus.ERROR for s in probe_level(since)))
    since = fft.count("diagnostics")
    assert fft.set_parameter("danger_limit", 0.0).successful
    assert fft.set_parameter("alarm_limit", 0.0).successful
    fft.wait_for("OK again", lambda: any(
        s.level == DiagnosticStatus.OK for s in probe_level(since)))


@pytest.mark.ros
def test_bad_messages_give_warn_and_the_node_keeps_working(fft):
    since, seen = fft.count("diagnostics"), fft.count("vectors")
    wrong = Float64MultiArray(data=[1.0, 2.0, 3.0])
    wrong.layout.dim = [MultiArrayDimension(label="channel", size=1, stride=3)]
    fft.bad.publish(wrong)
    nan_msg, _ = _probe_chunk(0)
    nan_msg.data[20] = float("nan")
    fft.bad.publish(nan_msg)
    warn = fft.wait_for("an input WARN", lambda: [
        s for s in fft.status("input", since) if s.level == DiagnosticStatus.WARN])[0]
    assert "rejected probes" in warn.message
    fft.wait_for("both rejections counted", lambda: [
        s for s in fft.status("input", since)
        if int({kv.key: kv.value for kv in s.values}["chunks_rejected"]) >= 2])
    after = fft.count("diagnostics")
    ok = fft.wait_for("input OK again", lambda: [
        s for s in fft.status("input", after) if s.level == DiagnosticStatus.OK])[-1]
    assert {kv.key: kv.value for kv in ok.values}["gap"] == "0"  # the buffer was not reset
    fft.wait_for("more vectors", lambda: fft.count("vectors") > seen + 3)
    vinfo, vec = _latest(fft, "vectors", TableInfo)
    row = dict(zip(vinfo.fields, vec.values[0], strict=True))
    assert row["1X_amplitude"] == pytest.approx(2 * AMP_1X, rel=1e-6)


@pytest.mark.ros
def test_bad_parameter_update_is_rejected_with_a_reason(fft):
    for name, value, reason in (("window", "kaiser", "window must be one of"),
                                ("fmax", 2000.0, "Nyquist"),
                                ("averaging", "median", "averaging must be one of"),
                                ("overlap", 0.95, "")):
        result = fft.set_parameter(name, value)
        assert not result.successful
        assert reason in result.reason and result.reason
    assert fft.proc.poll() is None
    seen = fft.count("spectrum/info")
    assert fft.set_parameter("window", "flattop").successful
    fft.wait_for("new spectrum/info", lambda: fft.count("spectrum/info") > seen)
    assert SpectrumInfo.from_msg(fft.got["spectrum/info"][-1]).window == "flattop"
    count = fft.count("spectrum")
    fft.wait_for("spectra with the new window", lambda: fft.count("spectrum") > count + 3)
    sinfo, spec = _latest(fft, "spectrum", SpectrumInfo)
    assert spec.info_id == sinfo.info_id
    assert spec.values[1, 10] == pytest.approx(2 * AMP_1X, rel=1e-6)


@pytest.mark.ros
def test_a_gap_resets_and_is_flagged(fft):
    since, seen = fft.count("diagnostics"), fft.count("vectors")
    fft.skip = True
    warn = fft.wait_for("a discontinuity WARN", lambda: [
        s for s in fft.status("input", since) if s.level == DiagnosticStatus.WARN])[0]
    assert "discontinuity" in warn.message and "reset" in warn.message
    after = fft.count("diagnostics")
    ok = fft.wait_for("input OK after the gap", lambda: [
        s for s in fft.status("input", after) if s.level == DiagnosticStatus.OK])[-1]
    assert {kv.key: kv.value for kv in ok.values}["gap"] == "1"
    fft.wait_for("vectors after the gap", lambda: fft.count("vectors") > seen + 2)
    vinfo, vec = _latest(fft, "vectors", TableInfo)
    assert vec.values[0, vinfo.fields.index("1X_amplitude")] == pytest.approx(2 * AMP_1X,
                                                                              rel=1e-6)


@pytest.mark.ros
def test_bad_startup_parameters_exit_nonzero_naming_the_field():
    cases = [(("-p", "lines:=7"), "parameter lines"),
             (("-p", "window:=kaiser"), "window must be one of"),
             (("-p", "fmax:=2.0e6"), "parameter fmax")]
    with Domain() as domain:
        processes = [NodeProcess([str(BIN / "fft"), "--ros-args", *args], domain.env)
                     for args, _ in cases]
        try:
            for process, (_, text) in zip(processes, cases, strict=True):
                assert process.wait(timeout=TIMEOUT) == 1
                output = process.output()
                assert "cannot start" in output and text in output, output
                assert "Traceback" not in output, output
        finally:
            for process in processes:
                process.stop()
