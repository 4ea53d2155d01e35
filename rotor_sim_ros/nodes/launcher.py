"""Console entry points of the node executables, and the signal handling of node processes.

The executables are ``simulator``, ``fft`` and ``status``; every node process shares the
SIGINT/SIGTERM handling here.

Signals set a flag (:data:`STOP`) instead of raising ``KeyboardInterrupt``: an exception raised
at an arbitrary point can be swallowed by a broad ``except`` in any library (seen during the
imports at start-up, when the node then kept running), and a second one can interrupt the
clean-up.  The main thread of a node only waits for the flag (``entry.run_node``), so a Ctrl-C
is acted on within 0.1 s at any moment, start-up included, and later signals are only noted.

The executables start here, where nothing heavy is imported yet: the handler is installed
first, the node module (rclpy, numpy, scipy, the compiled kernels: a second or more) is
imported, and a Ctrl-C that came meanwhile ends the process with status 0, as a node stopped
by Ctrl-C does.  (A signal in the first milliseconds, while the Python interpreter itself
starts, is reported by the interpreter before any package code runs.)
"""

from __future__ import annotations

import importlib
import signal
import sys
import threading


class StopSignals:
    """SIGINT/SIGTERM handler: the first signal sets :attr:`requested`, later ones are noted."""

    def __init__(self) -> None:
        self.event = threading.Event()
        self.name = "node"

    @property
    def requested(self) -> bool:
        """Whether a stop was asked for (a signal, or :meth:`set`)."""
        return self.event.is_set()

    def install(self, name: str) -> StopSignals:
        """Handle SIGINT and SIGTERM from now on (main thread); ``name`` labels the notes."""
        self.name = name
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self)
        return self

    def set(self) -> None:
        """Ask to stop (later signals are then only noted)."""
        self.event.set()

    @staticmethod
    def ignore() -> None:
        """Ignore SIGINT and SIGTERM from now on: the process is exiting.

        While the interpreter finalises it puts the default action back for the signals it
        handled, so a Ctrl-C in those last milliseconds would end a cleanly stopped process
        with status -2.
        """
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, signal.SIG_IGN)

    def wait(self, timeout: float) -> bool:
        """Wait up to ``timeout`` s for a stop request; returns whether there is one."""
        return self.event.wait(timeout)

    def __call__(self, signum: int, _frame: object) -> None:
        """Handle a signal: the first sets the flag, later ones are noted on stderr."""
        if not self.requested:
            self.event.set()
            return
        sys.stderr.write(f"[{self.name}] {signal.Signals(signum).name}: already stopping "
                         "(finishing the chunk in progress)\n")


STOP = StopSignals()
"""The process's stop flag, shared by the entry points and ``entry.run_node``."""


def _start(module: str) -> None:
    STOP.install(module)
    main = importlib.import_module(f"rotor_sim_ros.nodes.{module}").main
    if STOP.requested:
        STOP.ignore()
        raise SystemExit(0)
    main()


def simulator() -> None:
    """Run the simulator node (``ros2 run rotor_sim_ros simulator``)."""
    _start("simulator_node")


def fft() -> None:
    """Run the FFT node (``ros2 run rotor_sim_ros fft``)."""
    _start("fft_node")


def status() -> None:
    """Run the status node (``ros2 run rotor_sim_ros status``)."""
    _start("status_node")
