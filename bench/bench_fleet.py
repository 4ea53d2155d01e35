"""The cost of each simulated machine of a fleet: CPU, memory and the real-time factor kept.

For each fleet size N, ``python -m rotor_sim_ros.tools.bringup --machines N`` runs (at the
parameter file's real-time target, 1 by default) in a ROS domain of its own; once every
machine prints status lines, the CPU time of every process is measured over ``--seconds`` of
wall time (``/proc/<pid>/stat``), with its resident memory at the end, and the real-time factor
each machine's simulator reports.  Printed per fleet size: per machine the simulator's and the
FFT node's share of a core and memory, the bring-up process (all status nodes) and the
real-time factors.

Usage: ``python bench/bench_fleet.py [--machines 1 2 3] [--model compressor8_tpb]
[--scenario api_baseline] [--seconds 20]``
"""

from __future__ import annotations

import argparse
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TICK = os.sysconf("SC_CLK_TCK")
PAGE = os.sysconf("SC_PAGE_SIZE")
STATUS = re.compile(r"^\[(machine_\d+)\] t [\d.]+ s \| RTF ([\d.]+)")
START_TIMEOUT = 300.0


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK  # utime, stime


def rss_mb(pid: int) -> float:
    return int(Path(f"/proc/{pid}/statm").read_text().split()[1]) * PAGE / 2**20


def children(pid: int) -> dict[int, str]:
    """Child pid -> role (``machine_k/simulator`` or ``machine_k/fft``) of the bring-up."""
    out = {}
    for child in Path(f"/proc/{pid}/task/{pid}/children").read_text().split():
        cmd = Path(f"/proc/{child}/cmdline").read_bytes().split(b"\0")
        text = [c.decode() for c in cmd if c]
        module = text[text.index("-m") + 1].rsplit(".", 1)[-1]
        ns = next(a.split(":=/")[1] for a in text if a.startswith("__ns:="))
        out[int(child)] = f"{ns}/{'simulator' if 'simulator' in module else 'fft'}"
    return out


def measure(n: int, args) -> dict:
    env = dict(os.environ, ROS_DOMAIN_ID=str(random.randint(100, 199)),
               ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", PYTHONUNBUFFERED="1")
    log = tempfile.TemporaryFile("w+")
    argv = [sys.executable, "-m", "rotor_sim_ros.tools.bringup", "--machines", str(n),
            "--model", args.model, "--scenario", args.scenario]
    proc = subprocess.Popen(argv, env=env, stdout=log, stderr=subprocess.STDOUT)

    def lines() -> list[str]:
        log.flush()
        log.seek(0)
        return log.read().splitlines()

    try:
        end = time.monotonic() + START_TIMEOUT
        while len({m.group(1) for m in map(STATUS.match, lines()) if m}) < n:
            if time.monotonic() > end or proc.poll() is not None:
                raise RuntimeError("the fleet did not start:\n" + "\n".join(lines()[-20:]))
            time.sleep(0.5)
        time.sleep(args.settle)
        roles = children(proc.pid)
        pids = {**roles, proc.pid: "bringup"}
        before = {pid: cpu_seconds(pid) for pid in pids}
        t0 = time.monotonic()
        time.sleep(args.seconds)
        wall = time.monotonic() - t0
        cpu = {role: (cpu_seconds(pid) - before[pid]) / wall for pid, role in pids.items()}
        rss = {role: rss_mb(pid) for pid, role in pids.items()}
        rtf: dict[str, list[float]] = {}
        for m in map(STATUS.match, lines()[-4 * n * int(args.seconds):]):
            if m:
                rtf.setdefault(m.group(1), []).append(float(m.group(2)))
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=60)
    return {"cpu": cpu, "rss": rss, "rtf": rtf}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--machines", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--model", default="compressor8_tpb")
    parser.add_argument("--scenario", default="api_baseline")
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--settle", type=float, default=5.0)
    args = parser.parse_args()
    print(f"{args.model} / {args.scenario}, real-time target 1, {args.seconds:g} s measured")
    print(f"{'machines':>8} {'sim CPU':>9} {'fft CPU':>8} {'sim MB':>7} {'fft MB':>7} "
          f"{'bringup CPU':>11} {'RTF (per machine, min-max)':>28}")
    for n in args.machines:
        r = measure(n, args)
        sims = [v for k, v in r["cpu"].items() if k.endswith("/simulator")]
        ffts = [v for k, v in r["cpu"].items() if k.endswith("/fft")]
        sim_mb = [v for k, v in r["rss"].items() if k.endswith("/simulator")]
        fft_mb = [v for k, v in r["rss"].items() if k.endswith("/fft")]
        rtf = " ".join(f"{min(v):.2f}-{max(v):.2f}" for _, v in sorted(r["rtf"].items()))
        print(f"{n:8d} {100 * sum(sims) / n:8.1f}% {100 * sum(ffts) / n:7.1f}% "
              f"{sum(sim_mb) / n:7.0f} {sum(fft_mb) / n:7.0f} {100 * r['cpu']['bringup']:10.1f}% "
              f"{rtf:>28}")
    print("CPU: share of one core per process (mean over the machines); MB: resident memory")


if __name__ == "__main__":
    main()
