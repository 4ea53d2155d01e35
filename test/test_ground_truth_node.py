"""The live simulator node publishes the ground truth: one ``ground_truth`` message per data
chunk, aligned with ``probes`` on ``sequence`` and ``first_index``, and the latched
``ground_truth/schedule`` at start and again after a reset (DDS, a real subprocess)."""

import sys

import pytest

rclpy = pytest.importorskip("rclpy")

from rosutil import (  # noqa: E402
    DATA,
    FIRST_CHUNK_TIMEOUT,
    LATCHED,
    Domain,
    Listener,
    simulator,
    wait_until,
)
from std_msgs.msg import Float64MultiArray, String  # noqa: E402

from rotor_sim_ros.messages.ground_truth import unpack_schedule, unpack_truth  # noqa: E402
from rotor_sim_ros.messages.waveform import H_FIRST, H_NS, H_SEQ  # noqa: E402

SCENARIO = DATA / "seal_rub_jeffcott.yaml"


def _head(msg):
    return int(msg.data[H_SEQ]), int(msg.data[H_FIRST]), int(msg.data[H_NS])


@pytest.mark.ros
@pytest.mark.slow
def test_live_node_publishes_aligned_truth_and_the_latched_schedule():
    with Domain() as domain, simulator(domain, "-p", f"scenario:={SCENARIO}", "-p",
                                       "real_time_factor:=0.0") as process:
        listener = Listener(domain)
        try:
            listener.subscribe("probes", Float64MultiArray)
            listener.subscribe("ground_truth", String)
            listener.subscribe("ground_truth/schedule", String, LATCHED)
            wait_until("the schedule and 8 truths", lambda: listener.count(
                "ground_truth/schedule") and listener.count("ground_truth") >= 8,
                timeout=FIRST_CHUNK_TIMEOUT, process=process)
            schedule = unpack_schedule(listener.get("ground_truth/schedule")[0])
            assert schedule["scenario"] == "seal_rub_jeffcott"
            assert [f["name"] for f in schedule["faults"]] == ["seal_rub"]

            truths = [unpack_truth(m) for m in listener.get("ground_truth")]
            wait_until("the probes of those chunks", lambda: {
                (t["sequence"], t["first_index"], t["n"]) for t in truths} <= {
                _head(m) for m in listener.get("probes")}, process=process)
            sequences = [t["sequence"] for t in truths]
            assert sequences == list(range(sequences[0], sequences[0] + len(truths)))
            for t in truths:
                (f,) = t["faults"]
                if t["t0"] >= 0.05:  # after the ring engaged
                    assert f["severity"] == 1.0 and f["contact_fraction"] > 0

            before = listener.count("ground_truth")
            assert listener.trigger("/simulator/reset").success
            wait_until("the schedule again after the reset", lambda: listener.count(
                "ground_truth/schedule") >= 2, process=process)
            assert unpack_schedule(listener.get("ground_truth/schedule")[-1]) == schedule

            def restarted():
                after = [unpack_truth(m) for m in listener.get("ground_truth")[before:]]
                return [t for t in after if t["first_index"] == 0]

            (first,) = wait_until("a truth from sample 0 after the reset", restarted,
                                  process=process)
            assert first["sequence"] > sequences[-1]  # the sequence continues
            assert first["faults"][0]["severity"] == 0.0
            wait_until("the probes chunk of that truth", lambda: (
                first["sequence"], 0, first["n"]) in {_head(m) for m in listener.get("probes")},
                process=process)
        finally:
            listener.close()
            sys.stdout.write(process.output())
