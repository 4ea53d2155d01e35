"""``rotor-sim simulate``: the bag holds what the live simulator publishes, computed here with the
same core and packing code; interrupted, failed and refused runs; argument errors."""

import json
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

pytest.importorskip("rclpy")

from mcap.reader import make_reader  # noqa: E402
from mcap_ros2.reader import read_ros2_messages  # noqa: E402
from rclpy.serialization import deserialize_message  # noqa: E402
from rosbags.highlevel import AnyReader  # noqa: E402
from rosbags.interfaces import QosDurability  # noqa: E402
from rosbags.typesys import Stores, get_typestore  # noqa: E402
from std_msgs.msg import String  # noqa: E402

from rotor_sim_ros.core.failures import SimulationFailure  # noqa: E402
from rotor_sim_ros.core.modelfile import load_model  # noqa: E402
from rotor_sim_ros.core.output import OutputStage  # noqa: E402
from rotor_sim_ros.core.scenariofile import load_scenario  # noqa: E402
from rotor_sim_ros.core.simulation import METHODS, Simulation  # noqa: E402
from rotor_sim_ros.messages.diagnostics import ERROR, OK, clock_message  # noqa: E402
from rotor_sim_ros.messages.ground_truth import unpack_schedule, unpack_truth  # noqa: E402
from rotor_sim_ros.messages.streams import OutputStreams  # noqa: E402
from rotor_sim_ros.messages.waveform import unpack_waveform  # noqa: E402
from rotor_sim_ros.paths import resolve_model  # noqa: E402
from rotor_sim_ros.tools import cli, common  # noqa: E402
from rotor_sim_ros.tools.bag import (  # noqa: E402
    RESULT_METADATA,
    RUN_METADATA,
    message_definition,
    read_streams,
)

ROTOR_SIM = Path(sys.executable).with_name("rotor-sim")
NS = 1_000_000_000
#: Keys of the live node's simulator status (``core.run.Run.status_values``).
STATUS_KEYS = {"state", "sim_time", "integrator_time", "real_time_factor",
               "target_real_time_factor", "chunk_compute_time", "chunk_compute_time_mean",
               "capacity_real_time_factor", "chunk_duration", "chunk_integrate_time_mean",
               "chunk_resample_time_mean", "chunk_pack_time_mean", "chunk_publish_time_mean",
               "chunks_published", "sequence", "first_chunk_latency", "model", "scenario",
               "method", "dt", "tolerance", "speed", "speed_rpm", "target_speed", "unbalance",
               "pending_events", "last_event", "contact"}
STEP_SCENARIO = """\
format: rotor_sim_ros/scenario/1
name: quick_step
description: jeffcott, unbalance doubled at t = 0.1 s
model: jeffcott
duration: 0.2
events:
  - time: 0.1
    name: doubled
    set_unbalance:
      - {node: 4, magnitude: 4.0e-4, phase_deg: 30.0}
"""


def _ns(t):
    return round(t * NS)


def expected_run(model_name, scenario=None, duration=0.2, chunk_duration=0.05, seed=0,
                 sample_rate=25600.0):
    """What the live node publishes, chunk by chunk: (stamp, [(topic, msg)], last sample time)."""
    model = load_model(resolve_model(model_name))
    sim = Simulation(model, scenario, method="rosw", seed=seed)
    stage = OutputStage(sim, sample_rate)
    streams = OutputStreams(stage)
    n = max(1, round(chunk_duration / sim.dt))
    chunks = []
    for _ in range(math.ceil(duration / (n * sim.dt) - 1e-9)):
        out = stage.process(sim.advance(n))
        chunks.append((_ns(sim.t), streams.pack(out),
                       (out.first_index + out.n - 1) * out.dt))
    return streams, chunks


def same(raw, msg):
    """Whether serialized ``raw`` decodes to a message equal to ``msg`` (every field; arrays
    element by element). Bytes are not compared: CDR alignment padding is not initialised."""
    return deserialize_message(raw, type(msg)) == msg


def file_order(path):
    """(topic, log_time, publish_time, schema name, data) of every message, in file order."""
    with open(path, "rb") as f:
        return [(c.topic, m.log_time, m.publish_time, s.name, bytes(m.data))
                for s, c, m in make_reader(f).iter_messages(log_time_order=False)]


@pytest.fixture(scope="module")
def step_bag(tmp_path_factory):
    d = tmp_path_factory.mktemp("sim")
    scenario_file = d / "quick_step.yaml"
    scenario_file.write_text(STEP_SCENARIO)
    out = d / "jeffcott.mcap"
    rc = cli.main(["simulate", "--scenario", str(scenario_file), "--out", str(out),
                   "--no-progress"])
    assert rc == 0
    return out, load_scenario(scenario_file, resolve_model)


def test_bag_equals_core_and_streams(step_bag):
    path, scenario = step_bag
    streams, chunks = expected_run("jeffcott", scenario)
    records = file_order(path)

    # latched descriptions first, at t = 0, exactly the streams' info messages, then the
    # fault schedule (this scenario has no faults)
    infos = streams.info_messages()
    head = records[:len(infos) + 1]
    assert [(r[0], r[1], r[3]) for r in head] == [
        (f"/{t}", 0, "std_msgs/msg/String") for t, _ in infos] + [
        ("/ground_truth/schedule", 0, "std_msgs/msg/String")]
    assert all(same(r[4], m) for r, (_, m) in zip(head, infos, strict=False))
    schedule = unpack_schedule(deserialize_message(head[-1][4], String))
    assert (schedule["faults"], schedule["model"], schedule["scenario"]) == (
        [], "jeffcott", "quick_step")

    # then per chunk: every stream in OutputStreams order, /ground_truth, /clock,
    # /diagnostics, all at the sim time of the chunk end
    body = records[len(infos) + 1:]
    per_chunk = len(streams.streams) + 3
    assert len(body) == per_chunk * len(chunks)
    for k, (stamp, messages, last_sample) in enumerate(chunks):
        got = body[k * per_chunk:(k + 1) * per_chunk]
        assert [r[0] for r in got] == [f"/{t}" for t, _ in messages] + [
            "/ground_truth", "/clock", "/diagnostics"]
        assert {(r[1], r[2]) for r in got} == {(stamp, stamp)}
        for r, (_, msg) in zip(got, messages, strict=False):
            assert same(r[4], msg)  # layout and every sample exactly equal
        truth = unpack_truth(deserialize_message(got[-3][4], String))
        head_of = unpack_waveform(dict(messages)["probes"])
        assert (truth["sequence"], truth["first_index"], truth["n"]) == (
            head_of.sequence, head_of.first_index, head_of.data.shape[1])
        assert truth["healthy"] and truth["faults"] == []
        assert same(got[-2][4], clock_message(last_sample))
    assert chunks[-1][0] == _ns(0.2)


def test_both_readers_decode_the_same_arrays(step_bag):
    path, scenario = step_bag
    streams, chunks = expected_run("jeffcott", scenario)
    expected = {f"/{s.topic}": np.concatenate(
        [np.asarray(dict(m)[s.topic].data) for _, m, _ in chunks]) for s in streams.streams}

    store = get_typestore(Stores.ROS2_JAZZY)
    by_rosbags = {}
    with AnyReader([path], default_typestore=store) as reader:
        conns = {c.topic: c for c in reader.connections}
        for s in streams.streams:
            c = conns[f"/{s.info_topic}"]
            assert c.msgtype == "std_msgs/msg/String"
            assert c.ext.offered_qos_profiles[0].durability == QosDurability.TRANSIENT_LOCAL
            assert conns[f"/{s.topic}"].ext.offered_qos_profiles[0].durability == \
                QosDurability.VOLATILE
        assert conns["/clock"].msgtype == "rosgraph_msgs/msg/Clock"
        assert conns["/diagnostics"].msgtype == "diagnostic_msgs/msg/DiagnosticArray"
        for conn, _stamp, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.msgtype == "std_msgs/msg/Float64MultiArray":
                by_rosbags.setdefault(conn.topic, []).append(np.asarray(msg.data))
    for topic, data in expected.items():
        np.testing.assert_array_equal(np.concatenate(by_rosbags[topic]), data)

    by_mcap = {}
    statuses = []
    for m in read_ros2_messages(str(path)):
        if m.schema.name == "std_msgs/msg/Float64MultiArray":
            by_mcap.setdefault(m.channel.topic, []).append(np.asarray(m.ros_msg.data))
        elif m.channel.topic == "/diagnostics":
            statuses.append((m.log_time_ns, m.ros_msg.status[0]))
        elif m.channel.topic == "/clock":
            assert m.ros_msg.clock.sec * NS + m.ros_msg.clock.nanosec <= m.log_time_ns
    for topic, data in expected.items():
        np.testing.assert_array_equal(np.concatenate(by_mcap[topic]), data)

    # the simulator status: the node's name, identity, keys; the event shows up
    assert len(statuses) == len(chunks)
    for (_, st), (_stamp, _, last) in zip(statuses, chunks, strict=True):
        values = {kv.key: kv.value for kv in st.values}
        assert st.name == "simulator: jeffcott" and st.hardware_id == "/simulator"
        assert st.level == ord(OK) and set(values) == STATUS_KEYS  # mcap_ros2: byte as int
        assert values["sim_time"] == f"{last:.6f}" and values["scenario"] == "quick_step"
    first, last_status = (dict((kv.key, kv.value) for kv in s.values)
                          for s in (statuses[0][1], statuses[-1][1]))
    assert first["pending_events"] == "doubled at 0.1 s" and first["last_event"] == "none"
    assert last_status["pending_events"] == "none"
    assert last_status["last_event"].startswith("doubled at t = 0.1")
    assert "0.0004 kg·m at 30°" in last_status["unbalance"]


def test_schemas_and_metadata(step_bag):
    path, _ = step_bag
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        schemas = {s.name: s for s in summary.schemas.values()}
        meta = {r.name: r.metadata for r in reader.iter_metadata()}
    assert set(schemas) == {"std_msgs/msg/String", "std_msgs/msg/Float64MultiArray",
                            "rosgraph_msgs/msg/Clock", "diagnostic_msgs/msg/DiagnosticArray"}
    for name, schema in schemas.items():
        assert schema.encoding == "ros2msg"
        assert schema.data.decode() == message_definition(name)
    text = schemas["diagnostic_msgs/msg/DiagnosticArray"].data.decode()
    for nested in ("diagnostic_msgs/DiagnosticStatus", "diagnostic_msgs/KeyValue",
                   "std_msgs/Header", "builtin_interfaces/Time"):
        assert f"{'=' * 80}\nMSG: {nested}\n" in text
    assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
    assert summary.statistics.message_count == sum(
        summary.statistics.channel_message_counts.values())
    run = meta[RUN_METADATA]
    assert (run["model"], run["method"], run["seed"], run["scenario"]) == (
        "jeffcott", "rosw", "0", "quick_step")
    summary_json = json.loads(run["model_summary"])
    assert summary_json["bearings"]["left"]["bearing_clearance"] == pytest.approx(4e-5)
    assert meta[RESULT_METADATA]["status"] == "complete"
    assert meta["rosbag2"]["ROS_DISTRO"] == "jazzy"


def test_read_streams_round_trip(step_bag):
    path, scenario = step_bag
    streams, chunks = expected_run("jeffcott", scenario)
    rec = read_streams(path)
    for s in streams.streams:
        got = rec.stream(s.topic)
        assert got.info == s.info and got.gaps == 0 and got.chunks == len(chunks)
        want = np.concatenate([unpack_waveform(dict(m)[s.topic]).data for _, m, _ in chunks],
                              axis=1)
        np.testing.assert_array_equal(got.data, want)
    part = read_streams(path, 0.05, 0.1)
    t = part.stream("probes").times
    assert t[0] == pytest.approx(0.05) and t[-1] == pytest.approx(0.1)


def test_failure_writes_partial_chunk_and_error(tmp_path, capsys):
    out = tmp_path / "contact.mcap"
    # a model whose pads stop the run at a 25 µm film (on_contact: stop)
    path = str(Path(__file__).parent / "data" / "contact_jeffcott.yaml")
    rc = cli.main(["simulate", "--scenario", path, "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == common.EXIT_FAILURE
    assert "film closed (contact)" in err
    scenario = load_scenario(path, resolve_model)
    sim = Simulation(load_model(scenario.model), scenario, method="rosw")
    stage = OutputStage(sim, 25600.0)
    streams = OutputStreams(stage)
    n = round(0.05 / sim.dt)
    expected, event = [], None
    while event is None:
        try:
            chunk = sim.advance(n)
        except SimulationFailure as exc:
            event, chunk = exc.event, exc.partial
        expected.append((_ns(sim.t), streams.pack(stage.process(chunk))))
    assert event.describe() in err
    records = [r for r in file_order(out) if r[3] == "std_msgs/msg/Float64MultiArray"]
    want = [(f"/{t}", stamp, m) for stamp, msgs in expected for t, m in msgs]
    assert [(r[0], r[1]) for r in records] == [(t, stamp) for t, stamp, _ in want]
    assert all(same(r[4], m) for r, (_, _, m) in zip(records, want, strict=True))
    last = [m for m in read_ros2_messages(str(out)) if m.channel.topic == "/diagnostics"][-1]
    status = last.ros_msg.status[0]
    values = {kv.key: kv.value for kv in status.values}
    assert status.level == ord(ERROR) and event.describe() in status.message
    assert values["failure"] == "contact" and values["failure_location"] == event.location
    assert values["state"] == "failed"
    with open(out, "rb") as f:
        meta = {r.name: r.metadata for r in make_reader(f).iter_metadata()}
    assert meta[RESULT_METADATA]["status"] == "failed"


def _read_stderr(proc, buffer):
    while True:
        data = proc.stderr.read1(4096) if hasattr(proc.stderr, "read1") else proc.stderr.read(1)
        if not data:
            return
        buffer.extend(data)


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_leaves_a_valid_bag(tmp_path, sig):
    """SIGINT (Ctrl-C) and SIGTERM (timeout, kill, systemd) both close the bag with every
    complete chunk and the result record; the exit code is 128 + the signal number."""
    out = tmp_path / "long.mcap"
    proc = subprocess.Popen([str(ROTOR_SIM), "simulate", "compressor8_tpb_sfd", "--duration",
                             "30", "--out", str(out), "--progress"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})
    buffer = bytearray()
    reader = threading.Thread(target=_read_stderr, args=(proc, buffer), daemon=True)
    reader.start()
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline:
            text = buffer.decode(errors="replace")
            times = [float(p.split(" /")[0]) for p in text.split("sim t = ")[1:]
                     if " /" in p]
            if times and max(times) >= 0.15:
                break
            assert proc.poll() is None, text
            time.sleep(0.05)
        else:
            pytest.fail(f"no progress within 120 s: {buffer.decode(errors='replace')}")
        proc.send_signal(sig)
        rc = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    reader.join(timeout=5)
    assert rc == 128 + sig, buffer.decode(errors="replace")
    assert f"interrupted by {signal.Signals(sig).name}" in buffer.decode(errors="replace")
    rec = read_streams(out)
    probes = rec.stream("probes")
    assert probes.chunks >= 3 and probes.gaps == 0
    assert 0.15 <= probes.times[-1] < 29.0
    store = get_typestore(Stores.ROS2_JAZZY)
    with AnyReader([out], default_typestore=store) as reader_:
        counts = {c.topic: c.msgcount for c in reader_.connections}
        n = sum(1 for _ in reader_.messages())
    assert counts["/clock"] == counts["/diagnostics"] == probes.chunks
    assert n == sum(counts.values())
    assert sum(1 for _ in read_ros2_messages(str(out))) == n
    with open(out, "rb") as f:
        meta = {r.name: r.metadata for r in make_reader(f).iter_metadata()}
    assert meta[RESULT_METADATA]["status"] == "interrupted"


def test_refuses_to_overwrite(tmp_path, capsys):
    out = tmp_path / "exists.mcap"
    out.write_bytes(b"precious")
    args = ["simulate", "jeffcott", "--duration", "0.05", "--out", str(out)]
    assert cli.main(args) == common.EXIT_USAGE
    err = capsys.readouterr().err
    assert "exists" in err and "--force" in err
    assert out.read_bytes() == b"precious"
    assert cli.main([*args, "--force"]) == common.EXIT_OK
    assert read_streams(out).stream("probes").chunks == 1


def _bad_model(tmp_path):
    text = resolve_model("jeffcott").read_text()
    assert "pad_clearance: 5.0e-5" in text
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace("pad_clearance: 5.0e-5", "pad_clearance: -5.0e-5"))
    return path


@pytest.mark.parametrize("args, words", [
    (["no_such_model"], ["model 'no_such_model' not found", "jeffcott"]),
    (["jeffcott", "--scenario", "no_such_scenario"], ["scenario 'no_such_scenario' not found"]),
    ([], ["give a MODEL"]),
    (["jeffcott", "--duration", "-1"], ["--duration", "must be a finite number > 0"]),
    (["jeffcott", "--duration", "abc"], ["--duration", "not a number"]),
    (["jeffcott", "--method", "euler"], ["--method", "invalid choice"]),
    (["jeffcott", "--dt", "0.01"], ["dt = 0.01", "(0, 1e-3]"]),
    (["jeffcott", "--sample-rate", "0"], ["--sample-rate", "must be in [1, 1e+06] Hz"]),
    (["jeffcott", "--sample-rate", "1e9"], ["--sample-rate", "1e+09", "[1, 1e+06] Hz"]),
    (["jeffcott", "--sample-rate", "100"], ["--sample-rate = 100 Hz", "passes only up to 45 Hz",
                                            "at least 222.2 Hz"]),
    (["jeffcott", "--sample-rate", "1000", "--duration", "0.01"],
     ["--duration 0.01 s", "delays the output", "no sample would be written"]),
    (["jeffcott", "--chunk-duration", "5"], ["--chunk-duration", "[0.005, 1] s"]),
    (["jeffcott", "--tolerance", "0"], ["--tolerance", "must be in [1e-08, 0.1]"]),
    (["jeffcott", "--method", "rk4", "--tolerance", "1e-4"],
     ["--tolerance = 0.0001", "method 'rk4' has no error tolerance (only rosw)"]),
    (["jeffcott", "--dt", "-1e-6"], ["--dt", "must be a finite number > 0"]),
    (["jeffcott", "--seed", "-5"], ["--seed", "-5: must be in [0, 2.14748e+09]"]),
    (["jeffcott", "--seed", "1.5"], ["--seed", "not an integer"]),
    ("BAD_SCENARIO", ["unbalance[0].node = 20", "0..8", "jeffcott"]),
    ("BAD_MODEL", ["pad_clearance = -5e-05", "must be > 0"]),
])
def test_bad_arguments_exit_2(tmp_path, capsys, args, words):
    if args == "BAD_MODEL":
        args = [str(_bad_model(tmp_path))]
    elif args == "BAD_SCENARIO":
        path = tmp_path / "far.yaml"
        path.write_text(STEP_SCENARIO.replace("model: jeffcott\n", "").replace(
            "events:", "unbalance:\n  - {node: 20, magnitude: 1.0e-4}\nevents:"))
        args = ["jeffcott", "--scenario", str(path)]
    out = tmp_path / "x.mcap"
    rc = cli.main(["simulate", *args, "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == common.EXIT_USAGE, err
    for w in words:
        assert w in err, err
    assert not out.exists()


def test_bad_output_paths(tmp_path, capsys):
    assert cli.main(["simulate", "jeffcott", "--out", str(tmp_path / "x.bag")]) == 2
    assert ".mcap" in capsys.readouterr().err
    assert cli.main(["simulate", "jeffcott", "--out", str(tmp_path / "no" / "x.mcap")]) == 2
    assert "does not exist" in capsys.readouterr().err
    (tmp_path / "file.mcap").write_bytes(b"")
    assert cli.main(["simulate", "jeffcott", "--out", str(tmp_path / "file.mcap" / "x.mcap")]) \
        == 2
    assert "file.mcap is a file, not a directory" in capsys.readouterr().err
    assert cli.main(["simulate", "jeffcott"]) == 2
    assert "--out" in capsys.readouterr().err


def test_help_and_method_names(capsys):
    assert tuple(sorted(cli.METHOD_NAMES)) == tuple(sorted(METHODS))
    for command in ("simulate", "plot", "modes", "coefficients"):
        assert cli.main([command, "--help"]) == 0
        assert "usage: rotor-sim " + command in capsys.readouterr().out
    assert cli.main(["--help"]) == 0
    assert cli.main([]) == 2


@pytest.mark.ros
def test_record_of_the_live_node_equals_the_offline_bag(tmp_path):
    """The running simulator node, recorded with ``rotor-sim record``, gives the same topics,
    descriptions, chunks (every sample), clock values and status keys as ``simulate``."""
    from rosgraph_msgs.msg import Clock
    from rosutil import Domain, Listener, NodeProcess, simulator, wait_until

    offline = tmp_path / "offline.mcap"
    assert cli.main(["simulate", "jeffcott", "--duration", "4.0", "--out", str(offline),
                     "--no-progress"]) == 0
    live = tmp_path / "live.mcap"
    with Domain() as domain:
        with NodeProcess([str(ROTOR_SIM), "record", "--out", str(live)], domain.env) as rec:
            wait_until("the recorder", lambda: "recording" in rec.output(), process=rec)
            time.sleep(2.0)  # its subscriptions are announced before the node starts
            listener = Listener(domain)
            try:
                listener.subscribe("/clock", Clock)

                def past_offline_end():
                    clocks = listener.get("/clock")
                    return clocks and clocks[-1].clock.sec * NS + clocks[-1].clock.nanosec > \
                        4.5 * NS

                # the node holds its first chunk until the recorder's probe subscription matches
                with simulator(domain, "-p", "model:=jeffcott", "-p", "scenario:=''",
                               "-p", "real_time_factor:=1.0", "-p", "wait_for_subscribers:=1") \
                        as node:
                    wait_until("sim time past the offline bag's 4 s", past_offline_end,
                               timeout=90, process=node)
                    time.sleep(1.0)  # the recorder is not behind the listener by more
            finally:
                listener.close()
            assert rec.stop() == 0, rec.output()
    got, want = read_streams(live), read_streams(offline)
    assert set(got.streams) == set(want.streams)
    assert got.texts == want.texts  # the latched descriptions
    for topic, stream in want.streams.items():
        live_stream = got.streams[topic]
        assert live_stream.info == stream.info and live_stream.gaps == 0
        # the chunks published before DDS matched the recorder (discovery can take ~3 s) are
        # not in the live bag
        common, at_live, at_offline = np.intersect1d(live_stream.index, stream.index,
                                                     assume_unique=True, return_indices=True)
        assert common.size > 5_000 and common[-1] == stream.index[-1]
        np.testing.assert_array_equal(live_stream.data[:, at_live], stream.data[:, at_offline])
    # the ground truth: one per chunk, the same for the chunks both bags hold
    live_truth = {t["first_index"]: t for t in got.truth}
    assert len(live_truth) > 5 and got.schedule == want.schedule
    for truth in want.truth:
        if truth["first_index"] in live_truth:
            assert live_truth[truth["first_index"]] == truth

    def clocks_and_keys(path):
        clocks, keys = [], set()
        for m in read_ros2_messages(str(path), topics=["/clock", "/diagnostics"]):
            if m.channel.topic == "/clock":
                clocks.append(m.ros_msg.clock.sec * NS + m.ros_msg.clock.nanosec)
            else:
                keys |= {tuple(sorted(kv.key for kv in st.values)) for st in m.ros_msg.status
                         if st.name == "simulator: jeffcott" and st.values}
        return clocks, keys

    live_clocks, live_keys = clocks_and_keys(live)
    offline_clocks, offline_keys = clocks_and_keys(offline)
    in_range = [c for c in live_clocks if c <= offline_clocks[-1]]
    assert len(in_range) > 10 and set(in_range) <= set(offline_clocks)
    assert live_keys == offline_keys and len(live_keys) == 1


def test_duration_is_run_exactly_with_a_shorter_last_chunk(tmp_path, capsys):
    out = tmp_path / "short.mcap"
    assert cli.main(["simulate", "jeffcott", "--duration", "0.07", "--out", str(out)]) == 0
    meta = read_streams(out).metadata[RESULT_METADATA]
    assert float(meta["sim_time"]) == pytest.approx(0.07, abs=1e-9)
    assert meta["chunks"] == "2"  # 0.05 s, then 0.02 s


@pytest.mark.slow
def test_truncated_bag_is_recovered_up_to_its_last_complete_chunk(tmp_path, capsys):
    """A bag whose writer was killed (here: the file cut at 80 %) is reported as truncated and
    its complete chunks are read back, equal to the start of the whole bag, in every stream."""
    whole = tmp_path / "whole.mcap"
    assert cli.main(["simulate", "compressor8_tpb", "--duration", "1.0", "--out", str(whole),
                     "--no-progress"]) == 0
    data = whole.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[:int(0.8 * len(data))])
    full, part = read_streams(whole), read_streams(cut)
    assert full.truncated is None
    assert part.truncated and "truncated" in part.truncated and "recovered" in part.truncated
    ends = {t: s.index[-1] for t, s in part.streams.items()}
    assert len(set(ends.values())) == 1  # every stream cut at the same simulator chunk
    for topic, stream in part.streams.items():
        n = stream.index.size
        assert 0 < n < full.streams[topic].index.size and stream.gaps == 0
        np.testing.assert_array_equal(stream.data, full.streams[topic].data[:, :n])
    figures = tmp_path / "figures"
    assert cli.main(["plot", str(cut), "--out", str(figures)]) == 0
    assert "is truncated" in capsys.readouterr().err
    (tmp_path / "garbage.mcap").write_bytes(b"not a bag at all")
    assert cli.main(["plot", str(tmp_path / "garbage.mcap"), "--out", str(figures)]) == 2
    assert "not a readable MCAP bag (not MCAP at all" in capsys.readouterr().err


def test_plot_into_an_unwritable_folder_is_a_usage_error(tmp_path, capsys, step_bag):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert cli.main(["plot", str(step_bag[0]), "--out", str(blocker / "figures")]) == 2
    err = capsys.readouterr().err
    assert "cannot write the figures" in err and "Traceback" not in err


def test_unstable_step_is_not_reported_as_a_contact(tmp_path, capsys):
    """RK4 at 100 µs on the Jeffcott (its converged step is 1 µs) blows up: the film jumps
    shut within one step, which is told apart from a physical contact."""
    out = tmp_path / "blowup.mcap"
    rc = cli.main(["simulate", "jeffcott", "--method", "rk4", "--dt", "1e-4", "--duration",
                   "0.2", "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == common.EXIT_FAILURE, err
    assert "unstable integration" in err and "the step is too large" in err
    assert "film closed (contact)" not in err
    meta = read_streams(out).metadata[RESULT_METADATA]
    assert meta["status"] == "failed" and "unstable integration" in meta["failure"]


def test_negative_values_are_joined_to_their_option():
    assert cli.join_negative_values(["--dt", "-1e-6", "--seed", "-5", "-f", "x"]) == [
        "--dt=-1e-6", "--seed=-5", "-f", "x"]
    assert cli.join_negative_values(["--t0", "-.5"]) == ["--t0=-.5"]
    assert cli.join_negative_values(["--out", "-x.mcap"]) == ["--out", "-x.mcap"]


def test_out_of_memory_under_a_tighter_limit_is_reported_not_a_traceback(tmp_path, capsys,
                                                                        monkeypatch):
    """The sizes are checked against the available memory; a process limit below it (ulimit,
    a cgroup) can still end a run in MemoryError: reported, exit 3, the bag closed."""
    from rotor_sim_ros.tools import simulate

    def exhausted(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(simulate.OfflineSimulator, "run", exhausted)
    rc = cli.main(["simulate", "jeffcott", "--out", str(tmp_path / "x.mcap")])
    err = capsys.readouterr().err
    assert rc == 3 and "out of memory" in err and "Traceback" not in err
