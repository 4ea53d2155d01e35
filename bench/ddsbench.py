"""Shared code of the DDS benches (``bench_latency.py``, ``bench_soak.py``).

* :func:`run_session`: one measured run in its own ROS domain (``ROS_DOMAIN_ID`` reserved as
  in the tests, ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``): an independent consumer process
  subscribed to every topic starts first, then the nodes; after ``duration`` seconds of data
  everything is stopped (SIGINT, then SIGKILL) and the consumer's figures and every process's
  RSS and CPU are returned;
* :func:`print_topics`, :func:`print_processes`: the tables.

The consumer is this file run as a script (``python bench/ddsbench.py --out F [--fft]``). It
uses plain rclpy defaults, like a user's node: no transport profile of its own. It subscribes
reliable with the depths of ``docs/topics.md`` and records per topic: messages, lost chunks and
gap events (by the header's ``sequence`` and, for waveforms, ``first_sample_index``), reorders,
and two latencies from the writer's ``source_timestamp``: to the DDS ``received_timestamp``
(``dds``) and to the start of the Python callback (``app``, what a node sees), with when the
worst one was sent (s after the consumer's first chunk). It also pairs
every ``/clock`` with the chunk of each data topic that ends at that time and counts how often
``/clock`` came first (by DDS reception time and by callback order). On SIGINT it writes its
figures as JSON to ``--out`` and exits.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
import tempfile
import time
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

BENCH = Path(__file__).resolve().parent
sys.path.insert(0, str(BENCH.parent / "test"))

from rosutil import FIRST_CHUNK_TIMEOUT, Domain, NodeProcess, wait_until  # noqa: E402

from rotor_sim_ros.messages.spectrum import KINDS  # noqa: E402
from rotor_sim_ros.messages.streams import GROUP_TOPICS  # noqa: E402
from rotor_sim_ros.messages.waveform import H_FIRST, H_NS, H_SEQ, HEADER_LEN  # noqa: E402

DATA_TOPICS = tuple(GROUP_TOPICS.values())
FFT_TOPICS = tuple(KINDS)
DATA_DEPTH = 50  # the simulator's qos_depth default (docs/topics.md, QoS)
FFT_DEPTH = 10
READY = "consumer ready"
FIRST = "consumer first chunk"
BIN = Path(sys.executable).parent

# latency histogram: log-spaced bins of 1 % from 1 µs to 100 s (percentiles to 1 %)
_LO, _STEP = 1e-6, math.log(1.01)
_BINS = int(math.log(100.0 / _LO) / _STEP) + 2


class Latency:
    """Latencies in constant memory: a log-spaced histogram plus the exact maximum."""

    def __init__(self) -> None:
        self.counts = [0] * _BINS
        self.n = 0
        self.max = 0.0
        self.max_at = 0.0  # when the maximum was sent (wall clock, s)

    def add(self, seconds: float, sent: float) -> None:
        """Record the latency (s) of a message sent at ``sent`` (wall clock, s); a negative
        one (clock skew) counts as 0."""
        k = 0 if seconds <= _LO else min(_BINS - 1, int(math.log(seconds / _LO) / _STEP) + 1)
        self.counts[k] += 1
        self.n += 1
        if seconds > self.max:
            self.max, self.max_at = seconds, sent

    def percentile(self, q: float) -> float:
        """Upper edge of the bin holding the ``q``-th percentile (s); NaN when empty."""
        if not self.n:
            return math.nan
        rank, seen = q / 100.0 * self.n, 0
        for k, c in enumerate(self.counts):
            seen += c
            if seen >= rank and c:
                return min(self.max, _LO * math.exp(k * _STEP))
        return self.max

    def summary(self, start: float) -> dict[str, float]:
        """``{p50, p99, max}`` in ms and ``max_at``: when the maximum was sent, s after
        ``start`` (wall clock)."""
        return {"p50": 1e3 * self.percentile(50), "p99": 1e3 * self.percentile(99),
                "max": 1e3 * self.max if self.n else math.nan,
                "max_at": self.max_at - start if self.n else math.nan}


@dataclass
class TopicStats:
    """What one topic delivered to the consumer."""

    kind: str  # "waveform", "result" (FFT outputs: sequence only) or "other"
    messages: int = 0
    lost: int = 0  # chunks missing in forward jumps
    gaps: int = 0  # forward jumps
    reorders: int = 0  # sequence or index went backwards
    first_sequence: int | None = None
    expected: tuple[int, int] | None = None
    dds: Latency = field(default_factory=Latency)
    app: Latency = field(default_factory=Latency)

    def check_order(self, data: Sequence[float]) -> None:
        """Update the gap and reorder counts from a chunk's header."""
        if len(data) < HEADER_LEN:
            return
        seq = int(data[H_SEQ])
        first = int(data[H_FIRST]) if self.kind == "waveform" else 0
        if self.first_sequence is None:
            self.first_sequence = seq
        elif (seq, first) != self.expected:
            exp_seq, exp_first = self.expected
            if seq < exp_seq or first < exp_first:
                self.reorders += 1
            else:
                self.gaps += 1
                self.lost += seq - exp_seq
        n = int(data[H_NS]) if self.kind == "waveform" else 0
        self.expected = (seq + 1, first + n)

    def summary(self, start: float) -> dict[str, object]:
        """The figures as plain JSON values; times of the maxima in s after ``start``."""
        return {"kind": self.kind, "messages": self.messages, "lost": self.lost,
                "gaps": self.gaps, "reorders": self.reorders,
                "first_sequence": self.first_sequence,
                "dds": self.dds.summary(start), "app": self.app.summary(start)}


class ClockOrder:
    """Pairs each ``/clock`` with each data topic's chunk ending at that time."""

    KEEP = 400  # pending entries per side (20 s of chunks at the defaults)

    def __init__(self, topics: Sequence[str]) -> None:
        self.clocks: OrderedDict[int, int] = OrderedDict()  # clock ns -> received ns
        self.chunks = {t: OrderedDict() for t in topics}  # chunk end ns -> received ns
        self.pairs = dict.fromkeys(topics, 0)
        self.clock_first_dds = dict.fromkeys(topics, 0)
        self.clock_first_app = dict.fromkeys(topics, 0)
        self.first_clock: tuple[int, int] | None = None  # (sim ns, received ns)
        self.last_clock: tuple[int, int] | None = None

    @staticmethod
    def _keep(d: OrderedDict, key: int, value: int) -> None:
        d[key] = value
        while len(d) > ClockOrder.KEEP:
            d.popitem(last=False)

    def _pair(self, topic: str, clock_received: int, chunk_received: int,
              clock_called_first: bool) -> None:
        self.pairs[topic] += 1
        self.clock_first_dds[topic] += clock_received < chunk_received
        self.clock_first_app[topic] += clock_called_first

    def on_clock(self, t_ns: int, received: int) -> None:
        """A ``/clock`` of sim time ``t_ns`` received at ``received`` (DDS, ns)."""
        if self.first_clock is None:
            self.first_clock = (t_ns, received)
        self.last_clock = (t_ns, received)
        self._keep(self.clocks, t_ns, received)
        for topic, chunks in self.chunks.items():
            if t_ns in chunks:
                self._pair(topic, received, chunks.pop(t_ns), False)

    def on_chunk(self, topic: str, data: Sequence[float], received: int) -> None:
        """A chunk of a data topic received at ``received`` (DDS, ns)."""
        end = round((data[H_FIRST] + data[H_NS] - 1) * data[3] * 1e9)  # header: sample interval
        if end in self.clocks:
            self._pair(topic, self.clocks[end], received, True)
        else:
            self._keep(self.chunks[topic], end, received)

    def rate(self) -> float | None:
        """Sim time over wall time between the first and the last ``/clock`` received (the
        live real-time factor as a consumer sees it), ``None`` before two."""
        if self.first_clock is None or self.last_clock[1] == self.first_clock[1]:
            return None
        return (self.last_clock[0] - self.first_clock[0]) / (self.last_clock[1]
                                                           - self.first_clock[1])

    def summary(self) -> dict[str, dict[str, int]]:
        """Per data topic: pairs, /clock first by DDS time and by callback order."""
        return {t: {"pairs": self.pairs[t], "clock_first_dds": self.clock_first_dds[t],
                    "clock_first_app": self.clock_first_app[t]} for t in self.pairs}


def consume(out: Path, with_fft: bool) -> None:
    """The consumer process: subscribe to every topic until SIGINT, then write ``out``."""
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64MultiArray, String

    from rotor_sim_ros.messages.qos import CLOCK, LATCHED, reliable

    rclpy.init()
    node = rclpy.create_node("bench_consumer")
    stats: dict[str, TopicStats] = {}
    order = ClockOrder(DATA_TOPICS)
    first_seen: list[float] = []  # when the first chunk came (wall clock, s)

    def subscribe(topic, msg_type, qos, kind, on_data=None):
        s = stats[topic] = TopicStats(kind)

        def callback(msg, info):
            now, sent = time.time_ns(), info["source_timestamp"]
            s.messages += 1
            s.dds.add(1e-9 * (info["received_timestamp"] - sent), 1e-9 * sent)
            s.app.add(1e-9 * (now - sent), 1e-9 * sent)
            if on_data is not None:
                on_data(msg, info["received_timestamp"])

        node.create_subscription(msg_type, topic, callback, qos)

    def waveform(topic):
        def on_data(msg, received):
            stats[topic].check_order(msg.data)
            order.on_chunk(topic, msg.data, received)
            if not first_seen:
                first_seen.append(time.time())
                print(FIRST, flush=True)
        return on_data

    def result(topic):
        return lambda msg, received: stats[topic].check_order(msg.data)

    for topic in DATA_TOPICS:
        subscribe(topic, Float64MultiArray, reliable(DATA_DEPTH), "waveform", waveform(topic))
        subscribe(f"{topic}/info", String, LATCHED, "other")
    for topic in FFT_TOPICS if with_fft else ():
        subscribe(topic, Float64MultiArray, reliable(FFT_DEPTH), "result", result(topic))
        subscribe(f"{topic}/info", String, LATCHED, "other")
    subscribe("/clock", Clock, CLOCK, "other",
              lambda msg, received: order.on_clock(
                  msg.clock.sec * 1_000_000_000 + msg.clock.nanosec, received))
    subscribe("/diagnostics", DiagnosticArray, reliable(10), "other")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    print(READY, flush=True)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        start = first_seen[0] if first_seen else time.time()
        out.write_text(json.dumps({"topics": {t: s.summary(start) for t, s in stats.items()},
                                   "clock_order": order.summary(),
                                   "clock_rate": order.rate()}))
        node.destroy_node()
        rclpy.try_shutdown()


def proc_figures(pid: int) -> dict[str, float]:
    """RSS and peak RSS (MB) from ``/proc/<pid>/status`` and CPU seconds from ``stat``."""
    status = Path(f"/proc/{pid}/status").read_text().splitlines()
    kb = {line.split(":")[0]: int(line.split()[1]) for line in status
          if line.startswith(("VmRSS", "VmHWM"))}
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    cpu = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    return {"rss_mb": kb["VmRSS"] / 1024, "hwm_mb": kb["VmHWM"] / 1024, "cpu_s": cpu}


@dataclass
class SessionResult:
    """One run: the consumer's figures and each process's start/end figures."""

    label: str
    duration: float
    topics: dict[str, dict]
    clock_order: dict[str, dict[str, int]]
    clock_rate: float | None
    processes: dict[str, tuple[dict[str, float], dict[str, float]]]


def node_argv(executable: str, *ros_args: str) -> list[str]:
    """Command line of a node executable of the venv with ``--ros-args``."""
    return [str(BIN / executable), "--ros-args", *ros_args]


def run_session(label: str, nodes: dict[str, list[str]], duration: float, with_fft: bool,
                node_env: dict[str, str] | None = None) -> SessionResult:
    """Run ``nodes`` (name → argv, started in order) with the consumer for ``duration`` s of
    data in a fresh domain; ``node_env`` adds variables to the nodes' environment only."""
    with tempfile.TemporaryDirectory() as tmp, Domain() as domain:
        out = Path(tmp) / "consumer.json"
        argv = [sys.executable, str(Path(__file__)), "--out", str(out)]
        consumer = NodeProcess(argv + (["--fft"] if with_fft else []), domain.env)
        procs: dict[str, NodeProcess] = {"consumer": consumer}
        try:
            wait_until("the consumer", lambda: READY in consumer.output(), process=consumer)
            env = dict(domain.env, **(node_env or {}))
            for name, node in nodes.items():
                procs[name] = NodeProcess(node, env)
            wait_until("the first chunk", lambda: FIRST in consumer.output(),
                       timeout=FIRST_CHUNK_TIMEOUT, process=procs[next(iter(nodes))])
            start = {n: proc_figures(p.pid) for n, p in procs.items()}
            t0 = time.monotonic()
            while time.monotonic() < t0 + duration:
                dead = [n for n, p in procs.items() if not p.alive()]
                if dead:
                    raise RuntimeError(f"{dead[0]} exited:\n{procs[dead[0]].output()}")
                time.sleep(min(1.0, max(0.0, t0 + duration - time.monotonic())))
            end = {n: proc_figures(p.pid) for n, p in procs.items()}
            for name in reversed(list(nodes)):
                procs[name].stop()
            time.sleep(1.0)  # let the consumer take what is still in flight
            consumer.proc.send_signal(signal.SIGINT)
            wait_until("the consumer's figures", out.exists)
            figures = json.loads(out.read_text())
        finally:
            for p in reversed(list(procs.values())):
                p.__exit__()
    return SessionResult(label, duration, figures["topics"], figures["clock_order"],
                         figures["clock_rate"], {n: (start[n], end[n]) for n in procs})


def print_topics(result: SessionResult) -> None:
    """Per topic: messages, gaps, reorders, latencies; then the ``/clock`` order."""
    print(f"\n== {result.label}: {result.duration:.0f} s ==")
    print(f"{'topic':<22}{'msgs':>7}{'gaps':>6}{'lost':>6}{'reord':>6}{'first':>6}"
          f"  app p50/p99/max ms (max at s)      dds p50/p99/max ms")
    for topic, s in result.topics.items():
        if not s["messages"] and topic.endswith("/info"):
            continue
        first = "-" if s["first_sequence"] is None else str(s["first_sequence"])
        app, dds = s["app"], s["dds"]
        lat = (f"{app['p50']:7.2f} {app['p99']:7.2f} {app['max']:8.2f} ({app['max_at']:6.1f})  "
               f"{dds['p50']:7.2f} {dds['p99']:7.2f} {dds['max']:8.2f}")
        print(f"{topic:<22}{s['messages']:>7}{s['gaps']:>6}{s['lost']:>6}{s['reorders']:>6}"
              f"{first:>6}  {lat}")
    if result.clock_rate is not None:
        print(f"live real-time factor (sim time over wall time between the first and the last "
              f"/clock the consumer received): {result.clock_rate:.2f}")
    print("/clock before the chunk it describes (of the pairs matched):")
    for topic, c in result.clock_order.items():
        if c["pairs"]:
            print(f"  {topic:<20} {c['pairs']:>6} pairs: by DDS reception time "
                  f"{c['clock_first_dds']:>5} ({100 * c['clock_first_dds'] / c['pairs']:5.1f} %),"
                  f" by callback order {c['clock_first_app']:>5} "
                  f"({100 * c['clock_first_app'] / c['pairs']:5.1f} %)")


def print_processes(result: SessionResult) -> None:
    """RSS at start and end, peak RSS and CPU use of every process."""
    print(f"{'process':<12}{'RSS start MB':>14}{'RSS end MB':>12}{'peak MB':>9}{'CPU %':>7}")
    for name, (a, b) in result.processes.items():
        cpu = 100 * (b["cpu_s"] - a["cpu_s"]) / result.duration
        print(f"{name:<12}{a['rss_mb']:>14.1f}{b['rss_mb']:>12.1f}{b['hwm_mb']:>9.1f}"
              f"{cpu:>7.1f}")


def main() -> None:
    """The consumer process (see the module docstring)."""
    parser = argparse.ArgumentParser(description="bench consumer of every topic")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--fft", action="store_true", help="also the FFT node's outputs")
    args = parser.parse_args()
    consume(args.out, args.fft)


if __name__ == "__main__":
    main()
