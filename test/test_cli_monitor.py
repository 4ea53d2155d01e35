"""``rotor-sim monitor`` and ``export``: the FFT node's results offline, and tables with units."""

import csv
import math
import time

import numpy as np
import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from mcap_ros2.reader import read_ros2_messages  # noqa: E402
from std_msgs.msg import Float64MultiArray, String  # noqa: E402

from rotor_sim_ros.messages.diagnostics import status_values  # noqa: E402
from rotor_sim_ros.messages.spectrum import (  # noqa: E402
    SpectrumInfo,
    TableInfo,
    unpack_result,
)
from rotor_sim_ros.monitoring import ConditionMonitor, MonitorConfig, ProbeSetup  # noqa: E402
from rotor_sim_ros.tools import cli  # noqa: E402
from rotor_sim_ros.tools.bag import read_streams, scan_bag  # noqa: E402
from rotor_sim_ros.tools.export import unit_suffix  # noqa: E402

LINES = 200  # blocks of 5120 samples (0.2 s at 25.6 kHz), a result set every 0.1 s
KINDS = ("spectrum", "full_spectrum", "vectors", "orbits")


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    out = tmp_path_factory.mktemp("monitor") / "jeffcott.mcap"
    assert cli.main(["simulate", "jeffcott", "--duration", "0.8", "--out", str(out),
                     "--no-progress"]) == 0
    return out


@pytest.fixture(scope="module")
def monitored(bag):
    out = bag.with_name("monitored.mcap")
    assert cli.main(["monitor", str(bag), "--out", str(out), "--lines", str(LINES),
                     "--scaling", "peak"]) == 0
    return scan_bag(out)


def _frames(scan, kind):
    info_type = SpectrumInfo if "spectrum" in kind else TableInfo
    info = info_type.from_json(scan.strings[f"/{kind}/info"][0][1])
    return info, [unpack_result(kind, m, info) for _, m in scan.arrays[f"/{kind}"]]


def test_monitor_bag_holds_the_fft_nodes_topics(monitored):
    assert {f"/{k}" for k in KINDS} <= set(monitored.arrays)
    assert {f"/{k}/info" for k in KINDS} <= set(monitored.strings)
    counts = {k: len(monitored.arrays[f"/{k}"]) for k in KINDS}
    # 0.8 s minus the resampler's delay, blocks of 0.2 s every 0.1 s: 6 or 7 result sets
    assert len(set(counts.values())) == 1 and counts["vectors"] in (6, 7), counts
    sequences = [f.sequence for f in _frames(monitored, "vectors")[1]]
    assert sequences == list(range(len(sequences)))
    assert monitored.topics["/diagnostics"] == ("diagnostic_msgs/msg/DiagnosticArray",
                                                counts["vectors"])


def test_monitor_equals_the_monitor_fed_the_whole_recording(bag, monitored):
    """Same results as an independent feed: the whole recording pushed as one chunk."""
    rec = read_streams(bag)
    probes, keyphasor = rec.stream("probes"), rec.stream("keyphasor")
    setup = ProbeSetup.from_description(probes.channels, dict(probes.info.extra))
    monitor = ConditionMonitor(MonitorConfig(lines=LINES, scaling="peak"), setup,
                               keyphasor.channels, probes.dt)
    first = int(probes.index[0])
    monitor.push_probes(0, first, probes.dt, probes.data)
    results = monitor.push_keyphasor(0, first, probes.dt, keyphasor.data)
    info, frames = _frames(monitored, "vectors")
    assert len(results) == len(frames)
    column = info.fields.index("1X_amplitude")
    for r, f in zip(results, frames, strict=True):
        np.testing.assert_allclose(f.values[:, column], r.vectors.amplitude[:, 1], rtol=1e-12)
        assert (f.t_start, f.t_end) == pytest.approx((r.block_t_start, r.t_end), abs=1e-12)
        assert f.aux == pytest.approx(r.vectors.speed, rel=1e-12)
    sinfo, spectra = _frames(monitored, "spectrum")
    np.testing.assert_allclose(spectra[-1].values, results[-1].spectrum.amplitude("peak"),
                               rtol=1e-12, atol=1e-18)


def test_monitor_1x_vector_is_the_probe_fourier_coefficient(bag, monitored):
    """The 1X amplitude from an independent computation: the DFT over whole revolutions."""
    rec = read_streams(bag)
    info, frames = _frames(monitored, "vectors")
    f = frames[-1]
    probes, keyphasor = rec.stream("probes"), rec.stream("keyphasor")
    t = probes.times
    phi = keyphasor.channel("shaft_angle")
    inside = (t >= f.t_start) & (t <= f.t_end)
    revs = np.floor((phi[inside] - phi[inside][0]) / (2 * math.pi))
    whole = revs < revs.max()  # whole revolutions only
    for c in range(len(probes.channels)):
        x = probes.data[c, inside][whole]
        p = phi[inside][whole]
        a = 2 * np.mean(x * np.exp(-1j * p))  # steady state: a constant-speed 1X
        assert f.values[c, info.fields.index("1X_amplitude")] == pytest.approx(abs(a),
                                                                               rel=2e-3)


def test_monitor_writes_the_alarm_statuses(monitored):
    arrays = [m.ros_msg for m in read_ros2_messages(str(monitored.path),
                                                    topics=["/diagnostics"])]
    last = arrays[-1]
    names = [s.name for s in last.status]
    assert names == ["fft: input", "fft: probe left_x", "fft: probe left_y",
                     "fft: probe right_x", "fft: probe right_y"]
    values = status_values(last.status[1])
    _, frames = _frames(monitored, "vectors")
    assert float(values["t_end_s"]) == pytest.approx(frames[-1].t_end, abs=1e-6)
    assert values["limit_source"] == "API 617"
    assert float(values["alarm_limit_m"]) == pytest.approx(25.4e-6)  # 3000 rpm < 12000 rpm


@pytest.mark.parametrize("args, message", [
    (["--lines", "7"], "--lines 7: must be in [100, 6400]"),
    (["--window", "boxcar"], "--window: window must be one of"),
    (["--overlap", "0.95"], "--overlap 0.95: must be in [0, 0.9]"),
    (["--fmax", "20000"], "Nyquist"),
    (["--alarm-limit", "2e-5", "--danger-limit", "1e-5"], "must exceed"),
])
def test_monitor_bad_options_exit_2(bag, tmp_path, capsys, args, message):
    out = tmp_path / "m.mcap"
    assert cli.main(["monitor", str(bag), "--out", str(out), *args]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_monitor_bad_files_exit_2(bag, tmp_path, capsys):
    assert cli.main(["monitor", str(tmp_path / "none.mcap"), "--out",
                     str(tmp_path / "m.mcap")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert cli.main(["monitor", str(bag), "--out", str(bag), "--force"]) == 2
    assert "is the input bag" in capsys.readouterr().err
    not_a_bag = tmp_path / "x.mcap"
    not_a_bag.write_text("hello")
    assert cli.main(["monitor", str(not_a_bag), "--out", str(tmp_path / "m.mcap")]) == 2
    assert "not a readable MCAP bag" in capsys.readouterr().err


def test_unit_suffixes():
    assert [unit_suffix(u) for u in ("m", "rad/s", "N*m", "N·m", "1", "")] == [
        "_m", "_rad_per_s", "_N_m", "_N_m", "", ""]


@pytest.mark.parametrize("fmt", ["csv", "parquet", "npz"])
def test_export_tables_carry_units_and_the_bag_values(bag, monitored, tmp_path, fmt):
    out = tmp_path / fmt
    assert cli.main(["export", str(monitored.path.with_name("jeffcott.mcap")), "--format",
                     fmt, "--out", str(out)]) == 0
    rec = read_streams(bag)
    files = {p.stem for p in out.iterdir()}
    assert {"probes", "keyphasor", "journal", "bearing_forces", "pads", "nodes", "vectors",
            "orbits", "ground_truth"} == files
    truth = _read_table(out / f"ground_truth.{fmt}", fmt)  # a healthy run: no fault
    assert len(truth["first_index"]) == len(rec.truth) and set(truth["fault"]) == {""}
    table = _read_table(out / f"probes.{fmt}", fmt)
    probes = rec.stream("probes")
    assert list(table)[:2] == ["sample_index", "time_s"]
    for c, name in enumerate(probes.channels):
        np.testing.assert_array_equal(np.asarray(table[f"{name}_m"], float), probes.data[c])
    np.testing.assert_array_equal(np.asarray(table["time_s"], float), probes.times)
    kp = _read_table(out / f"keyphasor.{fmt}", fmt)
    assert {"shaft_angle_rad", "shaft_speed_rad_per_s"} <= set(kp)
    pads = _read_table(out / f"pads.{fmt}", fmt)
    assert {"left_pad1_force_N", "left_pad1_moment_N_m", "left_pad1_h_min_m"} <= set(pads)
    vectors = _read_table(out / f"vectors.{fmt}", fmt)
    assert {"channel", "t_start_s", "speed_rad_per_s", "1X_amplitude_m",
            "1X_phase_lag_rad", "direct_pk_pk_m"} <= set(vectors)
    orbits = _read_table(out / f"orbits.{fmt}", fmt)
    assert "1X_precession" in orbits and "1X_major_angle_rad" in orbits


def test_export_of_a_monitor_bag_gives_its_vectors(monitored, tmp_path):
    out = tmp_path / "tables"
    assert cli.main(["export", str(monitored.path), "--format", "csv", "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} == {"vectors.csv", "orbits.csv"}
    table = _read_table(out / "vectors.csv", "csv")
    info, frames = _frames(monitored, "vectors")
    rows = [np.asarray(table["1X_amplitude_m"], float)[i::len(info.channels)]
            for i in range(len(info.channels))]
    for c in range(len(info.channels)):
        np.testing.assert_array_equal(rows[c], [f.values[c, 2] for f in frames])
    assert table["channel"][:4] == list(info.channels)
    assert cli.main(["export", str(monitored.path), "--format", "csv", "--out", str(out)]) == 2


def _numbers_or_text(col):
    try:
        return np.array(col, float)
    except ValueError:  # a text column (the ground truth's fault, kind, whirl, flags)
        return list(col)


def _read_table(path, fmt):
    if fmt == "csv":
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        cols = list(zip(*rows[1:], strict=True)) or [()] * len(rows[0])
        return {name: list(col) if name == "channel" else _numbers_or_text(col)
                for name, col in zip(rows[0], cols, strict=True)}
    if fmt == "parquet":
        import pyarrow.parquet as pq
        t = pq.read_table(path)
        return {n: t.column(n).to_pylist() for n in t.column_names}
    with np.load(path) as d:
        return {n: d[n] for n in d.files}


# -- the live FFT node on the same data ----------------------------------------------------------

@pytest.mark.ros
def test_offline_results_equal_the_live_fft_nodes(bag, monitored):
    """The bag's probe and keyphasor chunks published to the ``fft`` executable give, message
    for message, the result values and descriptions ``rotor-sim monitor`` wrote."""
    from rosutil import BIN, LATCHED, RELIABLE, Domain, Listener, NodeProcess, wait_until

    scan = scan_bag(bag)
    expected = {k: [np.asarray(m.data) for _, m in monitored.arrays[f"/{k}"]] for k in KINDS}
    with Domain() as domain, NodeProcess(
            [str(BIN / "fft"), "--ros-args", "-p", f"lines:={LINES}", "-p", "scaling:=peak",
             "-p", "diagnostic_period:=0.2"], domain.env) as node:
        listener = Listener(domain)
        try:
            for kind in KINDS:
                listener.subscribe(kind, Float64MultiArray, RELIABLE)
                listener.subscribe(f"{kind}/info", String, LATCHED)
            listener.subscribe("/diagnostics", DiagnosticArray, RELIABLE)
            pubs = {t: listener.node.create_publisher(Float64MultiArray, t, 200)
                    for t in ("probes", "keyphasor")}
            for topic in ("probes", "keyphasor"):
                listener.node.create_publisher(String, f"{topic}/info", LATCHED).publish(
                    String(data=scan.strings[f"/{topic}/info"][0][1]))
            wait_until("the fft node's subscriptions", lambda: all(
                p.get_subscription_count() >= 1 for p in pubs.values()), process=node)
            wait_until("the fft node's descriptions", lambda: all(
                listener.count(f"{k}/info") for k in KINDS), process=node)
            for (_, p), (_, k) in zip(scan.arrays["/probes"], scan.arrays["/keyphasor"],
                                      strict=True):
                pubs["probes"].publish(p)
                pubs["keyphasor"].publish(k)
                time.sleep(0.03)
            n = len(expected["vectors"])
            wait_until(f"{n} result sets", lambda: all(
                listener.count(k) >= n for k in KINDS), timeout=60, process=node)
            for kind in KINDS:
                assert listener.get(f"{kind}/info")[-1].data == \
                    monitored.strings[f"/{kind}/info"][0][1]
                got = [np.asarray(m.data) for m in listener.get(kind)]
                assert len(got) == n
                for live, offline in zip(got, expected[kind], strict=True):
                    np.testing.assert_array_equal(live, offline)
            last_t_end = f"{_frames(monitored, 'vectors')[1][-1].t_end:.6f}"

            def live_probe_status():
                for array in reversed(listener.get("/diagnostics")):
                    for s in array.status:
                        if s.name == "fft: probe left_x" and \
                                status_values(s)["t_end_s"] == last_t_end:
                            return s
                return None

            live = wait_until("the last block's probe status", live_probe_status,
                              process=node)
        finally:
            listener.close()
    offline = [m.ros_msg for m in read_ros2_messages(str(monitored.path),
                                                     topics=["/diagnostics"])][-1].status[1]
    assert live.level == bytes([offline.level])  # mcap_ros2 decodes a byte as an int
    assert live.message == offline.message
    assert status_values(live) == status_values(offline)
