"""Console entry points of the node executables (``simulator``, ``fft``, ``status``).

Importing a node loads rclpy, numpy, scipy and the compiled kernels, a second or more; a
Ctrl-C in that time would print a ``KeyboardInterrupt`` traceback from the middle of an import.
The executables start here instead, where nothing heavy is imported yet: the node module is
imported under a guard, and a Ctrl-C during the import ends the process with status 0, as a
node stopped by Ctrl-C does.  (A signal in the first few milliseconds, while the Python
interpreter itself starts, is reported by the interpreter before any package code runs.)
"""

from __future__ import annotations

import importlib


def _start(module: str) -> None:
    try:
        main = importlib.import_module(f"rotor_sim_ros.nodes.{module}").main
    except KeyboardInterrupt:
        raise SystemExit(0) from None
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
