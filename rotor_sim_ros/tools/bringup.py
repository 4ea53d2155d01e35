"""Start the simulator and the FFT node, show a live status line, stop everything on Ctrl-C.

``python -m rotor_sim_ros.tools.bringup [--model M] [--scenario S] [--method rosw|rk4]
[--duration T]`` (what ``make run`` starts): the ``simulator`` and ``fft`` nodes run as child
processes with ``--ros-args --params-file <config>/simulator.yaml`` plus the overrides given,
their log lines are printed above the status line with a ``[simulator]`` / ``[fft]`` prefix,
and the status node runs in this process.  The simulator holds its first chunk until both
the FFT node and the status line have subscribed (``wait_for_subscribers:=2``), so neither
misses the start.  Ctrl-C (SIGINT) or SIGTERM stops the children (SIGINT, then SIGTERM and
SIGKILL if they hang) and exits with status 0; a child that exits by itself ends the bring-up
with status 1.  (``make run`` itself reports status 130 after Ctrl-C: make receives the same
SIGINT from the terminal and ends itself with it, whatever the bring-up returned.)
``ROS_AUTOMATIC_DISCOVERY_RANGE`` defaults to ``LOCALHOST``.

**Fleets**: ``--machines N`` or ``--machine [MODEL][:SCENARIO]`` (repeated, one per machine)
start a simulator and an FFT node per machine in the namespace ``/machine_<k>``
(``nodes/fleet.py``), and a status node per machine whose lines are prefixed
``[machine_<k>]``; each simulator waits for its own FFT node and status node.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

from ..nodes import fleet
from ..nodes.status_node import Display, StatusNode
from ..paths import config_dir
from .cli import METHOD_NAMES

CHILDREN = {"simulator": "rotor_sim_ros.nodes.simulator_node",
            "fft": "rotor_sim_ros.nodes.fft_node"}
STOP_TIMEOUT = 10.0  # s a child gets after SIGINT (the simulator finishes its chunk first)
BRINGUP_SUBSCRIBERS = 2
"""The simulator's ``wait_for_subscribers``: the FFT node and the status line subscribe to
``probes`` before the first chunk is computed."""
MAX_MACHINES = 64
"""Largest fleet of ``--machines`` (each machine is two processes and a status node)."""


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    """Parse the command line."""
    parser = argparse.ArgumentParser(
        prog="python -m rotor_sim_ros.tools.bringup",
        description="Run the simulator and the FFT node with a live status line (Ctrl-C stops).")
    parser.add_argument("--model", help="model name or file (default: the scenario's, else "
                                        "compressor8_tpb)")
    parser.add_argument("--scenario", help="scenario name or file ('' for none; default "
                                           "residual_unbalance)")
    parser.add_argument("--method", choices=METHOD_NAMES, help="integration method")
    parser.add_argument("--duration", type=float, metavar="T",
                        help="stop after T seconds of wall-clock time (default: run until "
                             "Ctrl-C)")
    parser.add_argument("--params-file", type=Path, default=None,
                        help="parameter file of both nodes (default <config>/simulator.yaml)")
    parser.add_argument("--machines", type=int, metavar="N",
                        help="a fleet of N machines in the namespaces /machine_1 .. /machine_N, "
                             "each running --model and --scenario")
    parser.add_argument("--machine", action="append", metavar="[MODEL][:SCENARIO]",
                        help="one machine of a fleet with its own model and scenario (an "
                             "empty part: --model / --scenario; 'MODEL:' no scenario); repeat "
                             "for each machine")
    args = parser.parse_args(argv)
    if args.duration is not None and not args.duration > 0:
        parser.error(f"--duration {args.duration}: must be > 0 s")
    if args.machines is not None and args.machine:
        parser.error("give either --machines N or one --machine per machine, not both")
    if args.machines is not None and not 1 <= args.machines <= MAX_MACHINES:
        parser.error(f"--machines {args.machines}: must be in [1, {MAX_MACHINES}]")
    return args


def machines(args: argparse.Namespace) -> list[fleet.Machine]:
    """Return the machines to start: one without namespace, or the command line's fleet."""
    if args.machine:
        given = [fleet.parse_machine(text, k) for k, text in enumerate(args.machine, 1)]
        return [fleet.Machine(m.namespace, m.model if m.model is not None else args.model,
                              m.scenario if m.scenario is not None else args.scenario)
                for m in given]
    if args.machines is not None:
        return [fleet.Machine(fleet.namespace(k), args.model, args.scenario)
                for k in range(1, args.machines + 1)]
    return [fleet.Machine("/", args.model, args.scenario)]


def child_command(module: str, params_file: Path, overrides: dict[str, str],
                  namespace: str = "/") -> list[str]:
    """Command line of a child node: ``python -m <module> --ros-args --params-file … -p …``.

    A ``namespace`` other than ``/`` puts the node into that fleet machine
    (:func:`~rotor_sim_ros.nodes.fleet.remaps`).
    """
    argv = [sys.executable, "-m", module, "--ros-args", "--params-file", str(params_file)]
    if namespace != "/":
        argv += fleet.remaps(namespace)
    for name, value in overrides.items():
        argv += ["-p", f"{name}:={value if value else repr('')}"]
    return argv


class Child:
    """A child node whose output lines are printed with a ``[name]`` prefix."""

    def __init__(self, name: str, argv: list[str], display: Display):
        self.name = name
        # line-buffered ROS console output, so the child's log lines arrive as they are written
        env = dict(os.environ, PYTHONUNBUFFERED="1", RCUTILS_LOGGING_BUFFERED_STREAM="1")
        # own session: a terminal's Ctrl-C reaches only the bring-up, which then stops the
        # children in order
        self.proc = subprocess.Popen(argv, env=env, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                     text=True, bufsize=1, start_new_session=True)
        self._reader = threading.Thread(target=self._forward, args=(display,), daemon=True)
        self._reader.start()

    def _forward(self, display: Display) -> None:
        for line in self.proc.stdout:
            display.message(f"[{self.name}] {line.rstrip()}")

    def stop(self, hurry: Callable[[], bool] = lambda: False) -> int:
        """Stop the child (SIGINT, then SIGTERM, then SIGKILL); returns its exit status.

        ``hurry()`` true (a second Ctrl-C) skips to SIGKILL.
        """
        for sig, timeout in ((signal.SIGINT, STOP_TIMEOUT), (signal.SIGTERM, 5.0),
                             (signal.SIGKILL, 5.0)):
            if self.proc.poll() is not None:
                break
            self.proc.send_signal(signal.SIGKILL if hurry() else sig)
            end = time.monotonic() + timeout
            while self.proc.poll() is None and time.monotonic() < end and not (
                    hurry() and sig != signal.SIGKILL):
                time.sleep(0.05)
        self._reader.join(timeout=2.0)
        return self.proc.wait()


class MachineDisplay:
    """The status lines and messages of one fleet machine, as prefixed lines of a display."""

    def __init__(self, display: Display, name: str):
        self.display, self.prefix = display, f"[{name}]"

    @property
    def width(self) -> int:
        """Columns left for a status line after the machine's prefix."""
        return max(self.display.width - len(self.prefix) - 1, 20)

    def status(self, lines: list[str]) -> None:
        """Print a status block (a fleet's blocks scroll, one per machine and period)."""
        for line in lines:
            self.display.message(f"{self.prefix} {line}")

    def message(self, text: str) -> None:
        """Print other output of the machine."""
        self.display.message(f"{self.prefix} {text}")

    def close(self) -> None:
        """Nothing to end: every line was printed whole."""


class _Signals:
    """SIGINT/SIGTERM, counted and never raised.

    An exception could be swallowed by a library or interrupt the clean-up: the first signal
    stops the bring-up, a second one stops the children at once.
    """

    def __init__(self) -> None:
        self.count = 0
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self)

    def __call__(self, _signum: int, _frame: object) -> None:
        self.count += 1


def run(args: argparse.Namespace, display: Display) -> int:
    """Run the bring-up until Ctrl-C, SIGTERM, the duration or a child's exit."""
    params_file = args.params_file or config_dir() / "simulator.yaml"
    if not params_file.is_file():
        display.message(f"bringup: parameter file {params_file} not found")
        return 1
    common = {"method": args.method} if args.method is not None else {}
    # the FFT node and this status line see the run from sample 0
    common["wait_for_subscribers"] = str(BRINGUP_SUBSCRIBERS)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    children: list[Child] = []
    status = 0
    signals = _Signals()
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    nodes: list[StatusNode] = []
    try:
        executor = SingleThreadedExecutor()
        for machine in machines(args):
            ns = machine.namespace
            prefix = "" if ns == "/" else f"{ns.strip('/')}/"
            shown = display if ns == "/" else MachineDisplay(display, ns.strip("/"))
            for name, module in CHILDREN.items():
                overrides = {**machine.overrides(), **common} if name == "simulator" else {}
                argv = child_command(module, params_file, overrides, ns)
                children.append(Child(prefix + name, argv, display))
            nodes.append(StatusNode(display=shown, namespace=ns))
            executor.add_node(nodes[-1])
        started = ", ".join(f"{c.name} (pid {c.proc.pid})" for c in children)
        display.message(f"bringup: started {started} with {params_file}; Ctrl-C stops")
        deadline = None if args.duration is None else time.monotonic() + args.duration
        while not signals.count and (deadline is None or time.monotonic() < deadline):
            executor.spin_once(timeout_sec=0.2)
            exited = [c for c in children if c.proc.poll() is not None]
            if exited:
                display.message("bringup: " + ", ".join(
                    f"{c.name} exited with status {c.proc.returncode}" for c in exited))
                status = 1
                break
    finally:
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
        codes = {}
        for child in reversed(children):
            codes[child.name] = child.stop(hurry=lambda: signals.count > 1)
        if codes:
            display.message("bringup: stopped " + ", ".join(
                f"{name} (status {code})" for name, code in codes.items()))
    return status


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m rotor_sim_ros.tools.bringup``."""
    args = parse_args(argv)
    return run(args, Display())


if __name__ == "__main__":
    sys.exit(main())
