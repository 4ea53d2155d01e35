"""The simulator node over DDS (real subprocesses), its diagnostics builders, the status node's
helpers and the bring-up.

The DDS tests run the ``simulator`` executable on the small ``jeffcott`` model with the fast
method, as fast as possible (``real_time_factor:=0``), each module fixture in its own ROS domain.
"""

import math
import re
import signal
import sys
import time

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from rosutil import (  # noqa: E402
    BIN,
    DATA,
    FIRST_CHUNK_TIMEOUT,
    LATCHED,
    RELIABLE,
    TIMEOUT,
    Domain,
    Listener,
    NodeProcess,
    processes_in_domain,
    simulator,
    wait_until,
)
from std_msgs.msg import Float64MultiArray, String  # noqa: E402

from rotor_sim_ros.core.controls import Controls, per_node  # noqa: E402
from rotor_sim_ros.core.modelfile import load_model  # noqa: E402
from rotor_sim_ros.core.output import OutputStage  # noqa: E402
from rotor_sim_ros.core.pacing import Pacer  # noqa: E402
from rotor_sim_ros.core.scenariofile import load_scenario  # noqa: E402
from rotor_sim_ros.core.simulation import Chunk, Simulation  # noqa: E402
from rotor_sim_ros.messages.diagnostics import (  # noqa: E402
    ERROR,
    OK,
    clock_message,
    diagnostic_array,
    find_simulator_status,
    simulator_status,
    stamp_seconds,
    status_values,
    time_message,
)
from rotor_sim_ros.messages.streams import GROUP_TOPICS  # noqa: E402
from rotor_sim_ros.messages.waveform import (  # noqa: E402
    H_DT,
    H_FIRST,
    H_NS,
    H_SEQ,
    H_T0,
    ChannelInfo,
    LayoutError,
    pack_waveform,
    unpack_waveform,
)
from rotor_sim_ros.nodes.status_node import (  # noqa: E402
    Display,
    amplitude_window,
    format_status,
    overall_pk_pk,
)
from rotor_sim_ros.paths import resolve_model, resolve_scenario  # noqa: E402

FS = 25600.0
CHUNK = 0.05
JEFFCOTT_TOPICS = ("probes", "keyphasor", "journal", "bearing_forces", "pads", "nodes")
TOPIC_GROUPS = {topic: group for group, topic in GROUP_TOPICS.items()}
FAST = ("-p", "real_time_factor:=0.0")


# -- pure helpers -----------------------------------------------------------------------------

def test_time_message_splits_seconds_exactly():
    for t, (sec, ns) in {0.0: (0, 0), 1.5: (1, 500_000_000), 0.05: (0, 50_000_000),
                         2.999_999_999_9: (3, 0), 1e-9: (0, 1), -0.25: (-1, 750_000_000),
                         12345.000_000_001: (12345, 1)}.items():
        stamp = time_message(t)
        assert (stamp.sec, stamp.nanosec) == (sec, ns), t
        assert 0 <= stamp.nanosec < 1_000_000_000
    assert clock_message(3.25).clock.nanosec == 250_000_000
    assert stamp_seconds(time_message(7.125)) == 7.125
    for bad in (math.nan, math.inf, 2.0**31):
        with pytest.raises(ValueError):
            time_message(bad)


def test_waveform_round_trip_and_rejections():
    info = ChannelInfo("waveform", ("a", "b"), ("m", "m"), 1e-3)
    data = np.arange(6.0).reshape(2, 3) * 1e-6
    chunk = unpack_waveform(pack_waveform(4, 12, 1e-3, data, info.info_id), info)
    assert (chunk.sequence, chunk.first_index, chunk.info_id) == (4, 12, info.info_id)
    np.testing.assert_array_equal(chunk.data, data)
    assert chunk.t0 == pytest.approx(12e-3)
    other = ChannelInfo("waveform", ("a", "b"), ("m", "m"), 2e-3)
    with pytest.raises(LayoutError, match="info_id"):
        unpack_waveform(pack_waveform(4, 12, 1e-3, data, other.info_id), info)
    with pytest.raises(LayoutError, match="channels"):
        unpack_waveform(pack_waveform(4, 12, 1e-3, data[:1], info.info_id), info)
    bad = data.copy()
    bad[1, 2] = math.nan
    with pytest.raises(LayoutError, match="non-finite"):
        unpack_waveform(pack_waveform(4, 12, 1e-3, bad, info.info_id), info)


def test_simulator_status_and_array():
    values = {"sim_time": 0.5, "state": "failed"}
    status = simulator_status("jeffcott", ERROR, "film closed", values, "/simulator")
    assert status.name == "simulator: jeffcott" and status.level == ERROR
    assert status_values(status) == {"sim_time": "0.5", "state": "failed"}
    array = diagnostic_array(12.5, [simulator_status("x", OK, "", {}), status])
    assert (array.header.stamp.sec, array.header.stamp.nanosec) == (12, 500_000_000)
    assert find_simulator_status(array).name == "simulator: x"
    assert find_simulator_status(DiagnosticArray(status=[DiagnosticStatus(name="fft: input")])) \
        is None
    with pytest.raises(ValueError, match="level"):
        simulator_status("x", b"\x07", "", {})


def test_unbalance_per_node_adds_phasors():
    from rotor_sim_ros.core.model import Unbalance

    table = (Unbalance(13, 2e-3, 0.0), Unbalance(17, 1e-3, math.pi / 2),
             Unbalance(17, 1e-3, -math.pi / 2))
    mags, phases = per_node(table, (13, 17, 4))
    assert mags[0] == 2e-3 and phases[0] == 0.0
    assert mags[1] < 1e-18 and mags[2] == 0.0
    controls = Controls((1e-3,), (90.0,), 300.0)
    (u,) = controls.unbalance((4,))
    assert (u.node, u.magnitude) == (4, 1e-3) and u.phase == pytest.approx(math.pi / 2)


def test_pacer_paces_catches_up_and_reports():
    pacer = Pacer(target=2.0, chunk_duration=0.05)
    pacer.restart(100.0, 0.0)
    assert pacer.delay(100.0) == 0.0
    pacer.record(100.01, 0.05, 0.01)
    assert pacer.delay(100.01) == pytest.approx(0.015)  # 0.05 s of sim time at 2× takes 25 ms
    for k in range(2, 12):  # slow chunks: 40 ms each for 25 ms of schedule
        pacer.record(100.0 + 0.04 * k, 0.05 * k, 0.04)
    assert pacer.delay(100.44) < 0  # behind: the next chunk starts at once
    assert pacer.achieved() == pytest.approx(0.55 / 0.44)  # 1.25 of the target 2: behind
    assert pacer.behind and pacer.capacity() == pytest.approx(0.05 / (0.41 / 11))
    pacer.record(101.5, 0.6, 0.04)  # more than MAX_LAG behind: the reference moves to now
    assert pacer.delay(101.5) == pytest.approx(0.0)
    pacer.set_target(0.0, 101.5)
    assert pacer.delay(200.0) == 0.0 and pacer.achieved() is None and not pacer.behind


def test_status_line_helpers():
    assert amplitude_window(0.1, None) == (0.1, 0)
    span, revs = amplitude_window(0.1, 2 * math.pi * 50)  # 50 Hz: 5 revolutions of 20 ms
    assert revs == 5 and span == pytest.approx(0.1)
    span, revs = amplitude_window(0.1, 2 * math.pi * 2)  # slower than 10 rev/s: one revolution
    assert revs == 1 and span == pytest.approx(0.5)
    x = np.vstack([np.sin(np.linspace(0, 20, 1000)) * 5e-6, np.full(1000, 1e-6)])
    np.testing.assert_allclose(overall_pk_pk(x), [1e-5, 0.0], atol=1e-9)
    sim = {"sim_time": "1.25", "real_time_factor": "0.98", "target_real_time_factor": "1",
           "state": "running", "level": "OK", "message": ""}
    lines = format_status(sim, {"left_x": 2.5e-5}, (0.1, 5), {"left_x": 2.0e-5})
    assert lines == ["t 1.250 s  RTF 0.98 (target 1)  running",
                     "µm pk-pk (last 5 rev)  left_x",
                     "overall                  25.0",
                     "1X                       20.0"]
    failed = dict(sim, state="failed", level="ERROR", message="film closed at t = 0.39 s")
    assert "failed (film closed at t = 0.39 s)" in format_status(failed, None, (0.1, 0), None)[0]
    assert format_status(None, None, (0.1, 0), None) == [
        "waiting for the simulator's /diagnostics  waiting for probes"]


@pytest.mark.parametrize("width", [80, 60])
def test_status_block_fits_the_width_with_every_probes_overall_and_1x(width):
    """8 probes (the damper model's shaft and housing pairs): wrapped, none cut off."""
    names = [f"{s}_{a}" for s in ("left", "right", "left_housing", "right_housing")
             for a in "xy"]
    pk_pk = {n: (i + 1) * 1.11e-5 for i, n in enumerate(names)}
    one_x = {n: (i + 1) * 1.0e-6 for i, n in enumerate(names)}
    sim = {"sim_time": "12.5", "real_time_factor": "1.00", "target_real_time_factor": "1",
           "state": "running", "level": "OK", "message": ""}
    lines = format_status(sim, pk_pk, (0.1, 14), one_x, width)
    assert all(len(line) <= width for line in lines), lines
    found = {}
    for header, overall, first in zip(lines[1::3], lines[2::3], lines[3::3], strict=True):
        assert overall.startswith("overall") and first.startswith("1X")
        for name, a, b in zip(header.split()[5:], overall.split()[1:], first.split()[1:],
                              strict=True):
            found[name] = (float(a), float(b))
    assert found == {n: (round(pk_pk[n] * 1e6, 1), round(one_x[n] * 1e6, 1)) for n in names}


class _Terminal:
    def __init__(self):
        self.text = ""

    def isatty(self):
        return True

    def write(self, text):
        self.text += text

    def flush(self):
        pass


def test_display_redraws_the_block_in_place():
    term = _Terminal()
    display = Display(term)
    display.status(["a", "b", "c"])
    assert term.text == "a\nb\nc"
    term.text = ""
    display.message("log line")  # above the block: back 2 lines, clear, text, block again
    assert term.text == "\x1b[2F\x1b[Jlog line\na\nb\nc"
    term.text = ""
    display.status(["d"])
    assert term.text == "\x1b[2F\x1b[Jd"
    term.text = ""
    display.status(["e"])
    assert term.text == "\r\x1b[Je"
    display.close()
    assert term.text.endswith("\n")


# -- helpers of the DDS tests ---------------------------------------------------------------------

def header(msg: Float64MultiArray) -> tuple[int, int, int, float, float]:
    """``(sequence, first_index, n_samples, dt, t0)`` of a waveform chunk."""
    h = msg.data[:8]
    return int(h[H_SEQ]), int(h[H_FIRST]), int(h[H_NS]), h[H_DT], h[H_T0]


def since_last_restart(messages: list, start: int = 0) -> list:
    """The chunks from the last one starting at sample 0 (the last start or reset) on, among
    ``messages[start:]``."""
    messages = messages[start:]
    firsts = [header(m)[1] for m in messages]
    starts = [i for i, f in enumerate(firsts) if f == 0]
    return messages[starts[-1]:] if starts else []


def current_run(messages: list) -> list:
    """The chunks of the current run: since the last restart at sample 0, or all of them if
    the listener missed the start (it subscribed while DDS discovery was still going on)."""
    return since_last_restart(messages) or messages


def assert_contiguous(messages: list) -> None:
    heads = [header(m) for m in messages]
    for (s0, f0, n0, dt0, _), (s1, f1, n1, dt1, t1) in zip(heads, heads[1:], strict=False):
        assert s1 == s0 + 1, f"sequence {s0} followed by {s1}"
        assert f1 == f0 + n0, f"chunk at sample {f0} with {n0} samples followed by {f1}"
        assert dt1 == dt0 == 1.0 / FS
        assert t1 == f1 * dt1  # the header's t0 is first_index · dt exactly
        assert n1 > 0


def simulator_statuses(listener: Listener, since: int = 0) -> list[dict[str, str]]:
    """Key/values (plus ``level`` and ``message``) of the simulator statuses received."""
    out = []
    for array in listener.get("/diagnostics")[since:]:
        status = find_simulator_status(array)
        if status is not None:
            values = status_values(status)
            values.update(level=status.level, message=status.message)
            out.append(values)
    return out


def wait_status(listener: Listener, what: str, predicate, process: NodeProcess,
                since: int = 0, timeout: float = TIMEOUT) -> dict[str, str]:
    def found():
        return next((s for s in reversed(simulator_statuses(listener, since)) if predicate(s)),
                    None)
    return wait_until(what, found, timeout=timeout, process=process)


def offline(scenario: str, n_chunks: int, trigger: bool = False) -> Chunk:
    """What the core computes for the node's defaults: fast method, 25.6 kHz, 50 ms chunks."""
    scn = load_scenario(scenario if scenario.endswith(".yaml") else resolve_scenario(scenario),
                        resolve_model)
    sim = Simulation(load_model(scn.model), scn, method="rosw", seed=0)
    stage = OutputStage(sim, FS)
    if trigger:
        sim.trigger_next_event()
    n_steps = round(CHUNK / sim.dt)
    return Chunk.concatenate([stage.process(sim.advance(n_steps)) for _ in range(n_chunks)])


def received(messages: list, info: ChannelInfo) -> np.ndarray:
    return np.concatenate([unpack_waveform(m, info).data for m in messages], axis=1)


class Running:
    def __init__(self, domain: Domain, process: NodeProcess, listener: Listener):
        self.domain, self.process, self.listener = domain, process, listener

    def info(self, topic: str) -> ChannelInfo:
        return ChannelInfo.from_msg(self.listener.get(f"{topic}/info")[-1])

    def service(self, name: str):
        return self.listener.trigger(f"/simulator/{name}")


def _listen(domain: Domain, topics) -> Listener:
    listener = Listener(domain)
    for topic in topics:
        listener.subscribe(topic, Float64MultiArray)
        listener.subscribe(f"{topic}/info", String, LATCHED)
    listener.subscribe("/clock", Clock, RELIABLE)
    listener.subscribe("/diagnostics", DiagnosticArray)
    return listener


@pytest.fixture(scope="module")
def jeffcott():
    """``simulator`` on jeffcott_step (event at t = 0.5 s), as fast as possible."""
    with Domain() as domain:
        process = simulator(domain, "-p", "scenario:=jeffcott_step", *FAST)
        listener = None
        try:
            listener = _listen(domain, JEFFCOTT_TOPICS)
            wait_until("probe chunks and every description", lambda: listener.count("probes") > 2
                       and all(listener.count(f"{t}/info") for t in JEFFCOTT_TOPICS),
                       timeout=FIRST_CHUNK_TIMEOUT, process=process)
            yield Running(domain, process, listener)
        finally:
            if listener is not None:
                listener.close()
            process.stop()
            sys.stdout.write(process.output())


# -- the node over DDS -------------------------------------------------------------------------

@pytest.mark.ros
def test_stream_is_gap_free_ordered_and_equal_to_the_core(jeffcott):
    listener = jeffcott.listener
    infos = {t: jeffcott.info(t) for t in JEFFCOTT_TOPICS}
    assert infos["probes"].channels == ("left_x", "left_y", "right_x", "right_y")
    assert all(i.sample_interval == 1.0 / FS for i in infos.values())
    assert infos["probes"].units == ("m",) * 4

    before = {t: listener.count(t) for t in JEFFCOTT_TOPICS}
    answer = jeffcott.service("reset")  # restart at sample 0 with the listener connected
    assert answer.success, answer.message
    n_chunks = 16  # 0.8 s: across the scheduled event at 0.5 s
    wait_until(f"{n_chunks} chunks of every stream after the reset", lambda: all(
        len(since_last_restart(listener.get(t), before[t])) >= n_chunks for t in JEFFCOTT_TOPICS),
        process=jeffcott.process)
    chunks = {t: since_last_restart(listener.get(t), before[t])[:n_chunks]
              for t in JEFFCOTT_TOPICS}

    for msgs in chunks.values():
        assert_contiguous(msgs)
    heads = {t: [header(m)[:3] for m in msgs] for t, msgs in chunks.items()}
    assert all(h == heads["probes"] for h in heads.values()), "streams disagree on a chunk"
    assert heads["probes"][0][0] > 0, "the sequence continues across the reset"

    reference = offline("jeffcott_step", n_chunks)
    assert header(chunks["probes"][-1])[1] + header(chunks["probes"][-1])[2] == \
        reference.first_index + reference.n
    for topic, msgs in chunks.items():
        data = received(msgs, infos[topic])
        expected = reference.data[TOPIC_GROUPS[topic]]
        assert data.shape == expected.shape, topic
        assert np.array_equal(data, expected), f"{topic} differs from the core's output"

    # /clock: after the jump back to 0 it advances to the last sample of each published chunk
    clocks = [stamp_seconds(c.clock) for c in listener.get("/clock")]
    restart = max(i for i, t in enumerate(clocks) if i == 0 or t < clocks[i - 1])
    after = clocks[restart:]
    assert after == sorted(after) and after[-1] > 0.5
    ends = {round((f + n - 1) / FS, 9) for _, f, n in heads["probes"]}
    assert {round(t, 9) for t in after if 0 < t <= max(ends)} <= ends


@pytest.mark.ros
def test_pause_stops_the_stream_and_resume_continues_it(jeffcott):
    """Asserted on sample indices, not on counts in a time window: no chunk received after the
    pause ends later than the last sample the pause answer reports, and the stream resumes at
    the next sample."""
    listener = jeffcott.listener
    answer = jeffcott.service("pause")
    assert answer.success and "paused at t =" in answer.message, answer.message
    last = float(re.search(r"last sample published: ([0-9.]+) s", answer.message).group(1))
    last_index = round(last * FS)
    wait_status(listener, "state paused", lambda s: s["state"] == "paused", jeffcott.process)
    assert jeffcott.service("pause").message.startswith("already paused")
    paused = current_run(listener.get("probes"))
    assert paused, "no chunk before the pause"
    for msg in paused:
        _, first, n, _, _ = header(msg)
        assert first + n - 1 <= last_index, "chunk published while paused"
    answer = jeffcott.service("resume")
    assert answer.success and "resumed" in answer.message, answer.message
    wait_until("chunks after resume", lambda: any(
        header(m)[1] > last_index for m in current_run(listener.get("probes"))),
        process=jeffcott.process)
    chunks = current_run(listener.get("probes"))
    assert_contiguous(chunks)
    after = next(m for m in chunks if header(m)[1] > last_index)
    assert header(after)[1] == last_index + 1, "the stream did not resume at the next sample"


@pytest.mark.ros
def test_trigger_event_applies_the_scenario_event_now(jeffcott):
    listener = jeffcott.listener
    assert jeffcott.service("pause").success
    before = listener.count("probes")
    answer = jeffcott.service("reset")
    assert answer.success and "still paused" in answer.message, answer.message
    since = len(listener.get("/diagnostics"))
    answer = jeffcott.service("trigger_event")
    assert answer.success and "unbalance_step" in answer.message, answer.message
    status = wait_status(listener, "the triggered event in the diagnostics",
                         lambda s: "unbalance_step" in s["last_event"], jeffcott.process, since)
    assert "triggered" in status["last_event"] and status["pending_events"] == "none"
    assert status["unbalance"] == "node 4: 0.0008 kg·m at 0°"
    again = jeffcott.service("trigger_event")
    assert not again.success and "no pending scenario event" in again.message
    wait_until("unbalance_magnitudes following the event", lambda: list(
        listener.get_parameters("/simulator", ["unbalance_magnitudes"])[0].double_array_value)
        == [8e-4])

    assert jeffcott.service("resume").success
    n_chunks = 8
    wait_until("chunks after the triggered event", lambda: len(
        since_last_restart(listener.get("probes"), before)) >= n_chunks, process=jeffcott.process)
    data = received(since_last_restart(listener.get("probes"), before)[:n_chunks],
                    jeffcott.info("probes"))
    triggered, untouched = offline("jeffcott_step", n_chunks, trigger=True), offline(
        "jeffcott_step", n_chunks)
    assert np.array_equal(data, triggered.data["probes"])
    # four times the unbalance: the response (still building up from rest) is well over twice
    late = slice(data.shape[1] // 2, None)
    assert np.ptp(data[:, late], axis=1).min() > 2 * np.ptp(untouched.data["probes"][:, late],
                                                            axis=1).max()


@pytest.mark.ros
def test_bad_parameter_updates_are_rejected_and_the_node_keeps_running(jeffcott):
    listener = jeffcott.listener
    rejected = {
        "real_time_factor": (-1.0, ["real_time_factor", "Min: 0.0", "Max: 100.0"]),
        "unbalance_magnitudes": ([-1e-4], ["unbalance_magnitudes[0]", ">= 0 kg·m"]),
        "unbalance_phases_deg": ([0.0, 10.0], ["unbalance_phases_deg", "one per unbalance node",
                                               "[4]"]),
        "speed": (0.0, ["speed", "(0, 10000] rad/s"]),
        "speed_rate": (0.0, ["speed_rate", "rad/s²"]),
        "method": ("rk4", ["read-only", "method"]),
        "no_such_parameter": (1.0, ["unknown parameter no_such_parameter",
                                    "node simulator has", "sample_rate"]),
    }
    for name, (value, words) in rejected.items():
        (result,) = listener.set_parameters("/simulator", {name: value})
        assert not result.successful, name
        for word in words:
            assert word in result.reason, (name, result.reason)
    count = listener.count("probes")
    wait_until("chunks after the rejected updates", lambda: listener.count("probes") > count + 5,
               process=jeffcott.process)

    since = len(listener.get("/diagnostics"))
    results = listener.set_parameters("/simulator", {"unbalance_magnitudes": [4e-4],
                                                     "real_time_factor": 2.0})
    assert all(r.successful for r in results), [r.reason for r in results]
    status = wait_status(listener, "the new unbalance and target in the diagnostics",
                         lambda s: s["unbalance"] == "node 4: 0.0004 kg·m at 0°"
                         and s["target_real_time_factor"] == "2", jeffcott.process, since)
    assert status["state"] == "running"
    assert_contiguous(since_last_restart(listener.get("probes")))


@pytest.mark.ros
def test_contact_gives_an_error_diagnostic_and_reset_restarts():
    scenario = DATA / "contact_jeffcott.yaml"
    with Domain() as domain, simulator(domain, "-p", f"scenario:={scenario}", *FAST) as process:
        listener = _listen(domain, ("probes", "keyphasor"))
        try:
            first = wait_status(listener, "an ERROR status", lambda s: s["level"] == ERROR,
                                process, timeout=FIRST_CHUNK_TIMEOUT)
            assert first["state"] == "failed" and first["failure"] == "contact"
            t_fail = float(first["failure_time"])
            assert 0.3 < t_fail < 1.0 and "pad" in first["failure_location"]
            assert f"t = {t_fail:.6f} s" in first["message"]
            assert first["failure_location"] in first["message"] and "minimum film" in \
                first["message"]
            assert process.alive()
            for service in ("trigger_event", "resume"):
                answer = listener.trigger(f"/simulator/{service}")
                assert not answer.success and "reset" in answer.message, answer.message
            sequence = max([header(m)[0] for m in listener.get("probes")], default=-1)

            since = len(listener.get("/diagnostics"))
            before = {t: listener.count(t) for t in ("probes", "keyphasor")}
            assert listener.trigger("/simulator/reset").success
            wait_status(listener, "running after the reset", lambda s: s["state"] == "running",
                        process, since)
            again = wait_status(listener, "the contact again", lambda s: s["level"] == ERROR,
                                process, since)
            assert again["failure_time"] == first["failure_time"]  # deterministic
            time.sleep(0.5)
            for topic in ("probes", "keyphasor"):
                msgs = since_last_restart(listener.get(topic), before[topic])
                assert_contiguous(msgs)
                assert header(msgs[0])[0] > sequence, "the sequence continues across the reset"
                info = ChannelInfo.from_msg(listener.get(f"{topic}/info")[-1])
                data = received(msgs, info)  # unpack_waveform rejects NaN and inf
                assert np.all(np.isfinite(data))
                _, f, n, dt, _ = header(msgs[-1])
                assert t_fail - 0.06 < (f + n - 1) * dt <= t_fail, "partial chunk not published"
            count = listener.count("probes")
            time.sleep(1.0)
            assert listener.count("probes") == count and process.alive()
        finally:
            listener.close()


@pytest.mark.ros
def test_bad_model_file_or_parameter_exits_nonzero_naming_the_field():
    with Domain() as domain:
        cases = [(("-p", f"model:={DATA / 'bad_viscosity.yaml'}", "-p", "scenario:=''"),
                  "supports[0].bearing.viscosity = -0.02"),
                 (("-p", "chunk_duration:=5.0"), "chunk_duration"),
                 (("-p", "method:=euler"), "parameter method = 'euler'"),
                 (("-p", "scenario:=jeffcott_step", "-p", "unbalance_magnitudes:=[-0.001]"),
                  "unbalance_magnitudes[0] = -0.001"),
                 (("-p", "sample_rate:=1.0e9"),
                  "parameter sample_rate = 1000000000.0: must be in [1, 1e+06] Hz"),
                 (("-p", "scenario:=jeffcott_step", "-p", "sample_rate:=100.0"),
                  "parameter sample_rate = 100 Hz: the output filter passes only up to 45 Hz")]
        processes = [simulator(domain, *args) for args, _ in cases]
        try:
            for process, (_, text) in zip(processes, cases, strict=True):
                assert process.wait(timeout=FIRST_CHUNK_TIMEOUT) != 0
                output = process.output()
                assert "cannot start" in output and text in output, output
                assert "Traceback" not in output, output
        finally:
            for process in processes:
                process.stop()


@pytest.mark.ros
def test_bringup_shows_status_lines_and_stops_cleanly_on_sigint():
    with Domain() as domain:
        argv = [sys.executable, "-m", "rotor_sim_ros.tools.bringup", "--model", "jeffcott",
                "--scenario", "jeffcott_step"]
        with NodeProcess(argv, domain.env) as bringup:
            def status_block():
                lines = bringup.output().splitlines()
                return any(line.startswith("t ") and following.startswith("µm pk-pk (last ")
                           and "left_x" in following
                           for line, following in zip(lines, lines[1:], strict=False))

            wait_until("a status block with the sim time and probe amplitudes", status_block,
                       timeout=FIRST_CHUNK_TIMEOUT, process=bringup)
            assert len(processes_in_domain(domain)) >= 3  # bringup, simulator, fft
            wait_until("the children's log lines", lambda: "[simulator]" in bringup.output()
                       and "[fft]" in bringup.output(), process=bringup)
            bringup.proc.send_signal(signal.SIGINT)
            assert bringup.wait(timeout=2 * TIMEOUT) == 0, bringup.output()
            output = bringup.output()
        assert "[simulator]" in output and "[fft]" in output
        assert "bringup: stopped fft (status 0), simulator (status 0)" in output, output
        assert "Traceback" not in output, output
        wait_until("no process left in the domain", lambda: not processes_in_domain(domain),
                   timeout=5)


@pytest.mark.ros
def test_a_subscriber_started_first_misses_nothing_and_unknown_parameters_are_named():
    """``wait_for_subscribers:=1`` holds the first chunk until the probes subscription has
    matched, so its first chunk is sample 0; a misspelt start-up parameter is warned about."""
    with Domain() as domain, simulator(domain, "-p", "scenario:=jeffcott_step", "-p",
                                       "wait_for_subscribers:=1", "-p", "smaple_rate:=100.0",
                                       *FAST) as process:
        wait_until("the waiting message", lambda: "waiting for 1 subscriptions on probes"
                   in process.output(), timeout=FIRST_CHUNK_TIMEOUT, process=process)
        assert "ignoring unknown parameter smaple_rate" in process.output()
        listener = _listen(domain, ("probes",))
        try:
            wait_until("probe chunks", lambda: listener.count("probes") >= 3,
                       timeout=FIRST_CHUNK_TIMEOUT, process=process)
            first = listener.get("probes")[0]
            assert header(first)[:2] == (0, 0), "the first chunk was not sample 0"
            assert_contiguous(listener.get("probes"))
        finally:
            listener.close()


@pytest.mark.ros
def test_start_paused_publishes_nothing_until_resume():
    with Domain() as domain, simulator(domain, "-p", "scenario:=jeffcott_step", "-p",
                                       "start_paused:=true", *FAST) as process:
        listener = _listen(domain, ("probes",))
        running = Running(domain, process, listener)
        try:
            wait_status(listener, "state paused", lambda s: s["state"] == "paused", process,
                        timeout=FIRST_CHUNK_TIMEOUT)
            assert listener.count("probes/info") == 1 and listener.count("probes") == 0
            assert running.service("resume").success
            wait_until("probe chunks after resume", lambda: listener.count("probes") >= 3,
                       process=process)
            assert header(listener.get("probes")[0])[:2] == (0, 0)
        finally:
            listener.close()


def _mapped(pid: int, library: str) -> bool:
    try:
        with open(f"/proc/{pid}/maps") as f:
            return library in f.read()
    except OSError:
        return False


def _interrupted_during_start_up(argv, env, after: float) -> tuple[int, str]:
    """Run ``argv``; once it has loaded numpy (past the interpreter's own start-up, inside the
    node's imports) wait ``after`` s and send SIGINT; return ``(status, output)``."""
    with NodeProcess(argv, env) as process:
        wait_until("numpy loaded", lambda: _mapped(process.pid, "_multiarray_umath"),
                   timeout=FIRST_CHUNK_TIMEOUT, process=process, interval=0.005)
        time.sleep(after)
        process.proc.send_signal(signal.SIGINT)
        status = process.wait(timeout=2 * TIMEOUT)
        return status, process.output()


@pytest.mark.ros
def test_ctrl_c_during_start_up_or_twice_exits_quietly():
    """Ctrl-C while the executable still imports, and a second Ctrl-C while the node shuts
    down, both end with status 0 and no traceback."""
    with Domain() as domain:
        argv = [str(BIN / "simulator"), "--ros-args", "-p", "scenario:=jeffcott_step"]
        for after in (0.0, 0.5):
            status, output = _interrupted_during_start_up(argv, domain.env, after)
            assert status == 0 and "Traceback" not in output, (after, status, output)
        with simulator(domain, "-p", "scenario:=jeffcott_step") as process:
            wait_until("the first chunk", lambda: "first chunk published" in process.output(),
                       timeout=FIRST_CHUNK_TIMEOUT, process=process)
            process.proc.send_signal(signal.SIGINT)
            time.sleep(0.05)
            process.proc.send_signal(signal.SIGINT)
            assert process.wait(timeout=2 * TIMEOUT) == 0, process.output()
            assert "Traceback" not in process.output()
