"""Throughput and latency of the FFT / condition-monitoring pipeline and node.

Two measurements, both with synthetic probe pairs (forward 1X orbit + 2X + noise) and a
keyphasor at a constant speed:

* ``pipeline``: :class:`ConditionMonitor` in this process, fed packed chunks as fast as it
  takes them (unpack + push + pack of every output, i.e. the node's work without DDS). Prints
  the sustained rate in multiples of real time and the processing time of block-completing
  chunks.
* ``dds``: the ``fft`` executable as a subprocess pinned to one core, fed over DDS at a paced
  multiple of real time. Prints the node's CPU use (so the real-time capacity of its core), the
  gaps it reported, and the latency from publishing the chunk that completes a block to
  receiving that block's spectrum (two DDS hops: an upper bound of arrival-to-publish).

Usage: ``.venv/bin/python bench/bench_fft.py [--mode pipeline|dds|all] [--channels 16]
[--rate 25600] [--chunk 256] [--seconds 30] [--speedup 1 4]``. Prints figures; asserts nothing.
"""

import argparse
import math
import os
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from rotor_sim_ros.messages.spectrum import KINDS, result_messages  # noqa: E402
from rotor_sim_ros.messages.waveform import ChannelInfo, pack_waveform, unpack_waveform  # noqa: E402
from rotor_sim_ros.monitoring import ConditionMonitor, MonitorConfig, ProbeSetup  # noqa: E402

OMEGA = 2 * math.pi * 9000.0 / 60.0


def describe(channels, rate):
    names = [f"b{i // 2}_{'xy'[i % 2]}" for i in range(channels)]
    pairs = [names[i:i + 2] for i in range(0, channels - 1, 2)]
    angles = [45.0 if i % 2 == 0 else 135.0 for i in range(channels)]
    probes = ChannelInfo("probes", tuple(names), ("m",) * channels, 1.0 / rate,
                         (("pairs", pairs), ("probe_angles_deg", angles)))
    keyphasor = ChannelInfo("keyphasor", ("shaft_angle", "shaft_speed"), ("rad", "rad/s"),
                            1.0 / rate)
    return probes, keyphasor


def make_chunks(probes, keyphasor, chunk, first, count, rng):
    """``count`` pairs of packed (probes, keyphasor) chunks, the first one number ``first``."""
    dt, c = probes.sample_interval, len(probes.channels)
    out = []
    for k in range(first, first + count):
        phi = OMEGA * np.arange(k * chunk, (k + 1) * chunk) * dt
        x = np.empty((c, chunk))
        x[0::2] = 2e-5 * np.cos(phi - 0.3) + 3e-6 * np.cos(2 * phi)
        x[1::2] = 2e-5 * np.sin(phi - 0.3)
        x += rng.normal(0.0, 1e-7, x.shape)
        out.append((pack_waveform(k, k * chunk, dt, x, probes.info_id),
                    pack_waveform(k, k * chunk, dt, np.vstack([phi, np.full_like(phi, OMEGA)]),
                                  keyphasor.info_id)))
    return out


def percentiles(values_ms):
    v = np.asarray(values_ms)
    return (f"median {np.median(v):.2f} ms, p95 {np.percentile(v, 95):.2f} ms, "
            f"max {v.max():.2f} ms (n={v.size})")


def bench_pipeline(args):
    probes, keyphasor = describe(args.channels, args.rate)
    config = MonitorConfig()
    setup = ProbeSetup.from_description(probes.channels, dict(probes.extra))
    monitor = ConditionMonitor(config, setup, keyphasor.channels, probes.sample_interval)
    n_chunks = int(args.seconds * args.rate / args.chunk)
    chunks = make_chunks(probes, keyphasor, args.chunk, 0, n_chunks, np.random.default_rng(1))
    block_ms, blocks = [], 0
    start = time.perf_counter()
    for p_msg, k_msg in chunks:
        t0 = time.perf_counter()
        p = unpack_waveform(p_msg, probes)
        results = monitor.push_probes(p.sequence, p.first_index, p.dt, p.data)
        k = unpack_waveform(k_msg, keyphasor)
        results += monitor.push_keyphasor(k.sequence, k.first_index, k.dt, k.data)
        for r in results:
            result_messages(r, config.scaling, blocks, dict.fromkeys(KINDS, 0))
            blocks += 1
        if results:
            block_ms.append(1e3 * (time.perf_counter() - t0))
    wall = time.perf_counter() - start
    data_s = n_chunks * args.chunk / args.rate
    print(f"pipeline: {args.channels} channels at {args.rate:g} Hz, {args.chunk}-sample chunks, "
          f"{config.lines} lines to {config.fmax:g} Hz, {config.window}, overlap "
          f"{config.overlap} (block {monitor.block}, hop {monitor.hop})")
    print(f"  {data_s:.1f} s of data in {wall:.2f} s: {data_s / wall:.1f}x real time "
          f"({args.channels * args.rate * data_s / wall / 1e6:.2f} M samples/s), {blocks} blocks")
    print(f"  block-completing chunk (unpack + analyse + pack): {percentiles(block_ms)}")


def cpu_seconds(pid):
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def bench_dds(args):
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import SingleThreadedExecutor
    from std_msgs.msg import Float64MultiArray, String

    from rotor_sim_ros.messages.qos import LATCHED
    from rotor_sim_ros.messages.spectrum import unpack_result

    probes, keyphasor = describe(args.channels, args.rate)
    domain = random.SystemRandom().randint(1, 200)
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    cores = sorted(os.sched_getaffinity(0))
    node_core, own_cores = cores[-1], cores[:-1] or cores
    proc = subprocess.Popen([str(Path(sys.executable).with_name("fft"))], env=env,
                            preexec_fn=lambda: os.sched_setaffinity(0, {node_core}),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.sched_setaffinity(0, set(own_cores))
    context = rclpy.context.Context()
    rclpy.init(context=context, domain_id=domain)
    node = rclpy.create_node("bench_fft_source", context=context)
    pub_p = node.create_publisher(Float64MultiArray, "probes", 50)
    pub_k = node.create_publisher(Float64MultiArray, "keyphasor", 50)
    for topic, info in (("probes/info", probes), ("keyphasor/info", keyphasor)):
        node.create_publisher(String, topic, LATCHED).publish(info.to_msg())
    received, gaps = [], [0]

    def on_spectrum(msg):
        received.append((time.perf_counter(), unpack_result("spectrum", msg).t_end))

    def on_diagnostics(msg):
        for s in msg.status:
            for kv in s.values:
                if s.name.endswith(": input") and kv.key in ("gap", "rewind"):
                    gaps[0] = max(gaps[0], int(kv.value))

    node.create_subscription(Float64MultiArray, "spectrum", on_spectrum, 50)
    node.create_subscription(DiagnosticArray, "/diagnostics", on_diagnostics, 10)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    rng = np.random.default_rng(2)
    print(f"dds: fft pinned to core {node_core}, source on {own_cores}; {args.channels} channels "
          f"at {args.rate:g} Hz in {args.chunk}-sample chunks, default node parameters")
    try:
        deadline = time.monotonic() + 20.0
        while pub_p.get_subscription_count() == 0 or pub_k.get_subscription_count() == 0:
            if time.monotonic() > deadline or proc.poll() is not None:
                raise RuntimeError("fft did not subscribe within 20 s")
            time.sleep(0.1)
        time.sleep(1.0)  # let the latched descriptions arrive
        first = 0
        for speedup in args.speedup:
            n_chunks = int(args.seconds * args.rate / args.chunk)
            # Each run continues the previous one's sample indices: one contiguous stream.
            chunks = make_chunks(probes, keyphasor, args.chunk, first, n_chunks, rng)
            period = args.chunk / args.rate / speedup
            sent = np.zeros(n_chunks)
            received.clear()
            cpu0, t0 = cpu_seconds(proc.pid), time.perf_counter()
            for k, (p_msg, k_msg) in enumerate(chunks):
                while time.perf_counter() < t0 + k * period:
                    time.sleep(min(0.002, max(0.0, t0 + k * period - time.perf_counter())))
                sent[k] = time.perf_counter()
                pub_p.publish(p_msg)
                pub_k.publish(k_msg)
            time.sleep(1.0)
            wall = sent[-1] - t0 + period
            cpu = cpu_seconds(proc.pid) - cpu0
            load = cpu / wall
            latency = []
            for when, t_end in received:
                last = round(t_end * args.rate)
                k = last // args.chunk - first
                if 0 <= k < n_chunks:
                    latency.append(1e3 * (when - sent[k]))
            data_s = n_chunks * args.chunk / args.rate
            print(f"  paced at {speedup:g}x real time ({data_s:.0f} s of data in {wall:.1f} s): "
                  f"node CPU {100 * load:.1f} % of a core -> capacity "
                  f"{speedup / load if load > 0 else float('inf'):.1f}x real time; "
                  f"{len(received)} spectra, gaps/rewinds reported {gaps[0]}")
            if latency:
                print(f"    chunk publish -> spectrum received: {percentiles(latency)}")
            first += n_chunks
    finally:
        executor.shutdown()
        node.destroy_node()
        context.try_shutdown()
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--mode", choices=("pipeline", "dds", "all"), default="all")
    parser.add_argument("--channels", type=int, default=16)
    parser.add_argument("--rate", type=float, default=25600.0)
    parser.add_argument("--chunk", type=int, default=256)
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--speedup", type=float, nargs="+", default=[1.0, 4.0])
    args = parser.parse_args()
    if args.mode in ("pipeline", "all"):
        bench_pipeline(args)
    if args.mode in ("dds", "all"):
        bench_dds(args)


if __name__ == "__main__":
    main()
