"""The ROS-free run loop and its worker thread, driven without DDS through a recording sink."""

import threading
import time
from pathlib import Path

import numpy as np
import pytest

from rotor_sim_ros.core import run_config
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.run import ERROR, OK, open_run
from rotor_sim_ros.core.scenariofile import load_scenario
from rotor_sim_ros.core.worker import RunWorker
from rotor_sim_ros.paths import resolve_model, resolve_scenario

LABELS = {n: n for n in ("dt", "sample_rate", "samples_per_rev", "chunk_duration")}
TIMEOUT = 60.0
DATA = Path(__file__).resolve().parent / "data"


class Packer:
    """Packs an output chunk as itself, numbering the chunks like OutputStreams."""

    def __init__(self, stage):
        self.sequence = 0

    def pack(self, chunk):
        self.sequence += 1
        return [("probes", chunk)]


class Sink:
    """Records what a worker hands over."""

    def __init__(self, subscriptions=0):
        self.chunks, self.statuses, self.lines = [], [], []
        self.restarts = 0
        self.subs = subscriptions
        self.lock = threading.Lock()

    def publish_chunk(self, result):
        with self.lock:
            self.chunks.extend(msg for _, msg in result.messages)

    def run_restarted(self):
        self.restarts += 1

    def run_state_changed(self, status):
        self.statuses.append(status)

    def probe_subscriptions(self):
        return self.subs

    def worker_log(self, level, text):
        self.lines.append((level, text))

    def firsts(self):
        with self.lock:
            return [c.first_index for c in self.chunks]


def wait(what, predicate, timeout=TIMEOUT):
    end = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < end, f"timed out waiting for {what}"
        time.sleep(0.005)


def make_worker(scenario="jeffcott_step", **options):
    scn = load_scenario(resolve_scenario(scenario), resolve_model)
    config = run_config.RunConfig(real_time_factor=0.0)
    run = open_run(load_model(scn.model), scn, config, Packer, LABELS)
    sink = Sink(options.pop("subscriptions", 0))
    return run, sink, RunWorker(run, sink, **options)


def contiguous(chunks):
    pairs = zip(chunks, chunks[1:], strict=False)
    return all(b.first_index == a.first_index + a.n for a, b in pairs)


def test_pause_resume_reset_and_trigger_between_chunks():
    run, sink, worker = make_worker()
    worker.start()
    try:
        wait("three chunks", lambda: len(sink.chunks) >= 3)
        ok, text = worker.call(worker.pause)
        assert ok and "paused at t =" in text
        held = len(sink.chunks)
        last = sink.chunks[-1]
        assert run.last_sample_time == pytest.approx((last.first_index + last.n - 1) * last.dt)
        time.sleep(0.3)
        assert len(sink.chunks) == held and worker.status.values["state"] == "paused"
        assert worker.call(worker.resume) == (True, f"resumed at t = {run.sim.t:.6f} s")
        wait("chunks after resume", lambda: len(sink.chunks) > held + 2)
        assert contiguous(sink.chunks)

        ok, text = worker.call(worker.trigger)
        assert ok and "unbalance_step" in text and run.last_event.endswith("(triggered)")
        assert worker.call(worker.trigger)[0] is False  # nothing pending any more

        ok, text = worker.call(worker.reset)
        assert ok and sink.restarts == 1 and run.sim.pending_events
        before = len(sink.chunks)  # the reset ran between two chunks: the next starts at 0
        wait("chunks after the reset", lambda: len(sink.chunks) > before + 1)
        after = sink.chunks[before:]
        assert after[0].first_index == 0 and contiguous(after)
    finally:
        worker.stop()
    assert not worker._thread.is_alive()


def test_a_run_split_by_the_worker_equals_the_core_run_done_at_once():
    run, sink, worker = make_worker()
    worker.start()
    try:
        wait("ten chunks", lambda: len(sink.chunks) >= 10)
        worker.call(worker.pause)
    finally:
        worker.stop()
    got = np.concatenate([c.data["probes"] for c in sink.chunks], axis=1)
    _, _, alone = make_worker()
    once = alone.run.stage.process(alone.run.sim.advance(len(sink.chunks) * run.n_steps))
    assert np.array_equal(got, once.data["probes"][:, :got.shape[1]])


def test_start_paused_and_wait_for_subscribers_hold_the_first_chunk():
    run, sink, worker = make_worker(start_paused=True)
    worker.start()
    try:
        time.sleep(0.3)
        assert not sink.chunks and worker.status.values["state"] == "paused"
        worker.call(worker.resume)
        wait("the first chunk", lambda: sink.chunks)
        assert sink.firsts()[0] == 0
    finally:
        worker.stop()

    run, sink, worker = make_worker(wait_for_subscribers=2, subscriptions=1)
    worker.start()
    try:
        wait("the waiting status", lambda: worker.status.values["state"] == "waiting")
        assert "waiting for 2 subscriptions on probes" in worker.status.message
        time.sleep(0.2)
        assert not sink.chunks
        sink.subs = 2
        wait("the first chunk", lambda: sink.chunks)
        assert sink.firsts()[0] == 0 and worker.status.level == OK
        assert any("2 subscriptions matched" in text for _, text in sink.lines)
    finally:
        worker.stop()


def test_a_failure_stops_the_run_until_reset():
    run, sink, worker = make_worker(str(DATA / "contact_jeffcott.yaml"))
    worker.start()
    try:
        wait("the failure", lambda: worker.failed, timeout=120)
        assert worker.status.level == ERROR and "simulation failed" in worker.status.message
        assert worker.call(worker.resume)[0] is False
        assert any(level == "error" for level, _ in sink.lines)
        worker.call(worker.reset)
        assert not worker.failed
    finally:
        worker.stop()

