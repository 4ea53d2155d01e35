"""The ground truth of faults: its messages (pack, checked unpack), the bag's ``ground_truth``
and ``ground_truth/schedule`` topics written by ``rotor-sim simulate`` and read back by
``read_streams``, the export table and the sweep labels."""

import csv
import json
from types import SimpleNamespace

import numpy as np
import pytest

pytest.importorskip("rclpy")

from mcap.reader import make_reader  # noqa: E402
from rosutil import DATA  # noqa: E402
from std_msgs.msg import String  # noqa: E402

from rotor_sim_ros.core.fault_schedule import Fault, step  # noqa: E402
from rotor_sim_ros.core.rub import Rub  # noqa: E402
from rotor_sim_ros.core.run import ChunkResult  # noqa: E402
from rotor_sim_ros.core.simulation import Chunk  # noqa: E402
from rotor_sim_ros.messages.ground_truth import (  # noqa: E402
    SCHEDULE_TOPIC,
    TRUTH_TOPIC,
    GroundTruthError,
    schedule_message,
    truth_message,
    truth_text,
    unpack_schedule,
    unpack_truth,
)
from rotor_sim_ros.messages.waveform import pack_waveform  # noqa: E402
from rotor_sim_ros.monitoring import MonitorConfig  # noqa: E402
from rotor_sim_ros.sweep.index import truth_labels  # noqa: E402
from rotor_sim_ros.tools import cli  # noqa: E402
from rotor_sim_ros.tools.bag import read_streams, scan_bag  # noqa: E402
from rotor_sim_ros.tools.bag_output import record_topics  # noqa: E402
from rotor_sim_ros.tools.export import truth_table  # noqa: E402
from rotor_sim_ros.tools.monitor import monitor_scan  # noqa: E402

SCENARIO = DATA / "seal_rub_jeffcott.yaml"
ONSET = 0.05
DT_OUT = 1.0 / 25600.0


def rub_truth(first_index=1205, n=1280, severity=1.0, contact=0.2):
    """A chunk's truth as the core computes it (``core.ground_truth.chunk_truth``)."""
    return {"first_index": first_index, "n": n, "t0": 0.05, "healthy": severity == 0.0,
            "faults": [{"name": "seal_rub", "kind": "rub", "location": {"node": 4},
                        "severity": severity, "active": severity > 0.0,
                        "contact_fraction": contact, "min_gap": -8.5e-6,
                        "max_normal_force": 85.6, "whirl": "forward"}],
            "films": {"min_pad_film": 2.7e-5, "min_damper_film": None,
                      "pad_contact_fraction": 0.0, "damper_contact_fraction": None,
                      "contacts": []}}


def fake_sim(faults=()):
    return SimpleNamespace(faults=tuple(faults), model=SimpleNamespace(name="jeffcott"),
                           scenario=SimpleNamespace(name="seal_rub_jeffcott"))


SEAL_RUB = Fault("seal_rub", Rub(node=4, clearance=5e-5, stiffness=1e7, damping=100.0,
                                 friction=0.1, shaft_radius=0.0, offset=(2.3e-6, -6.72e-5)),
                 step(ONSET))


# -- messages -----------------------------------------------------------------------------------

def test_truth_round_trip_sorted_keys_and_chunk_keys():
    text = truth_text(rub_truth(), sequence=7, sample_interval=DT_OUT)
    d = json.loads(text)
    assert text == json.dumps(d, sort_keys=True)
    got = unpack_truth(String(data=text))
    assert got == {**rub_truth(), "kind": "ground_truth", "version": 1, "sequence": 7,
                   "sample_interval": DT_OUT}
    assert unpack_truth(text) == got  # the text itself is accepted too


def test_truth_message_takes_the_sequence_of_the_chunks_data():
    out = Chunk(1205, DT_OUT, {"probes": np.zeros((2, 1280))})
    messages = [("probes", pack_waveform(3, 1205, DT_OUT, np.zeros((2, 1280)), 0))]
    result = ChunkResult(messages, out, None, 0.0, [], {}, truth=rub_truth())
    got = unpack_truth(truth_message(result))
    assert (got["sequence"], got["first_index"], got["n"], got["sample_interval"]) == (
        3, 1205, 1280, DT_OUT)
    empty = ChunkResult([], None, None, 0.0, [], {}, truth=None)
    assert truth_message(empty) is None


def test_schedule_round_trip():
    msg = schedule_message(fake_sim([SEAL_RUB]))
    d = unpack_schedule(msg)
    assert msg.data == json.dumps(d, sort_keys=True)
    assert (d["kind"], d["model"], d["scenario"]) == ("fault_schedule", "jeffcott",
                                                      "seal_rub_jeffcott")
    (f,) = d["faults"]
    assert (f["name"], f["kind"], f["location"]) == ("seal_rub", "rub", {"node": 4})
    assert f["parameters"]["clearance"] == 5e-5 and f["parameters"]["offset"] == [2.3e-6,
                                                                                   -6.72e-5]
    assert f["growth"] == [[ONSET, 0.0], [ONSET, 1.0]]
    assert unpack_schedule(schedule_message(fake_sim()))["faults"] == []


def _broken(change):
    d = json.loads(truth_text(rub_truth(), 0, DT_OUT))
    change(d)
    return json.dumps(d)


@pytest.mark.parametrize("text, words", [
    ("{not json", ["not JSON"]),
    ("[1, 2]", ["JSON object", "list"]),
    (_broken(lambda d: d.update(kind="waveform")), ["field kind", "'waveform'"]),
    (_broken(lambda d: d.update(version=2)), ["field version = 2"]),
    (_broken(lambda d: d.pop("first_index")), ["missing field first_index"]),
    (_broken(lambda d: d.update(n=-1)), ["field n = -1", ">= 0"]),
    (_broken(lambda d: d.update(n=1.5)), ["field n = 1.5", "must be int"]),
    (_broken(lambda d: d.update(t0=True)), ["field t0 = True"]),
    (_broken(lambda d: d.update(healthy="yes")), ["field healthy", "bool"]),
    (_broken(lambda d: d.update(sample_interval=0)), ["field sample_interval = 0", "> 0"]),
    (_broken(lambda d: d["films"].pop("min_pad_film")), ["films", "missing field min_pad_film"]),
    (_broken(lambda d: d["films"]["contacts"].append({"film": "left/pad1", "fraction": 2.0,
                                                      "first": 0.1, "min_film": 1e-6})),
     ["films.contacts[0]", "fraction"]),
    (_broken(lambda d: d["faults"][0].update(severity=1.5)),
     ["faults[0]", "field severity = 1.5", "[0, 1]"]),
    (_broken(lambda d: d["faults"][0].pop("contact_fraction")),
     ["faults[0]", "missing field contact_fraction"]),
    (_broken(lambda d: d["faults"][0].update(whirl="sideways")),
     ["faults[0]", "field whirl = 'sideways'"]),
    (_broken(lambda d: d.update(faults=[3])), ["faults[0]", "must be an object"]),
    (_broken(lambda d: d["films"].update(max_pad_tilt_pk_pk=1e-4,
                                         pad_tilt_pk_pk={"left_pad1": "wide"})),
     ["films.pad_tilt_pk_pk", "field left_pad1 = 'wide'"]),
    (_broken(lambda d: d["faults"].append({**d["faults"][0], "kind": "pad_wear",
                                           "tilt_pk_pk": 1e-4, "pivot_pk_pk": 2e-6})),
     ["faults[1]", "missing field min_film"]),
    (_broken(lambda d: d["faults"].append({**d["faults"][0], "kind": "crack",
                                           "stiffness_loss": 1.2})),
     ["faults[1]", "field stiffness_loss = 1.2", "[0, 1]"]),
    (_broken(lambda d: d["faults"].append({**d["faults"][0], "kind": "damper_lock",
                                           "housing_pk_pk": None, "min_film": 1e-5})),
     ["faults[1]", "field housing_pk_pk = None"]),
    (_broken(lambda d: d["faults"].append({**d["faults"][0], "kind": "misalignment"})),
     ["faults[1]", "missing field force"]),
])
def test_malformed_truth_is_refused_naming_the_field(text, words):
    with pytest.raises(GroundTruthError) as err:
        unpack_truth(String(data=text))
    for word in words:
        assert word in str(err.value), str(err.value)


def test_malformed_schedule_is_refused_naming_the_field():
    good = json.loads(schedule_message(fake_sim([SEAL_RUB])).data)
    for change, word in [(lambda d: d.pop("model"), "missing field model"),
                         (lambda d: d["faults"][0].update(growth=[[0.1]]), "growth[0]"),
                         (lambda d: d["faults"][0].update(location=4), "field location = 4"),
                         (lambda d: d.update(kind="ground_truth"), "field kind")]:
        d = json.loads(json.dumps(good))
        change(d)
        with pytest.raises(GroundTruthError, match=word.replace("[", r"\[")):
            unpack_schedule(json.dumps(d))
    with pytest.raises(GroundTruthError, match="not finite"):
        truth_text({**rub_truth(), "t0": float("nan")}, 0, DT_OUT)


def test_topics_are_relative_and_recorded_with_the_data_qos():
    assert (TRUTH_TOPIC, SCHEDULE_TOPIC) == ("ground_truth", "ground_truth/schedule")
    topics = {name: (latched, depth) for name, _, latched, depth in record_topics("machine_2")}
    assert topics["/machine_2/ground_truth/schedule"] == (True, 1)
    assert topics["/machine_2/ground_truth"] == topics["/machine_2/probes"]


def test_labels_and_table_of_truths():
    truths = [json.loads(truth_text(t, k, DT_OUT)) for k, t in enumerate(
        [rub_truth(0, 1205, 0.0, 0.0), rub_truth(1205, 1280, 1.0, 0.25)])]
    labels = truth_labels(truths)
    assert labels["truth_seal_rub_max_severity"] == 1.0
    assert labels["truth_seal_rub_contact_fraction"] == pytest.approx(0.25 * 1280 / 2485)
    assert labels["truth_healthy_fraction"] == pytest.approx(1205 / 2485)
    assert truth_labels([]) == {}
    table = truth_table(truths)
    assert list(table["first_index"]) == [0, 1205] and list(table["fault"]) == ["seal_rub"] * 2
    assert table["t_start_s"][1] == pytest.approx(1205 * DT_OUT)
    assert table["t_end_s"][1] == pytest.approx(2484 * DT_OUT)
    assert list(table["severity"]) == [0.0, 1.0] and list(table["location"]) == ["node=4"] * 2
    assert table["max_normal_force_N"][1] == 85.6 and np.isnan(table["force_N"][1])
    assert np.isnan(table["min_damper_film_m"][0]) and table["min_pad_film_m"][0] == 2.7e-5
    healthy = truth_table([json.loads(truth_text({**rub_truth(), "faults": [],
                                                  "healthy": True}, 0, DT_OUT))])
    assert list(healthy["fault"]) == [""] and list(healthy["healthy"]) == [True]


# -- offline: simulate → bag → read_streams, export, plot, monitor --------------------------------

@pytest.fixture(scope="module")
def rub_bag(tmp_path_factory):
    out = tmp_path_factory.mktemp("truth") / "rub.mcap"
    assert cli.main(["simulate", "--scenario", str(SCENARIO), "--out", str(out),
                     "--no-progress"]) == 0
    return out


def test_the_ring_is_clear_in_the_static_equilibrium():
    from rotor_sim_ros.core.fault_kernels import FR_GAP
    from rotor_sim_ros.core.modelfile import load_model
    from rotor_sim_ros.core.scenariofile import load_scenario
    from rotor_sim_ros.core.simulation import Simulation
    from rotor_sim_ros.paths import resolve_model
    scenario = load_scenario(SCENARIO, resolve_model)
    sim = Simulation(load_model(resolve_model("jeffcott")), scenario, method="rosw")
    assert sim.advance(1).faults[0, FR_GAP, 0] > 2e-5  # 30 µm clear at t = 0


def test_bag_has_one_truth_per_data_chunk_and_the_schedule(rub_bag):
    rec = read_streams(rub_bag)
    probes = [m for _, m in scan_bag(rub_bag).arrays["/probes"]]
    truths = rec.truth
    assert len(truths) == len(probes) == 6
    for truth, msg in zip(truths, probes, strict=True):
        assert (truth["sequence"], truth["first_index"], truth["n"]) == (
            int(msg.data[1]), int(msg.data[2]), int(msg.data[6]))
        assert truth["sample_interval"] == DT_OUT
    assert rec.stream("probes").index[-1] == truths[-1]["first_index"] + truths[-1]["n"] - 1
    assert rec.schedule["faults"][0]["name"] == "seal_rub"
    assert rec.schedule["faults"][0]["growth"] == [[ONSET, 0.0], [ONSET, 1.0]]
    assert "/ground_truth" not in rec.texts and "/ground_truth/schedule" in rec.texts

    before = [t for t in truths if t["t0"] + 0.05 <= ONSET]
    after = [t for t in truths if t["t0"] >= ONSET]
    assert len(before) == 1 and len(after) == 5
    for t in before:
        (f,) = t["faults"]
        assert f["severity"] == 0.0 and not f["active"] and t["healthy"]
        assert f["contact_fraction"] == 0.0 and f["max_normal_force"] == 0.0
    for t in after:
        (f,) = t["faults"]
        assert f["severity"] == 1.0 and f["active"] and not t["healthy"]
        assert 0.05 < f["contact_fraction"] < 0.5 and f["min_gap"] < 0
        assert f["max_normal_force"] > 10.0 and f["whirl"] == "forward"
        assert 2e-5 < t["films"]["min_pad_film"] < 5e-5 and t["films"]["min_damper_film"] is None

    window = read_streams(rub_bag, 0.1, 0.15).truth
    # chunk k holds the output samples from 0.047 + 0.05 (k - 1) s on: 2 and 3 overlap
    assert [t["sequence"] for t in window] == [2, 3]


def test_diagnostics_flag_the_rub_in_contact(rub_bag):
    """Contact is a state: the run goes on, and its status warns while the ring is touched."""
    from mcap_ros2.reader import read_ros2_messages

    from rotor_sim_ros.messages.diagnostics import status_values
    statuses = [st for m in read_ros2_messages(str(rub_bag), topics=["/diagnostics"])
                for st in m.ros_msg.status if st.name.startswith("simulator: ")]
    truths = read_streams(rub_bag).truth
    assert len(statuses) == len(truths)          # one status per chunk, in order
    for st, truth in zip(statuses, truths, strict=True):
        values = status_values(st)
        fraction = truth["faults"][0]["contact_fraction"]
        if fraction > 0:
            assert st.level == 1 and values["contact"] == f"seal_rub {100 * fraction:.1f} %"
            assert st.message.startswith("in contact at t = ")
        else:
            assert st.level == 0 and values["contact"] == "none"


def test_export_writes_the_ground_truth_table(rub_bag, tmp_path, capsys):
    assert cli.main(["export", str(rub_bag), "--format", "csv", "--out", str(tmp_path)]) == 0
    assert str(tmp_path / "ground_truth.csv") in capsys.readouterr().out
    with open(tmp_path / "ground_truth.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 6 and {r["fault"] for r in rows} == {"seal_rub"}
    for column in ("t_start_s", "t_end_s", "min_gap_m", "max_normal_force_N", "min_pad_film_m",
                   "severity", "contact_fraction"):
        assert column in rows[0]
    assert [float(r["severity"]) for r in rows] == [0.0] + [1.0] * 5
    assert cli.main(["export", str(rub_bag), "--format", "npz", "--out", str(tmp_path)]) == 0
    table = np.load(tmp_path / "ground_truth.npz")
    assert list(table["whirl"])[1:] == ["forward"] * 5


def test_plot_and_monitor_ignore_the_truth_topics(rub_bag, tmp_path, capsys):
    assert cli.main(["plot", str(rub_bag), "--out", str(tmp_path / "fig")]) == 0
    assert (tmp_path / "fig" / "probes.png").exists()
    list(monitor_scan(scan_bag(rub_bag), MonitorConfig()))  # no error on the String topics
    out = tmp_path / "monitored.mcap"
    assert cli.main(["monitor", str(rub_bag), "--out", str(out)]) == 0


def test_healthy_run_has_truths_without_faults(tmp_path):
    out = tmp_path / "healthy.mcap"
    assert cli.main(["simulate", "jeffcott", "--duration", "0.1", "--out", str(out),
                     "--no-progress"]) == 0
    rec = read_streams(out)
    assert rec.schedule["faults"] == [] and rec.schedule["scenario"] is None
    assert len(rec.truth) == 2
    assert all(t["healthy"] and t["faults"] == [] for t in rec.truth)
    with open(out, "rb") as f:
        channels = {c.topic: c for c in make_reader(f).get_summary().channels.values()}
    assert "transient_local" not in channels["/ground_truth"].metadata["offered_qos_profiles"]
    assert "durability: 1" in channels["/ground_truth/schedule"].metadata["offered_qos_profiles"]


def test_malformed_truth_in_a_bag_is_a_clear_export_error(tmp_path, capsys):
    from rotor_sim_ros.tools.bag import BagWriter
    out = tmp_path / "bad.mcap"
    with BagWriter(out) as bag:
        bag.add_topic("/ground_truth", String)
        bag.write("/ground_truth", String(data='{"kind": "ground_truth", "version": 1}'), 0)
    assert cli.main(["export", str(out), "--format", "csv", "--out", str(tmp_path / "t")]) == 2
    err = capsys.readouterr().err
    assert "/ground_truth message 0" in err and "missing field" in err and "Traceback" not in err
    assert read_streams(out, ground_truth=False).truths == {}  # what plot reads: no error
